#!/usr/bin/env python3
"""Instruction counts of the fast loop's hot contact loop, from the disassembly of a binary.

Finds, in the step-loop instantiations (`integrate<...MindlinTangential, KeepEnergy, Spin>`) of
BINARY (default build/bench/wearsim_bench), the innermost loops that hold at least 3 vector
square roots, and prints their vector multiplications, additions, subtractions, square roots,
divisions, loads/stores and blends: what bounds the Fig. 4 step (docs/performance.md, "Where a
step's time goes"). Needs objdump (binutils).

  python3 bench/loop_ops.py [BINARY]
"""
import collections
import re
import subprocess
import sys

OPS = ["vmulpd", "vaddpd", "vsubpd", "vsqrtpd", "vdivpd", "vmovupd", "vblendmpd"]


def main():
    binary = sys.argv[1] if len(sys.argv) > 1 else "build/bench/wearsim_bench"
    asm = subprocess.run(["objdump", "-d", "--no-show-raw-insn", "-C", binary],
                         capture_output=True, text=True, check=True).stdout
    funcs, cur = {}, None
    for line in asm.split("\n"):
        m = re.match(r"^[0-9a-f]+ <(.*)>:$", line)
        if m:
            cur = m.group(1)
            funcs[cur] = []
            continue
        m = re.match(r"\s*([0-9a-f]+):\s+(\S+)\s*(.*)", line)
        if cur and m:
            funcs[cur].append((int(m.group(1), 16), m.group(2), m.group(3)))
    for name, ins in funcs.items():
        if not (name.startswith("wearsim::ImpactResult wearsim::(anonymous namespace)::integrate")
                and "MindlinTangential, wearsim::kernels::KeepEnergy" in name and "clone" not in name):
            continue
        spin = "WithSpin" if "WithSpin>" in name else "NoSpin"
        loops = []
        for addr, op, arg in ins:
            m = re.match(r"([0-9a-f]+)", arg)
            if op.startswith("j") and m and int(m.group(1), 16) < addr:
                start = int(m.group(1), 16)
                body = [x for x in ins if start <= x[0] <= addr]
                counts = collections.Counter(x[1] for x in body)
                if counts["vsqrtpd"] >= 3 and len(body) < 400:
                    loops.append((len(body), start, counts))
        for n, start, counts in sorted(loops)[:1]:
            print(f"{spin:8} loop at {start:#x}, {n} instructions: " +
                  ", ".join(f"{op} {counts[op]}" for op in OPS))


if __name__ == "__main__":
    sys.exit(main())
