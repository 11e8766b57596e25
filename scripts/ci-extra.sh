#!/usr/bin/env bash
# Extra CI step (.ci/run calls it when it is executable): fuzz the case files for 60 s with
# Debian's clang and its libFuzzer runtime (installed if missing). A build that fails, or a
# finding, fails CI.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh --with-browser --with-fuzzer
echo "== fuzzing case files (libFuzzer + ASan + UBSan, 60 s) =="
bash scripts/fuzz.sh 60
