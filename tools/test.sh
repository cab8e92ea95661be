#!/usr/bin/env bash
# Builds everything and runs the whole test suite with ctest.
set -euo pipefail
cd "$(dirname "$0")/.."
tools/install-deps.sh
cmake --preset release >/dev/null
cmake --build build/release -j"$(nproc)"
ctest --preset release -j"$(nproc)"
