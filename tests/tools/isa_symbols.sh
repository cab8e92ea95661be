#!/usr/bin/env bash
# The AVX2 and AVX-512 copies of the pair loop (src/contact/pair_block_*.cpp) are
# compiled with wider instructions than the rest of a portable build. If one of them
# emitted an out-of-line function that another object file also defines (an inline
# function or template the linker merges), the linker could keep the wide copy and an
# older CPU would fault in code that should run anywhere. This check lists what each
# wide object defines and fails on anything outside its own namespace or lane types.
# Usage: isa_symbols.sh OBJECT...   (objects other than pair_block_avx2/_avx512 are skipped)
set -euo pipefail
status=0
found=0
IFS=';' read -r -a objs <<< "$(IFS=';'; echo "$*")"  # ctest passes $<TARGET_OBJECTS> as one ;-list
for obj in "${objs[@]}"; do
  [[ "$obj" =~ pair_block_(avx2|avx512)\.cpp\.o$ ]] || continue
  found=$((found + 1))
  [[ -f "$obj" ]] || { echo "missing object $obj"; exit 1; }
  # Defined text symbols that another object may define too (weak / unique / global).
  syms=$(nm -C --defined-only "$obj")
  bad=$(awk '$2 ~ /^[TWVu]$/ { $1 = ""; $2 = ""; print }' <<< "$syms" | sed 's/^ *//' |
        grep -v -E '^crumble::(isa_(scalar|avx2|avx512)::|pick_(block|kick|pass|sum)_(scalar|avx2|avx512)\()' |
        grep -v -E '\b(V4d|V8d|M4|M8)\b' || true)
  n=$(awk '$2 ~ /^[TWVut]$/' <<< "$syms" | wc -l)
  if [[ -n "$bad" ]]; then
    echo "FAIL $obj defines symbols that other objects may share:"
    echo "$bad" | sed 's/^/  /'
    status=1
  else
    echo "ok   $obj: $n text symbols, all its own"
  fi
done
[[ $found -eq 2 ]] || { echo "FAIL: expected the avx2 and avx512 objects, found $found"; exit 1; }
exit $status
