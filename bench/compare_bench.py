#!/usr/bin/env python3
"""Paired Google Benchmark medians of two builds, for ratios on a shared, noisy machine.

Runs the baseline's and the new build's wearsim_bench in turn (A B, then B A, ...) for
--rounds rounds, each with --benchmark_repetitions, and prints per benchmark the median real
time of each and their ratio new/base. Alternating both binaries in one run makes the ratio
hold when the machine's speed drifts; quote ratios, not times.

Both run on one CPU (--cpu, default the last this process may use): the CPUs of a shared
machine need not be equally fast. On the 2-core CI machine (2026-12-24) the Fig. 5 impact took
124 us on CPU 0 and 95 us on CPU 1, the same binary, every time; unpinned, each process landed
on one or the other, and two binaries of the same code differed by 0.77x to 1.3x.

Usage: bench/compare_bench.py BASE_BENCH NEW_BENCH [--filter REGEX] [--rounds N]
  e.g. git worktree add /tmp/base <commit> && cmake -S /tmp/base -B /tmp/base/build
       -DCMAKE_BUILD_TYPE=Release && cmake --build /tmp/base/build --target wearsim_bench;
       bench/compare_bench.py /tmp/base/build/bench/wearsim_bench build/bench/wearsim_bench \\
         --filter '^(BM_impact_fig5/|BM_clump_impact/shape:[0-5]/reference:[01]/lattice:0/tilted:0)'
"""
import argparse
import collections
import json
import os
import statistics
import subprocess

UNIT = {"ns": 1e-9, "us": 1e-6, "ms": 1e-3, "s": 1.0}


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("base")
    ap.add_argument("new")
    ap.add_argument("--filter", default="^(BM_impact_fig5/|BM_impact_fig4/|BM_half_space_fig5)")
    ap.add_argument("--rounds", type=int, default=4)
    ap.add_argument("--repetitions", type=int, default=3)
    ap.add_argument("--cpu", type=int, default=max(os.sched_getaffinity(0)),
                    help="the CPU both binaries run on")
    args = ap.parse_args()
    print(f"(both on CPU {args.cpu})")
    times = {"base": collections.defaultdict(list), "new": collections.defaultdict(list)}
    for r in range(args.rounds):
        order = [("base", args.base), ("new", args.new)]
        for tag, exe in order if r % 2 == 0 else reversed(order):
            out = subprocess.run(
                [exe, f"--benchmark_filter={args.filter}", "--benchmark_format=json",
                 f"--benchmark_repetitions={args.repetitions}", "--benchmark_min_time=0.1"],
                stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True, check=True,
                preexec_fn=lambda: os.sched_setaffinity(0, {args.cpu})).stdout
            for b in json.loads(out)["benchmarks"]:
                if b.get("run_type") == "iteration":
                    times[tag][b["run_name"]].append(b["real_time"] * UNIT[b["time_unit"]])
    print(f"{'benchmark':70s} {'base ms':>9s} {'new ms':>9s} {'new/base':>8s}")
    for name, base in times["base"].items():
        b, n = statistics.median(base), statistics.median(times["new"][name])
        print(f"{name:70s} {b * 1e3:9.3f} {n * 1e3:9.3f} {n / b:8.3f}")


if __name__ == "__main__":
    main()
