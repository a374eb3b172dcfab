// Repeats left out of the lifted garment where their threads still cross fabric away from
// their stitch nodes or touch another thread (stitch/thread_clearance.h). The fabric and
// the threads are made by hand here, and crossings are measured with the test's own AABB
// tree, not with the code under test.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "stitch/stitch_test_support.h"
#include "trueseams/stitch/thread_clearance.h"
#include "trueseams/stitch/thread_output.h"

using namespace trueseams;
using namespace trueseams::test;
using stitch::ThreadPointKind;

namespace {

/// At scale k: a floor (mesh 0, z = 0, 20 x 10) and a wall (mesh 1, the plane x = wallX,
/// |y| <= 2, |z| <= 1), and the threads each test lays on them.
struct Case {
  Sheets s;
  stitch::StitchResult result;
  std::vector<std::vector<Vec3d>> world;
  double k;

  struct Point {
    double x, y, z;
    bool node;
    int repeat;
  };
  /// A thread of `op` through `pts` (unscaled), `layer` its layerThickness.
  void custom(int op, const std::string& name, double layer, const std::vector<Point>& pts) {
    stitch::Thread t;
    t.operation = op;
    t.name = name;
    t.thickness = 0.2 * k;
    t.layerThickness = layer * k;
    std::vector<Vec3d> w;
    for (const Point& q : pts) {
      stitch::ThreadPoint p;
      p.kind = q.node ? ThreadPointKind::Puncture : ThreadPointKind::Face;
      p.repeat = q.repeat;
      p.seam = Vec3d(q.x * k, 0, 0);
      p.anchor.mesh = 0;
      p.anchor.triangle = 0;
      t.points.push_back(p);
      w.push_back(k * Vec3d(q.x, q.y, q.z));
    }
    result.threads.push_back(t);
    world.push_back(w);
    if (std::none_of(result.operations.begin(), result.operations.end(), [&](const auto& o) { return o.operation == op; })) {
      stitch::OperationStitching os;
      os.operation = op;
      os.stitchType = 301;
      result.operations.push_back(os);
    }
  }

  /// A thread of `op` along y with `repeats` repeats from x0: repeat r a stitch node at
  /// (x0 + r, y, 0) and a face point at (x0 + r + 0.5, y, 0.3).
  void thread(int op, double x0, double y, int repeats, double layer, const std::string& name = "needle") {
    std::vector<Point> pts;
    for (int r = 0; r < repeats; ++r) {
      pts.push_back({x0 + r, y, 0, true, r});
      pts.push_back({x0 + r + 0.5, y, 0.3, false, r});
    }
    custom(op, name, layer, pts);
  }

  Case(double scale, double wallX) : k(scale) {
    s.quad(k * Vec3d(-5, -5, 0), k * Vec3d(15, -5, 0), k * Vec3d(15, 5, 0), k * Vec3d(-5, 5, 0));
    s.quad(k * Vec3d(wallX, -2, -1), k * Vec3d(wallX, 2, -1), k * Vec3d(wallX, 2, 1), k * Vec3d(wallX, -2, 1));
  }

  stitch::ThreadClearance clear(int rounds = 8) const {
    stitch::ThreadClearanceOptions o;
    o.rounds = rounds;
    return stitch::clearThreads(result, world, s.meshes, s.offset, s.positions, {"first seam", "second seam"}, o);
  }
};

/// Wall crossings of the written polylines: the kept runs' segments through mesh 1.
int wallCrossings(const Case& c, const stitch::ThreadClearance& cl) {
  std::vector<std::array<int, 3>> wall(c.s.all.begin() + 2, c.s.all.end());
  const FabricTree tree(c.s.positions, wall);
  int n = 0;
  for (size_t t = 0; t < c.world.size(); ++t)
    for (const auto& [a, b] : stitch::keptRuns(cl.kept, t, c.world[t].size()))
      for (int i = a; i + 1 < b; ++i) n += static_cast<int>(tree.hits(c.world[t][i], c.world[t][i + 1]).size());
  return n;
}

}  // namespace

TEST_CASE("keptRuns gives the kept stretches of at least two points", "[stitch][clearance]") {
  CHECK(stitch::keptRuns({}, 0, 5) == std::vector<std::pair<int, int>>{{0, 5}});
  CHECK(stitch::keptRuns({}, 0, 1).empty());
  const std::vector<std::vector<char>> kept{{1, 1, 0, 1, 0, 1, 1, 1}};
  CHECK(stitch::keptRuns(kept, 0, 8) == std::vector<std::pair<int, int>>{{0, 2}, {5, 8}});
}

