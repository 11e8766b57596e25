#!/usr/bin/env bash
# The quick tests: install what is needed, build the release preset (warnings are errors) and run
# every test but the validation runs (label slow) and the long ones (label long): the unit tests,
# the bad-input corpus, the core's tests and the documentation check. Prints the count of tests
# and the time. The whole set, as CI runs it, is `bash .ci/run`.
set -euo pipefail
cd "$(dirname "$0")/.."
start=$(date +%s)
bash scripts/install-deps.sh --with-browser
export OMP_WAIT_POLICY=passive
cmake --preset release -DBOOMSPH_WERROR=ON > /dev/null
cmake --build --preset release -j "$(nproc)"
built=$(date +%s)
log=$(mktemp)
trap 'rm -f "$log"' EXIT
rc=0
ctest --preset quick -j "$(nproc)" 2>&1 | tee "$log" || rc=$?
end=$(date +%s)
count=$(sed -n 's/.*tests passed, \([0-9]*\) tests failed out of \([0-9]*\).*/\2/p' "$log" | tail -n 1)
echo "quick tests: ${count:-?} tests in $((end - built)) s (install and build $((built - start)) s, $((end - start)) s in all)"
exit "$rc"
