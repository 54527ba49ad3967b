#!/usr/bin/env bash
# The main job: install what is missing, build in Release, generate the thesis catalogue
# (125 configurations x 21 ordered bands) and answer one lookup from it.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
cmake --preset release >/dev/null
cmake --build --preset release -j "$(nproc)"
mkdir -p out
echo
echo "== orbmaint catalogue --config configs/thesis-1994.json --out out/thesis-1994.h5 --force"
build/release/orbmaint catalogue --config configs/thesis-1994.json --out out/thesis-1994.h5 --force
echo
echo "== orbmaint lookup --catalogue out/thesis-1994.h5 --label 234 --band 0.0086 --verify"
build/release/orbmaint lookup --catalogue out/thesis-1994.h5 --label 234 --band 0.0086 --verify
