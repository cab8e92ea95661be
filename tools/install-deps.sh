#!/usr/bin/env bash
# Installs the Debian packages crumble needs to build, test and make figures.
# Skips apt entirely when everything is already there.
set -euo pipefail
pkgs=(cmake g++ make pkg-config git libgtest-dev googletest libbenchmark-dev libtomlplusplus-dev libcli11-dev
      libfmt-dev libomp-dev libcairo2-dev libopenmpi-dev openmpi-bin python3 python3-matplotlib python3-numpy
      libxxhash-dev clang libclang-rt-14-dev)
# libxxhash-dev: checkpoint checksums. clang + libclang-rt-14-dev: the libFuzzer targets
# (tools/fuzz.sh). g++'s AddressSanitizer/UBSan runtimes (libasan8, libubsan1) come with g++.
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "installing: ${missing[*]}"
  SUDO=""
  [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq "${missing[@]}"
fi
