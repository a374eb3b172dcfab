#!/usr/bin/env bash
# Builds the libFuzzer targets (garment readers, plan reader, the validator's mesh reader)
# with clang and runs each for SECONDS (default 60) over tests/data/fuzz-corpus/<reader>/.
# New inputs go to a work folder inside the build folder, never into the committed corpus;
# crashes are written there too (crash-*, leak-*, timeout-*).
# Usage: scripts/fuzz.sh [SECONDS [READER...]] (readers: obj ply garmentcode plan soup).
set -euo pipefail
SECS="${1:-60}"
shift || true
READERS=("$@")
[ ${#READERS[@]} -eq 0 ] && READERS=(obj ply garmentcode plan soup)
ROOT="$(cd "$(dirname "$0")/.." && pwd)"
BUILD="${TRUESEAMS_FUZZ_BUILD:-$ROOT/build-fuzz}"
JOBS="${JOBS:-1}"

cmake -S "$ROOT" -B "$BUILD" -G Ninja \
  -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DTRUESEAMS_BUILD_FUZZERS=ON -DTRUESEAMS_BUILD_TESTS=OFF \
  -DTRUESEAMS_BUILD_PLUGIN=OFF -DTRUESEAMS_BUILD_VIZ=OFF >/dev/null
ninja -C "$BUILD" -j"$JOBS" "${READERS[@]/#/fuzz_}"

status=0
for reader in "${READERS[@]}"; do
  corpus="$ROOT/tests/data/fuzz-corpus/$reader"
  work="$BUILD/fuzz-work/$reader"
  mkdir -p "$work"
  dict=()
  [ -f "$ROOT/tests/fuzz/$reader.dict" ] && dict=(-dict="$ROOT/tests/fuzz/$reader.dict")
  echo "== fuzz_$reader for ${SECS}s (corpus $corpus)"
  if ! (cd "$work" && "$BUILD/tests/fuzz/fuzz_$reader" "${dict[@]}" -max_total_time="$SECS" \
        -max_len=16384 -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 "$work" "$corpus"); then
    echo "fuzz_$reader found a problem: see $work" >&2
    status=1
  fi
done
exit $status
