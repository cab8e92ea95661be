#!/usr/bin/env bash
# The isotropic compression at paper size (stage.compress.mode = "isotropic": height and
# periodic width shrink, no compaction front, the grid's horizontal gaps close), with
# affine_speed scaled by 200/48 as for paper_affine.sh. Every other default of commit
# 20e4534. Delta 3, seed 2 is the sample whose piston run failed along the black layer.
cd "$(dirname "$0")/../../../runs/paper"
exe=./crumble_20e4534.bin
run() { # name delta seed
  [ -e compress/$1 ] && { echo "compress/$1 exists, skipped"; return; }
  nice -n 5 $exe run /work/main/examples/paper.toml --out compress/$1 --threads 1 --set sample.delta=$2 --set sample.seed=$3 \
    --set 'stage.compress.mode="isotropic"' --set stage.compress.affine_speed=0.42 > compress/$1.console.txt 2>&1
  echo "compress/$1 rc=$? $(date)"
}
run isotropic_delta3_seed2 3.0 2
run isotropic_delta1.4_seed2 1.4 2
run isotropic_delta0_seed1 0.0 1
# Second seeds (run as two lanes of runs/paper/iso_seeds.sh on 2026-12-14):
run isotropic_delta3_seed1 3.0 1
run isotropic_delta1.4_seed1 1.4 1
run isotropic_delta0_seed2 0.0 2
