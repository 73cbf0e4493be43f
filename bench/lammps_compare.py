#!/usr/bin/env python3
"""Throughput of granular against LAMMPS on the same sheared frictional system.

Both codes start from the same relaxed state (granular's, exported with
`granular export --format lammps-data`), use the same dt, skin, contact stiffness, damping and
friction, and shear at the same rate (LAMMPS: pair_style gran/hooke/history, 2D,
fix deform xy erate ... remap v). Runs alternate between the codes; the medians of the
repeats are reported, with particle-steps per second = N * steps / loop time.

Usage: bench/lammps_compare.py [--granular build/granular] [--n 8000] [--phi 0.82] [--mu 1]
          [--rate 1e-4] [--steps 4000] [--repeats 3] [--threads 1 2] [--json OUT.json]
       bench/lammps_compare.py --scaling 1000 8000 32000 128000 [--particle-steps 2.4e7] ...
       bench/lammps_compare.py --output-cost [--n 8000 --steps 4000 ...]
       bench/lammps_compare.py --memory [--n 128000]

One-thread runs of both codes are pinned to one core (--cpu, default 0): the two vCPUs of
this project's VM run at different speeds. With threads 1 and 2, two one-thread runs are also
timed side by side (pinned one per core): their
summed speed over one run alone, in the same repeat, is the ceiling of a two-thread speed-up
on this machine (a shared host can give two busy cores much less than twice one). Speed-ups
are medians of the per-repeat ratios.

--scaling: one thread, granular and LAMMPS at each N (steps = particle-steps / N), with the
cost per particle-step relative to the first N. --output-cost: `granular run` with the default
output intervals against the same run with output off. --memory: bytes per particle of the
state, neighbour list and contact history, counted from vector capacities by
build/granular_bench after a short run (not the process RSS).
"""
import argparse
import json
import os
import re
import statistics
import subprocess
import sys
import tempfile

import h5py


def run_cmd(binary, work, extra, threads, out, config="bench.toml"):
    """`granular run` of the bench config with output off, the --set overrides `extra`."""
    return [binary, "run", os.path.join(work, config), "-o", out, "--overwrite", "--quiet",
            "--threads", str(threads)] + sum((["--set", s] for s in extra), [])


def run_speed(out):
    with h5py.File(out, "r") as f:
        return float(f["summary"].attrs["particle_steps_per_second"])


# The core that one-thread runs of both codes are pinned to (--cpu; None: not pinned). The two
# vCPUs of this project's VM are not equal: pinned, the same run went 27% slower on vCPU 1 than
# on vCPU 0, for granular and LAMMPS alike (2026-12-17), so unpinned runs compared whichever
# core the scheduler chose for each code.
PIN_CPU = None


def pinned(cmd, cpu):
    return cmd if cpu is None else ["taskset", "-c", str(cpu)] + cmd


def granular_run(binary, work, args, extra, threads, out, config="bench.toml"):
    cmd = run_cmd(binary, work, extra, threads, out, config)
    subprocess.run(pinned(cmd, PIN_CPU) if threads == 1 else cmd, check=True, stdout=subprocess.DEVNULL)
    return run_speed(out)


def granular_side_by_side(binary, work, args, extra, outs):
    """Two one-thread runs at the same time (one per core): their summed speed is what two
    independent streams of work get from this machine now, the ceiling of a two-thread run."""
    procs = [subprocess.Popen(pinned(run_cmd(binary, work, extra, 1, out), None if PIN_CPU is None else k),
                              stdout=subprocess.DEVNULL) for k, out in enumerate(outs)]
    for p in procs:
        if p.wait() != 0:
            sys.exit("granular run failed in the side-by-side measurement")
    return sum(run_speed(out) for out in outs)


