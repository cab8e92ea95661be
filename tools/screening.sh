#!/usr/bin/env bash
# The fidelity screening (docs/fidelity.md): the 8 design points of
# docs/fidelity/screening/cfg*.toml, one seed at a time over all points (a stopped
# screening still has whole designs), then the tables with every seed.
# Resumable: run it again and only the missing runs are made.
#   tools/screening.sh [SEEDS...]        (default 1 2 3)
set -euo pipefail
cd "$(dirname "$0")/.."
exe=${CRUMBLE_EXE:-build/release/crumble}
src=docs/fidelity/screening
seeds=("${@:-1 2 3}")
[ $# -gt 0 ] || seeds=(1 2 3)
mkdir -p runs/screening
for s in "${seeds[@]}"; do
  for f in "$src"/cfg*.toml; do
    n=$(basename "$f" .toml)
    tmp=runs/screening/.${n}_seed$s.toml
    sed -e "s|^base = \"base.toml\"|base = \"$PWD/$src/base.toml\"|" \
        -e "s|^out = .*|out = \"$PWD/runs/screening/$n\"|" \
        -e "s|^seeds = .*|seeds = [$s]|" "$f" > "$tmp"
    echo "== $(date +%T) $n seed $s"
    "$exe" sweep "$tmp" --no-figures > "runs/screening/$n.seed$s.log" 2>&1 || echo "   (some runs failed: runs/screening/$n.seed$s.log)"
  done
done
for f in "$src"/cfg*.toml; do
  "$exe" sweep "$f" --no-figures > /dev/null 2>&1 || true
done
echo "== $(date +%T) done: runs/screening/cfg*/sweep.csv"
