#!/usr/bin/env bash
# wall_vmax = 1 at Delta 3, seed S (argument): the Delta 3 central band of seed 3, again?
cd /work/main
s=$1
out=runs/paper/vmax1/delta3_seed$s
if [ -f $out/summary.json ]; then exit 0; fi
if [ -f $out/checkpoint.bin ]; then
  exec runs/paper/crumble_fc70354.bin run --resume $out --threads 1 > $out.console.txt 2>&1
fi
exec runs/paper/crumble_fc70354.bin run examples/paper.toml --out $out --threads 1 --set sample.delta=3 --set sample.seed=$s --set stage.compress.wall_vmax=1.0 > $out.console.txt 2>&1
