#!/usr/bin/env bash
# Installs the dependencies, builds wearsim (Release) and runs its tests with CTest. Extra
# arguments go to ctest, e.g. `-L bench`, `-LE slow`, `-R install`. Runnable from any directory.
#
# Then a second, smaller build for a machine without AVX or AVX-512 (WEARSIM_ARCH=x86-64-v2, in
# BUILD_DIR_V2, default build-x86-64-v2): the library, the test binary and the results tool,
# and a subset of the tests, including isa.agrees_with_reference, which requires this build's
# results to be bit-identical to the main build's (tests/isa/). It runs by default when no
# ctest arguments are given (as in CI, .ci/run); V2=1 forces it, V2=0 skips it.
# Environment: BUILD_DIR (default build), BUILD_DIR_V2, JOBS (default: nproc), V2.
set -euo pipefail

repo_root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$repo_root"
SECONDS=0
bash tools/build.sh
build_dir=${BUILD_DIR:-build}
ctest --test-dir "$build_dir" --output-on-failure -j2 "$@"
echo "run_tests: main build and tests took ${SECONDS} s"

v2=${V2:-auto}
if [[ "$v2" == auto ]]; then
  if [[ $# -eq 0 ]]; then v2=1; else v2=0; fi
fi
if [[ "$v2" != 1 ]]; then
  exit 0
fi
v2_dir=${BUILD_DIR_V2:-build-x86-64-v2}
reference="$(cd "$build_dir" && pwd)/tests/isa/wearsim_isa_results"
echo "run_tests: second build, -march=x86-64-v2, in $v2_dir"
SECONDS=0
cmake -S . -B "$v2_dir" -DCMAKE_BUILD_TYPE=Release -DWEARSIM_ARCH=x86-64-v2 \
  -DWEARSIM_BUILD_TOOLS=OFF -DWEARSIM_BUILD_BENCH=OFF -DWEARSIM_ISA_REFERENCE="$reference"
cmake --build "$v2_dir" -j"${JOBS:-$(nproc)}" --target wearsim_tests wearsim_isa_results
# The instruction set changes only how the library's own loops are compiled (contact, wear,
# integration, search), so this build runs every test of those, about 95 of the 148 library
# tests (kernels, grid, Hertz closed forms, energy balance, the paper scenes, the LAMMPS impact
# and scratch anchors, the stability matrix and guards, determinism, saved states, the return
# map) and the comparison with the main build. It leaves out what repeats that code on more
# cases or is text handling: scene-file parsing (scene_*), the sweeps (sweep_*, among them the
# 352-impact sweep_paper_claims), the dt/resolution ladders (Converge), the five scratch load
# studies (ScratchLoads; ScratchAnchor keeps the scratch path), and the command-line and install
# tests (no command line is built). That halves the test time (22 s instead of 40 s, 2 cores);
# the build of the test binary is most of this stage's cost anyway. A new test suite runs here
# unless it is added to this list.
ctest --test-dir "$v2_dir" --output-on-failure -j2 \
  -E '^(scene_|sweep_|Converge|ScratchLoads)|^install'
echo "run_tests: the x86-64-v2 build and its tests took ${SECONDS} s"
