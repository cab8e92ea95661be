# Sourced by the bench scripts: how busy the machine is with work other than theirs.
# Needs a `say` function (messages to stderr) and sets nothing else.
#   busy=$(wait_for_idle S)   wait up to S seconds until others use at most 20% of a
#                             core (over 1 s), print that share; warn if never reached
#   b0=$(sys_busy); o0=$(own_busy); t0=$(now); ...; other_pct "$b0" "$o0" "$t0"
#                             others' share of one core over a timed run of ours
idle_tck=$(getconf CLK_TCK)
sys_busy() { awk '/^cpu / { print $2 + $3 + $4 + $7 + $8 + $9 }' /proc/stat; }  # all CPUs, ticks
own_busy() { awk '{ print $14 + $15 + $16 + $17 }' "/proc/$$/stat"; }          # this shell + waited children
now() { date +%s.%N; }
other_pct() {  # B0 O0 T0: percent of one core used by others since then
  local b1 o1 t1
  b1=$(sys_busy); o1=$(own_busy); t1=$(now)
  awk -v b="$((b1 - $1))" -v o="$((o1 - $2))" -v t0="$3" -v t1="$t1" -v k="$idle_tck" \
    'BEGIN { x = 100 * (b - o) / k / (t1 - t0); printf "%d", x < 0 ? 0 : x + 0.5 }'
}
idle_now() {  # others' share over 1 s
  local b0 o0 t0
  b0=$(sys_busy); o0=$(own_busy); t0=$(now)
  sleep 1
  other_pct "$b0" "$o0" "$t0"
}
wait_for_idle() {
  local max="${1:-0}" waited=0 b
  b=$(idle_now)
  while (( b > 20 && waited < max )); do
    (( waited == 0 )) && say "machine busy (others ~${b}% of a core): waiting up to ${max} s"
    sleep 4; waited=$((waited + 5)); b=$(idle_now)
  done
  (( b > 20 )) && say "WARNING: others use ~${b}% of a core right now; the numbers will be low and spread"
  echo "$b"
}
