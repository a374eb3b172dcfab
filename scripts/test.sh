#!/usr/bin/env bash
# Installs what is missing (scripts/setup.sh), configures, builds everything and runs the
# whole test suite with ctest. Usage: scripts/test.sh [extra ctest args]
# Environment: TRUESEAMS_BUILD_DIR (default: build), TRUESEAMS_JOBS (default: nproc).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${TRUESEAMS_BUILD_DIR:-$root/build}"
jobs="${TRUESEAMS_JOBS:-$(nproc)}"

bash "$root/scripts/setup.sh"
cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$build" -j "$jobs"
cd "$build"
ctest --output-on-failure -j "$jobs" "$@"
