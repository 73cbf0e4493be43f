#!/usr/bin/env python3
"""Paired A/B speed comparison of two granular builds on a noisy shared host.

Usage: bench/ab_compare.py BUILD_A/granular BUILD_B/granular [--n 8000 32000] [--phi 0.82]
          [--mu 1] [--rate 1e-4] [--rounds 3] [--particle-steps 1.2e7] [--threads 1]

Each round runs the simulator loop of A (BUILD_A/granular_bench) on core 0 and that of B on
core 1 at the same time, then swaps the cores; the round's ratio B/A is the geometric mean of
the two. Both runs see the same spell of the host, and the swap cancels a slower core: on this
project's 2-core VM that makes a 2% difference visible, which medians of runs taken one
after the other are not (the host drifts by 30% within minutes). The two runs share the
memory bandwidth, so the ratio is that of two busy cores. Prints the median ratio over the
rounds (> 1: B is faster) and each round's ratio.

With --threads 2 each run needs both cores, so the runs are taken one after the other in the
order A B B A (--sequential does the same with one thread, on core 0: each run then has the
shared cache and the memory bandwidth to itself), and the round's ratio is the geometric mean of the two pairs: a drift of the
host that is linear over the round cancels; anything faster does not, so take more rounds.
"""
import argparse
import json
import math
import os
import statistics
import subprocess
import tempfile

import lammps_compare as lc


def start(bench, cpu, work, init, steps):
    cmd = ["taskset", "-c", str(cpu)] + lc.bench_cmd(bench, work, init, steps)
    return subprocess.Popen(cmd, stdout=subprocess.PIPE, text=True)


def run_team(bench, work, init, steps, threads, cpu=None):
    cmd = lc.bench_cmd(bench, work, init, steps, threads)
    if cpu is not None:
        cmd = ["taskset", "-c", str(cpu)] + cmd
    out = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
    return json.loads(out.strip().splitlines()[-1])["particle_steps_per_second"]


def speed(proc):
    out, _ = proc.communicate()
    if proc.returncode != 0:
        raise SystemExit("granular_bench failed")
    return json.loads(out.strip().splitlines()[-1])["particle_steps_per_second"]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("a", help="granular binary of build A (its granular_bench sits beside it)")
    ap.add_argument("b", help="granular binary of build B")
    ap.add_argument("--n", type=int, nargs="+", default=[8000])
    ap.add_argument("--phi", type=float, default=0.82)
    ap.add_argument("--mu", type=float, default=1.0)
    ap.add_argument("--rate", type=float, default=1e-4)
    ap.add_argument("--skin", type=float, default=0.2)
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--particle-steps", type=float, default=1.2e7, help="work per run")
    ap.add_argument("--threads", type=int, default=1, help="threads of each run (> 1: runs one after the other)")
    ap.add_argument("--sequential", action="store_true",
                    help="one-thread runs one after the other on core 0 (A B B A), each with the caches and "
                         "memory to itself")
    args = ap.parse_args()
    args.granular = args.a  # the initial states come from build A
    bench_a, bench_b = (os.path.join(os.path.dirname(os.path.abspath(x)), "granular_bench") for x in (args.a, args.b))
    work = tempfile.mkdtemp(prefix="granular-ab-")
    for n in args.n:
        init, _ = lc.initial_state(args, work, n)
        steps = max(100, int(round(args.particle_steps / n)))
        ratios, sa, sb = [], [], []
        for _ in range(args.rounds):
            if args.threads > 1 or args.sequential:
                cpu = 0 if args.threads == 1 else None
                a0 = run_team(bench_a, work, init, steps, args.threads, cpu)
                b0 = run_team(bench_b, work, init, steps, args.threads, cpu)
                b1 = run_team(bench_b, work, init, steps, args.threads, cpu)
                a1 = run_team(bench_a, work, init, steps, args.threads, cpu)
                ratios.append(math.sqrt((b0 / a0) * (b1 / a1)))
                sa += [a0, a1]
                sb += [b0, b1]
                continue
            pa, pb = start(bench_a, 0, work, init, steps), start(bench_b, 1, work, init, steps)
            a0, b1 = speed(pa), speed(pb)
            pb, pa = start(bench_b, 0, work, init, steps), start(bench_a, 1, work, init, steps)
            b0, a1 = speed(pb), speed(pa)
            ratios.append(math.sqrt((b1 / a0) * (b0 / a1)))
            sa += [a0, a1]
            sb += [b0, b1]
        print(f"N={n} rate={args.rate}: B/A = {statistics.median(ratios):.3f} (rounds: "
              + " ".join(f"{x:.3f}" for x in ratios)
              + f"); A {statistics.median(sa):.3e}, B {statistics.median(sb):.3e} particle-steps/s "
              + ("(two busy cores)" if args.threads == 1 and not args.sequential
                 else f"({args.threads} threads, one run at a time)"),
              flush=True)


if __name__ == "__main__":
    main()