def bench_cmd(binary, work, init, steps, threads=1, repeats=1, sets=()):
    """The simulator loop alone (granular_bench) from the state `init`."""
    return [binary, os.path.join(work, "bench.toml"), "--set", f"system.initial={init}", "--steps", str(steps),
            "--threads", str(threads), "--repeats", str(repeats)] + sum((["--set", s] for s in sets), [])


def granular_bench(binary, work, init, steps, threads=1, repeats=1, sets=()):
    out = subprocess.run(bench_cmd(binary, work, init, steps, threads, repeats, sets), check=True,
                         capture_output=True, text=True).stdout
    return json.loads(out.strip().splitlines()[-1])


def lammps_run(work, data, args, ranks, steps=None):
    # gran/hooke/history: F_n = kn delta - m_eff gamma_n v_n with m_eff = m/2, so gamma = 2 eta.
    steps = steps or args.steps
    script = os.path.join(work, "bench.lmp")
    with open(script, "w") as f:
        f.write(f"""dimension 2
units lj
atom_style sphere
boundary p p p
comm_modify vel yes
read_data {data}
pair_style gran/hooke/history 1.0 0.2 2.0 2.0 {args.mu} 1
pair_coeff * *
neighbor {args.skin} bin
neigh_modify delay 0 every 1 check yes
timestep 0.05
fix 1 all nve/sphere
fix 2 all enforce2d
fix 3 all deform 1 xy erate {args.rate} remap v
thermo {steps}
run {steps}
""")
    cmd = ["lmp", "-in", script, "-log", "none"]
    if ranks > 1:
        cmd = ["mpirun", "--allow-run-as-root", "--oversubscribe", "-np", str(ranks)] + cmd
    else:
        cmd = pinned(cmd, PIN_CPU)
    out = subprocess.run(cmd, check=True, capture_output=True, text=True, cwd=work).stdout
    m = re.search(r"Loop time of ([0-9.eE+-]+) on \d+ procs for (\d+) steps with (\d+) atoms", out)
    if not m:
        sys.exit("could not parse LAMMPS output:\n" + out[-2000:])
    t, steps, n = float(m.group(1)), int(m.group(2)), int(m.group(3))
    return n * steps / t


def write_config(work, args, n, output_default=False):
    output = "" if output_default else "[output]\nseries_interval = 1000000\ncheckpoint_interval = 1000000000\n"
    with open(os.path.join(work, "bench.toml" if not output_default else "bench_out.toml"), "w") as f:
        f.write(f"""[system]
N = {n}
phi = {args.phi}
seed = 1
[contact]
mu = {args.mu}
[integrator]
dt = 0.05
skin = {args.skin}
[protocol]
shear_rate = {args.rate}
steps = 1
warmup_strain = 0
{output}""")


def initial_state(args, work, n):
    """A relaxed state of N grains from granular, and the same as a LAMMPS data file."""
    write_config(work, args, n)
    init = os.path.join(work, f"init{n}.h5")
    granular_run(args.granular, work, args, [], 1, init)
    data = os.path.join(work, f"init{n}.data")
    subprocess.run([args.granular, "export", init, "--format", "lammps-data", "-o", data], check=True,
                   stdout=subprocess.DEVNULL)
    return init, data


def bench_binary(args):
    return os.path.join(os.path.dirname(os.path.abspath(args.granular)), "granular_bench")