TEST_CASE("a repeat whose thread crosses a layer away from its stitch nodes is left out, and only it",
          "[stitch][clearance]") {
  for (double k : {1e-3, 1.0, 1e3}) {
    CAPTURE(k);
    // The wall at x = 4.25 stands across repeat 4's way up (4 -> 4.5), 0.29 mm from its
    // stitch node: farther than the 0.1 mm needle hole.
    Case c(k, 4.25);
    c.thread(0, 0, 0, 10, 0.1);
    const stitch::ThreadClearance none{};
    REQUIRE(wallCrossings(c, none) == 1);
    const stitch::ThreadClearance cl = c.clear();
    CHECK(cl.removedTotal == 1);
    CHECK(cl.removed == std::vector<int>{1});
    CHECK(cl.left == 0);
    CHECK(wallCrossings(c, cl) == 0);
    // Repeat 4 is points 8 and 9; the floor's stitch nodes of the others are all written.
    CHECK(stitch::keptRuns(cl.kept, 0, 20) == std::vector<std::pair<int, int>>{{0, 8}, {10, 20}});
    REQUIRE(cl.warnings.size() == 1);
    char at[64];
    std::snprintf(at, sizeof at, "first seam: stitch 301, row 0: a repeat at %.3g mm", 4 * k);
    CHECK(cl.warnings[0].find(at) == 0);
    CHECK(cl.warnings[0].find("would cross fabric") != std::string::npos);
  }
}

TEST_CASE("a thread crossing a layer within a needle hole of its stitch node is kept", "[stitch][clearance]") {
  for (double k : {1e-3, 1.0, 1e3}) {
    CAPTURE(k);
    // The wall 0.03 mm past repeat 4's stitch node: the thread leaves the floor through it,
    // as a lifted interlock passes a layer beside its node (the validator's puncture
    // tolerance, the layer's thickness, has it as that node's).
    Case c(k, 4.03);
    c.thread(0, 0, 0, 10, 0.1);
    const stitch::ThreadClearance cl = c.clear();
    CHECK(cl.removedTotal == 0);
    CHECK(cl.kept.empty());
    CHECK(wallCrossings(c, cl) == 1);
  }
}

TEST_CASE("of two threads that touch, the repeat sewn later is left out", "[stitch][clearance]") {
  for (double k : {1e-3, 1.0, 1e3}) {
    CAPTURE(k);
    Case c(k, 14.5);  // the wall out of the way
    c.thread(0, 0, 0, 10, 0.1);
    // Operation 1's row: one thread 0.05 mm beside operation 0's repeat 5, the other 1 mm
    // away from everything.
    c.thread(1, 5, 0.05, 1, 0.1, "bobbin");
    c.thread(1, 8.2, 1.0, 3, 0.1, "bobbin");
    const stitch::ThreadClearance cl = c.clear();
    CHECK(cl.left == 0);
    // Operation 0 keeps all of its thread; operation 1 loses its repeat 0, on every thread of
    // its row (a repeat is sewn by all of them at once).
    CHECK(stitch::keptRuns(cl.kept, 0, 20) == std::vector<std::pair<int, int>>{{0, 20}});
    CHECK(stitch::keptRuns(cl.kept, 1, 2).empty());
    CHECK(stitch::keptRuns(cl.kept, 2, 6) == std::vector<std::pair<int, int>>{{2, 6}});
    CHECK(cl.removedTotal == 1);
    CHECK(cl.removed == std::vector<int>{0, 1});
    REQUIRE(cl.warnings.size() == 1);
    CHECK(cl.warnings[0].find("second seam:") == 0);
    CHECK(cl.warnings[0].find("first seam's needle thread") != std::string::npos);
  }
}

TEST_CASE("a crossing left without its stitch node by a removal is found on the next pass", "[stitch][clearance]") {
  for (double k : {1e-3, 1.0, 1e3}) {
    CAPTURE(k);
    // Operation 1's thread: repeat 0 along the top, repeat 1 down to its stitch node N at
    // x = 2, repeat 2 up and along the top, through the wall at x = 2.4: 0.5 mm from N,
    // within its 0.6 mm needle hole. Operation 0's thread touches repeat 1's way down, so
    // repeat 1 goes, and N with it: then repeat 2's crossing is nobody's.
    Case c(k, 2.4);
    c.custom(1, "needle", 0.6,
             {{0, 0, 0.3, false, 0}, {1, 0, 0.3, false, 0}, {2, 0, 0, true, 1}, {2.3, 0, 0.3, false, 2}, {3, 0, 0.3, false, 2}});
    c.custom(0, "cover", 0.6, {{1.45, 0.05, 0.165, false, 0}, {1.55, 0.05, 0.135, false, 0}});
    REQUIRE(wallCrossings(c, {}) == 1);
    const stitch::ThreadClearance once = c.clear(1);
    CHECK(once.removedTotal == 1);
    CHECK(once.left == 1);
    const stitch::ThreadClearance cl = c.clear();
    CHECK(cl.left == 0);
    CHECK(cl.removedTotal == 2);
    CHECK(cl.warnings.size() == 2);
    stitch::ThreadClearanceOptions terse;
    terse.warningsInAll = 1;  // the second place only counted
    const stitch::ThreadClearance said = stitch::clearThreads(c.result, c.world, c.s.meshes, c.s.offset, c.s.positions,
                                                               {"first seam", "second seam"}, terse);
    REQUIRE(said.warnings.size() == 2);
    CHECK(said.warnings[0] == cl.warnings[0]);
    CHECK(said.warnings[1].find("and 1 more repeat left out") != std::string::npos);
    CHECK(said.removedTotal == 2);
    CHECK(stitch::keptRuns(cl.kept, 0, 5) == std::vector<std::pair<int, int>>{{0, 2}});
    CHECK(stitch::keptRuns(cl.kept, 1, 2) == std::vector<std::pair<int, int>>{{0, 2}});
    CHECK(wallCrossings(c, cl) == 0);
  }
}

