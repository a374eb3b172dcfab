// Threads slid apart on the lifted garment (stitch/thread_output.h separateThreads): on
// hand-made fabric, where a lift at a tight turn leaves a thread's segment through a layer
// next to its stitch node (which trueseams-validate counts as that puncture's), and where a
// layer lies right beside a clean thread. Distances are measured here, independently.
#include <catch2/catch.hpp>

#include <algorithm>
#include <limits>

#include "stitch/stitch_test_support.h"
#include "trueseams/stitch/thread_output.h"

using namespace trueseams;
using namespace trueseams::test;
using stitch::ThreadPointKind;

namespace {

/// A thread of face points at `xs` along x, at (y, z), on mesh 0's first triangle (the
/// floor: its points slide in the horizontal plane).
stitch::Thread faceThread(const std::vector<double>& xs, double y, double z, double thickness,
                          std::vector<Vec3d>& world) {
  stitch::Thread t;
  t.thickness = thickness;
  world.clear();
  for (double x : xs) {
    stitch::ThreadPoint p;
    p.kind = ThreadPointKind::Face;
    p.anchor.mesh = 0;
    p.anchor.triangle = 0;
    t.points.push_back(p);
    world.push_back(Vec3d(x, y, z));
  }
  return t;
}

/// At scale k: a floor (mesh 0, z = 0), a wall (the quad `wall`, times k), and two threads
/// of points at x = -1, 0, 2, 3, z = 0.3, thickness 0.2, thread 0 at y = 0 and thread 1 at
/// y = 0.1 (half a thickness apart), the point at x = 0 a stitch node; everything times k.
struct TwoThreads {
  Sheets s;
  stitch::StitchResult r;
  std::vector<std::vector<Vec3d>> world{2};
  TwoThreads(double k, const std::array<Vec3d, 4>& wall) {
    s.quad(k * Vec3d(-5, -5, 0), k * Vec3d(5, -5, 0), k * Vec3d(5, 5, 0), k * Vec3d(-5, 5, 0));
    s.quad(k * wall[0], k * wall[1], k * wall[2], k * wall[3]);
    const std::vector<double> xs{-k, 0, 2 * k, 3 * k};
    r.threads.push_back(faceThread(xs, 0.0, 0.3 * k, 0.2 * k, world[0]));
    r.threads.push_back(faceThread(xs, 0.1 * k, 0.3 * k, 0.2 * k, world[1]));
    for (auto& t : r.threads) t.points[1].kind = ThreadPointKind::Puncture;
  }
  int separate() { return stitch::separateThreads(r, s.meshes, s.offset, s.positions, world); }
};

double segmentDistance(const Vec3d& a0, const Vec3d& a1, const Vec3d& b0, const Vec3d& b1) {
  // Dense sampling is plenty for these straight, parallel-ish segments.
  double best = std::numeric_limits<double>::infinity();
  for (int i = 0; i <= 200; ++i)
    for (int j = 0; j <= 200; ++j) {
      const Vec3d p = a0 + (i / 200.0) * (a1 - a0), q = b0 + (j / 200.0) * (b1 - b0);
      best = std::min(best, (p - q).norm());
    }
  return best;
}

double closestBetween(const std::vector<Vec3d>& a, const std::vector<Vec3d>& b) {
  double best = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i + 1 < a.size(); ++i)
    for (size_t j = 0; j + 1 < b.size(); ++j) best = std::min(best, segmentDistance(a[i], a[i + 1], b[j], b[j + 1]));
  return best;
}

}  // namespace

TEST_CASE("threads slide apart where their segments already pass a layer, and that layer is met no more often",
          "[stitch][separation]") {
  // Two threads 0.1 mm apart (half a thickness), both through a wall at x = 0.1, just past
  // their stitch nodes at x = 0: as a lifted interlock leg passes a layer beside its stitch
  // node. Sliding them apart keeps each through the wall once, as close to the node, so
  // they may slide.
  for (double k : {1e-3, 1.0, 1e3}) {
    CAPTURE(k);
    TwoThreads c(k, {{Vec3d(0.1, -2, -1), Vec3d(0.1, 2, -1), Vec3d(0.1, 2, 1), Vec3d(0.1, -2, 1)}});
    const auto& world = c.world;
    const FabricTree tree(c.s.positions, c.s.all);
    REQUIRE(tree.hits(world[0][1], world[0][2]).size() == 1);
    REQUIRE(closestBetween(world[0], world[1]) == Approx(0.1 * k).epsilon(1e-9));

    CHECK(c.separate() > 0);
    CHECK(closestBetween(world[0], world[1]) >= (0.2 - 1e-6) * k);
    for (const auto& w : world) {
      CHECK(tree.hits(w[0], w[1]).empty());
      CHECK(tree.hits(w[1], w[2]).size() == 1);
      CHECK(tree.hits(w[2], w[3]).empty());
      for (const auto& p : w) CHECK(p[2] == Approx(0.3 * k));  // slid along the floor only
    }
  }
}

TEST_CASE("a thread clear of the fabric is never slid through a layer beside it", "[stitch][separation]") {
  // A wall 0.03 mm beside thread 0, on the side away from thread 1: thread 0 would have to
  // pass it to take its half of the shortfall, so it stays and thread 1 takes all of it.
  for (double k : {1e-3, 1.0, 1e3}) {
    CAPTURE(k);
    TwoThreads c(k, {{Vec3d(-2, -0.03, -1), Vec3d(4, -0.03, -1), Vec3d(4, -0.03, 1), Vec3d(-2, -0.03, 1)}});
    const auto& world = c.world;
    const FabricTree tree(c.s.positions, c.s.all);
    c.separate();
    CHECK(closestBetween(world[0], world[1]) >= (0.2 - 1e-6) * k);
    for (const auto& w : world)
      for (size_t i = 0; i + 1 < w.size(); ++i) CHECK(tree.hits(w[i], w[i + 1]).empty());
    for (const auto& p : world[0]) CHECK(p[1] > -0.03 * k);
  }
}

TEST_CASE("a thread clear of a finely meshed layer is never slid through it", "[stitch][separation]") {
  // The floor and the wall in triangles far smaller than the separation's cells, so that
  // the wall is found among the fabric filed near the threads (runs of consecutive
  // triangles), not by a pass over every triangle.
  for (double k : {1e-3, 1.0, 1e3}) {
    CAPTURE(k);
    TwoThreads c(k, {{Vec3d(0, 0, 0), Vec3d(0, 0, 0), Vec3d(0, 0, 0), Vec3d(0, 0, 0)}});
    c.s = Sheets();
    c.s.grid(k * Vec3d(-5, -5, 0), k * Vec3d(10, 0, 0), k * Vec3d(0, 10, 0), 32);
    c.s.grid(k * Vec3d(-2, -0.03, -1), k * Vec3d(6, 0, 0), k * Vec3d(0, 0, 2), 32);
    const auto& world = c.world;
    const FabricTree tree(c.s.positions, c.s.all);
    REQUIRE(closestBetween(world[0], world[1]) == Approx(0.1 * k).epsilon(1e-9));
    CHECK(c.separate() > 0);
    CHECK(closestBetween(world[0], world[1]) >= (0.2 - 1e-6) * k);
    for (const auto& w : world)
      for (size_t i = 0; i + 1 < w.size(); ++i) CHECK(tree.hits(w[i], w[i + 1]).empty());
    for (const auto& p : world[0]) CHECK(p[1] > -0.03 * k);
  }
}
