#!/usr/bin/env bash
# The whole test suite under AddressSanitizer + UndefinedBehaviorSanitizer (preset
# "asan": g++, -O2 -g, -fsanitize=address,undefined, UBSan errors fatal; tests/ and the
# crumble binary they run are both instrumented). Leak checks are on; the suppressions
# in tools/sanitizer/lsan.supp cover Open MPI's own allocations only.
# Skipped, because they are inherently too slow under ASan (documented in
# docs/reliability.md): none at present (CRUMBLE_ASAN_EXCLUDE, a ctest -E regex, adds some).
set -euo pipefail
cd "$(dirname "$0")/.."
jobs="${CRUMBLE_JOBS:-$(nproc)}"
cmake --preset asan >/dev/null
cmake --build build/asan -j"$jobs"
args=(--preset asan -j"$jobs")
[ -n "${CRUMBLE_ASAN_EXCLUDE:-}" ] && args+=(-E "$CRUMBLE_ASAN_EXCLUDE")
ctest "${args[@]}"
