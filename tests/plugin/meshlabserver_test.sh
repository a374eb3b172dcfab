#!/usr/bin/env bash
# [plugin] End-to-end tests of the TrueSeams MeshLab filter plugin: the real
# meshlabserver (a copy in the build's sandbox, with the system plugins and ours) runs
# scripts/meshlab/*.mlx under xvfb-run on PLY garments written here.
#
#   meshlabserver_test.sh <case> <sandbox meshlabserver> <scripts/meshlab dir> <work dir>
#
# Cases:
#   inspect       two triangulated 100 mm squares sewn along one edge (welded in 3D, two
#                 UV islands): the report must show 2 pieces, 1 seam of 100 mm on both
#                 sides, areas of 10000 mm2 and ratio 1.
#   units         the same garment written in metres (x1e-3) and in cm (x0.1), read with
#                 the matching "units" value: the report must be the same in mm, which
#                 proves the parameter reaches the core; read with the wrong unit it must
#                 not be; and x1e3 in mm: same topology and ratios at a large scale.
#   no_texcoords  the same mesh without texture coordinates: meshlabserver must exit
#                 with its script-failure code (255, not a signal) and print our message.
#   cli_parity    real data and fixtures (the GarmentCode skirt OBJ, read in cm, and the
#                 CLI's t_shape / tube / asymmetric_curved / collar fixtures on curved
#                 drapes), written as PLY by the core (write_test_ply): the plugin's report
#                 inside MeshLab must equal `trueseams inspect` on the same PLY line for
#                 line, piece names aside (MeshLab drops the PLY comments that carry them).
#                 Extra arguments: <write_test_ply> <trueseams CLI> <shared data dir>.
#   apply         "TrueSeams: Apply construction plan" via scripts/meshlab/apply.mlx on
#                 the CLI's two_panels fixture (cylinder drape): fabric.ply and fabric.obj
#                 must be byte-identical to `trueseams apply`'s, and the fabric layer
#                 meshlabserver saves must have as many vertices as the CLI's fabric nodes.
#   apply_bad_plan  a plan path that does not exist, and a plan whose garment mesh does not:
#                 exit 255 with our message naming the file, no output folder.
#   apply_overrides  apply.mlx through scripts/meshlab/run.sh with resolution=2 and
#                 thickness=0.8: fabric.ply byte-identical to `trueseams apply` on a copy of
#                 the plan that says 2 mm and 0.8 mm; a bad override is exit 255 naming it.
#   apply_drape   use_current_layer with the plan's own PLY garment as the input mesh:
#                 the CLI's fabric byte for byte; with another mesh as input: exit 255 and
#                 our message naming both vertex counts; a moved and bent frame = the CLI on
#                 that frame; with reuse_2d, twice: prepared and kept, then reused, both =
#                 `trueseams apply --frames` on the frame (a thickness override rebuilds the
#                 cache); stitches=false = `trueseams apply --no-stitch`, no threads.
#                 Extra argument for the apply cases: <trueseams CLI>.
#   skirt         the real GarmentCode skirt plan: apply.mlx via run.sh, the layer saved by
#                 meshlabserver has the CLI's vertex count and fabric.ply is the CLI's byte
#                 for byte, piece names in fabric.ply and fabric.obj; select.mlx on the
#                 saved layer: 0 intersecting faces; section.mlx on it draws section_1.png.
#                 Extra arguments: <trueseams CLI> <source dir>.
#   select        select.mlx via run.sh on a small crossing mesh: the log counts 4 of 5
#                 faces and the saved PLY's face flags select exactly faces 0-3; on the
#                 same mesh with the squares apart: 0 faces.
#   section       section.mlx via run.sh at the worst intersection of the crossing mesh:
#                 OUTDIR/section_1.png written (a PNG, > 5 kB) and its path logged.
# Exit codes: 0 pass, 1 fail, 77 skip (xvfb-run missing: no display for meshlabserver).
set -u

case_name=${1:?case}
server=${2:?sandbox meshlabserver}
scripts=${3:?scripts/meshlab dir}
# shellcheck source=../../scripts/meshlab/under_xvfb.sh
. "$scripts/under_xvfb.sh"
work=${4:?work dir}

fail() { echo "FAIL [plugin] $case_name: $*" >&2; exit 1; }

if ! command -v xvfb-run >/dev/null 2>&1; then
  echo "SKIP [plugin] $case_name: xvfb-run not found (install xvfb and xauth; scripts/setup.sh does)"
  exit 77
fi
[ -x "$server" ] || fail "no sandbox meshlabserver at $server (build the filter_trueseams target first)"
[ -f "$scripts/inspect.mlx" ] || fail "no $scripts/inspect.mlx"

rm -rf "$work" && mkdir -p "$work" || fail "cannot create $work"