def scaling(args, work):
    rows = []
    print(f"N-scaling, 1 thread / 1 rank, phi={args.phi} mu={args.mu} rate={args.rate}, "
          f"{args.particle_steps:.3g} particle-steps per run, medians of {args.repeats} rounds over all N", flush=True)
    print(f"{'N':>8} {'steps':>6} {'granular ps/s':>14} {'ns/ps':>7} {'rel.':>6} {'LAMMPS ps/s':>12} {'ratio':>6} {'bytes/particle':>15}")
    # Each round runs every N (both codes) once, so that a drift of the host over the minutes of
    # the measurement reaches every N alike instead of the N measured while it lasted.
    cases = []
    for n in args.scaling:
        init, data = initial_state(args, work, n)
        steps = max(100, int(round(args.particle_steps / n)))
        cases.append({"n": n, "init": init, "data": data, "steps": steps, "ours": [], "theirs": []})
    for _ in range(args.repeats):
        for c in cases:
            write_config(work, args, c["n"])  # bench.toml names N
            extra = [f"system.initial={c['init']}", f"protocol.steps={c['steps']}"]
            c["ours"].append(granular_run(args.granular, work, args, extra, 1, os.path.join(work, "run.h5")))
            c["theirs"].append(lammps_run(work, c["data"], args, 1, c["steps"]))
    for c in cases:
        n, steps, ours, theirs = c["n"], c["steps"], c["ours"], c["theirs"]
        g, l = statistics.median(ours), statistics.median(theirs)
        write_config(work, args, n)
        mem = granular_bench(bench_binary(args), work, c["init"], 200,
                             sets=["protocol.shear_rate=1e-2"])["bytes_per_particle"]["total"]  # with rebuilds, as --memory
        rows.append({"N": n, "steps": steps, "granular": g, "lammps": l, "ratio": g / l, "bytes_per_particle": mem,
                     "granular_all": ours, "lammps_all": theirs})
        rel = (1 / g) / (1 / rows[0]["granular"])
        print(f"{n:>8} {steps:>6} {g:>14.3e} {1e9 / g:>7.1f} {rel:>6.2f} {l:>12.3e} {g / l:>6.2f} {mem:>15.1f}", flush=True)
    costs = [1 / r["granular"] for r in rows]
    lammps_costs = [1 / r["lammps"] for r in rows]
    print(f"cost per particle-step: max/min = {max(costs) / min(costs):.2f} over N = {args.scaling[0]}..{args.scaling[-1]} "
          f"(LAMMPS on the same machine: {max(lammps_costs) / min(lammps_costs):.2f})")
    return rows


def output_cost(args, work):
    init, _ = initial_state(args, work, args.n)
    write_config(work, args, args.n, output_default=True)
    extra = [f"system.initial={init}", f"protocol.steps={args.steps}"]
    off, on = [], []
    for _ in range(args.repeats):
        off.append(granular_run(args.granular, work, args, extra, 1, os.path.join(work, "run.h5")))
        on.append(granular_run(args.granular, work, args, extra, 1, os.path.join(work, "run_out.h5"), "bench_out.toml"))
    o, d = statistics.median(off), statistics.median(on)
    print(f"N={args.n} steps={args.steps}: output off {o:.3e}, default output intervals {d:.3e} particle-steps/s; "
          f"output costs {100 * (o / d - 1):.1f}% of run time (medians of {args.repeats})")
    return {"off": o, "default": d, "cost_percent": 100 * (o / d - 1), "off_all": off, "default_all": on}


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--granular", default=os.path.join(os.path.dirname(__file__), "..", "build", "granular"))
    ap.add_argument("--n", type=int, default=8000)
    ap.add_argument("--phi", type=float, default=0.82)
    ap.add_argument("--mu", type=float, default=1.0)
    ap.add_argument("--rate", type=float, default=1e-4)
    ap.add_argument("--skin", type=float, default=0.2)
    ap.add_argument("--steps", type=int, default=4000)
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--threads", type=int, nargs="+", default=[1, 2])
    ap.add_argument("--scaling", type=int, nargs="+", help="N-scaling mode: these N, one thread")
    ap.add_argument("--particle-steps", type=float, default=2.4e7, help="work per run in --scaling mode")
    ap.add_argument("--output-cost", action="store_true", help="default output intervals against output off")
    ap.add_argument("--memory", action="store_true", help="bytes per particle at --n")
    ap.add_argument("--cpu", type=int, default=0,
                    help="core for the one-thread runs of both codes (taskset; -1: not pinned)")
    ap.add_argument("--json")
    args = ap.parse_args()
    global PIN_CPU
    PIN_CPU = None if args.cpu < 0 else args.cpu
    work = tempfile.mkdtemp(prefix="granular-bench-")
    if args.scaling:
        result = {"scaling": scaling(args, work)}
    elif args.output_cost:
        result = {"output_cost": output_cost(args, work)}
    elif args.memory:
        init, _ = initial_state(args, work, args.n)
        # Sheared fast enough that the list is rebuilt within the 200 steps: a rebuild keeps the
        # old list aside (its history is carried over by rows), and that buffer counts too.
        b = granular_bench(bench_binary(args), work, init, 200, sets=["protocol.shear_rate=1e-2"])
        print(f"N={args.n}: bytes per particle (vector capacities after 200 steps at rate 1e-2, "
              f"{b['list_builds']} list rebuilds): " +
              ", ".join(f"{k} {v:.1f}" for k, v in b["bytes_per_particle"].items()) +
              f"; {b['pairs_per_particle']:.2f} list pairs per particle")
        result = {"memory": b}
    else:
        result = {"results": compare(args, work)}
    if args.json:
        with open(args.json, "w") as f:
            json.dump({"args": vars(args), **result}, f, indent=1)


