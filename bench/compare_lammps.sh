#!/usr/bin/env bash
# Throughput of `crumble bench` against LAMMPS (gran/hertz/history) on the same system.
#
# Usage: bench/compare_lammps.sh [--steps N] [--warmup N] [--chi X] [--cores "1 2"]
#                                [--repeat R] [--wait-idle S] [--json] [--keep DIR]
#
#   --steps N      timed steps for both codes (default 2000)
#   --warmup N     warm-up steps before timing (default 100, as crumble bench)
#   --chi X        crumble adhesion chi [%] (default 0). LAMMPS has no such adhesion and
#                  always runs plain Hertz with history, so chi > 0 compares unequal models.
#   --cores LIST   core counts to measure (default "1 2"): LAMMPS MPI ranks (-np N, one
#                  OpenMP thread each), crumble --threads N
#   --repeat R     run each measurement R times (codes alternating), keep the fastest
#                  (default 1)
#   --wait-idle S  before each run wait up to S seconds for the machine to be idle
#                  (other processes below 20% of a core; default 0: only warn)
#   --json         also print one JSON line with every number
#   --keep DIR     keep the LAMMPS logs and crumble JSON in DIR (default: temp dir, removed)
#   --exe PATH     the crumble binary to measure (default build/release/crumble); the
#                  environment's CRUMBLE_LANES (scalar, avx2, avx512) picks its lane set
#   -h, --help     this text
#
# Installs Debian's lammps (and an mpirun) with apt-get if missing, builds
# build/release/crumble if missing. Works from any directory. The LAMMPS input is
# bench/lammps_bench.in; the model mapping and measured numbers are in
# docs/lammps_reference.md. The "other" column is the CPU that processes other than
# the benchmark used during the kept run (percent of one core): above ~10% the pair
# of numbers is not trustworthy, and at 2 cores even a little hurts both codes.
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
INPUT="$ROOT/bench/lammps_bench.in"
CRUMBLE="$ROOT/build/release/crumble"

steps=2000
warmup=100
chi=0
cores="1 2"
repeat=1
wait_idle=0
json=0
keep=""

usage() { awk 'NR > 1 && /^#/ { sub(/^# ?/, ""); print; next } NR > 1 { exit }' "${BASH_SOURCE[0]}"; }

while [[ $# -gt 0 ]]; do
  case "$1" in
    --steps) steps="${2:?--steps needs a value}"; shift 2 ;;
    --warmup) warmup="${2:?--warmup needs a value}"; shift 2 ;;
    --chi) chi="${2:?--chi needs a value}"; shift 2 ;;
    --cores) cores="${2:?--cores needs a value}"; shift 2 ;;
    --repeat) repeat="${2:?--repeat needs a value}"; shift 2 ;;
    --wait-idle) wait_idle="${2:?--wait-idle needs a value}"; shift 2 ;;
    --json) json=1; shift ;;
    --keep) keep="${2:?--keep needs a directory}"; shift 2 ;;
    --exe) CRUMBLE="$(realpath "${2:?--exe needs a path}")"; shift 2 ;;
    -h|--help) usage; exit 0 ;;
    *) echo "compare_lammps.sh: unknown option '$1' (see --help)" >&2; exit 2 ;;
  esac
done

posint='^[1-9][0-9]*$'
[[ "$steps" =~ $posint ]] || { echo "error: --steps must be a positive integer" >&2; exit 2; }
[[ "$repeat" =~ $posint ]] || { echo "error: --repeat must be a positive integer" >&2; exit 2; }
[[ "$warmup" =~ ^[0-9]+$ ]] || { echo "error: --warmup must be a non-negative integer" >&2; exit 2; }
[[ "$wait_idle" =~ ^[0-9]+$ ]] || { echo "error: --wait-idle must be a non-negative integer" >&2; exit 2; }
[[ "$chi" =~ ^[0-9]*\.?[0-9]+([eE][-+]?[0-9]+)?$ ]] || { echo "error: --chi must be a number" >&2; exit 2; }
for n in $cores; do
  [[ "$n" =~ $posint ]] || { echo "error: --cores takes positive integers, got '$n'" >&2; exit 2; }
done

say() { echo "[compare_lammps] $*" >&2; }

# ---- 1. LAMMPS -------------------------------------------------------------------
apt_install() {
  # install first; refresh the package lists only if that fails
  DEBIAN_FRONTEND=noninteractive apt-get install -y "$@" >&2 ||
    { apt-get update >&2 && DEBIAN_FRONTEND=noninteractive apt-get install -y "$@" >&2; }
}
if ! command -v lmp >/dev/null 2>&1; then
  say "lmp not found: installing Debian's lammps"
  apt_install lammps
