#pragma once
// The folded fabric of one operation in its seamline space (§8): every fabric triangle the
// operation captured whole, at its folded coordinates (σ, μ, h') — σ arc length along side
// A's seamline (side B's points through the partner map of §4.1), μ the common-frame offset
// (< 0 side A's interior), h' the folded height (Eq. 6). A needle puncture at (σ, μ) is a
// line through the stack; `cast` returns every layer it crosses, with the fabric point there.
// This is the paper's ray casting "around the puncturing coordinates": the folded geometry
// of both sides is one continuum in seamline space, so no layer bookkeeping is needed.
#include <array>
#include <cmath>
#include <vector>

#include "trueseams/fabric/fabric_mesh.h"
#include "trueseams/fold/sew.h"
#include "trueseams/stitch/fabric_anchor.h"

namespace trueseams {
namespace stitch {

/// Where operation `op`'s fold put a node it captured, in its seamline space: (σ on side A,
/// common-frame μ, folded height h'), mm — the stack's coordinates of that node.
Vec3d foldedPoint(const fold::SewnOperation& op, const fold::CapturedNode& c);

/// One layer a needle line crosses.
struct LayerCrossing {
  double s = 0;      ///< position along the needle axis from the line's base point, mm
  int mesh = -1;     ///< fabric mesh (piece)
  int triangle = -1; ///< triangle of that mesh
  Vec3d bary{0, 0, 0};
  /// +1 when the layer's right side faces the axis' positive direction, −1 otherwise.
  int facing = 1;
  double thickness = 0;  ///< the layer's fabric thickness, mm
};

class FoldedStack {
 public:
  /// The stack of operation `op` of `sewing` over the final (refined) `fabric` meshes;
  /// `thickness[mesh]` is each mesh's fabric thickness (mm). `bucket` is the σ extent of the
  /// lookup cells, mm (> 0; the plan's resolution is a good value).
  FoldedStack(const fold::SewResult& sewing, const fold::SewnOperation& op, const std::vector<FabricMesh>& fabric,
              const std::vector<double>& thickness, double bucket);

  /// Layers crossed by the line base + s·axis, base = (σ, μ, h), axis a unit vector with no σ
  /// component, sorted by s ascending. A layer met at a shared edge or vertex counts once.
  std::vector<LayerCrossing> cast(const Vec3d& base, const Vec3d& axis) const;

  /// Where the segment p–q meets the stack's triangles: the segment parameters in [0, 1],
  /// unsorted (a point on a shared edge may come once per triangle).
  std::vector<double> segmentHits(const Vec3d& p, const Vec3d& q) const;

  /// The folded corners of a triangle the stack holds (σ, μ, h'), or false.
  bool corners(int mesh, int triangle, Vec3d& a, Vec3d& b, Vec3d& c) const;

  /// The height of the fabric beside the line μ = `mu` at σ: among the captured nodes within
  /// `window` mm of σ, those at most `band` mm further from the line than the nearest one;
  /// the middle of their heights (a crease's turn: its centre). False when there is none.
  bool creaseHeight(double sigma, double mu, double window, double band, double& h) const;

  /// The same per side of the line μ = `mu` (0: μ < mu, side A's; 1: μ > mu): the heights
  /// (lowest, highest) of the side's captured nodes within `window` of σ at most `band`
  /// further from the line than its nearest one: the span of that side's turn. False when a
  /// side has none.
  bool creaseSpans(double sigma, double mu, double window, double band, std::array<Vec2d, 2>& span) const;

  /// σ of side A at (segment, α) of side `side` (§4.1 partner map for side B).
  double sigmaOf(int side, const seamline::SeamlineCoordinates& at) const;

  int triangleCount() const { return static_cast<int>(tris_.size()); }
  double sigmaMin() const { return lo_; }
  double sigmaMax() const { return hi_; }

  /// σ from `a` to `b` crosses a cyclic side's closing point, where its fabric comes at
  /// σ ≈ 0 and σ ≈ its length: they are more than half the stack's σ range apart. Nothing
  /// of the stack (a triangle, a thread segment) runs straight between such points.
  bool spansJoin(double a, double b) const { return std::abs(b - a) > 0.5 * (hi_ - lo_); }

 private:
  struct Tri {
    int mesh, triangle;
    Vec3d p[3];
    /// Bounds of p in μ and h, padded far past the closed test's slack (1e-9 of an edge):
    /// a line or segment outside them cannot meet the triangle.
    double muLo, muHi, hLo, hHi;
  };
  const fold::SewnOperation& op_;
  std::vector<Tri> tris_;
  std::vector<Vec3d> nodes_;  // folded coordinates of the captured nodes
  std::vector<std::vector<int>> cells_, nodeCells_;
  std::vector<double> thickness_;
  std::vector<std::vector<int>> triIndex_;  // per mesh, per triangle: index into tris_ or -1 (empty: none)
  double bucket_ = 1, lo_ = 0, hi_ = 0;
  int cell(double sigma) const;
  /// Heights (lowest, highest) of the captured nodes within `window` of σ on `side` of the
  /// line μ = `mu` (−1: both, 0: μ < mu, 1: μ > mu) at most `band` further from it than the
  /// nearest of them; false when there is none.
  bool heightSpan(double sigma, double mu, double window, double band, int side, Vec2d& span) const;
};

}  // namespace stitch
}  // namespace trueseams
