#!/usr/bin/env bash
# Every velocity and pressure step of the gray layer ramped over strain 0.005 (about nine
# sound crossings), relaxation and fracture, from the same half-cycle compressions.
# Binary of commit after d3db047 with the pressure ramps (crumble_pramp.bin), 1 thread.
cd "$(dirname "$0")"
run() { # src name
  [ -e ramp/$2/summary.json ] && { echo "ramp/$2 done, skipped"; return; }
  nice -n 5 ./crumble_pramp.bin run --from $1/checkpoint_end_compress.bin --out ramp/$2 --threads 1 --force \
    --set 'stage.fracture.end="drop_or_saturation"' --set stage.relax.ramp_strain=0.005 --set stage.fracture.ramp_strain=0.005 \
    --set stage.relax.pressure_ramp=0.005 --set stage.fracture.pressure_ramp=0.005 --set stage.relax.cycles=0.5 > ramp/$2.console.txt 2>&1
  echo "ramp/$2 rc=$? $(date)"
}
run seeds/delta3_seed2 all_delta3_seed2
