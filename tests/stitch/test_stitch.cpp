// Threads through the folded stack (§8), checked on the lifted output with independent
// geometry (stitch_test_support.h): each needle puncture crosses exactly the layers there,
// threads cross fabric nowhere else, and each stitch type has its look.
#include <catch2/catch.hpp>

#include <map>
#include <set>

#include "stitch/stitch_test_support.h"

using namespace trueseams;
using namespace trueseams::test;
using stitch::ThreadPointKind;

namespace {

struct Audit {
  int pierces = 0, wrongLayers = 0, strayCrossings = 0, spanOverflow = 0;
};

/// For every pierce: the layers the output has on the thread's segment from the point before
/// its stitch nodes to the point after are exactly its stitch nodes (count and place); for a
/// pierce from a face of a stack-through type, no layer lies beyond that face on the needle
/// line. For every thread segment: it meets fabric only at a stitch node of its thread.
/// `bent`: later operations folded the threads, so a strand's layers are counted along the
/// strand itself, and a layer may lie `place` mm from its stitch node. A crossing within
/// `reach` mm of a stitch node of its thread is that node's (trueseams-validate allows a
/// fabric thickness).
Audit audit(const StitchedCase& sc, bool wholeStack, bool bent = false, double place = 0.01, double reach = 0.01) {
  Audit a;
  const auto& st = sc.st();
  for (const auto& pc : st.pierces) {
    const auto& th = st.threads[pc.thread];
    const auto& w = sc.world()[pc.thread];
    if (pc.first < 0 || pc.first + pc.layers + 1 >= static_cast<int>(w.size())) continue;
    ++a.pierces;
    const Vec3d from = w[pc.first], to = w[pc.first + pc.layers + 1];
    // Sewn last, the needle line is straight; a later fold bends it, and the layers are then
    // those along the thread's own strand through its nodes.
    std::vector<Vec3d> hits;
    if (!bent) {
      hits = sc.tree->hits(from, to, 0.05);
    } else {
      for (int k = pc.first; k <= pc.first + pc.layers; ++k)
        for (const auto& x : sc.tree->hits(w[k], w[k + 1], 0.05))
          if (hits.empty() || (x - hits.back()).norm() > 0.05) hits.push_back(x);
    }
    bool ok = static_cast<int>(hits.size()) == pc.layers;
    for (size_t k = 0; ok && k < hits.size(); ++k) ok = (hits[k] - w[pc.first + 1 + k]).norm() < place;
    if (!ok) ++a.wrongLayers;
    // Beyond a face the needle line meets no more fabric (the needle went through the whole stack).
    const auto kindFrom = th.points[pc.first].kind;
    if (wholeStack && kindFrom == ThreadPointKind::Face && pc.layers > 0) {
      const Vec3d dir = (from - to).normalized();
      if (!sc.tree->hits(from, from + 20.0 * dir, 0.05).empty()) ++a.spanOverflow;
    }
  }
  for (size_t t = 0; t < st.threads.size(); ++t) {
    const auto& w = sc.world()[t];
    std::vector<Vec3d> nodes;
    for (size_t i = 0; i < w.size(); ++i)
      if (st.threads[t].points[i].kind == ThreadPointKind::Puncture) nodes.push_back(w[i]);
    for (size_t i = 0; i + 1 < w.size(); ++i)
      for (const auto& x : sc.tree->hits(w[i], w[i + 1])) {
        double best = 1e9;
        for (const auto& n : nodes) best = std::min(best, (n - x).norm());
        if (best > reach) ++a.strayCrossings;
      }
  }
  return a;
}

/// Thread indices of operation 0 named `name` (prefix).
std::vector<int> threadsNamed(const stitch::StitchResult& st, const std::string& name) {
  std::vector<int> out;
  for (size_t t = 0; t < st.threads.size(); ++t)
    if (st.threads[t].name.rfind(name, 0) == 0) out.push_back(static_cast<int>(t));
  return out;
}

/// The two panels sewn by a topstitched lapped seam (three flat layers under the row).
std::unique_ptr<StitchedCase> lappedSeam(int stitchType) {
  FoldCase c;
  c.seamType = "LSb 2.02.01";
  c.variation = "a-over-b";
  return stitchCase(c, stitchType);
}

}  // namespace

