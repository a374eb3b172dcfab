"""[pymeshlab] The TrueSeams MeshLab 2025.07 plugin inside PyMeshLab 2025.7.post1, against
the CLI. Run by ctest through tests/python/run.sh with the project venv's Python:

    pymeshlab_test.py CASE --plugin SO --cli TRUESEAMS --source DIR --work DIR [--shared DIR]

Cases:
  apply_skirt    the GarmentCode skirt plan (tests/data/plans/garmentcode-skirt.json) through
                 ms.trueseams_apply_plan: the fabric layer has as many vertices as the fabric
                 `trueseams apply` writes, and fabric.ply is byte-identical to the CLI's.
  inspect        the skirt OBJ (welded, cm) and a CLI fixture written in the pieces layout:
                 the log's pieces and seams equal `trueseams inspect` line for line (piece
                 names aside where MeshLab drops the groups that carry them).
  select         a small crossing mesh: exactly its crossing faces are selected, a far face is
                 not; a clean mesh: none; a near-contact only with a clearance above its gap.
  bad_input      a drape without a layer, a bad plan, a missing plan, a bad override, a
                 drape with other vertices, a negative clearance, a layer without texture
                 coordinates, a cross-section without a display: each raises pymeshlab.PyMeshLabException carrying our one-line message, and
                 the interpreter goes on.
  drape          use_current_layer: the plan's own mesh as the layer gives the CLI's fabric
                 byte for byte; the layer moved by +10 mm in z moves the fabric by 10 mm.
  cross_section  Seam cross-section at the worst intersection writes a non-trivial PNG (needs
                 a display: ctest runs it under xvfb-run).
  readme         the README's "From Python (PyMeshLab)" script, as written, in a scratch folder.
Exit 0 pass, 1 fail.
"""
import argparse
import os
import re
import shutil
import subprocess
import sys

import numpy as np
import pymeshlab


def fail(msg):
    print("FAIL [pymeshlab] %s: %s" % (ARGS.case, msg), file=sys.stderr)
    sys.exit(1)


def check(cond, msg):
    if not cond:
        fail(msg)


def run_cli(*args, **kw):
    r = subprocess.run([ARGS.cli] + list(args), capture_output=True, text=True, **kw)
    if r.returncode != 0:
        fail("trueseams %s failed (%d): %s" % (" ".join(args), r.returncode, r.stderr.strip()))
    return r.stdout


def load_plugin():
    sys.path.insert(0, os.path.join(ARGS.source, "python"))
    import trueseams_meshlab

    check(os.path.isfile(ARGS.plugin), "no plugin at %s (build filter_trueseams_2025)" % ARGS.plugin)
    trueseams_meshlab.load(ARGS.plugin)
    return trueseams_meshlab


def ply_vertex_count(path):
    with open(path, "rb") as f:
        head = f.read(4096).decode("latin-1")
    m = re.search(r"element vertex (\d+)", head)
    check(m is not None, "no vertex count in %s" % path)
    return int(m.group(1))


def expect_error(fn, needle, what):
    try:
        fn()
    except pymeshlab.PyMeshLabException as e:
        text = str(e)
        check("TrueSeams: " in text and needle in text, "%s: the exception lacks %r: %s" % (what, needle, text))
        print("  %s -> %s" % (what, text.splitlines()[-1]))
        return text
    fail("%s: no exception" % what)


def case_apply_skirt():
    load_plugin()
    plan = os.path.join(ARGS.source, "tests", "data", "plans", "garmentcode-skirt.json")
    cli_out, py_out = os.path.join(ARGS.work, "cli"), os.path.join(ARGS.work, "py")
    run_cli("apply", plan, "-o", cli_out)
    nodes = ply_vertex_count(os.path.join(cli_out, "fabric.ply"))
    ms = pymeshlab.MeshSet()
    r = ms.trueseams_apply_plan(plan=plan, outdir=py_out)
    # The threads layer (edges), then the fabric layer, current.
    check(ms.mesh_number() == 2, "expected two new layers (threads, fabric), have %d" % ms.mesh_number())
    ms.set_current_mesh(0)
    check(ms.current_mesh().edge_number() > 0 and ms.current_mesh().face_number() == 0, "layer 0 should be the threads' edges")
    ms.set_current_mesh(1)
    m = ms.current_mesh()
    check(m.vertex_number() == nodes, "layer has %d vertices, trueseams apply wrote %d" % (m.vertex_number(), nodes))
    check(int(r["fabric_nodes"]) == nodes, "returned fabric_nodes %s != %d" % (r["fabric_nodes"], nodes))
    with open(os.path.join(cli_out, "fabric.ply"), "rb") as a, open(os.path.join(py_out, "fabric.ply"), "rb") as b:
        check(a.read() == b.read(), "fabric.ply differs from trueseams apply's")
    # Per-vertex quality is the piece, per-face quality the layer index (0 = on the garment).
    vq = m.vertex_scalar_array()
    check(set(np.unique(vq).tolist()) == {0.0, 1.0}, "vertex quality should be the piece (0, 1): %s" % np.unique(vq))
    fq = m.face_scalar_array()
    check(0.0 in fq and (fq != 0).any(), "face quality should hold layer indices, 0 and folded layers")
    print("  skirt: %d vertices, %d faces, same as trueseams apply" % (m.vertex_number(), m.face_number()))


