#!/usr/bin/env bash
# Runs every fuzz target of a WEARSIM_FUZZ=ON build for SECONDS each (one after the other),
# starting from the committed corpus tests/fuzz/corpus/<target>/ (read only: new inputs go to
# BUILD/fuzz-corpus/<target>/). Any crash, sanitizer finding, timeout (an input taking over 30 s)
# or broken property stops libFuzzer with a non-zero status, its input saved as
# BUILD/fuzz-artifacts/<target>-crash-*, and fails this script.
# Usage: tests/fuzz/run_fuzz.sh BUILD [SECONDS] [TARGET...]   (default 60 s, all four targets)
set -euo pipefail
repo_root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
build=$(cd "${1:?usage: run_fuzz.sh BUILD [SECONDS] [TARGET...]}" && pwd)
seconds=${2:-60}
shift $(( $# >= 2 ? 2 : 1 ))
targets=("$@")
if [[ ${#targets[@]} -eq 0 ]]; then targets=(scene sweep_spec state resume); fi
mkdir -p "$build/fuzz-artifacts"
status=0
for t in "${targets[@]}"; do
  work="$build/fuzz-corpus/$t"
  mkdir -p "$work"
  echo "run_fuzz: fuzz_$t for ${seconds} s"
  if ! ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1 \
      "$build/tests/fuzz/fuzz_$t" -max_total_time="$seconds" -timeout=30 -rss_limit_mb=2560 \
      -print_final_stats=1 -artifact_prefix="$build/fuzz-artifacts/$t-" \
      "$work" "$repo_root/tests/fuzz/corpus/$t" 2>"$build/fuzz-$t.log"; then
    echo "run_fuzz: fuzz_$t FAILED; its log: $build/fuzz-$t.log" >&2
    tail -n 60 "$build/fuzz-$t.log" >&2
    status=1
  fi
  grep -E '^(stat::number_of_executed_units|stat::peak_rss_mb)|cov: .*(DONE|INITED)' \
    "$build/fuzz-$t.log" | sed "s/^/run_fuzz: fuzz_$t /" || true
done
exit $status
