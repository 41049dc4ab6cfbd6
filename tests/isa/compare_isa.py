#!/usr/bin/env python3
"""Compares the results of two builds of wearsim (tests/isa/isa_results.cpp).

usage: compare_isa.py [--tolerance REL] THIS_BINARY REFERENCE_BINARY WORKDIR
       compare_isa.py [--tolerance REL] --files THIS.txt REFERENCE.txt

Runs both binaries (each writes "case quantity value" lines at %.17g) and compares every
value. Prints how many are bit-identical and, for those that are not, the largest relative
difference per quantity. Exit status 0 when every value is within --tolerance (default 0:
bit-identical, what the double-precision code with -ffp-contract=off gives), 1 when not,
2 on an error (a binary failed, the files list different cases).
"""
import argparse
import math
import subprocess
import sys
from pathlib import Path


def read(path):
    values = {}
    for line in Path(path).read_text().splitlines():
        case, quantity, value = line.split()
        values[(case, quantity)] = value
    return values


def run(binary, out):
    r = subprocess.run([binary, str(out)], capture_output=True, text=True)
    if r.returncode != 0:
        sys.stderr.write(f"compare_isa: {binary} failed ({r.returncode}):\n{r.stderr}")
        sys.exit(2)
    return out


def rel_diff(a, b):
    if a == b:
        return 0.0
    if math.isnan(a) or math.isnan(b):
        return math.inf
    scale = max(abs(a), abs(b))
    return abs(a - b) / scale if scale > 0 else 0.0


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--tolerance", type=float, default=0.0)
    ap.add_argument("--files", action="store_true", help="the arguments are result files")
    ap.add_argument("this")
    ap.add_argument("reference")
    ap.add_argument("workdir", nargs="?")
    a = ap.parse_args()
    if a.files:
        this, ref = a.this, a.reference
    else:
        work = Path(a.workdir or ".")
        work.mkdir(parents=True, exist_ok=True)
        this = run(a.this, work / "isa_results_this.txt")
        ref = run(a.reference, work / "isa_results_reference.txt")
    mine, theirs = read(this), read(ref)
    if mine.keys() != theirs.keys():
        sys.stderr.write("compare_isa: the two builds write different cases or quantities: "
                         f"{sorted(set(mine) ^ set(theirs))[:5]}\n")
        return 2
    identical = 0
    worst = {}  # quantity -> (relative difference, case, this, reference)
    hashes_differ = []
    for key in sorted(mine):
        x, y = mine[key], theirs[key]
        if x == y:
            identical += 1
            continue
        case, quantity = key
        if x.startswith("#"):
            hashes_differ.append(case)
            continue
        d = rel_diff(float(x), float(y))
        if d > worst.get(quantity, (-1,))[0]:
            worst[quantity] = (d, case, x, y)
    n = len(mine)
    print(f"compare_isa: {identical} of {n} values bit-identical ({this} against {ref})")
    if hashes_differ:
        print(f"  final surface z differs in: {', '.join(hashes_differ)}")
    for q, (d, case, x, y) in sorted(worst.items(), key=lambda kv: -kv[1][0]):
        print(f"  {q:32s} max rel. diff {d:.3g} ({case}: {x} vs {y})")
    largest = max((w[0] for w in worst.values()), default=0.0)
    if largest > a.tolerance:
        print(f"compare_isa: FAIL, largest relative difference {largest:.3g} > tolerance {a.tolerance:g}")
        return 1
    if hashes_differ and a.tolerance == 0.0:  # with a tolerance the scalars above decide
        print("compare_isa: FAIL, not bit-identical: the final surfaces differ")
        return 1
    print(f"compare_isa: OK (tolerance {a.tolerance:g})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