def section(lines, start):
    """From the line '<n> piece(s), ...' to the end of the seams block (pieces and seams)."""
    out, on = [], False
    for line in lines:
        if re.match(r"\d+ piece\(s\)", line):
            on = True
        if on and re.match(r"\d+ warning\(s\)", line.strip()):
            break
        if on and line.strip():
            out.append(line.rstrip())
    return out


def plugin_log(mesh_path, **params):
    """Runs trueseams_inspect_garment in a child Python with verbosity on; the log lines."""
    code = (
        "import sys; sys.path.insert(0, %r)\n"
        "import pymeshlab, trueseams_meshlab\n"
        "trueseams_meshlab.load(%r)\n"
        "ms = pymeshlab.MeshSet(); ms.load_new_mesh(%r); ms.set_verbosity(True)\n"
        "ms.trueseams_inspect_garment(**%r)\n"
    ) % (os.path.join(ARGS.source, "python"), ARGS.plugin, mesh_path, params)
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    check(r.returncode == 0, "inspect in PyMeshLab failed: %s" % r.stderr.strip())
    lines = []
    for line in r.stderr.splitlines():  # PyMeshLab writes the log to stderr
        m = re.match(r"LOG: \d+ (.*)$", line)
        if m and not m.group(1).startswith("TrueSeams: "):  # progress lines
            lines.append(m.group(1))
    return lines


def renumber(lines):
    """Piece names -> piece_<k> in order of first appearance."""
    names = []
    for line in lines:
        m = re.match(r"  (\S+): \d+ vertices", line)
        if m:
            names.append(m.group(1))
    out = []
    for line in lines:
        for k, n in enumerate(names):
            # Where reports name pieces: "  NAME: ..." and "side A: NAME, ...".
            line = re.sub(r"^  %s:" % re.escape(n), "  piece_%d:" % k, line)
            line = re.sub(r"(side [AB]: )%s," % re.escape(n), r"\g<1>piece_%d," % k, line)
        out.append(line)
    return out


def case_inspect():
    load_plugin()
    skirt = os.path.join(ARGS.shared, "garmentcode-skirt", "skirt_maya_coords_sim.obj")
    check(os.path.isfile(skirt), "no real data at %s" % skirt)
    cli = section(run_cli("inspect", skirt, "--units", "cm", "--layout", "welded").splitlines(), 0)
    ml = section(plugin_log(skirt, units=1, layout=0), 0)
    check(len(cli) > 5, "no CLI report")
    check(ml == cli, "welded skirt: the plugin's report differs:\n%s\n--- vs CLI ---\n%s" % ("\n".join(ml), "\n".join(cli)))
    print("  skirt (welded): %s" % cli[0])
    # Pieces layout: a CLO3D-like export (unwelded pieces, one group each). MeshLab keeps no
    # groups, so the plugin finds the pieces as 3D components and numbers them.
    fx = os.path.join(ARGS.work, "fx")
    run_cli("fixture", "two_panels", "--shape", "cylinder", "--layout", "pieces", "-o", fx)
    mesh = os.path.join(fx, "two_panels.obj")
    cli = section(run_cli("inspect", mesh, "--units", "mm", "--layout", "pieces").splitlines(), 0)
    ml = section(plugin_log(mesh, units=0, layout=1), 0)
    strip = lambda ls: [l for l in renumber(ls) if not l.startswith("pieces found:")]
    check(len(cli) > 5, "no CLI report for %s" % mesh)
    check(strip(ml) == strip(cli), "pieces layout: the plugin's report differs:\n%s\n--- vs CLI ---\n%s"
          % ("\n".join(strip(ml)), "\n".join(strip(cli))))
    print("  two_panels (pieces): %s" % cli[0])


def crossing_mesh(offset):
    """A unit square in z = 0 (faces 0, 1), a vertical square through it at x = 0.5 + offset
    (faces 2, 3), and a far triangle (face 4)."""
    x = 0.5 + offset
    v = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0],
                  [x, -0.5, -1], [x, 1.5, -1], [x, 1.5, 1], [x, -0.5, 1],
                  [10, 0, 0], [11, 0, 0], [10, 1, 0]], dtype=np.float64)
    f = np.array([[0, 1, 2], [0, 2, 3], [4, 5, 6], [4, 6, 7], [8, 9, 10]], dtype=np.int32)
    return pymeshlab.Mesh(vertex_matrix=v, face_matrix=f)


