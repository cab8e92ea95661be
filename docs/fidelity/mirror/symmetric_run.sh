#!/usr/bin/env bash
# The symmetric protocol (both layers driven at -+V_e/2, the gray held at its height in the
# relaxation), relaxation and fracture to strain 0.03, from isotropic (equal sides) and
# piston compressions. Binary of commit fc70354 (the engine of the defaults when this ran).
cd /work/main/runs/paper
while pgrep -f "vmax1/run.sh" > /dev/null; do sleep 30; done
exe=$PWD/crumble_fc70354.bin
run() {  # name source
  local out=symmetric/$1
  [ -f $out/summary.json ] && return
  if [ -f $out/checkpoint.bin ]; then $exe run --resume $out --threads 1 > $out.console.txt 2>&1; return; fi
  $exe run --from $2 --out $out --threads 1 --set boundary.split_drive=true --set stage.relax.hold_height=true \
    --set stage.relax.cycles=0.5 --set 'stage.fracture.end="drop_or_saturation"' --set stage.fracture.max_strain=0.03 \
    > $out.console.txt 2>&1
}
run iso_delta1.4_seed1 compress/isotropic_delta1.4_seed1/checkpoint_end_compress.bin
run piston_delta1.4_seed3 timing_delta1.4_seed3/checkpoint_end_compress.bin
run iso_delta0_seed1 compress/isotropic_delta0_seed1/checkpoint_end_compress.bin
run piston_delta1.4_seed2 cycles05_delta1.4_seed2/checkpoint_end_compress.bin
run iso_delta3_seed1 compress/isotropic_delta3_seed1/checkpoint_end_compress.bin
run piston_delta1.4_seed1 default_delta1.4/checkpoint_end_compress.bin
run iso_delta0_seed2 compress/isotropic_delta0_seed2/checkpoint_end_compress.bin
run iso_delta3_seed2 compress/isotropic_delta3_seed2/checkpoint_end_compress.bin
