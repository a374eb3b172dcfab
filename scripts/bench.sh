#!/usr/bin/env bash
# All benchmarks (never run by the tests): builds what they need, then runs each one.
# Figures are recorded by hand, with the machine, in docs/benchmarks/*.md.
# Usage: scripts/bench.sh [table|apply|validate]...   (default: all)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${TRUESEAMS_BUILD_DIR:-$root/build}"
bash "$root/scripts/setup.sh"
cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$build" -j "$(nproc)" --target trueseams_cli trueseams_validate
which=("$@")
[ ${#which[@]} -gt 0 ] || which=(table apply validate)
for b in "${which[@]}"; do
  echo "== bench: $b"
  case "$b" in
    table) bash "$root/scripts/bench_table.sh" "$build" ;;
    apply) bash "$root/scripts/bench_apply.sh" "$build" ;;
    validate) bash "$root/scripts/bench_validate.sh" "$build" ;;
    *) echo "bench: unknown benchmark '$b' (table, apply, validate)" >&2; exit 2 ;;
  esac
done