def selected(m):
    return np.flatnonzero(m.face_selection_array()).tolist()


def case_select():
    load_plugin()
    ms = pymeshlab.MeshSet()
    ms.add_mesh(crossing_mesh(0.0), "crossing")
    r = ms.trueseams_select_self_intersections(clearance=0.0)
    check(selected(ms.current_mesh()) == [0, 1, 2, 3], "crossing mesh: selected %s, expected [0, 1, 2, 3]" % selected(ms.current_mesh()))
    check(int(r["selected_faces"]) == 4 and int(r["intersecting_pairs"]) >= 2, "crossing mesh: counts %s" % r)
    check(int(r["intersecting_pairs_between_components"]) == int(r["intersecting_pairs"]),
          "the two squares are separate components: %s" % r)
    ms.add_mesh(crossing_mesh(3.0), "clean")
    r = ms.trueseams_select_self_intersections(clearance=0.0)
    check(selected(ms.current_mesh()) == [] and int(r["selected_faces"]) == 0, "clean mesh: selected %s" % selected(ms.current_mesh()))
    # Two parallel triangles 0.1 apart: a near-contact below a clearance of 0.2, not of 0.05.
    v = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 0.1], [1, 0, 0.1], [0, 1, 0.1]], dtype=np.float64)
    f = np.array([[0, 1, 2], [3, 4, 5]], dtype=np.int32)
    ms.add_mesh(pymeshlab.Mesh(vertex_matrix=v, face_matrix=f), "near")
    r = ms.trueseams_select_self_intersections(clearance=0.05)
    check(selected(ms.current_mesh()) == [], "gap 0.1, clearance 0.05: selected %s" % selected(ms.current_mesh()))
    r = ms.trueseams_select_self_intersections(clearance=0.2)
    check(selected(ms.current_mesh()) == [0, 1] and int(r["near_contact_pairs"]) == 1,
          "gap 0.1, clearance 0.2: selected %s, %s" % (selected(ms.current_mesh()), r))
    print("  crossing: 4 of 5 faces; clean: 0; near-contact: only with clearance 0.2")


def case_bad_input():
    load_plugin()
    ms = pymeshlab.MeshSet()
    plan = os.path.join(ARGS.source, "tests", "data", "plans", "garmentcode-skirt.json")
    expect_error(lambda: ms.trueseams_apply_plan(plan=plan, outdir=os.path.join(ARGS.work, "out"), use_current_layer=True),
                 "no current mesh", "drape without a layer")
    bad = os.path.join(ARGS.work, "bad_plan.json")
    with open(bad, "w") as f:
        f.write('{"format": "trueseams/1", "garment": ')
    expect_error(lambda: ms.trueseams_apply_plan(plan=bad, outdir=os.path.join(ARGS.work, "out")), bad, "bad plan")
    missing = os.path.join(ARGS.work, "no_such_plan.json")
    expect_error(lambda: ms.trueseams_apply_plan(plan=missing, outdir=os.path.join(ARGS.work, "out")), missing, "missing plan")
    check(not os.path.exists(os.path.join(ARGS.work, "out")), "an output folder was made for failed runs")
    expect_error(lambda: ms.trueseams_apply_plan(plan=plan, outdir=os.path.join(ARGS.work, "out"), resolution="fine"),
                 "parameter 'resolution'", "bad resolution")
    # The skirt with its 80 unused vertices removed (a MeshLab cleaning filter) is no longer
    # the plan's vertex list: the drape is refused, naming both counts.
    skirt = os.path.join(ARGS.shared, "garmentcode-skirt", "skirt_maya_coords_sim.obj")
    ms.load_new_mesh(skirt)
    full = ms.current_mesh().vertex_number()
    ms.meshing_remove_unreferenced_vertices()
    n = ms.current_mesh().vertex_number()
    check(n < full, "expected unreferenced vertices in %s" % skirt)
    expect_error(lambda: ms.trueseams_apply_plan(plan=plan, outdir=os.path.join(ARGS.work, "out"), use_current_layer=True),
                 "the draped mesh has %d vertices, this garment file has %d" % (n, full), "drape with other vertices")
    expect_error(lambda: ms.trueseams_select_self_intersections(clearance=-1.0), "parameter 'clearance'", "negative clearance")
    check(ms.mesh_number() == 1, "a failed filter added a layer")
    tri = pymeshlab.Mesh(vertex_matrix=np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0]], dtype=np.float64),
                         face_matrix=np.array([[0, 1, 2]], dtype=np.int32))
    ms.add_mesh(tri, "tri")
    expect_error(lambda: ms.trueseams_inspect_garment(), "layer 'tri' has no texture coordinates", "no texcoords")
    os.environ.pop("DISPLAY", None)  # the renderer reads it when it draws
    expect_error(lambda: ms.trueseams_seam_cross_section(outdir=os.path.join(ARGS.work, "sec")), "no X display",
                 "cross-section without a display")
    print("  the interpreter went on after 8 errors")


