#!/usr/bin/env bash
# Installs the Debian 12 packages boomsph needs to build, test and draw. Idempotent.
set -euo pipefail
PKGS=(cmake g++ make libtomlplusplus-dev libcli11-dev libfmt-dev nlohmann-json3-dev
      libgtest-dev libgmock-dev libbenchmark-dev libhwy-dev libcairo2-dev libopenmpi-dev openmpi-bin
      python3-vtk9 python3-numpy python3-matplotlib)
# --with-browser: also Chromium (report screenshots in the tests) and ffmpeg (MP4 animations)
# --with-fuzzer: also clang and its libFuzzer runtime (scripts/fuzz.sh)
for arg in "$@"; do
  case "$arg" in
    --with-browser) PKGS+=(chromium ffmpeg) ;;
    --with-fuzzer) PKGS+=(clang libclang-rt-14-dev) ;;
    *) echo "install-deps.sh: unknown option $arg (--with-browser, --with-fuzzer)" >&2; exit 2 ;;
  esac
done
missing=()
for p in "${PKGS[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