TEST_CASE("a long chord a later fold pulled across the layers is checked like any segment", "[stitch][clearance]") {
  for (double k : {1e-3, 1.0, 1e3}) {
    CAPTURE(k);
    // A long thread of operation 0 (100 repeats along y = 0) and operation 1's one-segment
    // chord from (2, -8, -8) to (18, 8, 8): far longer than the grid's cells, it passes
    // through the floor at (10, 0, 0), operation 0's stitch node there, with no stitch node
    // of its own.
    Case c(k, 200);
    c.thread(0, 0, 0, 100, 0.1);
    c.custom(1, "bobbin", 0.1, {{2, -8, -8, false, 0}, {18, 8, 8, false, 0}});
    const stitch::ThreadClearance cl = c.clear();
    CHECK(cl.left == 0);
    CHECK(cl.removedTotal == 1);
    CHECK(cl.removed == std::vector<int>{0, 1});
    CHECK(stitch::keptRuns(cl.kept, 0, 200) == std::vector<std::pair<int, int>>{{0, 200}});
    CHECK(stitch::keptRuns(cl.kept, 1, 2).empty());
  }
}

TEST_CASE("two threads apart by less than threads.obj's rounding touch", "[stitch][clearance]") {
  // threads.obj keeps five decimals (mm). Operation 0's thread runs along x at (y, z) =
  // (-4.9e-6, -4.9e-6), written (0, 0); operation 1's at (0.1414249, 0.1414249), written
  // (0.14142, 0.14142). Apart by 0.2000126 mm here, 0.199995 as written: 0.2 mm threads that
  // trueseams-validate would see touch. Absolute mm, so at scale 1 only.
  auto lay = [](Case& c) {
    std::vector<Case::Point> a, b;
    for (int r = 0; r < 6; ++r) {
      a.push_back({1.0 + r, -4.9e-6, -4.9e-6, r % 2 == 0, r / 2});
      b.push_back({1.0 + r, 0.1414249, 0.1414249, r % 2 == 0, r / 2});
    }
    c.custom(0, "needle", 0.1, a);
    c.custom(1, "needle", 0.1, b);
  };
  // The least distance between the two threads' written points (the lines are parallel).
  auto writtenGap = [](const Case& c, const stitch::ThreadClearance& cl) {
    const std::string obj = stitch::threadsObj(c.result, c.world, {"first seam", "second seam"}, "t.mtl", cl.kept);
    std::vector<std::pair<double, double>> first, second;
    bool inSecond = false;
    size_t at = 0;
    while (at < obj.size()) {
      const size_t end = obj.find('\n', at);
      const std::string line = obj.substr(at, end - at);
      at = end == std::string::npos ? obj.size() : end + 1;
      if (line.rfind("g ", 0) == 0) inSecond = line.find("second_seam") != std::string::npos;  // spaces written as _
      double x, y, z;
      if (std::sscanf(line.c_str(), "v %lf %lf %lf", &x, &y, &z) == 3) (inSecond ? second : first).push_back({y, z});
    }
    double gap = 1e9;
    for (const auto& p : first)
      for (const auto& q : second) gap = std::min(gap, std::hypot(p.first - q.first, p.second - q.second));
    return gap;
  };
  Case c(1.0, 200);
  lay(c);
  stitch::ThreadClearanceOptions exact;
  exact.writtenSlack = 0;
  const stitch::ThreadClearance kept =
      stitch::clearThreads(c.result, c.world, c.s.meshes, c.s.offset, c.s.positions, {"first seam", "second seam"}, exact);
  CHECK(kept.removedTotal == 0);
  CHECK(writtenGap(c, kept) < 0.2);  // what the slack is for
  const stitch::ThreadClearance cl = c.clear();
  CHECK(cl.left == 0);
  CHECK(cl.removedTotal == 3);  // operation 1's every repeat: each lies beside operation 0's
  CHECK(cl.removed == std::vector<int>{0, 3});
  CHECK(stitch::keptRuns(cl.kept, 0, 6) == std::vector<std::pair<int, int>>{{0, 6}});
  CHECK(writtenGap(c, cl) == 1e9);  // nothing of operation 1 is written
}
