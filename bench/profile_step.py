#!/usr/bin/env python3
"""Where the time of an impact step goes: search, contact maths, sums, wear, integration.

Builds the library with debug line info (Release flags plus -g) in BUILD_DIR (default
build-profile), runs `perf record` (Debian package linux-perf; installed with apt-get when
missing) on bench/profile_impact.cpp over N impacts of a scene, and sums the samples by the
source line they fall on, grouped into the phases of engine/src/step/step_driver.hpp:

  search       the neighbour list: stale test, rebuilds, write-back (neighbour_list.*)
  contact      the contact test and law: masked_contact_loop, contact_terms, Mindlin, Hertz
  sums         the lane sums of forces, torques, energies and wear, formed inside the loops
               (their accumulator lines in kernels/masked.hpp)
  wear         the flow rule: masked_flow_loop, PaperFlow::increment, paper_wear (wear.hpp)
  vector helpers  loads, stores, selects and square roots (kernels/simd.hpp), which every
               vector loop inlines: mostly the contact loop's
  integration  the rest of the step: velocity Verlet, guards, energy terms, run bookkeeping

  python3 bench/profile_step.py scenes/paper_fig5_oblique.toml [--impacts 3000] [--set K=V]

Sampling on a shared machine: fractions are stable to a few percent, absolute times are not
(use the Google Benchmark numbers for those).
"""
import argparse
import collections
import os
import re
import shutil
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def run(cmd, **kw):
    return subprocess.run(cmd, check=True, text=True, **kw)


def function_ranges(path, names):
    """Line ranges [start, end) of the named functions in a header (to the next blank-line-free
    closing brace at column 0 or 4)."""
    lines = open(path).read().split("\n")
    ranges = {}
    for name in names:
        start = next(i for i, l in enumerate(lines) if re.search(r"\b%s\(" % name, l)) + 1
        end = start
        depth, seen = 0, False
        for i in range(start - 1, len(lines)):
            depth += lines[i].count("{") - lines[i].count("}")
            seen = seen or "{" in lines[i]
            if seen and depth <= 0:
                end = i + 2
                break
        ranges[name] = (start, end)
    return ranges


KERNELS = os.path.join(ROOT, "kernels/include/wearsim/kernels")
MASKED_LINES = open(os.path.join(KERNELS, "masked.hpp")).read().split("\n")
SIMD_LINES = open(os.path.join(KERNELS, "simd.hpp")).read().split("\n")


def phase_of(file, line, masked):
    base = os.path.basename(file)
    if base == "simd.hpp":  # loads, stores, selects, square roots of every vector loop
        text = SIMD_LINES[line - 1] if 0 < line <= len(SIMD_LINES) else ""
        return "sums" if "part[" in text else "vector helpers (simd.hpp)"  # LaneSum
    if base.startswith("neighbour_list"):
        return "search"
    if base in ("contact.hpp", "batch.hpp"):
        return "contact"
    if base == "wear.hpp":
        return "wear"
    if base == "masked.hpp":
        # the sums are formed inside the loops: their accumulator lines (s_....add) and the trees
        text = MASKED_LINES[line - 1] if 0 < line <= len(MASKED_LINES) else ""
        if re.search(r"\bs_\w+\.add\(|tree_sums|pair_sums", text):
            return "sums"
        for name, phase in (("masked_contact_loop", "contact"), ("masked_flow_loop", "wear"),
                            ("tree_sums", "sums")):
            a, b = masked[name]
            if a <= line < b:
                return phase
        return "sums"
    if base in ("step_driver.hpp", "bodies.hpp", "stepper.hpp", "energy.hpp", "impact.cpp",
                "surface.cpp", "surface.hpp") or base.endswith(".h"):  # .h: Eigen, the STL, intrinsics inlined
        return "integration"
    return "other (libc, kernel, set-up)"


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("scene")
    ap.add_argument("--impacts", type=int, default=3000)
    ap.add_argument("--set", action="append", default=[], help="KEY=VALUE override")
    ap.add_argument("--build-dir", default=os.environ.get("BUILD_DIR", os.path.join(ROOT, "build-profile")))
    a = ap.parse_args()

    if shutil.which("perf") is None:
        run(["apt-get", "install", "-y", "linux-perf"])
    run(["cmake", "-S", ROOT, "-B", a.build_dir, "-DCMAKE_BUILD_TYPE=Release", "-DCMAKE_CXX_FLAGS=-g",
         "-DWEARSIM_BUILD_TESTS=OFF", "-DWEARSIM_BUILD_TOOLS=OFF"], stdout=subprocess.DEVNULL)
    build = subprocess.run(["cmake", "--build", a.build_dir, "-j2", "--target", "wearsim_profile_impact"],
                           text=True, capture_output=True)
    if build.returncode != 0:
        sys.exit(build.stdout + build.stderr)
    exe = os.path.join(a.build_dir, "bench", "wearsim_profile_impact")
    data = os.path.join(a.build_dir, "profile.perf")
    out = run(["perf", "record", "-e", "cpu-clock", "-o", data, exe, a.scene, str(a.impacts)] + a.set,
              capture_output=True)
    print(out.stdout.strip())
    report = run(["perf", "report", "-i", data, "--no-children", "--stdio", "--sort", "srcline"],
                 capture_output=True).stdout
    masked = function_ranges(os.path.join(ROOT, "kernels/include/wearsim/kernels/masked.hpp"),
                             ["masked_contact_loop", "masked_flow_loop", "tree_sums"])
    totals = collections.Counter()
    for line in report.splitlines():
        m = re.match(r"\s+([\d.]+)%\s+(\S+):(\d+)", line)
        if m:
            totals[phase_of(m.group(2), int(m.group(3)), masked)] += float(m.group(1))
        elif re.match(r"\s+([\d.]+)%\s", line):
            totals["other (libc, kernel, set-up)"] += float(line.split("%")[0])
    step = sum(v for k, v in totals.items() if not k.startswith("other"))
    print(f"{'phase':<30} {'% of samples':>12} {'% of the step':>14}")
    for phase in ("search", "contact", "sums", "wear", "vector helpers (simd.hpp)", "integration",
                  "other (libc, kernel, set-up)"):
        v = totals.get(phase, 0.0)
        share = f"{100 * v / step:14.1f}" if not phase.startswith("other") and step else f"{'':>14}"
        print(f"{phase:<30} {v:12.1f} {share}")


if __name__ == "__main__":
    sys.exit(main())
