#!/usr/bin/env bash
# Table-1-style benchmark (issue 12 item 1): `trueseams apply` end to end on garment-scale
# inputs, one row per garment: input vertices, output vertices, stage times, peak memory,
# output vertices per second per core; then the animation-frame path (apply --frames) on
# the skirt, and one frame of the sweatshirt-scale garment. With BENCH_OLD=/path/to/old/trueseams every garment runs with both binaries,
# alternated, rows side by side. Figures are recorded in docs/benchmarks/table1.md.
# BENCH_THREADS="1 2" runs each garment with `--threads 1` and `--threads 2` (default "0":
# every core); per core = output vertices per second / threads.
# Usage: scripts/bench_table.sh [BUILD_DIR]    Environment: BENCH_OLD, BENCH_THREADS, BENCH_RUNS (default 1)
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
build="${1:-$here/build}"
runs="${BENCH_RUNS:-1}"
read -r -a threadCounts <<< "${BENCH_THREADS:-0}"
new="$build/bin/trueseams"
[ -x "$new" ] || { echo "bench_table: $new not found; build the trueseams_cli target first" >&2; exit 2; }
old="${BENCH_OLD:-}"
[ -z "$old" ] || [ -x "$old" ] || { echo "bench_table: BENCH_OLD=$old is not an executable" >&2; exit 2; }
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT

echo "machine: $(nproc) cores, $(lscpu | sed -n 's/^Model name: *//p' | head -n1), $(free -g | awk '/^Mem:/{print $2}') GiB, load $(cut -d' ' -f1-3 /proc/loadavg), $(date -u +%Y-%m-%dT%H:%MZ), commit $(git -C "$here" rev-parse --short HEAD 2>/dev/null || echo unknown)"

# Garments: the real GarmentCode skirt, and the generated GarmentCode-like shirt (6 panels,
# 12 stitches, two mirrored; cyclic armholes) at its default 15 mm and at 5 mm triangles,
# and hemmed (body, cuffs, neckline: cyclic hems across the seams); the sweatshirt-scale
# garment (12 panels: long sleeves, cuffs and a collar band on cyclic seams, hemmed) at
# 5 mm triangles.
"$new" fixture shirt -o "$work/shirt15" >/dev/null 2>&1
"$new" fixture shirt --edge-length 5 -o "$work/shirt5" >/dev/null 2>&1
"$new" fixture shirt --edge-length 5 --hems -o "$work/shirt5h" >/dev/null 2>&1
"$new" fixture sweatshirt --edge-length 5 -o "$work/sweat5" >/dev/null 2>&1
garments=("skirt|$here/tests/data/plans/garmentcode-skirt.json"
          "shirt, 15 mm input|$work/shirt15/shirt.json"
          "shirt, 5 mm input|$work/shirt5/shirt.json"
          "shirt hemmed, 5 mm input|$work/shirt5h/shirt.json"
          "sweatshirt, 5 mm input|$work/sweat5/sweatshirt.json")

row() {  # label binary plan threads -> one table row
  local label="$1" bin="$2" plan="$3" threads="$4" out="$work/out" flag=()
  rm -rf "$out"
  # An old binary that knows --threads gets it too (its default is every core: until
  # 2026-12-25 the old rows ran on two cores under a "1"); one that does not ran on one.
  if [ "$bin" = "$new" ] || "$bin" apply --help 2>/dev/null | grep -q -- '--threads'; then flag=(--threads "$threads"); else threads=1; fi
  [ "$threads" != 0 ] || threads=$(nproc)
  /usr/bin/time -f "%e %M" -o "$work/time.txt" "$bin" apply "$plan" "${flag[@]}" -o "$out" >/dev/null 2>"$work/err.txt" ||
    { echo "| $label | failed: $(tail -n1 "$work/err.txt") |"; return; }
  read -r wall maxkb < "$work/time.txt"
  python3 - "$out/report.json" "$plan" "$label" "$wall" "$maxkb" "$threads" <<'PY'
import json, os, sys
r = json.load(open(sys.argv[1])); label = sys.argv[3]; wall = float(sys.argv[4]); kb = int(sys.argv[5]); threads = int(sys.argv[6])
t = r["timings_s"]; c = r["counts"]
mesh = r["garment"]
inputs = sum(1 for line in open(mesh, "rb") if line.startswith(b"v ")) if mesh.lower().endswith(".obj") else "?"
lift = sum(t.get(k, 0) for k in ("seamed surface", "normal field", "lift", "threads", "rest angles"))
fmt = lambda k: f"{t[k]:.2f}" if k in t else "—"
n = c["fabric_nodes"]
print(f"| {label} | {threads} | {inputs:,} | {n:,} | {fmt('pattern optimisation')} | {fmt('folding')} | {fmt('stitching')} | {lift:.2f} | {wall:.2f} | "
      f"{kb / 1024:,.0f} MiB ({kb * 1024 / n:,.0f} B/vertex) | {n / wall:,.0f} | {n / wall / threads:,.0f} |")
PY
}