# write_ply <file> <scale> <with texcoords: 1|0>
# Vertices 1 and 2 are shared by both squares in 3D; in the pattern square A is
# [0,100]^2 and square B is [200,300]x[0,100], so those two vertices carry different
# per-wedge texcoords in A's and B's faces: that edge is the seam.
write_ply() {
  local file=$1 s=$2 tex=$3
  awk -v s="$s" -v tex="$tex" 'BEGIN {
    n = split("0 0 0|100 0 0|100 100 0|0 100 0|200 0 0|200 100 0", V, "|");
    split("0 1 2|0 2 3|1 4 5|1 5 2", F, "|");
    split("0 0 100 0 100 100|0 0 100 100 0 100|200 0 300 0 300 100|200 0 300 100 200 100", T, "|");
    print "ply"; print "format ascii 1.0"; print "comment TrueSeams plugin test garment";
    print "element vertex " n;
    print "property float x"; print "property float y"; print "property float z";
    print "element face 4"; print "property list uchar int vertex_indices";
    if (tex) print "property list uchar float texcoord";
    print "end_header";
    for (i = 1; i <= n; i++) { split(V[i], c, " "); printf "%.9g %.9g %.9g\n", c[1]*s, c[2]*s, c[3]*s }
    for (f = 1; f <= 4; f++) {
      line = "3 " F[f];
      if (tex) { m = split(T[f], t, " "); line = line " 6"; for (k = 1; k <= m; k++) line = line sprintf(" %.9g", t[k]*s) }
      print line
    }
  }' > "$file" || fail "cannot write $file"
}

# run_server <ply> <mlx> <log>: meshlabserver's exit code in $rc, its output in <log>.
run_server() {
  (cd "$work" && under_xvfb timeout 90 "$server" -i "$1" -s "$2") >"$3" 2>&1
  rc=$?
}

# The report must have these lines (fixed strings), whatever the unit of the file.
expect_report() {
  local log=$1
  for want in \
    "2 piece(s), 1 operation(s), 1 detected seam(s)" \
    "piece_0: 4 vertices, 2 faces, area 2D 10000.0 mm2, 3D 10000.0 mm2, ratio 1.0000, 1 boundary loop(s)" \
    "piece_1: 4 vertices, 2 faces, area 2D 10000.0 mm2, 3D 10000.0 mm2, ratio 1.0000, 1 boundary loop(s)" \
    "side A: piece_0, 1 segments, 2D 100.00 mm, 3D 100.00 mm" \
    "side B: piece_1, 1 segments, 2D 100.00 mm, 3D 100.00 mm" \
    "asymmetry: 2D 0.00%, 3D 0.00%" \
    "0 warning(s)"; do
    grep -qF -- "$want" "$log" || { cat "$log" >&2; fail "report lacks '$want' ($log)"; }
  done
  # Exactly one seam and two pieces, not more.
  [ "$(grep -cE '^ +([0-9]+\. )?detected seam [0-9]+ \[detected\]' "$log")" = 1 ] || { cat "$log" >&2; fail "not exactly one seam listed"; }
  [ "$(grep -cE '^ *piece_[0-9]+: ' "$log")" -ge 2 ] || fail "pieces not listed"
  grep -qE '^ *piece_2: ' "$log" && fail "a third piece was reported"
  return 0
}

# report_of <output>: the inspection report from its "N piece(s), ..." line to the end,
# blank lines dropped, piece names replaced by P<k> in order of first listing (the
# same order in both: pieces are texcoord islands in face order).
report_of() {
  awk '
    /^[0-9]+ piece\(s\), / { on = 1 }
    !on || /^$/ { next }
    # How pieces were named: from the PLY comments for the CLI, which MeshLab drops.
    /^pieces found: / { sub(/, numbered piece_<k> \(no names in the file\)$/, "") }
    match($0, /^  [^ ][^:]*: [0-9]+ vertices, /) {
      n = substr($0, 3, index(substr($0, 3), ":") - 1)
      if (!(n in id)) id[n] = "P" k++
      $0 = "  " id[n] substr($0, 3 + length(n))
    }
    match($0, /^    side [AB]: /) {
      head = substr($0, 1, RLENGTH); rest = substr($0, RLENGTH + 1)
      cut = index(rest, ", "); m = split(substr(rest, 1, cut - 1), ps, "+"); out = ""
      for (i = 1; i <= m; i++) out = out (i > 1 ? "+" : "") ((ps[i] in id) ? id[ps[i]] : ps[i])
      $0 = head out substr(rest, cut)
    }
    { print }' "$1"
}

# mlx_with_units <index> <out>: the shipped script with another "units" value.
mlx_with_units() {
  sed -E 's/(name="units" value=")[0-9]+"/\1'"$1"'"/' "$scripts/inspect.mlx" > "$2" || fail "cannot write $2"
  grep -q "name=\"units\" value=\"$1\"" "$2" || fail "could not set units=$1 in a copy of inspect.mlx"
}

