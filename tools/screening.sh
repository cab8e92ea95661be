#!/usr/bin/env bash
# The fidelity screening (docs/fidelity.md): the 8 design points of
# docs/fidelity/screening/cfg*.toml, in passes over chi groups and seeds (a stopped
# screening still has whole designs for what it finished), then the tables.
# Resumable: run it again and only the missing runs are made.
#   tools/screening.sh                 chi 1 and 5 for seeds 1, 2, 3; then chi 3
#   CHI_GROUPS="1.0,5.0" SEEDS="1" tools/screening.sh
#   POINTS=docs/fidelity/screening/chosen.toml tools/screening.sh   (the confirmation point)
#   DESIGN=screening_mu01 tools/screening.sh   (the second round, mu = 0.1: docs/fidelity/screening_mu01)
#   PARALLEL=1 tools/screening.sh      runs at a time (default: one per core), e.g. to leave a core free
#   TABLES=0 tools/screening.sh        skip the closing pass that writes every point's sweep.csv (that
#                                      pass also makes any run still missing, PARALLEL at a time)
set -euo pipefail
cd "$(dirname "$0")/.."
exe=${CRUMBLE_EXE:-build/release/crumble}
design=${DESIGN:-screening}
src=docs/fidelity/$design
base=$PWD/docs/fidelity/screening/base.toml
read -r -a groups <<< "${CHI_GROUPS:-1.0,5.0 3.0}"
read -r -a seeds <<< "${SEEDS:-1 2 3}"
mkdir -p runs/$design
for g in "${groups[@]}"; do
  for s in "${seeds[@]}"; do
    for f in ${POINTS:-"$src"/cfg*.toml}; do
      n=$(basename "$f" .toml)
      tmp=runs/$design/.${n}_chi${g//,/_}_seed$s.toml
      sed -e "s|^base = .*|base = \"$base\"|" \
          -e "s|^out = .*|out = \"$PWD/runs/$design/$n\"|" \
          -e "s|^chi = .*|chi = [$g]|" \
          -e "s|^seeds = .*|seeds = [$s]|" \
          -e "s|^threads_per_run = .*|&${PARALLEL:+\nparallel = $PARALLEL}|" "$f" > "$tmp"
      echo "== $(date +%T) $n chi $g seed $s"
      "$exe" sweep "$tmp" --no-figures >> "runs/$design/$n.log" 2>&1 || echo "   (some runs failed: runs/$design/$n.log)"
    done
  done
done
[ "${TABLES:-1}" = 0 ] && exit 0
for f in "$src"/cfg*.toml $(ls "$src"/chosen.toml 2>/dev/null); do
  tmp=runs/$design/.$(basename "$f" .toml)_all.toml
  sed -e "s|^base = .*|base = \"$base\"|" -e "s|^out = .*|out = \"$PWD/runs/$design/$(basename "$f" .toml)\"|" \
      -e "s|^threads_per_run = .*|&${PARALLEL:+\nparallel = $PARALLEL}|" "$f" > "$tmp"
  "$exe" sweep "$tmp" --no-figures > /dev/null 2>&1 || true
done
echo "== $(date +%T) done: runs/$design/cfg*/sweep.csv"
