#!/usr/bin/env bash
# Installs dependencies, builds the release preset and runs the main job: layered evolution, default preset.
# Extra arguments go to `evolve` (for example --runs 2 --out results/mine).
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install-deps.sh
cmake --preset release >/dev/null
cmake --build --preset release -j"$(nproc)"
exec ./build/release/apps/evolve/evolve --experiment layered "$@"
