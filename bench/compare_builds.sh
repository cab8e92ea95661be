#!/usr/bin/env bash
# Two builds of crumble, measured alternately on the same host: the check before a
# kernel change lands (docs/performance.md, "No regressions, checked").
#
# Usage: bench/compare_builds.sh [options] OLD NEW
#
#   OLD, NEW        a crumble binary, or a git commit (any rev git understands), which is
#                   built once into $TMPDIR/crumble_builds/<sha>/crumble (release preset;
#                   with --callgrind, <sha>-portable: -DCRUMBLE_NATIVE=OFF, as valgrind
#                   cannot run the AVX-512 code -march=native makes on such hosts)
#   --rounds R      alternating rounds (default 6): OLD, NEW, OLD, NEW, ... per system
#   --systems LIST  benches to run (default "lattice packing"): `crumble bench --system`
#   --threads T     threads per run (default 1)
#   --steps N       timed steps (default 2000 for lattice, 1000 for packing)
#   --chi X         adhesion chi [%] for both systems (default: the bench's own, 0 and 1)
#   --callgrind N   instead of timing: instructions per lattice step (one thread, 16 x 16,
#                   from runs of N and 2N steps) under valgrind --tool=callgrind; stable
#                   on a busy machine. CRUMBLE_SUMS defaults to scalar (the start-up
#                   timing cannot pick differently) and CRUMBLE_LANES to avx2 (valgrind
#                   has no AVX-512)
#   --wait-idle S   before each run wait up to S seconds for the machine to be idle
#                   (other processes below 20% of a core); default 0: only warn
#   --out FILE      also write every run's JSON (one per line) to FILE
#   -h, --help      this text
#
# Prints, per system, each build's median and spread (min-max) of M particle-steps/s,
# the ratio NEW/OLD of the medians, the CPU (lscpu's model name, family, model) and
# what else used the CPU during the runs. Exit 2 on a bad option.
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
rounds=6
systems="lattice packing"
threads=1
steps=""
chi=""
callgrind=0
wait_idle=0
out=""

usage() { awk 'NR > 1 && /^#/ { sub(/^# ?/, ""); print; next } NR > 1 { exit }' "${BASH_SOURCE[0]}"; }
say() { echo "[compare_builds] $*" >&2; }
die() { echo "compare_builds.sh: $*" >&2; exit 2; }

args=()
while [[ $# -gt 0 ]]; do
  case "$1" in
    --rounds) rounds="${2:?--rounds needs a value}"; shift 2 ;;
    --systems) systems="${2:?--systems needs a value}"; shift 2 ;;
    --threads) threads="${2:?--threads needs a value}"; shift 2 ;;
    --steps) steps="${2:?--steps needs a value}"; shift 2 ;;
    --chi) chi="${2:?--chi needs a value}"; shift 2 ;;
    --callgrind) callgrind="${2:?--callgrind needs a step count}"; shift 2 ;;
    --wait-idle) wait_idle="${2:?--wait-idle needs a value}"; shift 2 ;;
    --out) out="${2:?--out needs a file}"; shift 2 ;;
    -h|--help) usage; exit 0 ;;
    -*) die "unknown option '$1' (see --help)" ;;
    *) args+=("$1"); shift ;;
  esac
