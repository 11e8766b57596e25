#!/usr/bin/env bash
# Fuzz the case-file loader, its checks and the region fill (fuzz/fuzz_case.cpp) with libFuzzer,
# AddressSanitizer and UndefinedBehaviorSanitizer, built with Debian's clang (packages clang,
# libclang-rt-14-dev; scripts/ci-extra.sh installs them).
#   usage: scripts/fuzz.sh [SECONDS]        (default 60)
# Seeds: cases/validation/*.toml, fuzz/seeds/*.toml (valid cases that reach every part of the
# set-up) and tests/bad_cases/*. Exits non-zero on a finding (crash,
# sanitizer report, leak, timeout, out of memory); the input that caused it is kept in
# build/fuzz-libfuzzer/artifacts/ (replay: build/fuzz-libfuzzer/fuzz_case FILE).
set -euo pipefail
cd "$(dirname "$0")/.."
secs=${1:-60}
case "$secs" in ''|*[!0-9]*) echo "usage: $0 [SECONDS]" >&2; exit 2 ;; esac

CXX=${CXX:-clang++}
command -v "$CXX" > /dev/null || { echo "fuzz.sh: $CXX not found (apt-get install clang libclang-rt-14-dev)" >&2; exit 2; }
out=build/fuzz-libfuzzer
mkdir -p "$out/obj" "$out/corpus" "$out/artifacts"

# shellcheck disable=SC2207
pkg=($(pkg-config --cflags tomlplusplus))
flags=(-std=c++20 -g -O1 -fno-omit-frame-pointer -Isrc "${pkg[@]}"
       -fsanitize=address,undefined -fno-sanitize-recover=all)
libs=(-ltomlplusplus -lfmt)

# The sources loading and checking a case needs, and not the solver's passes: the case loader, the
# file reading, the geometry of the fill, the tow's path and the kernel's names. Instrumented for
# coverage but without libFuzzer's main; rebuilt when the source or any header is newer than the object, or the flags changed.
sources=(src/io/case_*.cpp src/io/files.cpp src/flume/geometry.cpp src/flume/tow.cpp src/flume/speed_ramp.cpp src/core/kernel.cpp)
newest_header=$(ls -t src/core/*.hpp src/flume/*.hpp src/io/*.hpp | head -n 1)
stamp="$out/obj/flags"
if [ "$(cat "$stamp" 2>/dev/null)" != "$CXX ${flags[*]}" ]; then
  rm -f "$out"/obj/*.o
  printf '%s' "$CXX ${flags[*]}" > "$stamp"
fi
objs=()
todo=()
for src in "${sources[@]}"; do
  obj="$out/obj/$(basename "$(dirname "$src")")_$(basename "${src%.cpp}").o"
  objs+=("$obj")
  if [ ! -f "$obj" ] || [ "$src" -nt "$obj" ] || [ "$newest_header" -nt "$obj" ]; then
    todo+=("$src")
  fi
done
if [ ${#todo[@]} -gt 0 ]; then
  echo "fuzz.sh: compiling ${#todo[@]} file(s) with $CXX"
  export CXX out
  printf '%s\n' "${todo[@]}" | xargs -P 2 -I{} sh -c \
    'exec "$CXX" "$@" -fsanitize=fuzzer-no-link -c {} -o "$out/obj/$(basename "$(dirname {})")_$(basename {} .cpp).o"' sh "${flags[@]}"
fi
"$CXX" "${flags[@]}" -fsanitize=fuzzer fuzz/fuzz_case.cpp "${objs[@]}" "${libs[@]}" -o "$out/fuzz_case"

# Seeds: copies, so that libFuzzer never writes into the source tree.
seeds="$out/seeds"
rm -rf "$seeds"
mkdir -p "$seeds"
cp cases/validation/*.toml "$seeds"/ 2>/dev/null || true
for f in fuzz/seeds/*.toml; do [ -f "$f" ] && cp "$f" "$seeds/seed_$(basename "$f")"; done
for f in tests/bad_cases/*; do [ -f "$f" ] && cp "$f" "$seeds/bad_$(basename "$f")"; done

echo "fuzz.sh: fuzzing for $secs s"
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1:allocator_may_return_null=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
status=0
"$out/fuzz_case" -max_total_time="$secs" -timeout=10 -rss_limit_mb=2048 -max_len=65536 \
  -dict=fuzz/case.dict -artifact_prefix="$out/artifacts/" -print_final_stats=1 \
  "$out/corpus" "$seeds" || status=$?
if [ "$status" -ne 0 ]; then
  echo "fuzz.sh: FINDING (exit status $status); inputs kept in $out/artifacts/:" >&2
  ls -l "$out/artifacts/" >&2 || true
  exit 1
fi
echo "fuzz.sh: no finding in $secs s"
