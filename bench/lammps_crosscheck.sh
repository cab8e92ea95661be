#!/usr/bin/env bash
# Physics cross-check of the LAMMPS twin (bench/lammps_bench.in) against crumble.
#
# Usage: bench/lammps_crosscheck.sh [--steps N] [--keep DIR]
#
#   --steps N    steps after the first 50 (default 300; the contact period is ~100 steps)
#   --keep DIR   keep the LAMMPS log, the particle file and crumble's run in DIR
#
# LAMMPS writes its initial state (lattice + random velocities, omega = 0); crumble
# `run` starts from exactly that state with the bench material (chi = 0, same dt, same
# skin) and writes trajectory.csv every 50 steps. The script prints the kinetic energy
# (translational + rotational, 0.4 m a^2 inertia) of both codes at the LAMMPS thermo
# steps and their relative difference. Both codes then integrate the same Hertz law with
# the same masses, stiffnesses and friction; only the damping differs (constant eta in
# crumble, eta scaled by sqrt(delta/delta0) in LAMMPS). Expected: total within ~1e-3
# after the first contact period (3.3e-6 at worst over 1000 steps since init() no longer
# advances the tangential history; see docs/lammps_reference.md). A wrong Kn or mass
# shows up as tens of percent.
# Needs lmp (bench/compare_lammps.sh installs it) and build/release/crumble.
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
INPUT="$ROOT/bench/lammps_bench.in"
CRUMBLE="$ROOT/build/release/crumble"
steps=300
keep=""
while [[ $# -gt 0 ]]; do
  case "$1" in
    --steps) steps="${2:?}"; shift 2 ;;
    --keep) keep="${2:?}"; shift 2 ;;
    -h|--help) awk 'NR > 1 && /^#/ { sub(/^# ?/, ""); print; next } NR > 1 { exit }' "${BASH_SOURCE[0]}"; exit 0 ;;
    *) echo "lammps_crosscheck.sh: unknown option '$1'" >&2; exit 2 ;;
  esac
done
[[ "$steps" =~ ^[1-9][0-9]*$ ]] || { echo "error: --steps must be a positive integer" >&2; exit 2; }
command -v lmp >/dev/null || { echo "error: lmp missing (run bench/compare_lammps.sh once)" >&2; exit 1; }
[[ -x "$CRUMBLE" ]] || { echo "error: $CRUMBLE missing (cmake --preset release && cmake --build build/release)" >&2; exit 1; }

if [[ -n "$keep" ]]; then mkdir -p "$keep"; work="$(cd "$keep" && pwd)"
else work="$(mktemp -d "${TMPDIR:-/tmp}/lammps_crosscheck.XXXXXX")"; trap 'rm -rf "$work"' EXIT; fi

warm=50
(cd "$work" && lmp -in "$INPUT" -var warmup "$warm" -var steps "$steps" -var dump 1 \
   -var dumpfile "$work/initial.dump" -log "$work/lammps.log" -screen none)

# LAMMPS dump -> crumble particle file; the box comes from the dump header
awk 'NR == 6 { xhi = $2 } NR == 7 { yhi = $2 } END { printf "%.17g %.17g\n", xhi, yhi }' \
  "$work/initial.dump" > "$work/box.txt"
read -r lx ly < "$work/box.txt"
awk 'NR == 9 { print "x,y,radius,vx,vy,omega"; next } NR > 9 { print $2 "," $3 "," $4 "," $5 "," $6 "," $7 }' \
  "$work/initial.dump" > "$work/particles.csv"
total=$((warm + steps))
cat > "$work/case.toml" <<EOF
# crumble twin of bench/lammps_bench.in's initial state (chi = 0)
[particles]
file = "particles.csv"
[box]
x = [0.0, $lx]
y = [0.0, $ly]
y_walls = false
[material]
E = 4.9e9
nu = 0.23
rho = 2480.0
mu = 0.5
[contact]
chi = 0.0
eta_n = 8.0e-5
eta_s = 5.0e-5
s = 0.41
[time]
dt = 2.0e-8
[neighbor]
skin = 0.05
[output]
trajectory_every = $warm
[[stage]]
type = "free"
duration = $(awk -v n="$total" 'BEGIN { printf "%.17g", n * 2e-8 }')
EOF
"$CRUMBLE" run "$work/case.toml" --out "$work/crumble_run" --force >"$work/crumble_run.out" 2>&1 ||
  { cat "$work/crumble_run.out" >&2; echo "error: crumble run failed" >&2; exit 1; }

# crumble kinetic energies per written step (trajectory.csv columns found by name),
# sphere mass and inertia as in crumble: translational, rotational
awk -F, 'NR == 1 { for (k = 1; k <= NF; k++) c[$k] = k
                  if (!("step" in c) || !("vx" in c) || !("vy" in c) || !("omega" in c)) {
                    print "error: trajectory.csv header lacks step/vx/vy/omega: " $0 > "/dev/stderr"; exit 1 }
                  next }
         { m = 4.0 / 3.0 * 3.141592653589793 * 2480.0 * 1e-12; s = $c["step"]
           t[s] += 0.5 * m * ($c["vx"] ^ 2 + $c["vy"] ^ 2); r[s] += 0.5 * 0.4 * m * 1e-8 * $c["omega"] ^ 2 }
         END { for (s in t) printf "%d %.9g %.9g\n", s, t[s], r[s] }' "$work/crumble_run/trajectory.csv" |
  sort -n > "$work/crumble_ke.txt"
# LAMMPS thermo: Step Atoms Temp v_ekin c_erot v_etot ... (6 significant digits)
awk '/^Step Atoms/ {on = 1; next} /^Loop time/ {on = 0} on && $1 ~ /^[0-9]+$/ { print $1, $4, $5 }' \
  "$work/lammps.log" | sort -n -u > "$work/lammps_ke.txt"

echo "kinetic energy from the same initial state, dt = 2e-8 s (trans = translational, rot = rotational)"
awk 'NR == FNR { lt[$1] = $2; lr[$1] = $3; next } ($1 in lt) { print $1, lt[$1], lr[$1], $2, $3 }' \
  "$work/lammps_ke.txt" "$work/crumble_ke.txt" | awk '
  function rel(l, c) { return l != 0 ? (c - l) / l : (c == 0 ? 0 : 1) }
  BEGIN { printf "%6s %12s %12s %9s %12s %12s %9s %9s\n", "step", "LMP trans J", "crm trans J", "diff",
                 "LMP rot J", "crm rot J", "diff", "tot diff" }
  { dt = rel($2, $4); dr = rel($3, $5); dd = rel($2 + $3, $4 + $5)
    printf "%6d %12.6g %12.6g %9.2e %12.6g %12.6g %9.2e %9.2e\n", $1, $2, $4, dt, $3, $5, dr, dd
    if (dd < 0) dd = -dd; if (dd > w) w = dd }
  END { printf "largest relative difference of the total: %.3g\n", w }'
if [[ -n "$keep" ]]; then echo "files: $work"; fi
