#!/usr/bin/env bash
# Installs the dependencies, builds wearsim (Release) and runs its tests with CTest. Extra
# arguments go to ctest, e.g. `-L bench`, `-LE cli`, `-R install`. Runnable from any directory.
#
# Then smaller builds for other instruction sets (ISAS, default "x86-64-v2 x86-64-v3": a
# machine without AVX, whose vector kernels run on SSE2 registers of 2 doubles, and an AVX2
# machine, registers of 4; the main build is -march=native, AVX-512 here), each in
# build-<isa> (BUILD_DIR_V2 overrides the x86-64-v2 one): the library, the test binary and the
# results tool, and a subset of the tests, including isa.agrees_with_reference, which requires
# the build's results to be bit-identical to the main build's (tests/isa/). They run by default
# when no ctest arguments are given (as in CI, .ci/run); V2=1 forces them, V2=0 skips them.
#
# Last, a sanitizer build (build-asan: -fsanitize=address,undefined -fno-sanitize-recover=all,
# the library, the command line and the tests) runs the whole suite but the install test (its
# consumer is built without the sanitizers): any finding fails the run. By default with the
# ISA stages, SANITIZE=1 forces it, SANITIZE=0 skips it.
#
# After it, the fuzz stage (build-fuzz: clang 14 with libFuzzer, installed here by
# install_deps.sh --fuzz): the default targets of tests/fuzz/run_fuzz.sh (scene files with
# overrides, sweep specs and cases files, saved states, a sweep resumed from its results.csv,
# a stream resumed from its checkpoint), each run from its committed corpus for a fixed number
# of inputs from seed 1 (FUZZ_TIME=N runs N seconds each instead, which explores further but
# differs from run to run); a crash, sanitizer finding or broken property fails the run
# (docs/validation.md, "Fuzzing"). By default with the other stages, FUZZ=1 forces it,
# FUZZ=0 skips it. What each stage takes: docs/validation.md, "CI".
# Environment: BUILD_DIR (default build), BUILD_DIR_V2, ISAS, JOBS (default: nproc), V2,
# SANITIZE, FUZZ, FUZZ_TIME.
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
sanitize=${SANITIZE:-auto}
if [[ "$sanitize" == auto ]]; then
  if [[ $# -eq 0 ]]; then sanitize=1; else sanitize=0; fi
fi
fuzz=${FUZZ:-auto}
if [[ "$fuzz" == auto ]]; then
  if [[ $# -eq 0 ]]; then fuzz=1; else fuzz=0; fi
fi

run_sanitizers() {
  echo "run_tests: AddressSanitizer + UndefinedBehaviorSanitizer build in build-asan"
  SECONDS=0
  local flags="-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer"
  # no Python module: an instrumented extension does not load into Debian's interpreter; no
  # MPI sweeps: OpenMPI itself is not instrumented, and the stage keeps its time (the MPI
  # sweep code is tested in the main build)
  cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DWEARSIM_BUILD_BENCH=OFF \
    -DWEARSIM_BUILD_PYTHON=OFF -DWEARSIM_MPI=OFF \
    "-DCMAKE_CXX_FLAGS=$flags" "-DCMAKE_EXE_LINKER_FLAGS=-fsanitize=address,undefined"
  cmake --build build-asan -j"${JOBS:-$(nproc)}"
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1 \
    ctest --test-dir build-asan --output-on-failure -j2 -E '^install'
  echo "run_tests: the sanitizer build and its tests took ${SECONDS} s"
}

run_fuzz() {
  echo "run_tests: fuzz targets (clang, libFuzzer) in build-fuzz"
  SECONDS=0
  bash tools/install_deps.sh --fuzz
  cmake -S . -B build-fuzz -DCMAKE_CXX_COMPILER=clang++-14 -DWEARSIM_FUZZ=ON \
    -DCMAKE_BUILD_TYPE=RelWithDebInfo -DWEARSIM_BUILD_TESTS=OFF -DWEARSIM_BUILD_BENCH=OFF \
    -DWEARSIM_BUILD_TOOLS=OFF -DWEARSIM_BUILD_PYTHON=OFF
  cmake --build build-fuzz -j"${JOBS:-$(nproc)}"
  bash tests/fuzz/run_fuzz.sh build-fuzz "${FUZZ_TIME:-fixed}"
  echo "run_tests: the fuzz stage took ${SECONDS} s"
}

if [[ "$v2" != 1 ]]; then
  if [[ "$sanitize" == 1 ]]; then run_sanitizers; fi
  if [[ "$fuzz" == 1 ]]; then run_fuzz; fi
  exit 0
fi
reference="$(cd "$build_dir" && pwd)/tests/isa/wearsim_isa_results"
for isa in ${ISAS:-x86-64-v2 x86-64-v3}; do
  isa_dir=build-$isa
  if [[ "$isa" == x86-64-v2 ]]; then isa_dir=${BUILD_DIR_V2:-build-x86-64-v2}; fi
  echo "run_tests: build for -march=$isa in $isa_dir"
  SECONDS=0
  cmake -S . -B "$isa_dir" -DCMAKE_BUILD_TYPE=Release -DWEARSIM_ARCH="$isa" \
    -DWEARSIM_BUILD_TOOLS=OFF -DWEARSIM_BUILD_BENCH=OFF -DWEARSIM_BUILD_PYTHON=OFF \
    -DWEARSIM_ISA_REFERENCE="$reference"
  cmake --build "$isa_dir" -j"${JOBS:-$(nproc)}" --target wearsim_tests wearsim_isa_results
  # The instruction set changes only how the library's own loops are compiled (contact, wear,
  # integration, search), so this build runs every test of those, about 95 of the 148 library
  # tests (kernels, grid, Hertz closed forms, energy balance, the paper scenes, the LAMMPS
  # impact and scratch anchors, the stability matrix and guards, determinism, saved states, the
  # return map, the two step loops) and the comparison with the main build. It leaves out what
  # repeats that code on more cases or is text handling: scene-file parsing (scene_*), the
  # sweeps (sweep_*, among them the 352-impact sweep_paper_claims), the dt/resolution ladders
  # (Converge), the five scratch load studies (ScratchLoads; ScratchAnchor keeps the scratch
  # path), the sampled stability matrix (SampledStability: guards, not bits, and slow), and
  # the command-line and install tests (no command line is built). That halves the test time;
  # the build of the test binary is most of this stage's cost anyway. A new test suite runs
  # here unless it is added to this list.
  ctest --test-dir "$isa_dir" --output-on-failure -j2 \
    -E '^(scene_|sweep_|Converge|ScratchLoads|SampledStability)|^install'
  echo "run_tests: the $isa build and its tests took ${SECONDS} s"
done
if [[ "$sanitize" == 1 ]]; then run_sanitizers; fi
if [[ "$fuzz" == 1 ]]; then run_fuzz; fi
