#!/usr/bin/env bash
# Install what is missing, build in Release and run every test (unit, golden, CLI, find_package).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
cmake --preset release >/dev/null
cmake --build --preset release -j "$(nproc)"
ctest --preset release -j "$(nproc)"