case "$case_name" in
  inspect)
    write_ply "$work/garment.ply" 1 1
    run_server "$work/garment.ply" "$scripts/inspect.mlx" "$work/log.txt"
    [ "$rc" = 0 ] || { cat "$work/log.txt" >&2; fail "meshlabserver exited with $rc"; }
    grep -qF "filter: TrueSeams: Inspect garment" "$work/log.txt" || fail "the filter did not run"
    expect_report "$work/log.txt"
    grep -qF "(read in mm, reported in mm)" "$work/log.txt" || fail "unit line missing"
    ;;
  units)
    # The same garment written in metres (x1e-3) and in cm (x0.1); with the matching
    # units parameter both must report exactly the mm values of the inspect case.
    write_ply "$work/garment_m.ply" 0.001 1
    mlx_with_units 2 "$work/inspect_m.mlx"
    run_server "$work/garment_m.ply" "$work/inspect_m.mlx" "$work/log_m.txt"
    [ "$rc" = 0 ] || { cat "$work/log_m.txt" >&2; fail "meshlabserver (m) exited with $rc"; }
    expect_report "$work/log_m.txt"
    grep -qF "(read in m, reported in mm)" "$work/log_m.txt" || fail "m: unit line missing"

    write_ply "$work/garment_cm.ply" 0.1 1
    mlx_with_units 1 "$work/inspect_cm.mlx"
    run_server "$work/garment_cm.ply" "$work/inspect_cm.mlx" "$work/log_cm.txt"
    [ "$rc" = 0 ] || { cat "$work/log_cm.txt" >&2; fail "meshlabserver (cm) exited with $rc"; }
    expect_report "$work/log_cm.txt"

    # And the wrong unit is visible: the metre file read as mm is 1e6 times smaller.
    run_server "$work/garment_m.ply" "$scripts/inspect.mlx" "$work/log_wrong.txt"
    [ "$rc" = 0 ] || { cat "$work/log_wrong.txt" >&2; fail "meshlabserver (wrong unit) exited with $rc"; }
    grep -qF "area 2D 0.0 mm2" "$work/log_wrong.txt" || { cat "$work/log_wrong.txt" >&2; fail "unit parameter has no effect"; }

    # x1e3 in mm: lengths and areas scale, the pieces, the seam and the ratios do not.
    write_ply "$work/garment_big.ply" 1000 1
    run_server "$work/garment_big.ply" "$scripts/inspect.mlx" "$work/log_big.txt"
    [ "$rc" = 0 ] || { cat "$work/log_big.txt" >&2; fail "meshlabserver (x1e3) exited with $rc"; }
    for want in "2 piece(s), 1 operation(s), 1 detected seam(s)" \
      "area 2D 10000000000.0 mm2, 3D 10000000000.0 mm2, ratio 1.0000" \
      "side A: piece_0, 1 segments, 2D 100000.00 mm, 3D 100000.00 mm" "0 warning(s)"; do
      grep -qF -- "$want" "$work/log_big.txt" || { cat "$work/log_big.txt" >&2; fail "x1e3: report lacks '$want'"; }
    done
    ;;
  no_texcoords)
    write_ply "$work/plain.ply" 1 0
    run_server "$work/plain.ply" "$scripts/inspect.mlx" "$work/log.txt"
    # meshlabserver exits with exit(-1) = 255 when a filter returns false; a crash would
    # be 128 + signal, a timeout 124, success 0.
    [ "$rc" = 255 ] || { cat "$work/log.txt" >&2; fail "expected meshlabserver's script-failure exit 255, got $rc"; }
    grep -qF "TrueSeams: layer 'plain.ply' has no texture coordinates" "$work/log.txt" ||
      { cat "$work/log.txt" >&2; fail "our error message is missing"; }
    grep -qF "Problem with filter: TrueSeams: Inspect garment" "$work/log.txt" || fail "meshlabserver did not see the failure"
    grep -qF "piece(s)" "$work/log.txt" && fail "a report was printed for a mesh without a pattern"
    ;;
  cli_parity)
    helper=${5:?write_test_ply}; cli=${6:?trueseams CLI}; shared=${7:?shared data dir}
    skirt="$shared/garmentcode-skirt/skirt_maya_coords_sim.obj"
    [ -f "$skirt" ] || fail "no real data at $skirt (TRUESEAMS_SHARED_DATA_DIR)"
    "$helper" "$skirt" cm "$work/skirt.ply" || fail "write_test_ply failed on $skirt"
    plys="$work/skirt.ply"
    for fx in t_shape:cylinder tube:cylinder asymmetric_curved:sphere-cap collar:cylinder; do
      name=${fx%%:*}; shape=${fx#*:}
      "$cli" fixture "$name" --shape "$shape" -o "$work/fx" >/dev/null || fail "trueseams fixture $name failed"
      "$helper" "$work/fx/$name.obj" mm "$work/$name.ply" || fail "write_test_ply failed on $name"
      plys="$plys $work/$name.ply"
    done
    for ply in $plys; do
      base=$(basename "$ply" .ply)
      "$cli" inspect "$ply" > "$work/$base.cli.txt" || fail "trueseams inspect $ply failed"
      (cd "$work" && under_xvfb timeout 90 "$server" -i "$ply" -s "$scripts/inspect.mlx") \
        >"$work/$base.ml.txt" 2>"$work/$base.ml.err"
      rc=$?
      [ "$rc" = 0 ] || { cat "$work/$base.ml.txt" "$work/$base.ml.err" >&2; fail "meshlabserver on $base exited with $rc"; }
      # The report from its count line on (the first line names the file, which differs).
      report_of "$work/$base.cli.txt" > "$work/$base.cli.norm"
      report_of "$work/$base.ml.txt" > "$work/$base.ml.norm"
      [ -s "$work/$base.cli.norm" ] || fail "$base: no CLI report"
      diff -u "$work/$base.cli.norm" "$work/$base.ml.norm" >&2 ||
        fail "$base: the plugin's report differs from trueseams inspect"
      echo "  $base: $(head -n1 "$work/$base.cli.norm")"
    done
    ;;
  apply|apply_bad_plan)
    cli=${5:?trueseams CLI}
    [ -f "$scripts/apply.mlx" ] || fail "no $scripts/apply.mlx"
    "$cli" fixture two_panels --shape cylinder -o "$work/fx" >/dev/null || fail "trueseams fixture failed"
    plan="$work/fx/two_panels.json"
    [ "$case_name" = apply_bad_plan ] && plan="$work/fx/no_such_plan.json"
    export TRUESEAMS_MESHLABSERVER=$server
    sed -e "s|name=\"plan\" value=\"[^\"]*\"|name=\"plan\" value=\"$plan\"|" \
        -e "s|name=\"outdir\" value=\"[^\"]*\"|name=\"outdir\" value=\"$work/out\"|" \
        "$scripts/apply.mlx" > "$work/apply.mlx" || fail "cannot write $work/apply.mlx"
    grep -qF "$work/out" "$work/apply.mlx" || fail "could not set the paths in a copy of apply.mlx"
    (cd "$work" && under_xvfb timeout 200 "$server" -s "$work/apply.mlx" -o "$work/layer.ply") >"$work/log.txt" 2>&1
    rc=$?
    if [ "$case_name" = apply_bad_plan ]; then
      [ "$rc" = 255 ] || { cat "$work/log.txt" >&2; fail "expected exit 255, got $rc"; }
      grep -qF "TrueSeams: $plan" "$work/log.txt" || { cat "$work/log.txt" >&2; fail "our error message naming the plan is missing"; }
      [ -e "$work/out" ] && fail "an output folder was created for a failed run"
      # A plan whose garment mesh is missing: the message names the mesh file.
      sed -e 's|"two_panels.obj"|"no_such_garment.obj"|' "$work/fx/two_panels.json" > "$work/fx/no_garment.json"
      grep -qF no_such_garment.obj "$work/fx/no_garment.json" || fail "could not point the plan at a missing garment"
      (cd "$work" && timeout 200 bash "$scripts/run.sh" apply plan="$work/fx/no_garment.json" outdir="$work/out_ng") \
        >"$work/no_garment.txt" 2>&1
      rc=$?
      [ "$rc" = 255 ] || { cat "$work/no_garment.txt" >&2; fail "missing garment: expected exit 255, got $rc"; }
      grep -qE "TrueSeams: .*no_such_garment.obj" "$work/no_garment.txt" ||
        { cat "$work/no_garment.txt" >&2; fail "missing garment: no message naming the mesh file"; }
      [ -e "$work/out_ng" ] && fail "an output folder was created for a plan whose garment is missing"
      echo "  missing plan and missing garment: exit 255, our message naming the file, nothing written"
    else
      [ "$rc" = 0 ] || { cat "$work/log.txt" >&2; fail "meshlabserver exited with $rc"; }
      "$cli" apply "$work/fx/two_panels.json" -o "$work/cli" > "$work/cli.txt" || fail "trueseams apply failed"
      for f in fabric.ply fabric.obj; do
        cmp -s "$work/cli/$f" "$work/out/$f" || fail "$f differs from trueseams apply's"
      done
      [ -s "$work/out/report.json" ] || fail "no report.json"
      nodes=$(sed -nE 's/.* ([0-9]+) fabric nodes.*/\1/p' "$work/cli.txt")
      [ -n "$nodes" ] || fail "no node count in the CLI's summary"
      grep -qF "added layer 'two_panels fabric': $nodes vertices" "$work/log.txt" || { cat "$work/log.txt" >&2; fail "no fabric layer of $nodes vertices"; }
      grep -qE "saved as .*layer.ply \($nodes vn" "$work/log.txt" || fail "meshlabserver did not save the fabric layer"
      echo "  fabric: $nodes nodes, byte-identical to trueseams apply"
    fi
    ;;
  apply_overrides|apply_drape)
    cli=${5:?trueseams CLI}
    runsh="$scripts/run.sh"
    export TRUESEAMS_MESHLABSERVER=$server
    "$cli" fixture two_panels --shape cylinder -o "$work/fx" >/dev/null || fail "trueseams fixture failed"
    if [ "$case_name" = apply_overrides ]; then
      python3 - "$work/fx/two_panels.json" "$work/fx/edited.json" <<'PY' || fail "cannot edit the plan"
