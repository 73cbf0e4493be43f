#!/usr/bin/env python3
"""Throughput of granular against LAMMPS on the same sheared frictional system.

Both codes start from the same relaxed state (granular's, exported with
`granular export --format lammps-data`), use the same dt, skin, contact stiffness, damping and
friction, and shear at the same rate (LAMMPS: pair_style gran/hooke/history, 2D,
fix deform xy erate ... remap v). Runs alternate between the codes; the medians of the
repeats are reported, with particle-steps per second = N * steps / loop time.

Usage: bench/lammps_compare.py [--granular build/granular] [--n 8000] [--phi 0.82] [--mu 1]
          [--rate 1e-4] [--steps 4000] [--repeats 3] [--threads 1 2] [--json OUT.json]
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


def granular_run(binary, work, args, extra, threads, out):
    cmd = [binary, "run", os.path.join(work, "bench.toml"), "-o", out, "--overwrite", "--quiet",
           "--threads", str(threads)] + sum((["--set", s] for s in extra), [])
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
    with h5py.File(out, "r") as f:
        return float(f["summary"].attrs["particle_steps_per_second"])


def lammps_run(work, data, args, ranks):
    # gran/hooke/history: F_n = kn delta - m_eff gamma_n v_n with m_eff = m/2, so gamma = 2 eta.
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
thermo {args.steps}
run {args.steps}
""")
    cmd = ["lmp", "-in", script, "-log", "none"]
    if ranks > 1:
        cmd = ["mpirun", "--allow-run-as-root", "--oversubscribe", "-np", str(ranks)] + cmd
    out = subprocess.run(cmd, check=True, capture_output=True, text=True, cwd=work).stdout
    m = re.search(r"Loop time of ([0-9.eE+-]+) on \d+ procs for (\d+) steps with (\d+) atoms", out)
    if not m:
        sys.exit("could not parse LAMMPS output:\n" + out[-2000:])
    t, steps, n = float(m.group(1)), int(m.group(2)), int(m.group(3))
    return n * steps / t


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
    ap.add_argument("--json")
    args = ap.parse_args()
    work = tempfile.mkdtemp(prefix="granular-bench-")
    with open(os.path.join(work, "bench.toml"), "w") as f:
        f.write(f"""[system]
N = {args.n}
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
[output]
series_interval = 1000000
checkpoint_interval = 1000000000
""")
    init = os.path.join(work, "init.h5")
    granular_run(args.granular, work, args, [], 1, init)
    data = os.path.join(work, "init.data")
    subprocess.run([args.granular, "export", init, "--format", "lammps-data", "-o", data], check=True,
                   stdout=subprocess.DEVNULL)
    extra = [f"system.initial={init}", f"protocol.steps={args.steps}"]
    results = {}
    for threads in args.threads:
        ours, theirs = [], []
        for _ in range(args.repeats):
            ours.append(granular_run(args.granular, work, args, extra, threads, os.path.join(work, "run.h5")))
            theirs.append(lammps_run(work, data, args, threads))
        g, l = statistics.median(ours), statistics.median(theirs)
        results[threads] = {"granular": g, "lammps": l, "ratio": g / l, "granular_all": ours, "lammps_all": theirs}
        print(f"N={args.n} phi={args.phi} mu={args.mu} rate={args.rate} threads/ranks={threads}: "
              f"granular {g:.3e}  LAMMPS {l:.3e} particle-steps/s  ratio {g / l:.2f}  "
              f"(medians of {args.repeats})", flush=True)
    if 1 in results and 2 in results:
        print(f"granular 2-thread speed-up: {results[2]['granular'] / results[1]['granular']:.2f}x")
    if args.json:
        with open(args.json, "w") as f:
            json.dump({"args": vars(args), "results": results}, f, indent=1)


if __name__ == "__main__":
    main()
