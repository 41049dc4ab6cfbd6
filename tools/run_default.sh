#!/usr/bin/env bash
# Installs the dependencies, builds wearsim (Release) and runs the default scene, the paper's
# Fig. 5 oblique impact. Results go to out/paper_fig5_oblique/. Runnable from any directory.
# Extra arguments go to `wearsim run` (e.g. --set impact.angle="30 deg").
set -euo pipefail

repo_root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$repo_root"
bash tools/build.sh
"${BUILD_DIR:-build}"/bin/wearsim run scenes/paper_fig5_oblique.toml --out out/paper_fig5_oblique "$@"
