// Continuity across a chunk transition (§4.3 last paragraph, §6.1): the T shape's seam 2
// sews the bar (A, then B, two chunks joined by seam 1) to the stem C. Along it, the fold
// must not see where A ends and B begins: its seamline space runs on through seam 1, every
// node near seam 2 is captured whichever piece the first fold left it on, and nodes that
// are neighbours in that space before the fold get heights after it that differ no more
// than the profile and the heightmap's smoothness allow.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <vector>

#include "fold/fold_test_support.h"

using namespace trueseams;
using namespace trueseams::test;

namespace {

struct Continuity {
  int window = 0, uncaptured = 0;  ///< nodes that seam 2 must capture near seam 1, and those it did not
  int foldedBySeam1 = 0;           ///< of those, moved by seam 1's fold (some onto the other piece)
  double coordinateError = 0;      ///< largest |(σ, u) − where seam 1 left the node|, mm
  int crossPairs = 0;              ///< neighbour pairs either side of seam 1
  double worstExcess = -1e300;     ///< largest |Δh'| − (|Δh| + |Δu| + 2·smoothness·Δσ), mm
};

/// Seam 2's side on A and B: in the fixture's pattern, A is [0, 150]×[50, 150] and B
/// [200, 350]×[50, 150] (×scale); the side runs along y = 50 from x = 100 on A to
/// x = 250 on B, seam 1 at x = 150 on A and x = 200 on B, so σ = x − 100 on A and
/// x − 150 on B, and u = 50 − y (out of the pieces, into seam 2's allowance).
Continuity acrossSeam1(const PreparedFabric& pf, double scale, double thickness, double smoothness) {
  const auto& op = pf.sewing.operations.at(1);
  const auto& side = op.seamline.sides[0];
  REQUIRE(side.chunkStart.size() == 3);  // two chunks
  std::map<int, const fold::CapturedNode*> captured;  // flat node index -> its capture
  for (const auto& cn : op.captured)
    if (cn.side == 0) captured[pf.nodeOffset[pf.sewing.nodeMesh[cn.node]] + pf.sewing.nodeLocal[cn.node]] = &cn;
  // Where seam 1's fold left a node: its (u', h') in seam 1's frame, whose normals run
  // along ±x (A's side out of A, B's out of B), so σ = 50 + u' from A's side, 50 − u' from
  // B's, on whichever piece it now lies (§5.3).
  std::map<int, std::pair<double, bool>> afterSeam1;  // flat node index -> (its σ along seam 2 after seam 1, moved)
  for (const auto& cn : pf.sewing.operations.at(0).captured)
    afterSeam1[pf.nodeOffset[pf.sewing.nodeMesh[cn.node]] + pf.sewing.nodeLocal[cn.node]] =
        {50 * scale + (cn.side == 0 ? cn.folded[0] : -cn.folded[0]), cn.moved};
  auto sigma = [&](const fold::CapturedNode& c) { return side.arcLength(c.at.segment, c.at.alpha); };
  const double s = scale, ci = op.figures.captureInside[0], co = op.figures.captureOutside[0];
  const double margin = 0.5 * scale;  // half the resolution: a node right at the region's rim may fall either way
  Continuity out;
  for (int m = 0; m < 2; ++m)
    for (size_t n = 0; n < pf.fabric[m].positions.size(); ++n) {
      const int node = pf.nodeOffset[m] + static_cast<int>(n);
      const Vec2d q = pf.fabric[m].positions[n];
      const double cut = m == 0 ? q[0] - 100 * s : q[0] - 150 * s, u = 50 * s - q[1];
      const auto moved = afterSeam1.find(node);
      const double sg = moved == afterSeam1.end() ? cut : moved->second.first;
      if (std::abs(sg - 50 * s) > 15 * s || u < -ci + margin || u > co - margin) continue;
      ++out.window;
      const auto it = captured.find(node);
      if (it == captured.end()) {
        ++out.uncaptured;
        continue;
      }
      if (moved != afterSeam1.end() && moved->second.second) ++out.foldedBySeam1;
      out.coordinateError = std::max(out.coordinateError, std::hypot(sigma(*it->second) - sg, it->second->at.u - u));
    }
  // Neighbours in seam 2's space before its fold (close in σ and u, in the same layer),
  // one on each side of seam 1 (σ = 50). The profile is parametrised by arc length, so a
  // step in u moves a node by no more than itself; a step in σ changes the plate under it
  // by at most the smoothness above and below.
  std::vector<std::pair<double, const fold::CapturedNode*>> bySigma;
  for (const auto& [n, c] : captured) bySigma.push_back({sigma(*c), c});
  std::sort(bySigma.begin(), bySigma.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
  const double reach = 3 * s;
  for (size_t i = 0; i < bySigma.size(); ++i) {
    if (bySigma[i].first < 50 * s - reach) continue;
    if (bySigma[i].first > 50 * s) break;
    const fold::CapturedNode& a = *bySigma[i].second;
    for (size_t j = i + 1; j < bySigma.size() && bySigma[j].first - bySigma[i].first <= reach; ++j) {
      const fold::CapturedNode& b = *bySigma[j].second;
      // On seam 1's line both lie at σ = 50: there A's node and B's are the pair.
      const bool across = bySigma[j].first > 50 * s || pf.sewing.nodeMesh[a.node] != pf.sewing.nodeMesh[b.node];
      if (!across) continue;
      const double ds = bySigma[j].first - bySigma[i].first, du = std::abs(a.at.u - b.at.u), dh = std::abs(a.h - b.h);
      if (du > 1.5 * s || dh > 0.05 * thickness) continue;
      ++out.crossPairs;
      out.worstExcess =
          std::max(out.worstExcess, std::abs(a.folded[1] - b.folded[1]) - (dh + du + 2 * smoothness * ds));
    }
  }
  return out;
}

}  // namespace

TEST_CASE("along the T shape's seam 2 the fold runs on through seam 1: every node captured, coordinates and heights continuous",
          "[fold][multichunk]") {
  const std::vector<std::string> variations = {"open/inside",   "open/outside",   "side-a/inside",
                                               "side-a/outside", "side-b/inside", "side-b/outside"};
  struct Case {
    double thickness, allowance, scale;
  };
  // 2 mm needs a longer allowance than the fixture's 10 mm: pressed to one side the
  // seam-1 stack takes 10.14 mm of it (the plan is refused, saying so). The scale cases
  // are of a fabric a plan accepts at 1e3 times the size (40 mm). Flat only: the sewing
  // works in pattern space, and on the cylinder and the sphere cap every figure here was
  // the same to the last digit.
  const std::vector<Case> cases = {{0.3, 10, 1}, {1.0, 10, 1}, {2.0, 14, 1}, {0.04, 10, 1e-3}, {0.04, 10, 1}, {0.04, 10, 1e3}};
  for (const Case& k : cases)
    for (const std::string& variation : variations) {
      if (k.thickness == 0.04 && variation.find("inside") == std::string::npos) continue;
      FoldCase c;
      c.fixture = "t_shape";
      c.variation = variation;
      c.thickness = k.thickness;
      c.allowance = k.allowance;
      c.scale = k.scale;
      const FoldedCase f = sewCase(c);
      const fold::SewOptions defaults;
      const Continuity r = acrossSeam1(f.prepared, k.scale, k.thickness * k.scale, defaults.heightmap.smoothness);
      INFO(variation << " at " << k.thickness << " mm, ×" << k.scale << ": " << r.uncaptured << " of " << r.window
                     << " nodes near seam 2 uncaptured; (σ, u) off where seam 1 left them by " << r.coordinateError
                     << " mm (" << r.foldedBySeam1 << " of them folded by seam 1); " << r.crossPairs << " pairs across seam 1, worst height excess "
                     << r.worstExcess << " mm");
      CHECK(r.window > 1000);
      CHECK(r.uncaptured == 0);
      CHECK(r.foldedBySeam1 > 100);
      CHECK(r.coordinateError < 1e-6 * k.scale);
      CHECK(r.crossPairs > 100);
      CHECK(r.worstExcess <= 1e-9 * k.scale);
      // The heightmap of the side, across seam 1's stack, keeps to its smoothness.
      for (const auto& hm : f.prepared.sewing.operations.at(1).heightmaps)
        CHECK(hm.maxSlope() <= defaults.heightmap.smoothness * (1 + 1e-9));
    }
}
