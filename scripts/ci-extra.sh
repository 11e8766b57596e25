#!/usr/bin/env bash
# Extra CI step (.ci/run calls it when it is executable): fuzz the case files for 60 s.
# Needs Debian's clang with the libFuzzer runtime; installs it if missing. A build that fails, or
# a finding, fails CI.
set -euo pipefail
cd "$(dirname "$0")/.."
PKGS=(clang libclang-rt-14-dev)
missing=()
for p in "${PKGS[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
echo "== fuzzing case files (libFuzzer + ASan + UBSan, 60 s) =="
bash scripts/fuzz.sh 60
