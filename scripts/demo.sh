#!/usr/bin/env bash
# The main job on the project's own default garment: installs what is missing, builds,
# generates the T-shape of three pieces (paper Fig. 13) draped over a sphere cap, and runs
# TrueSeams on it. Output goes to build/demo/ (override with TRUESEAMS_DEMO_DIR).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${TRUESEAMS_BUILD_DIR:-$root/build}"
out="${TRUESEAMS_DEMO_DIR:-$build/demo}"

bash "$root/scripts/setup.sh"
cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$build" -j "$(nproc)" --target trueseams_cli trueseams_validate
ts="$build/bin/trueseams"

mkdir -p "$out"
echo "== generating the default garment (T-shape over a sphere cap)"
"$ts" fixture t_shape --shape sphere-cap --edge-length 10 -o "$out"
echo
echo "== trueseams inspect $out/t_shape.json"
"$ts" inspect "$out/t_shape.json"

echo
echo "== trueseams allowance: the cut pattern"
"$ts" allowance "$out/t_shape.json" -o "$out/cut.svg"

echo
echo "== trueseams apply: seam allowances cut, folded by seam type in construction order, lifted onto the drape"
"$ts" apply "$out/t_shape.json" -o "$out/apply"

echo
echo "== trueseams-validate: self-intersections, near-contacts, threads through fabric, report"
set +e
threads=()
[ -f "$out/apply/threads.obj" ] && threads=(--threads "$out/apply/threads.obj")
# shellcheck source=meshlab/under_xvfb.sh
. "$root/scripts/meshlab/under_xvfb.sh"  # the validator's own exit code, not xvfb-run's
under_xvfb "$build/bin/trueseams-validate" "$out/apply/fabric.ply" "${threads[@]}" --report "$out/validate"
rc=$?
set -e
case $rc in
  0) echo "validation: clean (no self-intersections)" ;;
  1) echo "validation: the seamed fabric self-intersects (see the report): this is a bug, please report it" >&2; exit 1 ;;
  *) echo "validation failed with exit code $rc" >&2; exit "$rc" ;;
esac