done
[[ ${#args[@]} -eq 2 ]] || die "give two builds, OLD and NEW (binaries or commits); got ${#args[@]}"
posint='^[1-9][0-9]*$'
[[ "$rounds" =~ $posint ]] || die "--rounds must be a positive integer, got '$rounds'"
[[ "$threads" =~ $posint ]] || die "--threads must be a positive integer, got '$threads'"
[[ -z "$steps" || "$steps" =~ $posint ]] || die "--steps must be a positive integer, got '$steps'"
[[ "$callgrind" =~ ^[0-9]+$ ]] || die "--callgrind must be a step count, got '$callgrind'"
[[ "$wait_idle" =~ ^[0-9]+$ ]] || die "--wait-idle must be a non-negative integer, got '$wait_idle'"
[[ -z "$chi" || "$chi" =~ ^[0-9]*\.?[0-9]+([eE][-+]?[0-9]+)?$ ]] || die "--chi must be a number, got '$chi'"
for s in $systems; do
  [[ "$s" == lattice || "$s" == packing ]] || die "--systems takes lattice and packing, got '$s'"
done

# ---- the two binaries ------------------------------------------------------------------
resolve() {  # a binary path, or a commit built once into the cache
  local a="$1"
  if [[ -f "$a" && -x "$a" ]]; then realpath "$a"; return; fi
  local sha
  sha=$(git -C "$ROOT" rev-parse --verify -q "$a^{commit}") || die "'$a' is neither an executable nor a commit"
  local flavour="" native=()
  if (( callgrind > 0 )); then flavour="-portable"; native=(-DCRUMBLE_NATIVE=OFF); fi
  local dir="${TMPDIR:-/tmp}/crumble_builds/$sha$flavour"
  if [[ ! -x "$dir/crumble" ]]; then
    say "building $a ($sha) in $dir.src"
    rm -rf "$dir" "$dir.src"
    mkdir -p "$dir"
    git -C "$ROOT" worktree add --detach -f "$dir.src" "$sha" >&2
    (cd "$dir.src" && cmake --preset release "${native[@]}" >&2 &&
      cmake --build build/release --target crumble -j"$(nproc)" >&2) &&
      cp "$dir.src/build/release/crumble" "$dir/crumble"
    git -C "$ROOT" worktree remove --force "$dir.src" 2>/dev/null || rm -rf "$dir.src"  # the binary is kept in $dir
  fi
  [[ -x "$dir/crumble" ]] || die "the build of $a failed"
  echo "$dir/crumble"
}
OLD=$(resolve "${args[0]}")
NEW=$(resolve "${args[1]}")

cpu=$(lscpu | awk -F: '/^Model name/ { sub(/^ +/, "", $2); n = $2 } /^CPU family/ { gsub(/ /, "", $2); f = $2 }
                       /^Model:/ { gsub(/ /, "", $2); m = $2 } END { printf "%s (family %s model %s)", n, f, m }')
say "CPU: $cpu"
say "OLD: $OLD"
say "NEW: $NEW"

work="$(mktemp -d "${TMPDIR:-/tmp}/compare_builds.XXXXXX")"
trap 'rm -rf "$work"' EXIT

# ---- instruction counts: no timing -------------------------------------------------------
# N and 2N steps, the difference per step: start-up (the sums' timing, the lattice) drops out.
if (( callgrind > 0 )); then
  command -v valgrind >/dev/null || die "--callgrind needs valgrind (apt-get install valgrind)"
  export CRUMBLE_SUMS="${CRUMBLE_SUMS:-scalar}"
  export CRUMBLE_LANES="${CRUMBLE_LANES:-avx2}"  # valgrind has no AVX-512
  count() {  # exe steps -> instructions
    valgrind --tool=callgrind --callgrind-out-file="$work/cg.out" "$1" bench --system lattice --threads 1 \
      --per-row 16 --rows 16 --warmup 20 --steps "$2" > /dev/null 2> "$work/vg.err" ||
      { cat "$work/vg.err" >&2; die "valgrind failed on $1"; }
    awk '/^summary:/ { print $2 }' "$work/cg.out"
  }
  for who in OLD NEW; do
    exe=${!who}
    a=$(count "$exe" "$callgrind"); b=$(count "$exe" $((2 * callgrind)))
    per=$(( (b - a) / callgrind ))
    echo "$per" > "$work/$who.ir"
    printf '%s\t%s instructions per step (256 powders, 768 contacts; lanes %s, sums %s)\n' "$who" "$per" \
      "$CRUMBLE_LANES" "$CRUMBLE_SUMS"
  done
  awk -v a="$(cat "$work/OLD.ir")" -v b="$(cat "$work/NEW.ir")" 'BEGIN { printf "NEW/OLD instructions per step: %.4f\n", b / a }'
  echo "CPU: $cpu"
  exit 0
fi

# ---- timing, alternating -----------------------------------------------------------------
. "$(dirname "$0")/idle.sh"   # wait_for_idle: others' share of a core, waited down to 20%

: > "$work/runs.tsv"
for sys in $systems; do
  n=${steps:-$([[ $sys == lattice ]] && echo 2000 || echo 1000)}
  extra=()
  [[ -n "$chi" ]] && extra+=(--chi "$chi")
  for ((r = 1; r <= rounds; r++)); do
    for who in OLD NEW; do
      exe=${!who}
      busy=$(wait_for_idle "$wait_idle")
      j=$("$exe" bench --system "$sys" --threads "$threads" --steps "$n" --json "${extra[@]}" 2>/dev/null | tail -n 1)
      [[ -n "$out" ]] && echo "{\"build\": \"$who\", \"round\": $r, \"others_pct\": $busy, \"run\": $j}" >> "$out"
      rate=$(echo "$j" | /usr/bin/python3 -c 'import json, sys; print(json.load(sys.stdin)["particle_steps_per_second"])')
      printf '%s\t%s\t%s\t%s\n' "$sys" "$who" "$rate" "$busy" >> "$work/runs.tsv"
      say "$sys round $r $who: $(awk -v x="$rate" 'BEGIN { printf "%.2f", x / 1e6 }') M particle-steps/s (others ~$busy%)"
    done
  done
done

/usr/bin/python3 - "$work/runs.tsv" "$cpu" "$threads" <<'EOF'
import statistics, sys
rows = [l.split("\t") for l in open(sys.argv[1]).read().splitlines()]
print(f"CPU: {sys.argv[2]}; {sys.argv[3]} thread(s); M particle-steps/s, median (min-max) of the rounds")
print("| system | OLD | NEW | NEW/OLD | others, % of a core (max) |")
print("| --- | --- | --- | --- | --- |")
for sysname in dict.fromkeys(r[0] for r in rows):
    v = {w: [float(r[2]) / 1e6 for r in rows if r[0] == sysname and r[1] == w] for w in ("OLD", "NEW")}
    busy = max(int(r[3]) for r in rows if r[0] == sysname)
    m = {w: statistics.median(v[w]) for w in v}
    cell = lambda w: f"{m[w]:.2f} ({min(v[w]):.2f}-{max(v[w]):.2f})"
    print(f"| {sysname} | {cell('OLD')} | {cell('NEW')} | {m['NEW'] / m['OLD']:.3f} | {busy} |")
EOF
