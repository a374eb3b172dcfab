#!/usr/bin/env bash
# Benchmark for `trueseams apply` (issues 4, 8): the real GarmentCode skirt at the plan's 1 mm
# resolution (two side seams, two hems), end to end (load, support refinement, allowance,
# fabric meshing, folding, normal field, lift, write), the output rate in fabric vertices per
# second, and folding's time against the fabric meshing stage's. Prints the figures with
# the machine; docs/benchmarks/apply.md records them.
# Usage: scripts/bench_apply.sh [BUILD_DIR]   Environment: BENCH_RUNS (default 3)
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
build="${1:-$here/build}"
runs="${BENCH_RUNS:-3}"
ts="$build/bin/trueseams"
plan="$here/tests/data/plans/garmentcode-skirt.json"
[ -x "$ts" ] || { echo "bench_apply: $ts not found; build the trueseams_cli target first" >&2; exit 2; }
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT

echo "machine: $(nproc) cores, $(lscpu | sed -n 's/^Model name: *//p' | head -n1), $(free -g | awk '/^Mem:/{print $2}') GiB, $(date -u +%Y-%m-%dT%H:%MZ), commit $(git -C "$here" rev-parse --short HEAD 2>/dev/null || echo unknown)"
best=""
for i in $(seq "$runs"); do
  /usr/bin/time -f "%e %U %S %M" -o "$out/time.txt" "$ts" apply "$plan" -o "$out/apply" >/dev/null
  read -r wall user sys maxkb < "$out/time.txt"
  cpu=$(python3 -c "print(round($user + $sys, 3))")
  mesh=$(python3 -c "import json; print(round(json.load(open('$out/apply/report.json'))['timings_s']['fabric meshing'], 3))")
  fold=$(python3 -c "import json; print(round(json.load(open('$out/apply/report.json'))['timings_s'].get('folding', 0), 3))")
  echo "run $i: wall ${wall} s, cpu ${cpu} s, max RSS $((maxkb / 1024)) MiB, fabric meshing ${mesh} s, folding ${fold} s"
  if [ -z "$best" ] || python3 -c "import sys; sys.exit(0 if $wall < $best else 1)"; then best=$wall; fi
done
python3 - "$out/apply/report.json" "$best" <<'PY'
import json, sys
r = json.load(open(sys.argv[1])); wall = float(sys.argv[2])
c = r["counts"]; t = r["timings_s"]
print(f"fabric vertices: {c['fabric_nodes']}, triangles: {c['fabric_triangles']}, band vertices: {c['band_nodes']}, "
      f"max band edge {c['max_band_edge']:.4f} mm; supports {c['support_vertices_before']} -> {c['support_vertices_after']}")
print("stage seconds (last run): " + ", ".join(f"{k} {v:.3f}" for k, v in t.items()))
print(f"rate: {c['fabric_nodes'] / wall:,.0f} output vertices/s end to end (best wall {wall} s); "
      f"meshing alone {c['fabric_nodes'] / t['fabric meshing']:,.0f} vertices/s")
if "folding" in t:
    print(f"folding / fabric meshing: {t['folding'] / t['fabric meshing']:.2f} (goal: at most 1); "
          f"{r['sewing']['fabric_nodes_meshed']} nodes meshed, {r['sewing']['fabric_nodes_after_refinement']} after refining the folds")
PY
