#!/usr/bin/env bash
# The main job: install what is missing, build in Release, run the sample configuration.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
cmake --preset release >/dev/null
cmake --build --preset release -j "$(nproc)"
echo
echo "== orbmaint simulate --config configs/sample-234.json"
build/release/orbmaint simulate --config configs/sample-234.json
