#!/usr/bin/env bash
# The shock hypothesis: the gray layer's velocity jumps (0 -> V_e, +V_e -> -V_e at the
# relaxation's turn, -V_e -> +V_e at the fracture's start) send shear waves of stress
# rho c dV that double at the fixed black layer. Ramped over strain 0.005 (about nine
# sound crossings of the sample), from the same half-cycle paper-size samples.
# Binary of commit d3db047 (crumble_ramp.bin), 1 thread.
cd "$(dirname "$0")"
run() { # src checkpoint name sets...
  local src=$1 ck=$2 name=$3; shift 3
  [ -e ramp/$name/summary.json ] && { echo "ramp/$name done, skipped"; return; }
  nice -n 5 ./crumble_ramp.bin run --from $src/$ck --out ramp/$name --threads 1 --force \
    --set 'stage.fracture.end="drop_or_saturation"' "$@" > ramp/$name.console.txt 2>&1
  echo "ramp/$name rc=$? $(date)"
}
mkdir -p ramp
run cycles05_delta1.4_seed2 checkpoint_end_relax.bin fracture_delta1.4_seed2 --set stage.fracture.ramp_strain=0.005
run cycles05_delta1.4_seed2 checkpoint_end_compress.bin both_delta1.4_seed2 --set stage.relax.ramp_strain=0.005 --set stage.fracture.ramp_strain=0.005
run cycles05_delta3_seed2 checkpoint_end_relax.bin fracture_delta3_seed2 --set stage.fracture.ramp_strain=0.005
run cycles05_delta3_seed2 checkpoint_end_compress.bin both_delta3_seed2 --set stage.relax.ramp_strain=0.005 --set stage.fracture.ramp_strain=0.005