def compare(args, work):
    """Each repeat runs every thread count of both codes (and, with 1 and 2 threads, the
    side-by-side pair) back to back, so the ratios within a repeat are taken minutes apart at
    most: on a shared host the speed of a core drifts over minutes."""
    init, data = initial_state(args, work, args.n)
    extra = [f"system.initial={init}", f"protocol.steps={args.steps}"]
    ours = {t: [] for t in args.threads}
    theirs = {t: [] for t in args.threads}
    pair = []
    both = 1 in args.threads and 2 in args.threads
    for _ in range(args.repeats):
        for threads in args.threads:
            ours[threads].append(granular_run(args.granular, work, args, extra, threads, os.path.join(work, "run.h5")))
            theirs[threads].append(lammps_run(work, data, args, threads))
        if both:
            pair.append(granular_side_by_side(args.granular, work, args, extra,
                                              [os.path.join(work, "side_a.h5"), os.path.join(work, "side_b.h5")]))
    results = {}
    for threads in args.threads:
        g, l = statistics.median(ours[threads]), statistics.median(theirs[threads])
        results[threads] = {"granular": g, "lammps": l, "ratio": g / l, "granular_all": ours[threads],
                            "lammps_all": theirs[threads]}
        print(f"N={args.n} phi={args.phi} mu={args.mu} rate={args.rate} threads/ranks={threads}: "
              f"granular {g:.3e}  LAMMPS {l:.3e} particle-steps/s  ratio {g / l:.2f}  "
              f"(medians of {args.repeats})", flush=True)
    if both:
        speed_up = [b / a for a, b in zip(ours[1], ours[2])]
        ceiling = [b / a for a, b in zip(ours[1], pair)]
        lammps_up = [b / a for a, b in zip(theirs[1], theirs[2])]
        results["two_threads"] = {"speed_up": statistics.median(speed_up), "speed_up_all": speed_up,
                                  "side_by_side_all": pair, "ceiling": statistics.median(ceiling),
                                  "ceiling_all": ceiling, "lammps_two_ranks": statistics.median(lammps_up)}
        print(f"granular 2-thread speed-up {statistics.median(speed_up):.2f}x (repeats: "
              + " ".join(f"{x:.2f}" for x in speed_up) + "); LAMMPS 2 ranks "
              f"{statistics.median(lammps_up):.2f}x; two one-thread granular runs side by side "
              f"{statistics.median(ceiling):.2f}x one run (repeats: " + " ".join(f"{x:.2f}" for x in ceiling)
              + "), the most that two threads can get from this machine now", flush=True)
    return results


if __name__ == "__main__":
    main()