import json, sys
plan = json.load(open(sys.argv[1]))
plan["resolution"] = 2.0
for f in plan["fabrics"]:
    f["thickness"] = 0.8
json.dump(plan, open(sys.argv[2], "w"))
PY
      "$cli" apply "$work/fx/edited.json" -o "$work/cli" >/dev/null || fail "trueseams apply failed"
      (cd "$work" && timeout 200 bash "$runsh" apply plan="$work/fx/two_panels.json" outdir="$work/out" \
        resolution=2 thickness=0.8) >"$work/log.txt" 2>&1 || { cat "$work/log.txt" >&2; fail "run.sh apply failed"; }
      cmp -s "$work/cli/fabric.ply" "$work/out/fabric.ply" || fail "fabric.ply differs from trueseams apply's on the edited plan"
      grep -qF "resolution 2 mm (parameter" "$work/log.txt" || fail "no log line for the resolution override"
      (cd "$work" && timeout 200 bash "$runsh" apply plan="$work/fx/two_panels.json" outdir="$work/bad" \
        resolution=fine) >"$work/bad.txt" 2>&1
      rc=$?
      [ "$rc" = 255 ] || { cat "$work/bad.txt" >&2; fail "bad override: expected exit 255, got $rc"; }
      grep -qF "TrueSeams: parameter 'resolution': 'fine' is not a length" "$work/bad.txt" || fail "no message naming the bad override"
      echo "  overrides: byte-identical to the CLI on the edited plan; a bad one is refused"
    else
      # MeshLab 2020.09 cannot open OBJ: the plan's garment as a PLY, the same file as input.
      "$cli" fixture two_panels --shape cylinder -o "$work/fx" >/dev/null
      write_ply "$work/other.ply" 1 1
      helper_ply="$work/fx/two_panels.ply"
      python3 - "$work/fx/two_panels.obj" "$helper_ply" <<'PY' || fail "cannot write the PLY garment"