TEST_CASE("every stitch type on every seam type of the flat two panels: punctures cross exactly the layers there, "
          "threads cross fabric nowhere else",
          "[stitch][slow]") {
  const Catalog& cat = defaultCatalog();
  int combinations = 0, sewn = 0;
  std::map<int, int> sewnByStitch;
  for (const auto& type : cat.seamTypes) {
    if (type.sides != 2 || !type.profile) continue;
    for (const auto& variation : type.variations) {
      for (const auto& stt : cat.stitchTypes) {
        if (!stt.pattern) continue;
        INFO(type.names.front() << " " << variation << " stitch " << stt.code);
        FoldCase c;
        c.seamType = type.names.front();
        c.variation = variation;
        auto sc = stitchCase(c, stt.code);
        ++combinations;
        REQUIRE(sc->st().operations.size() == 1);
        const auto& fig = sc->st().operations[0];
        if (fig.repeats == 0) {
          // A stitch the seam type cannot take says so first, in one line, not only as gaps.
          REQUIRE(!fig.warnings.empty());
          CHECK(fig.warnings.front().find("sewn nowhere: all") != std::string::npos);
          continue;
        }
        const Audit a = audit(*sc, !stt.pattern->wrapsEdge);
        CHECK(a.pierces > 0);
        CHECK(a.wrongLayers == 0);
        CHECK(a.spanOverflow == 0);
        CHECK(a.strayCrossings == 0);
        // Both lockstitches and the chainstitches sew every repeat of every seam type.
        if (stt.code == 301 || stt.code == 401) CHECK(fig.skipped == 0);
        ++sewn;
        ++sewnByStitch[stt.code];
      }
    }
  }
  // Measured: 16 two-sided variations x 7 stitch types, 82 sewn (101: 14, 301: 16, 304: 8,
  // 401: 16, 406: 14, 504: 8, 605: 6). Not sewn: stitches wider than a pressed-open crease,
  // an overedge with no raw edge in reach (felled and bound seams enclose theirs), a
  // zig-zag over a fold's edge.
  CHECK(combinations == 112);
  CHECK(sewn >= 82);
  for (int code : {101, 301, 304, 401, 406, 504, 605}) CHECK(sewnByStitch[code] > 0);
}

TEST_CASE("301 looks the same on both sides: needle thread on top, bobbin underneath, interlocked mid-stack",
          "[stitch]") {
  FoldCase c;
  c.variation = "side-a/inside";  // three layers under the row
  auto sc = stitchCase(c, 301);
  const auto& st = sc->st();
  const auto needle = threadsNamed(st, "needle"), bobbin = threadsNamed(st, "bobbin");
  REQUIRE(needle.size() == 1);
  REQUIRE(bobbin.size() == 1);
  // Where each point lies in the stack under it: layers above and below (z is the outside).
  auto place = [&](const Vec3d& p) {
    const auto z = layersAt(*sc->tree, p[0], p[1]);
    int below = 0;
    for (double v : z) below += v < p[2];
    return std::make_pair(static_cast<int>(z.size()) - below, below);
  };
  std::array<std::vector<double>, 2> faceGap;  // distance off the outermost layer
  std::array<int, 2> interlocks{{0, 0}};
  for (int side = 0; side < 2; ++side) {
    const int t = side == 0 ? needle[0] : bobbin[0];
    const auto& pts = st.threads[t].points;
    const auto& w = sc->world()[t];
    for (size_t i = 0; i < pts.size(); ++i) {
      const auto [above, below] = place(w[i]);
      if (pts[i].kind == ThreadPointKind::Face) {
        // The needle's faces are on top of everything, the bobbin's under everything.
        CHECK((side == 0 ? above : below) == 0);
        CHECK((side == 0 ? below : above) >= 2);
        faceGap[side].push_back(sc->tree->distance(w[i]));
      } else if (pts[i].kind == ThreadPointKind::Interlock) {
        ++interlocks[side];
        CHECK(above >= 1);
        CHECK(below >= 1);
        CHECK(std::abs(above - below) <= 1);  // mid-stack
      }
    }
  }
  REQUIRE(faceGap[0].size() > 100);
  REQUIRE(faceGap[1].size() > 100);
  // The same look: both threads lie the same distance off their face (on the fabric, a
  // thread radius off its surface), with as many interlocks.
  const double t = 0.5, d = 0.2;
  for (int side = 0; side < 2; ++side)
    for (double g : faceGap[side]) CHECK(g == Approx(0.5 * t + 0.5 * d).margin(0.01));
  CHECK(interlocks[0] == interlocks[1]);
  CHECK(interlocks[0] == 2 * st.operations[0].repeats);
}

