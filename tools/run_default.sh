#!/usr/bin/env bash
# Installs the dependencies, builds wearsim (Release) and runs the default scene, the paper's
# Fig. 5 oblique impact. Results go to out/paper_fig5_oblique/. Runnable from any directory.
# Environment: BUILD_DIR (default: build, relative to the repository root), JOBS (default: nproc).
set -euo pipefail

repo_root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$repo_root"
build_dir=${BUILD_DIR:-build}
jobs=${JOBS:-$(nproc)}

bash tools/install_deps.sh
cmake -S . -B "$build_dir" -DCMAKE_BUILD_TYPE=Release
cmake --build "$build_dir" -j"$jobs"
"$build_dir"/bin/wearsim run scenes/paper_fig5_oblique.toml --out out/paper_fig5_oblique "$@"
