#!/usr/bin/env bash
# `cpack -G DEB` from the build tree into a temporary directory: the package's name and
# version (project version + commit), its declared dependencies (from the shared
# libraries the binary and the module link, dpkg-shlibdeps) and its file list.
# Usage: deb_test.sh BUILD_DIR PYMODULE(ON|OFF)
set -uo pipefail
BUILD="$1" PYMODULE="$2"
fail() { echo "deb_test: FAIL: $*" >&2; exit 1; }
for t in cpack dpkg-deb dpkg-shlibdeps; do
  command -v "$t" >/dev/null || { echo "SKIPPED: deb_test needs $t (cmake, dpkg-dev)"; exit 77; }
done
TMP="$(mktemp -d "${TMPDIR:-/tmp}/crumble_deb.XXXXXX")" || fail "mktemp"
[ -n "${KEEP_TMP:-}" ] && echo "deb_test: keeping $TMP" || trap 'rm -rf "$TMP"' EXIT
(cd "$TMP" && cpack -G DEB --config "$BUILD/CPackConfig.cmake" -B "$TMP") >"$TMP/cpack.log" 2>&1 ||
  { cat "$TMP/cpack.log"; fail "cpack -G DEB"; }
version=$(cat "$BUILD/version.txt")
arch=$(dpkg --print-architecture)
deb="$TMP/crumble_${version}_${arch}.deb"
[ -f "$deb" ] || { ls "$TMP"; fail "no $deb"; }

# --- control fields ------------------------------------------------------------
[ "$(dpkg-deb -f "$deb" Package)" = crumble ] || fail "Package: $(dpkg-deb -f "$deb" Package)"
[ "$(dpkg-deb -f "$deb" Version)" = "$version" ] || fail "Version: $(dpkg-deb -f "$deb" Version), expected $version"
[ "$(dpkg-deb -f "$deb" Architecture)" = "$arch" ] || fail "Architecture: $(dpkg-deb -f "$deb" Architecture)"
depends=$(dpkg-deb -f "$deb" Depends)
echo "Depends: $depends"
names=$(echo "$depends" | tr ',' '\n' | sed 's/(.*)//; s/|.*//; s/ //g')
# One package per library the build links (Debian 12 names).
for pkg in libc6 libstdc++6 libgcc-s1 libgomp1 libfmt9 libcairo2 libxxhash0 libvoro++1 libtomlplusplus3 libopenmpi3 \
           python3 python3-numpy; do
  grep -qxF "$pkg" <<<"$names" || fail "Depends lacks $pkg: $depends"
done
echo ", $depends," | grep -Eq ", libc6 \(>= [0-9.]+\)," || fail "libc6 without a version bound: $depends"
# Every Depends entry is an installable package name (apt-get install ./crumble_*.deb resolves them).
if command -v apt-cache >/dev/null; then
  for pkg in $names; do
    apt-cache show "$pkg" >/dev/null 2>&1 || fail "Depends names $pkg, which apt does not know"
  done
fi

# --- files ---------------------------------------------------------------------
dpkg-deb -c "$deb" | awk '{print $6}' >"$TMP/files"
for f in ./usr/bin/crumble ./usr/share/man/man1/crumble.1 ./usr/share/crumble/examples/quick.toml \
         ./usr/share/crumble/examples/paper.toml ./usr/share/crumble/tools/figures.py ./usr/share/crumble/README.md \
         ./usr/share/crumble/docs/reliability.md; do
  grep -qxF "$f" "$TMP/files" || fail "the package lacks $f"
done
if [ "$PYMODULE" = ON ]; then
  grep -qxF ./usr/lib/python3/dist-packages/crumble/__init__.py "$TMP/files" || fail "the package lacks the Python package"
  grep -Eq '^\./usr/lib/python3/dist-packages/crumble/_crumble\..*\.so$' "$TMP/files" || fail "the package lacks _crumble*.so"
fi
bad=$(grep -v '/$' "$TMP/files" | grep -Ev '^\./usr/(bin|lib/python3/dist-packages|share/(crumble|man))/' | head -3)
[ -z "$bad" ] || fail "files outside the expected folders: $bad"
bad=$(grep '^\./usr/share/crumble/docs/' "$TMP/files" | grep -v '/$' | grep -v '\.md$' | head -3)
[ -z "$bad" ] || fail "docs beyond Markdown: $bad"
mode=$(dpkg-deb -c "$deb" | awk '$6 == "./usr/bin/crumble" {print $1}')
[ "$mode" = "-rwxr-xr-x" ] || fail "usr/bin/crumble mode $mode"
echo "deb_test: OK ($(basename "$deb"), $(wc -l <"$TMP/files") entries)"