TEST_CASE("101 loops only on the underside", "[stitch]") {
  auto sc = lappedSeam(101);
  const auto& st = sc->st();
  REQUIRE(st.threads.size() == 1);
  const auto& pts = st.threads[0].points;
  const auto& w = sc->world()[0];
  int loops = 0, top = 0;
  for (size_t i = 0; i < pts.size(); ++i) {
    const auto z = layersAt(*sc->tree, w[i][0], w[i][1]);
    REQUIRE_FALSE(z.empty());
    if (w[i][2] > z.back() + 1e-3) {
      // Above the stack: only the straight run on the top face, nothing hangs up there.
      ++top;
      CHECK(pts[i].kind == ThreadPointKind::Face);
      CHECK(w[i][2] - z.back() == Approx(0.35).margin(0.01));
    }
    if (pts[i].kind == ThreadPointKind::Loop) {
      ++loops;
      CHECK(w[i][2] < z.front() - 0.25 - 0.1);  // below the bottom face
    }
  }
  CHECK(top > 100);
  CHECK(loops == 4 * st.operations[0].repeats);
}

TEST_CASE("504 wraps the raw edge of the allowance", "[stitch]") {
  FoldCase c;
  c.variation = "side-a/inside";  // both allowances pressed under panel A
  auto sc = stitchCase(c, 504);
  const auto& st = sc->st();
  REQUIRE(st.operations[0].repeats > 100);
  const auto lower = threadsNamed(st, "lower_looper"), upper = threadsNamed(st, "upper_looper");
  REQUIRE(lower.size() >= 1);
  REQUIRE(upper.size() >= 1);
  // Panel A's allowance ends at its raw edge, x = 200 - 10 mm (the seamline is x = 200):
  // every edge point lies beyond it (at fewer layers than the needle), the upper looper
  // over the block that ends there and the lower one under it.
  int over = 0, under = 0, edges = 0;
  for (const auto& group : {lower, upper})
    for (int t : group) {
      const auto& pts = st.threads[t].points;
      const auto& w = sc->world()[t];
      for (size_t i = 0; i < pts.size(); ++i) {
        if (pts[i].kind != ThreadPointKind::Edge) continue;
        ++edges;
        const auto here = layersAt(*sc->tree, w[i][0], w[i][1]);
        const auto inside = layersAt(*sc->tree, w[i][0] + 0.6, w[i][1]);  // towards the seam
        CHECK(here.size() < inside.size());
        CHECK(w[i][0] < 191.0);
        CHECK(w[i][0] > 189.0);
        // The block that ends: the layers inside that are not here.
        std::vector<double> block;
        for (double z : inside) {
          bool continues = false;
          for (double h : here) continues = continues || std::abs(h - z) < 0.2;
          if (!continues) block.push_back(z);
        }
        REQUIRE_FALSE(block.empty());
        if (w[i][2] > block.back()) ++over;
        if (w[i][2] < block.front()) ++under;
      }
    }
  CHECK(edges >= 8 * st.operations[0].repeats);
  CHECK(over >= 2 * st.operations[0].repeats);
  CHECK(under >= 2 * st.operations[0].repeats);
}

