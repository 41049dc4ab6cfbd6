#!/usr/bin/env bash
# Installs the dependencies, builds wearsim (Release) and runs its tests with CTest. Extra
# arguments go to ctest, e.g. `-L bench`, `-LE slow`, `-R install`. Runnable from any directory.
# Environment: BUILD_DIR (default: build, relative to the repository root), JOBS (default: nproc).
set -euo pipefail

repo_root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$repo_root"
build_dir=${BUILD_DIR:-build}
jobs=${JOBS:-$(nproc)}

bash tools/install_deps.sh
cmake -S . -B "$build_dir" -DCMAKE_BUILD_TYPE=Release
cmake --build "$build_dir" -j"$jobs"
ctest --test-dir "$build_dir" --output-on-failure -j2 "$@"