fi
if ! command -v mpirun >/dev/null 2>&1; then
  say "mpirun not found: installing openmpi-bin"
  apt_install openmpi-bin
fi
command -v lmp >/dev/null 2>&1 || { echo "error: lmp still missing after apt-get" >&2; exit 1; }

# ---- 2. crumble --------------------------------------------------------------------
if [[ ! -x "$CRUMBLE" ]]; then
  say "building $CRUMBLE"
  (cd "$ROOT" && cmake --preset release >&2 && cmake --build build/release -j2 >&2)
fi
[[ -x "$CRUMBLE" ]] || { echo "error: $CRUMBLE missing after the build" >&2; exit 1; }

# ---- work dir ------------------------------------------------------------------------
if [[ -n "$keep" ]]; then
  mkdir -p "$keep"
  work="$(cd "$keep" && pwd)"
else
  work="$(mktemp -d "${TMPDIR:-/tmp}/compare_lammps.XXXXXX")"
  trap 'rm -rf "$work"' EXIT
fi

# ---- CPU accounting: how much did processes other than ours use? (bench/idle.sh) ------
. "$(dirname "$0")/idle.sh"

natoms=40000
lmp_version=$(lmp -h 2>/dev/null | sed -n 's/^Large-scale Atomic\/Molecular Massively Parallel Simulator - //p' | head -1)
jget() { sed -n "s/.*\"$1\": *\([^,}]*\).*/\1/p" <<<"$2"; }
faster() { awk -v a="$1" -v b="$2" 'BEGIN { exit !(b == "" || a + 0 < b + 0) }'; }

declare -A L_PSS L_SEC L_PAIR L_CONT L_NEIGH L_EK0 L_EK1 L_OTHER C_PSS C_SEC C_CONT C_PAIRS C_OTHER

for n in $cores; do
  for ((rep = 1; rep <= repeat; rep++)); do
    # ---- LAMMPS, n MPI ranks ----
    wait_for_idle "$wait_idle" >/dev/null
    log="$work/lammps_np${n}_r$rep.log"
    say "LAMMPS  -np $n: $warmup + $steps steps (run $rep/$repeat)"
    b0=$(sys_busy); o0=$(own_busy); t0=$(now)
    (cd "$work" && mpirun --allow-run-as-root -np "$n" -x OMP_NUM_THREADS=1 \
        lmp -in "$INPUT" -var steps "$steps" -var warmup "$warmup" -log "$log" -screen none) ||
      { echo "error: LAMMPS failed (log: $log)" >&2; tail -20 "$log" >&2 || true; exit 1; }
    oth=$(other_pct "$b0" "$o0" "$t0")
    loop=$(grep '^Loop time of' "$log" | tail -1)
    [[ "$(awk '{print $9}' <<<"$loop")" == "$steps" ]] ||
      { echo "error: unexpected LAMMPS loop line: $loop" >&2; exit 1; }
    sec=$(awk '{print $4}' <<<"$loop")
    # thermo columns: Step Atoms Temp v_ekin c_erot v_etot v_contacts c_msum v_vrms
    thermo=$(awk '/^Step Atoms/ {on = 1; next} /^Loop time/ {on = 0} on && $1 ~ /^[0-9]+$/' "$log")
    atoms_end=$(tail -1 <<<"$thermo" | awk '{print $2}')
    [[ "$atoms_end" == "$natoms" ]] || { echo "error: LAMMPS lost atoms ($atoms_end left)" >&2; exit 1; }
    say "  LAMMPS: $sec s loop, others used ${oth}% of a core"
    if faster "$sec" "${L_SEC[$n]:-}"; then
      L_SEC[$n]=$sec
      L_OTHER[$n]=$oth
      L_PSS[$n]=$(awk -v n="$natoms" -v s="$steps" -v t="$sec" 'BEGIN { printf "%.6g", n * s / t }')
      L_PAIR[$n]=$(grep '^Pair ' "$log" | tail -1 | awk -F'|' '{gsub(/ /, "", $6); print $6}')
      L_NEIGH[$n]=$(grep '^Total # of neighbors' "$log" | tail -1 | awk '{print $NF}')
      L_EK0[$n]=$(head -1 <<<"$thermo" | awk '{print $6}')
      L_EK1[$n]=$(tail -1 <<<"$thermo" | awk '{print $6}')
      L_CONT[$n]=$(tail -1 <<<"$thermo" | awk '{print $7}')
      awk -v e0="${L_EK0[$n]}" -v e1="${L_EK1[$n]}" 'BEGIN { exit !(e1 == e1 + 0 && e1 > 0 && e1 <= e0) }' ||
        say "WARNING: LAMMPS kinetic energy went from ${L_EK0[$n]} to ${L_EK1[$n]} J"
    fi

    # ---- crumble, n threads ----
    wait_for_idle "$wait_idle" >/dev/null
    say "crumble --threads $n: $warmup + $steps steps, chi = $chi (run $rep/$repeat)"
    b0=$(sys_busy); o0=$(own_busy); t0=$(now)
    "$CRUMBLE" bench --threads "$n" --steps "$steps" --warmup "$warmup" --chi "$chi" --json \
      > "$work/crumble_t${n}_r$rep.json"
    oth=$(other_pct "$b0" "$o0" "$t0")
    cj=$(cat "$work/crumble_t${n}_r$rep.json")
    csec=$(jget seconds "$cj")
    [[ -n "$(jget particle_steps_per_second "$cj")" ]] ||
      { echo "error: no particle_steps_per_second in crumble output: $cj" >&2; exit 1; }
    say "  crumble: $csec s timed, others used ${oth}% of a core"
    if faster "$csec" "${C_SEC[$n]:-}"; then
      C_SEC[$n]=$csec
      C_OTHER[$n]=$oth
      C_PSS[$n]=$(jget particle_steps_per_second "$cj")
      C_CONT[$n]=$(jget contacts "$cj")
      C_PAIRS[$n]=$(jget pairs_listed "$cj")
    fi
  done
