#!/usr/bin/env bash
# The main job: build crumble, run the small default sample, say where the results are.
set -euo pipefail
cd "$(dirname "$0")/.."
tools/install-deps.sh
cmake --preset release >/dev/null
cmake --build build/release -j"$(nproc)" --target crumble
./build/release/crumble run examples/quick.toml --out runs/quick --force
echo
echo "Results: runs/quick/summary.json (D_f, S_f, crack counts), runs/quick/timeseries.csv,"
echo "  crack map picture: runs/quick/crack_map.png"
echo "  snapshots for ParaView: runs/quick/snapshots.pvd; for OVITO: runs/quick/snapshots/*.dump"
echo "  movie of the fracture: ./build/release/crumble movie runs/quick --stage fracture"
echo "    (frames from the snapshots; for a smooth one run with --set output.snapshot_interval=1e-4)"
