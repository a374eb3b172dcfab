#!/usr/bin/env bash
# Benchmark for trueseams-validate (issue 3): reading + checking a clean 2-million-triangle
# mesh, against MeshLab's "select self intersecting faces" filter (pymeshlab) on the same
# file. Prints both figures and the machine; docs/benchmarks/validate.md records them.
# Usage: scripts/bench_validate.sh [BUILD_DIR] [WORK_DIR]
#   BUILD_DIR  a build folder holding bin/trueseams-validate (default: build)
#   WORK_DIR   where the generated mesh goes (default: a temporary folder)
# Environment: BENCH_NX, BENCH_NY (grid cells per layer; default 1000 x 500, two layers
# = 2,000,000 triangles), BENCH_RUNS (timed runs of each tool, best kept; default 3).
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
build="${1:-$here/build}"
work="${2:-$(mktemp -d)}"
tool="$build/bin/trueseams-validate"
nx="${BENCH_NX:-1000}"; ny="${BENCH_NY:-500}"; runs="${BENCH_RUNS:-3}"
[ -x "$tool" ] || { echo "bench_validate: $tool not found; build the trueseams_validate target first" >&2; exit 2; }
mkdir -p "$work"
mesh="$work/wavy_layers_$((4 * nx * ny)).ply"

# 1. The mesh: two stacked wavy sheets (1 mm grid, 20 mm waves, 2 mm apart along z),
#    binary little-endian PLY with a per-face piece id. Clean by construction: the layers
#    are translated copies more than 1.7 mm apart along the normal, well above the
#    default clearance (0.25 mm).
if [ ! -s "$mesh" ]; then
  echo "bench_validate: writing $mesh" >&2
  python3 - "$mesh" "$nx" "$ny" <<'PY'
import math, struct, sys
from array import array
path, nx, ny = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
layers, gap = 2, 2.0
nv = (nx + 1) * (ny + 1)
nf = 2 * nx * ny
with open(path, "wb") as out:
    out.write((
        "ply\nformat binary_little_endian 1.0\ncomment trueseams bench_validate wavy layers\n"
        f"element vertex {layers * nv}\nproperty float x\nproperty float y\nproperty float z\n"
        f"element face {layers * nf}\nproperty list uchar int vertex_indices\nproperty int piece\n"
        "end_header\n").encode())
    for L in range(layers):
        v = array("f")
        for j in range(ny + 1):
            y = float(j)
            wy = 20.0 * math.sin(2 * math.pi * y / 230.0)
            for i in range(nx + 1):
                x = float(i)
                v.extend((x, y, 20.0 * math.sin(2 * math.pi * x / 200.0) + wy + L * gap))
        out.write(v.tobytes())
    rec = struct.Struct("<Biiii")
    for L in range(layers):
        base = L * nv
        buf = bytearray()
        for j in range(ny):
            row = base + j * (nx + 1)
            for i in range(nx):
                a = row + i; b = a + 1; c = a + nx + 1; d = c + 1
                buf += rec.pack(3, a, b, d, L)
                buf += rec.pack(3, a, d, c, L)
        out.write(buf)
PY
fi
ls -l "$mesh" >&2

# 2. pymeshlab (MeshLab's own filters), installed with pip if missing.
if ! python3 -c "import pymeshlab" 2>/dev/null; then
  echo "bench_validate: installing pymeshlab with pip" >&2
  python3 -m pip install --quiet pymeshlab
fi

echo "== machine"
echo "date:      $(date -u '+%Y-%m-%d %H:%M UTC')"
echo "nproc:     $(nproc)"
echo "cpu:       $(lscpu | sed -n 's/^Model name: *//p' | head -1)"
echo "ram:       $(free -g | awk '/^Mem:/{print $2 " GiB"}')"
echo "load avg:  $(cut -d" " -f1-3 /proc/loadavg) (other work on the machine slows both tools alike)"

echo "== trueseams-validate (read + all checks, exact predicates, TBB), best of $runs"
echo "   (wall clock, and CPU = user + sys over all threads: on a shared machine CPU time is the steadier figure)"
best=""; bestcpu=""
for r in $(seq "$runs"); do
  set +e; /usr/bin/time -f "%e %U %S" -o "$work/time.txt" "$tool" "$mesh" --json > "$work/ours.json" 2>/dev/null; rc=$?; set -e
  read -r wall user sys < "$work/time.txt"
  cpu=$(python3 -c "print(f'{$user + $sys:.2f}')")
  echo "run $r: ${wall} s wall, ${cpu} s CPU (exit $rc)"
  [ "$rc" -eq 0 ] || { echo "bench_validate: the benchmark mesh should be clean (exit $rc)" >&2; exit 1; }
  if [ -z "$best" ] || python3 -c "import sys; sys.exit(0 if $wall < $best else 1)"; then best=$wall; fi
  if [ -z "$bestcpu" ] || python3 -c "import sys; sys.exit(0 if $cpu < $bestcpu else 1)"; then bestcpu=$cpu; fi
done
python3 - "$work/ours.json" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
print("stages of the last run (s):", ", ".join(f"{k} {v:.2f}" for k, v in j["timings_s"].items()))
print("self-intersections:", j["summary"]["self_intersections"], " near-contacts:", j["summary"]["near_contacts"],
      " faces:", j["input"]["faces"])
PY
echo "trueseams-validate best: ${best} s wall, ${bestcpu} s CPU"

echo "== pymeshlab: load_new_mesh + compute_selection_by_self_intersections_per_face, best of $runs"
python3 - "$mesh" "$runs" <<'PY'
import sys, time, pymeshlab
path, runs = sys.argv[1], int(sys.argv[2])
best = bestcpu = None
for r in range(runs):
    t0, c0 = time.perf_counter(), time.process_time()
    ms = pymeshlab.MeshSet()
    ms.load_new_mesh(path)
    t1 = time.perf_counter()
    f = getattr(ms, "compute_selection_by_self_intersections_per_face", None) or getattr(ms, "select_self_intersecting_faces")
    f()
    t2, c2 = time.perf_counter(), time.process_time()
    sel = ms.current_mesh().selected_face_number()
    print(f"run {r + 1}: {t2 - t0:.2f} s wall (load {t1 - t0:.2f} s, filter {t2 - t1:.2f} s), {c2 - c0:.2f} s CPU, "
          f"selected faces {sel}")
    best = t2 - t0 if best is None else min(best, t2 - t0)
    bestcpu = c2 - c0 if bestcpu is None else min(bestcpu, c2 - c0)
print(f"pymeshlab best: {best:.2f} s wall, {bestcpu:.2f} s CPU")
PY
echo "load average at the end: $(cut -d' ' -f1-3 /proc/loadavg)"