import sys
# OBJ (v, vt, f v/vt, g) -> PLY with the same vertices in the same order, per-wedge
# texcoords, and the groups as piece labels named in "comment trueseams piece" lines.
v, vt, faces, groups = [], [], [], []
for line in open(sys.argv[1]):
    t = line.split()
    if not t: continue
    if t[0] == "v": v.append(t[1:4])
    elif t[0] == "vt": vt.append(t[1:3])
    elif t[0] == "g": groups.append(t[1])
    elif t[0] == "f": faces.append(([c.split("/") for c in t[1:4]], len(groups) - 1))
with open(sys.argv[2], "w") as out:
    out.write("ply\nformat ascii 1.0\ncomment units mm\n")
    for k, g in enumerate(groups): out.write("comment trueseams piece %d %s\n" % (k, g))
    out.write("element vertex %d\nproperty double x\nproperty double y\nproperty double z\n" % len(v))
    out.write("element face %d\nproperty list uchar int vertex_indices\nproperty list uchar float texcoord\n" % len(faces))
    out.write("property int piece\nend_header\n")
    # MeshLab 2020.09 holds positions as float: write float-exact values, so that the
    # layer MeshLab hands back is the very garment the CLI reads.
    import struct
    f32 = lambda x: repr(struct.unpack("f", struct.pack("f", float(x)))[0])
    for p in v: out.write(" ".join(f32(x) for x in p) + "\n")
    for f, g in faces:
        out.write("3 " + " ".join(str(int(c[0]) - 1) for c in f) + " 6 " + " ".join(" ".join(vt[int(c[1]) - 1]) for c in f) + " %d\n" % g)
PY
      sed -e 's|"two_panels.obj"|"two_panels.ply"|' "$work/fx/two_panels.json" > "$work/fx/ply_plan.json"
      "$cli" apply "$work/fx/ply_plan.json" -o "$work/cli" >/dev/null || fail "trueseams apply on the PLY plan failed"
      (cd "$work" && timeout 200 bash "$runsh" apply "$helper_ply" plan="$work/fx/ply_plan.json" outdir="$work/out" \
        use_current_layer=true) >"$work/log.txt" 2>&1 || { cat "$work/log.txt" >&2; fail "run.sh apply with the drape failed"; }
      cmp -s "$work/cli/fabric.ply" "$work/out/fabric.ply" || fail "the plan's own mesh as the drape: fabric.ply differs"
      grep -qF "draped garment: layer 'two_panels.ply'" "$work/log.txt" || fail "no log line naming the drape layer"
      (cd "$work" && timeout 200 bash "$runsh" apply "$work/other.ply" plan="$work/fx/ply_plan.json" outdir="$work/bad" \
        use_current_layer=true) >"$work/bad.txt" 2>&1
      rc=$?
      [ "$rc" = 255 ] || { cat "$work/bad.txt" >&2; fail "other drape: expected exit 255, got $rc"; }
      n=$(sed -nE 's/^element vertex ([0-9]+)/\1/p' "$helper_ply")
      grep -qE "TrueSeams: .*two_panels.ply: the draped mesh has 6 vertices, this garment file has $n;.*\(current layer 'other.ply'\)" "$work/bad.txt" ||
        { cat "$work/bad.txt" >&2; fail "no message naming both vertex counts"; }
      [ -e "$work/bad" ] && fail "an output folder was created for a refused drape"
      # An animation frame: the garment moved by a rigid motion and bent a little (same
      # vertices, same order). Through the plugin with the plan's garment as the pattern
      # and the frame as the layer, the fabric must be the CLI's on a plan naming the frame.
      python3 - "$helper_ply" "$work/fx/frame.ply" <<'PY' || fail "cannot write the frame"
import math, struct, sys
lines = open(sys.argv[1]).read().split("\n")
n = next(int(l.split()[2]) for l in lines if l.startswith("element vertex"))
start = lines.index("end_header") + 1
f32 = lambda x: repr(struct.unpack("f", struct.pack("f", x))[0])
c, s = math.cos(0.4), math.sin(0.4)
for i in range(start, start + n):
    x, y, z = (float(t) for t in lines[i].split())
    z += 2e-4 * (x - 200.0) ** 2                       # a small bend
    x, y = c * x - s * y + 30.0, s * x + c * y - 12.0  # turned about z and moved
    lines[i] = " ".join(f32(t) for t in (x, y, z + 5.0))
