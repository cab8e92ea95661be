#!/usr/bin/env bash
# Issue 10, goal 2: the step on a real run's packing against the lattice bench, in
# alternating rounds (and, with several --exe, alternating binaries), one JSON line per
# measurement, then the table: real / lattice per round (median, range) per binary and
# thread count. Run it with nothing else running (docs/performance.md).
#   bench/goal2.sh --from RUN/checkpoint_end_relax.bin [--exe BIN]... [--rounds 6]
#                  [--threads "1 2"] [--steps 3000] [--out FILE.jsonl]
set -euo pipefail
cd "$(dirname "$0")/.."
exes=() from="" rounds=6 threads="1 2" steps=3000 out=""
while [ $# -gt 0 ]; do
  case "$1" in
    --exe) exes+=("$2"); shift 2 ;;
    --from) from="$2"; shift 2 ;;
    --rounds) rounds="$2"; shift 2 ;;
    --threads) threads="$2"; shift 2 ;;
    --steps) steps="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    *) echo "goal2.sh: unknown option '$1' (--from, --exe, --rounds, --threads, --steps, --out)" >&2; exit 2 ;;
  esac
done
[ -n "$from" ] || { echo "goal2.sh: --from RUN/checkpoint_end_relax.bin is required" >&2; exit 2; }
[ -f "$from" ] || { echo "goal2.sh: no checkpoint '$from'" >&2; exit 2; }
[ ${#exes[@]} -gt 0 ] || exes=(build/release/crumble)
out=${out:-runs/goal2_$(date +%Y%m%d_%H%M%S).jsonl}
mkdir -p "$(dirname "$out")"
tag() { sed "s|}\$|, \"exe\": \"$1\", \"round\": $2}|"; }
for t in $threads; do
  for r in $(seq 1 "$rounds"); do
    for x in "${exes[@]}"; do
      "$x" bench --system lattice --threads "$t" --steps "$steps" --json | tag "$x" "$r" >> "$out"
      "$x" bench --from "$from" --threads "$t" --steps "$steps" --json | tag "$x" "$r" >> "$out"
    done
  done
done
/usr/bin/python3 - "$out" <<'EOF'
import json, statistics, sys
rows = [json.loads(l) for l in open(sys.argv[1])]
rate = {}
for j in rows:
    rate[(j["exe"], j["threads"], j["round"], j["system"])] = j["particle_steps_per_second"] / 1e6
print(f"{sys.argv[1]}: M particle-steps/s, mean over rounds; real / lattice per round: median (range)")
print("| binary | threads | lattice | real run | real / lattice |")
print("| --- | --- | --- | --- | --- |")
for exe, t in sorted({(k[0], k[1]) for k in rate}, key=lambda k: (k[1], k[0])):
    rs = sorted({k[2] for k in rate if k[:2] == (exe, t)})
    lat = [rate[(exe, t, r, "lattice")] for r in rs]
    real = [rate[(exe, t, r, "from")] for r in rs]
    q = [a / b for a, b in zip(real, lat)]
    print(f"| {exe} | {t} | {statistics.mean(lat):.1f} | {statistics.mean(real):.1f} | "
          f"{statistics.median(q):.2f} ({min(q):.2f}-{max(q):.2f}) |")
EOF
