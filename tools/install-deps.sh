#!/usr/bin/env bash
# Installs the Debian packages crumble needs to build, test and make figures.
# Skips apt entirely when everything is already there. The optional packages (the
# Python module, the real readers of the tests, the movie encoder) are installed one
# by one; one that cannot be installed is reported and its tests are skipped.
set -euo pipefail
pkgs=(cmake g++ make pkg-config git libgtest-dev googletest libbenchmark-dev libtomlplusplus-dev libcli11-dev
      libfmt-dev libomp-dev libcairo2-dev libopenmpi-dev openmpi-bin python3 python3-matplotlib python3-numpy
      libxxhash-dev voro++-dev clang libclang-rt-14-dev help2man dpkg-dev)
# libxxhash-dev: checkpoint checksums. voro++-dev: the radical tessellation of the packing measures. clang + libclang-rt-14-dev: the libFuzzer targets
# (tools/fuzz.sh). help2man: the man page; dpkg-dev: dpkg-shlibdeps, the .deb's Depends (cpack -G DEB). g++'s AddressSanitizer/UBSan runtimes (libasan8, libubsan1) come with g++.
optional=(python3-dev pybind11-dev python3-pytest python3-vtk9 lammps liblammps-dev ffmpeg)
# liblammps-dev: pair_style crumble and crumble-lmp (lammps/, docs/lammps.md) and their tests
missing() {
  local out=()
  for p in "$@"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || out+=("$p")
  done
  echo "${out[@]+"${out[@]}"}"
}
read -r -a need <<<"$(missing "${pkgs[@]}")"
read -r -a want <<<"$(missing "${optional[@]}")"
if [ ${#need[@]} -gt 0 ] || [ ${#want[@]} -gt 0 ]; then
  SUDO=""
  [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  $SUDO apt-get update -qq
  if [ ${#need[@]} -gt 0 ]; then
    echo "installing: ${need[*]}"
    DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq "${need[@]}"
  fi
  for p in "${want[@]+"${want[@]}"}"; do
    echo "installing (optional): $p"
    DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq "$p" ||
      echo "WARNING: could not install $p; the tests that need it will be SKIPPED" >&2
  done
fi
