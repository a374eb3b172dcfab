#include "trueseams/stitch/thread_lift.h"

#include <algorithm>
#include <memory>

#include "trueseams/fabric/support.h"
#include "trueseams/stitch/fabric_anchor.h"
#include "trueseams/stitch/thread_output.h"
#include "trueseams/util/error.h"

namespace trueseams {
namespace stitch {

std::vector<std::vector<lift::FabricNodeSupport>> threadNodeSupports(const StitchResult& result,
                                                                    const std::vector<FabricMesh>& fabric,
                                                                    const Garment& garment) {
  std::vector<std::unique_ptr<SupportLocator>> locators(garment.pieces.size());
  auto locator = [&](int piece) -> const SupportLocator& {
    auto& l = locators[piece];
    if (!l) l = std::make_unique<SupportLocator>(garment.pieces[piece], piece);
    return *l;
  };
  std::vector<std::vector<lift::FabricNodeSupport>> out(result.threads.size());
  for (size_t t = 0; t < result.threads.size(); ++t) {
    const auto& pts = result.threads[t].points;
    out[t].resize(pts.size());
    for (size_t i = 0; i < pts.size(); ++i) {
      const FabricAnchor& a = pts[i].anchor;
      lift::FabricNodeSupport& s = out[t][i];
      s.piece = -1;
      if (a.mesh < 0 || a.triangle < 0) continue;
      const FabricMesh& m = fabric[a.mesh];
      const auto& tri = m.triangles[a.triangle];
      const int piece = m.support[tri[0]].piece;
      bool same = piece >= 0;
      for (int k = 0; k < 3; ++k) {
        const NodeSupport& ns = m.support[tri[k]];
        same = same && ns.piece == piece && !ns.mirrored;
      }
      if (!same) continue;
      // The triangle where its nodes are supported: pattern position and height, the frame
      // Eq. 8 lifts (right-handed as the pattern with h up, as the world is with N out).
      const SupportLocator& loc = locator(piece);
      Vec3d c[3];
      double rest = 0, there = 0;
      for (int k = 0; k < 3; ++k) {
        const Vec2d q = loc.position(m.support[tri[k]]);
        c[k] = Vec3d(q[0], q[1], m.height[tri[k]]);
      }
      for (int k = 0; k < 3; ++k) {
        rest = std::max(rest, (m.positions[tri[k]] - m.positions[tri[(k + 1) % 3]]).norm());
        there = std::max(there, (c[k] - c[(k + 1) % 3]).norm());
      }
      // A triangle whose corners the sewing put far apart (across a seam, on a partner's
      // piece beside its own): its own lifted facet is the better guide.
      if (!(there <= 4 * rest + 1e-9)) continue;
      const Vec3d x = a.bary[0] * c[0] + a.bary[1] * c[1] + a.bary[2] * c[2] + a.offset * rightNormal(c[0], c[1], c[2]);
      const NodeSupport at = loc.locate(Vec2d(x[0], x[1]));
      // Off the piece between corners on it: the triangle spans a dart's or a slit's gap
      // (its corners sewn together across it), where the pattern holds no fabric to lift by.
      bool cornerOutside = false;
      for (int k = 0; k < 3; ++k) cornerOutside = cornerOutside || m.support[tri[k]].outside;
      if (at.outside && !cornerOutside) continue;
      s = lift::FabricNodeSupport{at.piece, at.triangle, at.bary, x[2]};
    }
  }
  return out;
}

std::vector<std::vector<Vec3d>> liftThreadPoints(const StitchResult& result,
                                                 const std::vector<std::vector<lift::FabricNodeSupport>>& supports,
                                                 const lift::SeamedSurface& surface, const std::vector<Vec3d>& normals,
                                                 const std::vector<FabricMesh>& fabric, const std::vector<int>& nodeOffset,
                                                 const std::vector<Vec3d>& positions) {
  if (supports.size() != result.threads.size()) return threadWorldPoints(result, fabric, nodeOffset, positions);
  std::vector<lift::FabricNodeSupport> flat;
  for (const auto& t : supports)
    for (const auto& s : t)
      if (s.piece >= 0) flat.push_back(s);
  const lift::LiftResult lr = lift::liftNodes(surface, normals, flat);
  if (!lr.status.ok()) return {};
  std::vector<std::vector<Vec3d>> world(result.threads.size());
  size_t k = 0;
  for (size_t t = 0; t < supports.size(); ++t) {
    const auto& pts = result.threads[t].points;
    TRUESEAMS_ASSERT(supports[t].size() == pts.size(), "one support per thread point expected");
    world[t].reserve(pts.size());
    for (size_t i = 0; i < pts.size(); ++i)
      world[t].push_back(supports[t][i].piece >= 0 ? lr.positions[k++]
                                                   : evaluateAnchor(pts[i].anchor, fabric, nodeOffset, positions));
  }
  return world;
}

void moveThreadsWithFabric(const StitchResult& result, const std::vector<std::vector<lift::FabricNodeSupport>>& supports,
                           const lift::SeamedSurface& surface, const std::vector<Vec3d>& normals,
                           const std::vector<FabricMesh>& fabric, const std::vector<int>& nodeOffset,
                           const std::vector<lift::LayerBlend>& blends, std::vector<std::vector<Vec3d>>& world) {
  if (blends.empty() || supports.size() != result.threads.size()) return;
  auto blendOf = [&](int node) -> const lift::LayerBlend* {
    const auto it = std::lower_bound(blends.begin(), blends.end(), node,
                                     [](const lift::LayerBlend& b, int n) { return b.node < n; });
    return it != blends.end() && it->node == node ? &*it : nullptr;
  };
  for (size_t t = 0; t < result.threads.size(); ++t) {
    const auto& pts = result.threads[t].points;
    TRUESEAMS_ASSERT(world[t].size() == pts.size() && supports[t].size() == pts.size(), "one point per support expected");
    for (size_t i = 0; i < pts.size(); ++i) {
      const lift::FabricNodeSupport& s = supports[t][i];
      if (s.piece < 0 || s.h == 0) continue;
      const FabricAnchor& a = pts[i].anchor;
      const auto& tri = fabric[a.mesh].triangles[a.triangle];
      double w = 0, squeeze = 0;
      Vec3d dir(0, 0, 0);
      for (int k = 0; k < 3; ++k)
        if (const lift::LayerBlend* b = blendOf(nodeOffset[a.mesh] + tri[k])) {
          w += a.bary[k] * b->weight;
          dir += a.bary[k] * b->weight * b->direction;
          squeeze += a.bary[k] * b->squeeze;
        } else {
          squeeze += a.bary[k];
        }
      if (!(w > 0) || !(dir.norm() > 1e-12)) continue;
      const Vec3d n = lift::fieldDirection(surface, normals, s);
      if (n.sqrnorm() == 0) continue;
      Vec3d d = (1 - std::min(w, 1.0)) * n + std::min(w, 1.0) * (dir / dir.norm());
      if (!(d.norm() > 1e-12)) continue;
      world[t][i] += s.h * (squeeze * d / d.norm() - n);  // Eq. 8 along d instead of the field
    }
  }
}

}  // namespace stitch
}  // namespace trueseams