open(sys.argv[2], "w").write("\n".join(lines))
PY
      sed -e 's|"two_panels.obj"|"frame.ply"|' "$work/fx/two_panels.json" > "$work/fx/frame_plan.json"
      "$cli" apply "$work/fx/frame_plan.json" -o "$work/cli_frame" >/dev/null || fail "trueseams apply on the frame failed"
      (cd "$work" && timeout 200 bash "$runsh" apply "$work/fx/frame.ply" plan="$work/fx/ply_plan.json" outdir="$work/out_frame" \
        use_current_layer=true) >"$work/frame_log.txt" 2>&1 || { cat "$work/frame_log.txt" >&2; fail "run.sh apply on the frame failed"; }
      cmp -s "$work/cli_frame/fabric.ply" "$work/out_frame/fabric.ply" || fail "the frame re-lifted through the plugin differs from trueseams apply on the frame"
      cmp -s "$work/cli/fabric.ply" "$work/out_frame/fabric.ply" && fail "the frame gave the unmoved garment's fabric"
      echo "  drape: the plan's PLY as the layer gives the CLI's fabric; 6 vs $n vertices refused; a moved and bent frame = the CLI on that frame"
      # Reusing the 2D work: the first run prepares and keeps it, the second reads it; both
      # lift the frame as `trueseams apply --frames` does, byte for byte.
      "$cli" apply "$work/fx/ply_plan.json" --frames "$work/fx/frame.ply" -o "$work/cli_frames" >/dev/null ||
        fail "trueseams apply --frames failed"
      for pass in 1 2; do
        (cd "$work" && timeout 200 bash "$runsh" apply "$work/fx/frame.ply" plan="$work/fx/ply_plan.json" outdir="$work/out_reuse" \
          use_current_layer=true reuse_2d=true) >"$work/reuse_$pass.txt" 2>&1 ||
          { cat "$work/reuse_$pass.txt" >&2; fail "run.sh apply with reuse_2d failed (pass $pass)"; }
        cmp -s "$work/cli_frames/frame/fabric.ply" "$work/out_reuse/fabric.ply" ||
          fail "reuse_2d, pass $pass: fabric.ply differs from trueseams apply --frames on the frame"
        cmp -s "$work/cli_frames/frame/threads.obj" "$work/out_reuse/threads.obj" ||
          fail "reuse_2d, pass $pass: threads.obj differs from trueseams apply --frames on the frame"
      done
      [ -f "$work/out_reuse/prepared.tscache" ] || fail "reuse_2d kept no prepared.tscache"
      # A frame into a folder of its own, sharing that cache.
      (cd "$work" && timeout 200 bash "$runsh" apply "$work/fx/frame.ply" plan="$work/fx/ply_plan.json" outdir="$work/out_frame2" \
        use_current_layer=true reuse_2d=true cache="$work/out_reuse/prepared.tscache") >"$work/reuse_shared.txt" 2>&1 ||
        { cat "$work/reuse_shared.txt" >&2; fail "run.sh apply with a shared cache failed"; }
      grep -qF "2D work reused from $work/out_reuse/prepared.tscache" "$work/reuse_shared.txt" ||
        { cat "$work/reuse_shared.txt" >&2; fail "a frame in its own folder did not reuse the named cache"; }
      cmp -s "$work/cli_frames/frame/fabric.ply" "$work/out_frame2/fabric.ply" || fail "shared cache: fabric.ply differs from apply --frames"
      [ -e "$work/out_frame2/prepared.tscache" ] && fail "shared cache: a second cache was written into the frame's folder"
      grep -qF "2D work prepared (cache missing" "$work/reuse_1.txt" || { cat "$work/reuse_1.txt" >&2; fail "first reuse_2d run: no line saying the 2D work was prepared"; }
      grep -qF "2D work reused from $work/out_reuse/prepared.tscache" "$work/reuse_2.txt" ||
        { cat "$work/reuse_2.txt" >&2; fail "second reuse_2d run did not reuse the cache"; }
      grep -qF '"frame"' "$work/out_reuse/report.json" || fail "reuse_2d: report.json names no frame"
      # An override changes the 2D work: the cache is not used, and the result is the CLI's
      # on the edited plan.
      (cd "$work" && timeout 200 bash "$runsh" apply "$work/fx/frame.ply" plan="$work/fx/ply_plan.json" outdir="$work/out_reuse" \
        use_current_layer=true reuse_2d=true thickness=0.8) >"$work/reuse_3.txt" 2>&1 ||
        { cat "$work/reuse_3.txt" >&2; fail "run.sh apply with reuse_2d and a thickness failed"; }
      grep -qF "2D work reused" "$work/reuse_3.txt" && fail "a thickness override reused the 2D work of another thickness"
      grep -qF "2D work prepared (cache stale" "$work/reuse_3.txt" || { cat "$work/reuse_3.txt" >&2; fail "no stale-cache line after the override"; }
      # A layer of other vertices is refused before any work, and nothing is written.
      (cd "$work" && timeout 200 bash "$runsh" apply "$work/other.ply" plan="$work/fx/ply_plan.json" outdir="$work/bad_reuse" \
        use_current_layer=true reuse_2d=true) >"$work/bad_reuse.txt" 2>&1
      rc=$?
      [ "$rc" = 255 ] || { cat "$work/bad_reuse.txt" >&2; fail "reuse_2d, other drape: expected exit 255, got $rc"; }
      grep -qE "TrueSeams: layer 'other.ply': the frame has 6 vertices, the garment .*two_panels.ply has $n" "$work/bad_reuse.txt" ||
        { cat "$work/bad_reuse.txt" >&2; fail "reuse_2d, other drape: no message naming the layer and both counts"; }
      grep -qF "fabric meshing" "$work/bad_reuse.txt" && fail "reuse_2d, other drape: the 2D work ran before the drape was checked"
      [ -e "$work/bad_reuse" ] && fail "reuse_2d: an output folder was created for a refused drape"
      echo "  reuse_2d: prepared then reused, both = trueseams apply --frames on the frame; a thickness override rebuilds it; another mesh refused first"
      # Stitches off: the CLI's --no-stitch, and no threads file.
      "$cli" apply "$work/fx/ply_plan.json" --no-stitch -o "$work/cli_nostitch" >/dev/null || fail "trueseams apply --no-stitch failed"
      (cd "$work" && timeout 200 bash "$runsh" apply "$helper_ply" plan="$work/fx/ply_plan.json" outdir="$work/out_nostitch" \
        stitches=false) >"$work/nostitch.txt" 2>&1 || { cat "$work/nostitch.txt" >&2; fail "run.sh apply stitches=false failed"; }
      cmp -s "$work/cli_nostitch/fabric.ply" "$work/out_nostitch/fabric.ply" || fail "stitches=false: fabric.ply differs from --no-stitch"
      [ -e "$work/out_nostitch/threads.obj" ] && fail "stitches=false wrote threads.obj"
      [ -e "$work/cli/threads.obj" ] || fail "the stitched run wrote no threads.obj (the comparison means nothing)"
      echo "  stitches=false: = trueseams apply --no-stitch, no threads"
      # Inspect with the plan: the plan's report (named pieces, operations) on the layer,
      # line for line what `trueseams inspect PLAN` prints; on the frame too (other lengths,
      # same pieces); a layer of other vertices is refused naming both counts.
      plan_report() { awk '/^[0-9]+ piece\(s\), / { on = 1 } on && !/^$/ && !/^draped garment: /' "$1"; }
      "$cli" inspect "$work/fx/ply_plan.json" > "$work/inspect_plan.cli.txt" || fail "trueseams inspect PLAN failed"
      (cd "$work" && timeout 100 bash "$scripts/run.sh" inspect "$helper_ply" plan="$work/fx/ply_plan.json") \
        >"$work/inspect_plan.ml.txt" 2>&1 || { cat "$work/inspect_plan.ml.txt" >&2; fail "run.sh inspect with a plan failed"; }
      plan_report "$work/inspect_plan.cli.txt" > "$work/inspect_plan.cli.norm"
      plan_report "$work/inspect_plan.ml.txt" > "$work/inspect_plan.ml.norm"
      [ -s "$work/inspect_plan.cli.norm" ] || fail "no CLI report for the plan"
      diff -u "$work/inspect_plan.cli.norm" "$work/inspect_plan.ml.norm" >&2 ||
        fail "Inspect with the plan differs from trueseams inspect PLAN"
      grep -q "piece_0" "$work/inspect_plan.ml.norm" && fail "Inspect with the plan still numbers the pieces"
      names=$(awk '/^pieces:/ {on = 1; next} on && !/^  / {on = 0} on && /^  [^ ]/ {n = $0; sub(/^  /, "", n); sub(/:.*/, "", n); printf "%s ", n}' "$work/inspect_plan.ml.norm")
      [ -n "$names" ] || fail "no piece names in the plugin's report"
      "$cli" inspect "$work/fx/frame_plan.json" > "$work/inspect_frame.cli.txt" || fail "trueseams inspect on the frame's plan failed"
      (cd "$work" && timeout 100 bash "$scripts/run.sh" inspect "$work/fx/frame.ply" plan="$work/fx/ply_plan.json") \
        >"$work/inspect_frame.ml.txt" 2>&1 || { cat "$work/inspect_frame.ml.txt" >&2; fail "run.sh inspect of the frame with a plan failed"; }
      plan_report "$work/inspect_frame.cli.txt" > "$work/inspect_frame.cli.norm"
      plan_report "$work/inspect_frame.ml.txt" > "$work/inspect_frame.ml.norm"
      diff -u "$work/inspect_frame.cli.norm" "$work/inspect_frame.ml.norm" >&2 ||
        fail "Inspect of the frame with the plan differs from trueseams inspect on the frame's plan"
      (cd "$work" && timeout 100 bash "$scripts/run.sh" inspect "$work/other.ply" plan="$work/fx/ply_plan.json") \
        >"$work/inspect_other.txt" 2>&1
      rc=$?
      [ "$rc" = 255 ] || { cat "$work/inspect_other.txt" >&2; fail "Inspect, plan and another mesh: expected exit 255, got $rc"; }
      grep -qE "TrueSeams: .*the draped mesh has 6 vertices, this garment file has $n;.*\(current layer 'other.ply'\)" "$work/inspect_other.txt" ||
        { cat "$work/inspect_other.txt" >&2; fail "Inspect with a plan: no message naming both vertex counts"; }
      echo "  inspect with the plan: = trueseams inspect PLAN (pieces ${names% }), on the frame too; another mesh refused"
    fi
    ;;
  skirt)
    # The real GarmentCode skirt through every script a user chains: apply.mlx (the fabric
    # saved by meshlabserver), select.mlx on that saved layer, section.mlx on it.
    cli=${5:?trueseams CLI}; source_dir=${6:?source dir}
    export TRUESEAMS_MESHLABSERVER=$server
    plan="$source_dir/tests/data/plans/garmentcode-skirt.json"
    grep -q '"mesh"' "$plan" || fail "no skirt plan at $plan"
    "$cli" apply "$plan" -o "$work/cli" >"$work/cli.txt" 2>&1 || { cat "$work/cli.txt" >&2; fail "trueseams apply on the skirt failed"; }
    (cd "$work" && timeout 280 bash "$scripts/run.sh" apply plan="$plan" outdir="$work/out" -- -o "$work/layer.ply" -m vq fq vc fc) \
      >"$work/apply.txt" 2>&1 || { cat "$work/apply.txt" >&2; fail "run.sh apply on the skirt failed"; }
    cmp -s "$work/cli/fabric.ply" "$work/out/fabric.ply" || fail "skirt: the plugin's fabric.ply differs from the CLI's"
    cli_n=$(sed -nE 's/^element vertex ([0-9]+)/\1/p' "$work/cli/fabric.ply" | head -n1)
    ml_n=$(sed -nE 's/^element vertex ([0-9]+)/\1/p' "$work/layer.ply" | head -n1)
    [ -n "$cli_n" ] && [ "$cli_n" = "$ml_n" ] || fail "skirt: the saved layer has '${ml_n:-no}' vertices, the CLI's fabric $cli_n"
    # Piece names: in every file the plugin writes, as the CLI's.
    names=$(grep -a '^comment trueseams piece ' "$work/out/fabric.ply" | awk '{print $5}' | tr '\n' ' ')
    [ "$names" = "$(grep -a '^comment trueseams piece ' "$work/cli/fabric.ply" | awk '{print $5}' | tr '\n' ' ')" ] && [ -n "$names" ] ||
      fail "skirt: piece names missing from the plugin's fabric.ply ('$names')"
    for n in $names; do grep -q "^g .*$n" "$work/out/fabric.obj" || fail "skirt: piece '$n' has no group in fabric.obj"; done
    (cd "$work" && timeout 200 bash "$scripts/run.sh" select "$work/layer.ply" clearance=0) >"$work/select.txt" 2>&1 ||
      { cat "$work/select.txt" >&2; fail "run.sh select on the saved skirt layer failed"; }
    grep -qE "selected 0 of [0-9]+ faces: 0 intersecting pairs" "$work/select.txt" ||
      { grep -E "selected" "$work/select.txt" >&2; fail "skirt: the saved layer is not intersection-free"; }
    (cd "$work" && timeout 200 bash "$scripts/run.sh" section "$work/layer.ply" at_worst_intersection=true outdir="$work/sections") \
      >"$work/section.txt" 2>&1 || { cat "$work/section.txt" >&2; fail "run.sh section on the saved skirt layer failed"; }
    [ -s "$work/sections/section_1.png" ] || fail "skirt: no section_1.png"
    echo "  skirt: $ml_n vertices saved = the CLI's, fabric.ply byte-identical, pieces ${names% }, $(grep -oE 'selected 0 of [0-9]+ faces' "$work/select.txt" | head -n1), section drawn"
    ;;
  select|section)
    export TRUESEAMS_MESHLABSERVER=$server
    # write_crossing <file> <x of the vertical square>: a unit square in z = 0 (faces 0, 1),
    # a vertical square through x (faces 2, 3), a far triangle (face 4).
    write_crossing() {
      { printf 'ply\nformat ascii 1.0\nelement vertex 11\nproperty float x\nproperty float y\nproperty float z\n'
        printf 'element face 5\nproperty list uchar int vertex_indices\nend_header\n'
        printf '0 0 0\n1 0 0\n1 1 0\n0 1 0\n%s -0.5 -1\n%s 1.5 -1\n%s 1.5 1\n%s -0.5 1\n10 0 0\n11 0 0\n10 1 0\n' "$2" "$2" "$2" "$2"
        printf '3 0 1 2\n3 0 2 3\n3 4 5 6\n3 4 6 7\n3 8 9 10\n'; } > "$1"
    }
    write_crossing "$work/crossing.ply" 0.5
    write_crossing "$work/clean.ply" 3.5
    if [ "$case_name" = select ]; then
      for m in crossing clean; do
        (cd "$work" && timeout 100 bash "$scripts/run.sh" select "$work/$m.ply" clearance=0 -- -o "$work/$m.sel.ply" -m ff) \
          >"$work/$m.txt" 2>&1 || { cat "$work/$m.txt" >&2; fail "run.sh select on $m failed"; }
      done
      grep -qF "selected 4 of 5 faces" "$work/crossing.txt" || { cat "$work/crossing.txt" >&2; fail "crossing: expected 4 of 5 faces selected"; }
      grep -qF "selected 0 of 5 faces" "$work/clean.txt" || fail "clean: expected 0 faces selected"
      sel=$(python3 - "$work/crossing.sel.ply" <<'PY'
import struct, sys
data = open(sys.argv[1], "rb").read()
head, body = data.split(b"end_header\n", 1)
assert b"property int flags" in head and b"binary_little_endian" in head
nv = int(head.split(b"element vertex ")[1].split()[0]); nf = int(head.split(b"element face ")[1].split()[0])
off, sel = nv * 12, []
for f in range(nf):
    n = body[off]; off += 1 + 4 * n
    flags, = struct.unpack_from("<i", body, off); off += 4
    if flags & 0x20: sel.append(f)   # vcg FaceBase::SELECTED
print(",".join(map(str, sel)))
PY
)
      [ "$sel" = "0,1,2,3" ] || fail "saved selection is '$sel', expected faces 0,1,2,3"
      echo "  crossing: faces $sel selected and saved; clean: none"
    else
      (cd "$work" && timeout 100 bash "$scripts/run.sh" section "$work/crossing.ply" outdir="$work/sec" radius=2 thickness=0.1 \
        at_worst_intersection=true) >"$work/log.txt" 2>&1 || { cat "$work/log.txt" >&2; fail "run.sh section failed"; }
      png="$work/sec/section_1.png"
      [ -f "$png" ] && [ "$(stat -c %s "$png")" -gt 5000 ] || fail "no drawn $png"
      [ "$(head -c 4 "$png" | tail -c 3)" = "PNG" ] || fail "$png is not a PNG"
      grep -qF "wrote $work/sec/section_1.png" "$work/log.txt" || fail "the picture's path is not logged"
      echo "  section: $png ($(stat -c %s "$png") bytes)"
    fi
    ;;
  *)
    fail "unknown case (inspect, units, no_texcoords, cli_parity, apply, apply_bad_plan, apply_overrides, apply_drape, skirt, select, section)"
    ;;
esac
echo "PASS [plugin] $case_name"
exit 0
