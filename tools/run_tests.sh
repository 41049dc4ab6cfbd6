#!/usr/bin/env bash
# Installs the dependencies, builds wearsim (Release) and runs its tests with CTest. Extra
# arguments go to ctest, e.g. `-L bench`, `-LE slow`, `-R install`. Runnable from any directory.
set -euo pipefail

repo_root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$repo_root"
bash tools/build.sh
ctest --test-dir "${BUILD_DIR:-build}" --output-on-failure -j2 "$@"
