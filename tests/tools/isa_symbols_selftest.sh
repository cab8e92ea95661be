#!/usr/bin/env bash
# isa_symbols.sh must fail on an object that defines a shared (weak) function: here a
# std::vector member emitted out of line, as -O0 does.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cat > "$tmp/shared.cpp" <<'CPP'
#include <vector>
int uses_vector() { std::vector<int> v(3); v.push_back(1); return static_cast<int>(v.size()); }
CPP
cat > "$tmp/own.cpp" <<'CPP'
namespace crumble { namespace isa_avx512 { namespace { int f(int x) { return 2 * x; } } }
int pick_block_avx512(int x) { return isa_avx512::f(x); } }
CPP
${CXX:-c++} -O0 -c "$tmp/shared.cpp" -o "$tmp/pair_block_avx2.cpp.o"
${CXX:-c++} -O0 -c "$tmp/own.cpp" -o "$tmp/pair_block_avx512.cpp.o"
if out=$(bash "$here/isa_symbols.sh" "$tmp/pair_block_avx2.cpp.o" "$tmp/pair_block_avx512.cpp.o"); then
  echo "isa_symbols.sh passed an object with a shared std::vector function:"; echo "$out"; exit 1
fi
grep -q "std::vector" <<< "$out" || { echo "the failure does not name the shared function:"; echo "$out"; exit 1; }
grep -q "^ok .*pair_block_avx512" <<< "$out" || { echo "the clean object was not passed:"; echo "$out"; exit 1; }
echo "isa_symbols.sh refuses the shared function and passes the clean object"