TEST_CASE("605 has three needle rows and a cover thread on top", "[stitch]") {
  auto sc = lappedSeam(605);
  const auto& st = sc->st();
  const auto needles = threadsNamed(st, "needle"), cover = threadsNamed(st, "cover");
  REQUIRE(needles.size() == 3);
  REQUIRE(cover.size() == 1);
  // Each needle's stitch nodes form one row across the seam (x), rows 2.8 mm apart.
  std::vector<double> rows;
  for (int t : needles) {
    double lo = 1e9, hi = -1e9;
    for (size_t i = 0; i < st.threads[t].points.size(); ++i)
      if (st.threads[t].points[i].kind == ThreadPointKind::Puncture) {
        lo = std::min(lo, sc->world()[t][i][0]);
        hi = std::max(hi, sc->world()[t][i][0]);
      }
    CHECK(hi - lo < 0.6);  // the two strands of a hole, 2 x 1.25 d apart
    rows.push_back(0.5 * (lo + hi));
  }
  std::sort(rows.begin(), rows.end());
  CHECK(rows[1] - rows[0] == Approx(2.8).margin(0.05));
  CHECK(rows[2] - rows[1] == Approx(2.8).margin(0.05));
  // The cover thread: never through the fabric, always on top, across all three rows.
  const auto& pts = st.threads[cover[0]].points;
  const auto& w = sc->world()[cover[0]];
  double lo = 1e9, hi = -1e9;
  for (size_t i = 0; i < pts.size(); ++i) {
    CHECK(pts[i].kind != ThreadPointKind::Puncture);
    const auto z = layersAt(*sc->tree, w[i][0], w[i][1]);
    REQUIRE_FALSE(z.empty());
    CHECK(w[i][2] > z.back());
    lo = std::min(lo, w[i][0]);
    hi = std::max(hi, w[i][0]);
  }
  CHECK(lo < rows[0] - 0.5);
  CHECK(hi > rows[2] + 0.5);
}

TEST_CASE("T shape: seam 1's threads in seam 2's capture are moved by seam 2 and stay on the fabric", "[stitch]") {
  FoldCase c;
  c.fixture = "t_shape";
  c.variation = "side-a/inside";
  auto sc = stitchCase(c, 301);
  const auto& pf = sc->f.prepared;
  REQUIRE(pf.sewing.operations.size() == 2);
  const auto& seam2 = pf.sewing.operations[1];
  // Nodes seam 2 moved.
  std::vector<char> moved(pf.sewing.nodeMesh.size(), 0);
  for (const auto& cn : seam2.captured) moved[cn.node] = cn.moved;
  std::vector<std::vector<int>> gid(pf.fabric.size());
  for (size_t m = 0; m < pf.fabric.size(); ++m) gid[m].assign(pf.fabric[m].positions.size(), -1);
  for (size_t g = 0; g < pf.sewing.nodeMesh.size(); ++g) gid[pf.sewing.nodeMesh[g]][pf.sewing.nodeLocal[g]] = static_cast<int>(g);
  const auto& st = sc->st();
  int carried = 0;
  double worst = 0;
  for (size_t t = 0; t < st.threads.size(); ++t) {
    if (st.threads[t].operation != 0) continue;
    for (size_t i = 0; i < st.threads[t].points.size(); ++i) {
      const auto& a = st.threads[t].points[i].anchor;
      const auto& tri = pf.fabric[a.mesh].triangles[a.triangle];
      bool all = true;
      for (int k = 0; k < 3; ++k) all = all && moved[gid[a.mesh][tri[k]]];
      if (!all) continue;
      ++carried;
      // Still on the fabric it was sewn to: within a thread thickness of the fabric's
      // surface (half a fabric thickness off its mid-surface).
      const double off = sc->tree->distance(sc->world()[t][i]) - 0.5 * 0.5;
      worst = std::max(worst, off);
    }
  }
  CHECK(carried > 50);
  CHECK(worst < 0.2);
  // And seam 2's fold did not make any of them cross fabric; each strand still takes its
  // layers, at its stitch nodes.
  const Audit a = audit(*sc, true, true, 0.05);
  CHECK(a.strayCrossings == 0);
  CHECK(a.wrongLayers == 0);
}