def case_drape():
    load_plugin()
    fx = os.path.join(ARGS.work, "fx")
    run_cli("fixture", "two_panels", "--shape", "cylinder", "-o", fx)
    plan = os.path.join(fx, "two_panels.json")
    run_cli("apply", plan, "-o", os.path.join(ARGS.work, "cli"))
    ms = pymeshlab.MeshSet()
    ms.load_new_mesh(os.path.join(fx, "two_panels.obj"))
    ms.trueseams_apply_plan(plan=plan, outdir=os.path.join(ARGS.work, "same"), use_current_layer=True)
    with open(os.path.join(ARGS.work, "cli", "fabric.ply"), "rb") as a, open(os.path.join(ARGS.work, "same", "fabric.ply"), "rb") as b:
        check(a.read() == b.read(), "the plan's own mesh as the drape: fabric.ply differs from trueseams apply's")
    base = ms.current_mesh().bounding_box().min()
    ms.set_current_mesh(0)
    ms.compute_matrix_from_translation(axisz=10.0, freeze=True)
    ms.trueseams_apply_plan(plan=plan, outdir=os.path.join(ARGS.work, "moved"), use_current_layer=True)
    moved = ms.current_mesh().bounding_box().min()
    dz = moved[2] - base[2]
    check(abs(dz - 10.0) < 1e-3 and abs(moved[0] - base[0]) < 1e-3, "moved drape: fabric moved by %s, expected (0, 0, 10)" % (moved - base))
    print("  plan's mesh as drape: byte-identical; moved +10 mm: fabric moved %.6f mm" % dz)


def case_cross_section():
    load_plugin()
    ms = pymeshlab.MeshSet()
    ms.add_mesh(crossing_mesh(0.0), "crossing")
    out = os.path.join(ARGS.work, "section")
    ms.trueseams_seam_cross_section(at_worst_intersection=True, radius=2.0, thickness=0.1, outdir=out)
    png = os.path.join(out, "section_1.png")
    check(os.path.isfile(png), "no %s" % png)
    with open(png, "rb") as f:
        data = f.read()
    check(data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > 2000, "%s is not a drawn PNG (%d bytes)" % (png, len(data)))
    ms.trueseams_seam_cross_section(point=np.array([0.5, 0.5, 0.0]), radius=2.0, outdir=os.path.join(ARGS.work, "at_point"))
    check(os.path.isfile(os.path.join(ARGS.work, "at_point", "section_1.png")), "no section at a point")
    print("  %s: %d bytes" % (png, len(data)))


def case_readme():
    readme = os.path.join(ARGS.source, "README.md")
    text = open(readme).read()
    m = re.search(r"## From Python \(PyMeshLab\).*?```python\n(.*?)```", text, re.S)
    check(m is not None, "no python block under '## From Python (PyMeshLab)' in README.md")
    scratch = os.path.join(ARGS.work, "readme")
    os.makedirs(scratch, exist_ok=True)
    script = os.path.join(scratch, "example.py")
    with open(script, "w") as f:
        f.write(m.group(1))
    # As a user runs it: from the project root (the README's paths are relative to it), with
    # the plugin from the build tree via TRUESEAMS_MESHLAB_PLUGIN.
    env = dict(os.environ, TRUESEAMS_MESHLAB_PLUGIN=ARGS.plugin, PYTHONPATH=os.path.join(ARGS.source, "python"))
    out_dir = os.path.join(ARGS.source, "skirt-out")
    existed = os.path.exists(out_dir)
    r = subprocess.run([sys.executable, script], cwd=ARGS.source, env=env, capture_output=True, text=True)
    if not existed:
        shutil.rmtree(out_dir, ignore_errors=True)
    check(r.returncode == 0, "the README example failed (%d):\n%s\n%s" % (r.returncode, r.stdout, r.stderr))
    print("  " + "\n  ".join(r.stdout.strip().splitlines()[-3:]))


CASES = {n[5:]: f for n, f in globals().items() if n.startswith("case_")}

if __name__ == "__main__":
    p = argparse.ArgumentParser()
    p.add_argument("case", choices=sorted(CASES))
    p.add_argument("--plugin", required=True)
    p.add_argument("--cli", required=True)
    p.add_argument("--source", required=True)
    p.add_argument("--work", required=True)
    p.add_argument("--shared", default="")
    ARGS = p.parse_args()
    shutil.rmtree(ARGS.work, ignore_errors=True)
    os.makedirs(ARGS.work)
    CASES[ARGS.case]()
    print("PASS [pymeshlab] %s" % ARGS.case)
