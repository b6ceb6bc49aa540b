#!/usr/bin/env bash
# Installs dependencies, builds the release preset and runs the whole test suite.
# LE_WERROR=1 turns warnings into errors (CI sets it).
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install-deps.sh
cmake --preset release -DLE_WARNINGS_AS_ERRORS="${LE_WERROR:-OFF}" >/dev/null
cmake --build --preset release -j"$(nproc)"
ctest --preset release