TEST_CASE("a 301 on a plain seam is sewn on thin fabric too, pressed open or to one side: the turns hold its loops",
          "[stitch]") {
  // SSa 1.01 open turns each allowance at radius downA + c = 0.6 t; at 0.3 and 0.4 mm that
  // is lower than a 301's loops reach either side of the needle (1.25 thread diameters),
  // and every repeat found no fabric under its outer anchors ("sewn nowhere"); pressed to
  // one side, a loop crossed A's turn. The table's turns are now at least 1.5 thread
  // diameters in radius (the profile variable `thread`).
  for (const std::string variation : {"open/inside", "side-a/inside"}) {
    for (const double t : {0.3, 0.4, 0.5}) {
      CAPTURE(variation, t);
      FoldCase c;
      c.variation = variation;
      c.thickness = t;
      auto sc = stitchCase(c, 301);
      REQUIRE(sc->st().operations.size() == 1);
      const auto& fig = sc->st().operations[0];
      CHECK(fig.repeats > 100);
      CHECK(fig.skipped == 0);
      CHECK(fig.acrossAxis == (variation == "open/inside" ? fig.repeats : 0));
      const Audit a = audit(*sc, true);
      CHECK(a.pierces > 0);
      CHECK(a.wrongLayers == 0);
      CHECK(a.strayCrossings == 0);
    }
  }
}

TEST_CASE("a seam pressed open sews across the turned allowances of one pressed open before it", "[stitch]") {
  // Where seam 2's crease holds seam 1's allowances, one side turns two layers (1.5 mm
  // high at 0.5 mm) and the other one: a needle line across at the middle of the nearest
  // fabric met one side only, or the lockstitch's bobbin lines a quarter millimetre either
  // side of it did, and the repeat was dropped. Measured before the needle went where both
  // turns are: the T shape's seam 2 dropped 9 of 75 repeats at 0.5 mm, 5 at 1 and 2 mm;
  // the collar 79 of 195 at 0.5 mm, 156 at 0.3 mm. Now 1, 2, 0 and 0, 1 (flat and on a
  // cylinder alike); at 0.3 mm the T shape's turns leave the lockstitch no room and 8 stay.
  struct Case {
    std::string fixture;
    double thickness;
    int skippedAtMost;
  };
  for (const Case& k : {Case{"t_shape", 0.5, 1}, Case{"t_shape", 1.0, 2}, Case{"t_shape", 2.0, 0}, Case{"collar", 0.3, 1},
                        Case{"collar", 0.5, 0}}) {
    for (const FixtureShape shape : {FixtureShape::Flat, FixtureShape::Cylinder}) {
      CAPTURE(k.fixture, k.thickness, static_cast<int>(shape));
      FoldCase c;
      c.fixture = k.fixture;
      c.shape = shape;
      c.thickness = k.thickness;
      auto sc = stitchCase(c, 301);
      const auto& ops = sc->st().operations;
      REQUIRE(!ops.empty());
      int skipped = 0, repeats = 0;
      for (const auto& fig : ops) skipped += fig.skipped, repeats += fig.repeats;
      CHECK(skipped <= k.skippedAtMost);
      CHECK(repeats > 80);
      // The threads sewn there cross fabric only at their stitch nodes, after the later
      // folds too, within trueseams-validate's tolerance of a fabric thickness (the turns
      // bend a strand through a crease: most such crossings lie 0.01-0.06 mm from the
      // node). A strand's layers are its stitch nodes but at a few pierces a later fold
      // bent (measured 0-3 on the T shape; on the collar 4-8 since the refined supports
      // follow the edge curves' normals, 0-3 before).
      const Audit a = audit(*sc, true, true, 0.05, k.thickness);
      CHECK(a.strayCrossings == 0);
      CHECK(a.wrongLayers <= (k.fixture == "collar" ? 8 : 3));
    }
  }
  // The same at a thousandth of the size (the plan refuses fabric a thousand times thicker).
  FoldCase c;
  c.fixture = "t_shape";
  c.scale = 1e-3;
  auto sc = stitchCase(c, 301);
  int skipped = 0;
  for (const auto& fig : sc->st().operations) skipped += fig.skipped;
  CHECK(skipped <= 1);
  CHECK(audit(*sc, true, true, 0.05e-3, 0.5e-3).strayCrossings == 0);
}
