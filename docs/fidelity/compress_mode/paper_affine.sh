#!/usr/bin/env bash
# The compression reading at paper size: after the piston the powders near the bottom are
# looser than near the top in every run (density_profile), and the fracture often
# follows the bottom layer. Affine compression (stage.compress.mode = "affine") has no
# compaction front; affine_speed scaled by the height ratio 200/48 gives the strain rate
# of the 48 x 48 screening. Every other default (commit in crumble_c05.commit).
cd "$(dirname "$0")/.."
exe=./crumble_c05.bin
run() { # name delta seed
  [ -e compress/$1 ] && { echo "compress/$1 exists, skipped"; return; }
  $exe run /work/main/examples/paper.toml --out compress/$1 --threads 1 --set sample.delta=$2 --set sample.seed=$3 \
    --set 'stage.compress.mode="affine"' --set stage.compress.affine_speed=0.42 > compress/$1.console.txt 2>&1
}
run affine_delta3_seed2 3.0 2
run affine_delta1.4_seed2 1.4 2
run affine_delta0_seed1 0.0 1
