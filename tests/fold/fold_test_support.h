#pragma once
// Shared by the folding tests: a fixture sewn by a chosen seam type, as a user's plan
// would sew it, and measurements on the folded, lifted output.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdlib>
#include <cmath>
#include <string>
#include <vector>

#include "apps/cli_runner.h"
#include "trueseams/fixtures/fixture_plan.h"
#include "trueseams/io/garment_writer.h"
#include "trueseams/pipeline/apply.h"
#include "trueseams/plan/plan_writer.h"
#include "trueseams/util/atomic_file.h"

namespace trueseams::test {

/// What to sew: a fixture, its seams' type, and extra one-sided operations.
struct FoldCase {
  std::string fixture = "two_panels";
  FixtureShape shape = FixtureShape::Flat;
  std::string seamType = "SSa 1.01";
  std::string variation = "open/inside";
  double thickness = 0.5;
  double allowance = 10.0;  ///< every seam's and hem's, both sides
  double resolution = 1.0;
  double scale = 1.0;
  double edgeLength = 10.0;
  /// Extra operations after the fixture's own: a hem or a fold (type and variation), on
  /// the two-panel fixture's panel A left edge (hem) or panel B's vertical mid line (fold).
  std::string hemType, hemVariation;
  std::string foldVariation;
  bool laterSeam = false;        ///< asymmetric_curved: the band sewn across the curved seam (§6.2)
  bool optimizePattern = true;   ///< ApplyOptions::optimizePattern
  /// ISO 4915 stitch type of each of the fixture's own operations, in plan order; empty:
  /// the fixture plan's (301).
  std::vector<int> stitchTypes;
};

/// The job of `c`, written to files and loaded as `trueseams apply` loads it.
inline Job foldCaseJob(const FoldCase& c) {
  FixtureOptions fo;
  fo.shape = c.shape;
  fo.scale = c.scale;
  fo.edgeLength = c.edgeLength;
  fo.laterSeam = c.laterSeam;
  auto fx = buildFixture(c.fixture, fo);
  REQUIRE(fx);
  const std::string dir = tempFolder("fold_case");
  const std::string mesh = dir + "/" + c.fixture + ".obj";
  REQUIRE(io::writeGarmentObj(fx->garment, mesh).ok());
  FixturePlanOptions po;
  po.seamType = c.seamType;
  po.variation = c.variation;
  po.thickness = c.thickness * c.scale;
  po.resolution = c.resolution * c.scale;
  po.allowance = c.allowance * c.scale;
  Plan plan = fixturePlan(*fx, mesh, po);
  // The same garment at another scale has its stitches (§8) at that scale too.
  for (auto& op : plan.operations) {
    op.stitchLength *= c.scale;
    op.threadThickness = 0.2 * c.scale;
  }
  REQUIRE(c.stitchTypes.size() <= plan.operations.size());
  for (size_t k = 0; k < c.stitchTypes.size(); ++k) plan.operations[k].stitchType = c.stitchTypes[k];
  if (!c.hemType.empty()) addTwoPanelHem(plan, c.hemType, c.hemVariation, c.allowance * c.scale, c.scale);
  if (!c.foldVariation.empty()) addTwoPanelFold(plan, c.foldVariation, c.scale);
  REQUIRE(writeFileAtomic(dir + "/" + c.fixture + ".json", planToJson(plan, dir)).ok());
  JobLoadResult jr = loadJob(dir + "/" + c.fixture + ".json");
  INFO(jr.status.message);
  REQUIRE(jr.status.ok());
  return jr.job;
}

struct FoldedCase {
  Job job;
  PreparedFabric prepared;
  LiftedFabric lifted;
};

inline FoldedCase sewCase(const FoldCase& c) {
  FoldedCase f{foldCaseJob(c), {}, {}};
  ApplyOptions o;
  o.keepCaptures = true;  // the tests read the folded nodes
  o.optimizePattern = c.optimizePattern;
  f.prepared = prepareFabric(f.job, o);
  INFO(f.prepared.status.message);
  REQUIRE(f.prepared.status.ok());
  f.lifted = liftFabric(f.prepared);
  INFO(f.lifted.status.message);
  REQUIRE(f.lifted.status.ok());
  return f;
}

/// Fabric nodes lost or duplicated by the sewing: mesh slots that no global node id, or
/// more than one, maps to, plus the difference between the meshes' node count and the
/// sewing's own (0 when each node is in the output exactly once).
inline long nodesLostOrDuplicated(const PreparedFabric& pf) {
  size_t nodes = 0;
  for (const auto& m : pf.fabric) nodes += m.positions.size();
  std::vector<int> seen(nodes, 0);
  long bad = std::labs(static_cast<long>(nodes) - pf.sewing.nodesAfter) + std::labs(static_cast<long>(pf.nodes.size()) - static_cast<long>(nodes));
  for (size_t g = 0; g < pf.sewing.nodeMesh.size(); ++g) {
    const size_t slot = static_cast<size_t>(pf.nodeOffset[pf.sewing.nodeMesh[g]] + pf.sewing.nodeLocal[g]);
    if (slot < nodes) ++seen[slot];
    else ++bad;
  }
  return bad + static_cast<long>(nodes) - std::count(seen.begin(), seen.end(), 1);
}

/// The output as one triangle list over lifted positions.
inline std::vector<std::array<int, 3>> outputTriangles(const PreparedFabric& pf) {
  std::vector<std::array<int, 3>> t;
  for (size_t pi = 0; pi < pf.fabric.size(); ++pi)
    for (const auto& tri : pf.fabric[pi].triangles)
      t.push_back({tri[0] + pf.nodeOffset[pi], tri[1] + pf.nodeOffset[pi], tri[2] + pf.nodeOffset[pi]});
  return t;
}

/// Counts the fabric layers a ray along z crosses at (x, y): triangles whose xy projection
/// holds the point strictly. Rays are cast at points off every vertex and edge of a
/// regular mesh; for the flat fixtures z is the surface normal.
class VerticalRays {
 public:
  VerticalRays(const std::vector<Vec3d>& p, const std::vector<std::array<int, 3>>& tris, double cell)
      : p_(p), tris_(tris), cell_(cell) {
    lo_ = Vec2d(1e300, 1e300);
    Vec2d hi(-1e300, -1e300);
    for (const auto& q : p) {
      lo_.minimize(Vec2d(q[0], q[1]));
      hi.maximize(Vec2d(q[0], q[1]));
    }
    nx_ = static_cast<int>((hi[0] - lo_[0]) / cell_) + 1;
    ny_ = static_cast<int>((hi[1] - lo_[1]) / cell_) + 1;
    cells_.assign(static_cast<size_t>(nx_) * ny_, {});
    for (size_t t = 0; t < tris.size(); ++t) {
      Vec2d a(1e300, 1e300), b(-1e300, -1e300);
      for (int k = 0; k < 3; ++k) {
        a.minimize(Vec2d(p[tris[t][k]][0], p[tris[t][k]][1]));
        b.maximize(Vec2d(p[tris[t][k]][0], p[tris[t][k]][1]));
      }
      for (int y = cy(a[1]); y <= cy(b[1]); ++y)
        for (int x = cx(a[0]); x <= cx(b[0]); ++x) cells_[static_cast<size_t>(y) * nx_ + x].push_back(static_cast<int>(t));
    }
  }
  int count(double x, double y) const {
    if (x < lo_[0] || y < lo_[1]) return 0;
    const int ix = cx(x), iy = cy(y);
    int n = 0;
    for (int t : cells_[static_cast<size_t>(iy) * nx_ + ix]) {
      const auto& a = p_[tris_[t][0]];
      const auto& b = p_[tris_[t][1]];
      const auto& c = p_[tris_[t][2]];
      const double d = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
      if (std::abs(d) < 1e-18) continue;
      const double l1 = ((b[0] - x) * (c[1] - y) - (b[1] - y) * (c[0] - x)) / d;
      const double l2 = ((c[0] - x) * (a[1] - y) - (c[1] - y) * (a[0] - x)) / d;
      const double l3 = 1 - l1 - l2;
      if (l1 > 0 && l2 > 0 && l3 > 0) ++n;
    }
    return n;
  }

 private:
  int cx(double x) const { return std::clamp(static_cast<int>((x - lo_[0]) / cell_), 0, nx_ - 1); }
  int cy(double y) const { return std::clamp(static_cast<int>((y - lo_[1]) / cell_), 0, ny_ - 1); }
  const std::vector<Vec3d>& p_;
  const std::vector<std::array<int, 3>>& tris_;
  double cell_;
  Vec2d lo_;
  int nx_ = 1, ny_ = 1;
  std::vector<std::vector<int>> cells_;
};

}  // namespace trueseams::test
