#!/usr/bin/env bash
# The whole test suite under AddressSanitizer + UndefinedBehaviorSanitizer (preset
# "asan": g++, -O2 -g, -fsanitize=address,undefined, UBSan errors fatal; tests/ and the
# crumble binary they run are both instrumented). Leak checks are on; the suppressions
# in tools/sanitizer/lsan.supp cover Open MPI's own allocations only.
# Skipped, because they are inherently too slow under ASan (documented in
# docs/reliability.md): Compress.SettleShrinksTheCrystalToOverlapD0UnderPe, a physics test
# of 600,000 steps whose code paths the other settle tests run under ASan, and
# LammpsPacking.np1/np2 (24 x 24 packings against the reference kernel, 2D and 3D; the
# release suite runs them, LammpsTwoBody and LammpsDriver run the style under ASan).
# CRUMBLE_ASAN_EXCLUDE (a ctest -E regex) replaces the list.
set -euo pipefail
cd "$(dirname "$0")/.."
jobs="${CRUMBLE_JOBS:-$(nproc)}"
cmake --preset asan >/dev/null
cmake --build build/asan -j"$jobs"
args=(--preset asan -j"$jobs")
exclude="${CRUMBLE_ASAN_EXCLUDE-Compress\.SettleShrinksTheCrystalToOverlapD0UnderPe|LammpsPacking}"
[ -n "$exclude" ] && args+=(-E "$exclude")
ctest "${args[@]}"