echo
echo "| garment | threads | input vertices | output vertices | pattern optimisation s | folding s | stitching s | lift s | total s | peak memory | output vertices/s | per core |"
echo "|---|---|---|---|---|---|---|---|---|---|---|---|"
for g in "${garments[@]}"; do
  name="${g%%|*}" plan="${g#*|}"
  for i in $(seq "$runs"); do
    [ -z "$old" ] || row "$name (old)" "$old" "$plan" 1
    for t in "${threadCounts[@]}"; do row "$name" "$new" "$plan" "$t"; done
  done
done
echo
echo "Threads run the per-piece stages, the normal field's separate parts and the writing; the rest is sequential."

# Animation frames: the skirt's own drape and two turned copies, 2D work once.
mesh="$here/../shared/data/garmentcode-skirt/skirt_maya_coords_sim.obj"
if [ -f "$mesh" ]; then
  mkdir -p "$work/frames"
  cp "$mesh" "$work/frames/f0.obj"
  python3 - "$mesh" "$work/frames" <<'PY'
import math, sys
lines = open(sys.argv[1]).read().split("\n")
for k, a in ((1, 0.05), (2, 0.10)):  # sway: turned about the vertical axis, more towards the hem
    out = []
    for l in lines:
        if l.startswith("v "):
            x, y, z = map(float, l.split()[1:4]); t = a * max(0.0, 100 - y) / 100; c, s = math.cos(t), math.sin(t)
            out.append("v %.9g %.9g %.9g" % (c * x + s * z, y, -s * x + c * z))
        else:
            out.append(l)
    open(f"{sys.argv[2]}/f{k}.obj", "w").write("\n".join(out))
PY
  # The first run does the 2D work and caches it (OUTDIR/prepared.tscache), the second
  # reads it back, the third does it again without the cache: what the cache saves. Then,
  # from the cache, the fabric PLY and the threads only (--frame-files), one frame at a
  # time and as many at once as there are cores.
  for pass in "first run|all|1|" "second run, cache|all|1|" "second run, --no-cache|all|1|--no-cache" \
              "cache, --frame-files ply,threads|ply,threads|1|" "cache, --frame-files ply,threads, every core|ply,threads|0|"; do
    IFS='|' read -r label files t flags <<< "$pass"
    echo
    echo "frames (skirt, apply --frames, 3 frames, $label, --threads $t):"
    /usr/bin/time -f "%e %M" -o "$work/time.txt" "$new" apply "$here/tests/data/plans/garmentcode-skirt.json" \
      --frames "$work/frames/*.obj" --frame-files "$files" --threads "$t" -o "$work/frames_out" $flags 2>/dev/null |
      grep -E "^(cache|prepared|frame|wrote)" | sed "s|$work/||g"
    read -r wall maxkb < "$work/time.txt"
    echo "wall ${wall} s, peak $((maxkb / 1024)) MiB"
  done
fi

# The sweatshirt-scale garment's own drape as a frame: the skirt's drape gives the normal
# field and the layer separation little to do, this one much, and a frame does it again.
mkdir -p "$work/sweat_frames"
cp "$work/sweat5/sweatshirt.obj" "$work/sweat_frames/g0.obj"
echo
echo "frames (sweatshirt, 5 mm input, apply --frames, its own drape as 1 frame, --frame-files ply,threads, --threads 1):"
/usr/bin/time -f "%e %M" -o "$work/time.txt" "$new" apply "$work/sweat5/sweatshirt.json" --frames "$work/sweat_frames/*.obj" \
  --frame-files ply,threads --threads 1 -o "$work/sweat_frames_out" 2>/dev/null | grep -E "^(prepared|frame|wrote)" | sed "s|$work/||g"
read -r wall maxkb < "$work/time.txt"
echo "wall ${wall} s, peak $((maxkb / 1024)) MiB"
python3 - "$work/sweat_frames_out/g0/report.json" <<'PY'
import json, sys
t = json.load(open(sys.argv[1]))["timings_s"]
print("frame stages: " + ", ".join(f"{k} {v:.2f} s" for k, v in t.items()))
PY
