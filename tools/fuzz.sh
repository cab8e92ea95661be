#!/usr/bin/env bash
# Builds the libFuzzer targets (preset "fuzz": Debian's clang, ASan + UBSan) and runs
# each for a fixed time on its committed seed corpus (fuzz/corpus/<target>). New inputs
# go to a scratch corpus, not into the repository. Any crash, leak, timeout or sanitizer
# report fails the script and leaves the input in build/fuzz/artifacts/.
#   tools/fuzz.sh [SECONDS_PER_TARGET (default 25)] [TARGET ...]
set -euo pipefail
cd "$(dirname "$0")/.."
secs="${1:-25}"
shift || true
targets=("$@")
[ ${#targets[@]} -eq 0 ] && targets=(config particle_csv sweep checkpoint)
jobs="${CRUMBLE_JOBS:-$(nproc)}"
cmake --preset fuzz >/dev/null
cmake --build build/fuzz -j"$jobs" --target $(printf 'fuzz_%s ' "${targets[@]}")
mkdir -p build/fuzz/artifacts
export ASAN_OPTIONS="detect_leaks=1:allocator_may_return_null=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
for t in "${targets[@]}"; do
  work="build/fuzz/corpus_$t"
  mkdir -p "$work"
  echo "fuzz_$t: ${secs} s"
  build/fuzz/fuzz/fuzz_$t "$work" "fuzz/corpus/$t" -max_total_time="$secs" -timeout=10 -rss_limit_mb=2048 \
    -max_len=16384 -print_final_stats=1 -artifact_prefix="build/fuzz/artifacts/${t}-" 2>build/fuzz/fuzz_$t.log ||
    { tail -60 build/fuzz/fuzz_$t.log; echo "fuzz_$t FAILED (input in build/fuzz/artifacts/)"; exit 1; }
  grep -E "^stat::number_of_executed_units|^stat::peak_rss_mb" build/fuzz/fuzz_$t.log | tr '\n' ' '
  echo
done
echo "fuzz: all targets clean"