done

# ---- table -------------------------------------------------------------------------------
m() { awk -v x="$1" 'BEGIN { printf "%.3g", x / 1e6 }'; }
echo
echo "crumble vs LAMMPS ($lmp_version), $natoms powders, $steps timed steps after $warmup," \
  "dt = 2e-8 s, crumble chi = $chi%, best of $repeat"
printf '%-5s %11s %12s %8s %9s %15s %12s %17s\n' \
  cores "LAMMPS M/s" "crumble M/s" ratio "LMP Pair" "contacts L/C" "other L/C %" "LMP E_kin J"
for n in $cores; do
  ratio=$(awk -v c="${C_PSS[$n]}" -v l="${L_PSS[$n]}" 'BEGIN { printf "%.2f", c / l }')
  printf '%-5s %11s %12s %8s %8s%% %15s %12s %17s\n' "$n" "$(m "${L_PSS[$n]}")" "$(m "${C_PSS[$n]}")" \
    "${ratio}x" "${L_PAIR[$n]}" "${L_CONT[$n]}/${C_CONT[$n]}" "${L_OTHER[$n]}/${C_OTHER[$n]}" \
    "${L_EK0[$n]}->${L_EK1[$n]}"
done
echo "(M/s: million particle-steps per second = $natoms x $steps / timed seconds; ratio = crumble / LAMMPS;"
echo " other: CPU used by other processes during the run, % of one core; E_kin: LAMMPS translational+"
echo " rotational kinetic energy at the start of the warm-up and at the end)"
if [[ -n "$keep" ]]; then echo "logs: $work"; fi

if (( json )); then
  rows=""
  for n in $cores; do
    ratio=$(awk -v c="${C_PSS[$n]}" -v l="${L_PSS[$n]}" 'BEGIN { printf "%.4g", c / l }')
    rows+="${rows:+, }{\"cores\": $n, \"lammps_particle_steps_per_second\": ${L_PSS[$n]}, \"lammps_seconds\": ${L_SEC[$n]}, \"lammps_pair_percent\": ${L_PAIR[$n]}, \"lammps_contacts\": ${L_CONT[$n]}, \"lammps_neighbors\": ${L_NEIGH[$n]}, \"lammps_other_percent\": ${L_OTHER[$n]}, \"crumble_particle_steps_per_second\": ${C_PSS[$n]}, \"crumble_seconds\": ${C_SEC[$n]}, \"crumble_contacts\": ${C_CONT[$n]}, \"crumble_pairs_listed\": ${C_PAIRS[$n]}, \"crumble_other_percent\": ${C_OTHER[$n]}, \"ratio\": $ratio}"
  done
  echo "{\"particles\": $natoms, \"steps\": $steps, \"warmup\": $warmup, \"repeat\": $repeat, \"chi\": $chi, \"lammps_version\": \"$lmp_version\", \"results\": [$rows]}"
fi
