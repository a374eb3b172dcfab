#include "trueseams/stitch/folded_stack.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace trueseams {
namespace stitch {

namespace {

double sigmaOnSideA(const fold::SewnOperation& op, int side, const seamline::SeamlineCoordinates& at) {
  if (side == 0) return op.seamline.sides[0].arcLength(at.segment, at.alpha);
  const auto p = op.seamline.partner(side, at);
  return op.seamline.sides[0].arcLength(p.segment, p.alpha);
}

}  // namespace

Vec3d foldedPoint(const fold::SewnOperation& op, const fold::CapturedNode& c) {
  return Vec3d(sigmaOnSideA(op, c.side, c.at), c.side == 0 ? c.folded[0] : -c.folded[0], c.folded[1]);
}

double FoldedStack::sigmaOf(int side, const seamline::SeamlineCoordinates& at) const { return sigmaOnSideA(op_, side, at); }

FoldedStack::FoldedStack(const fold::SewResult& sewing, const fold::SewnOperation& op,
                         const std::vector<FabricMesh>& fabric, const std::vector<double>& thickness, double bucket)
    : op_(op), thickness_(thickness), bucket_(bucket) {
  // Folded coordinates of every captured node, and which it is by mesh and node there; a
  // mesh the operation captured nothing of is not looked at (the sweatshirt's 23 stacks
  // each went over all 12 meshes' nodes and triangles).
  std::vector<std::vector<int>> capturedAt(fabric.size());
  nodes_.reserve(op.captured.size());
  for (size_t k = 0; k < op.captured.size(); ++k) {
    const auto& c = op.captured[k];
    const int m = sewing.nodeMesh[c.node];
    if (capturedAt[m].empty()) capturedAt[m].assign(fabric[m].positions.size(), -1);
    capturedAt[m][sewing.nodeLocal[c.node]] = static_cast<int>(k);
    nodes_.push_back(foldedPoint(op, c));
  }
  lo_ = std::numeric_limits<double>::infinity();
  hi_ = -lo_;
  for (const auto& p : nodes_) {
    lo_ = std::min(lo_, p[0]);
    hi_ = std::max(hi_, p[0]);
  }
  if (nodes_.empty()) lo_ = hi_ = 0;
  triIndex_.resize(fabric.size());
  for (size_t m = 0; m < fabric.size(); ++m) {
    if (capturedAt[m].empty()) continue;
    triIndex_[m].assign(fabric[m].triangles.size(), -1);
    for (size_t t = 0; t < fabric[m].triangles.size(); ++t) {
      Tri tri{static_cast<int>(m), static_cast<int>(t), {}, 0, 0, 0, 0};
      bool all = true;
      for (int k = 0; k < 3 && all; ++k) {
        const int i = capturedAt[m][fabric[m].triangles[t][k]];
        if (i < 0) all = false;
        else tri.p[k] = nodes_[i];
      }
      if (!all) continue;
      // A cyclic side's nodes near its closing point come at σ ≈ 0 and σ ≈ its length: a
      // triangle joining the two would span the whole seam. Such a triangle is not in the
      // stack (its layer is there in the triangles beside it, each on one side of the join).
      double a = tri.p[0][0], b = a;
      for (int k = 1; k < 3; ++k) {
        a = std::min(a, tri.p[k][0]);
        b = std::max(b, tri.p[k][0]);
      }
      if (spansJoin(a, b)) continue;
      for (int axis : {1, 2}) {
        double l = tri.p[0][axis], h = l;
        for (int k = 1; k < 3; ++k) {
          l = std::min(l, tri.p[k][axis]);
          h = std::max(h, tri.p[k][axis]);
        }
        const double pad = 1e-6 + 1e-6 * (h - l);
        (axis == 1 ? tri.muLo : tri.hLo) = l - pad;
        (axis == 1 ? tri.muHi : tri.hHi) = h + pad;
      }
      triIndex_[m][t] = static_cast<int>(tris_.size());
      tris_.push_back(tri);
    }
  }
  const int n = std::max(1, static_cast<int>(std::ceil((hi_ - lo_) / bucket_)) + 1);
  cells_.assign(n, {});
  nodeCells_.assign(n, {});
  for (size_t i = 0; i < tris_.size(); ++i) {
    double a = tris_[i].p[0][0], b = a;
    for (int k = 1; k < 3; ++k) {
      a = std::min(a, tris_[i].p[k][0]);
      b = std::max(b, tris_[i].p[k][0]);
    }
    for (int c = cell(a); c <= cell(b); ++c) cells_[c].push_back(static_cast<int>(i));
  }
  for (size_t i = 0; i < nodes_.size(); ++i) nodeCells_[cell(nodes_[i][0])].push_back(static_cast<int>(i));
}

int FoldedStack::cell(double sigma) const {
  const int n = static_cast<int>(cells_.size());
  return std::clamp(static_cast<int>(std::floor((sigma - lo_) / bucket_)), 0, n - 1);
}

bool FoldedStack::corners(int mesh, int triangle, Vec3d& a, Vec3d& b, Vec3d& c) const {
  if (triIndex_[mesh].empty()) return false;  // a mesh the operation captured nothing of
  const int i = triIndex_[mesh][triangle];
  if (i < 0) return false;
  a = tris_[i].p[0];
  b = tris_[i].p[1];
  c = tris_[i].p[2];
  return true;
}

bool FoldedStack::heightSpan(double sigma, double mu, double window, double band, int side, Vec2d& span) const {
  if (sigma < lo_ - window || sigma > hi_ + window) return false;
  auto onSide = [&](const Vec3d& p) { return side < 0 || (side == 0 ? p[1] < mu : p[1] > mu); };
  double best = std::numeric_limits<double>::infinity();
  std::vector<const Vec3d*> near;
  for (int c = cell(sigma - window); c <= cell(sigma + window); ++c)
    for (int i : nodeCells_[c]) {
      const Vec3d& p = nodes_[i];
      if (std::abs(p[0] - sigma) > window || !onSide(p)) continue;
      best = std::min(best, std::abs(p[1] - mu));
      near.push_back(&p);
    }
  if (!std::isfinite(best)) return false;
  span = Vec2d(std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity());
  for (const Vec3d* p : near)
    if (std::abs((*p)[1] - mu) <= best + band) {
      span[0] = std::min(span[0], (*p)[2]);
      span[1] = std::max(span[1], (*p)[2]);
    }
  return true;
}

bool FoldedStack::creaseHeight(double sigma, double mu, double window, double band, double& h) const {
  Vec2d span;
  if (!heightSpan(sigma, mu, window, band, -1, span)) return false;
  h = 0.5 * (span[0] + span[1]);
  return true;
}

bool FoldedStack::creaseSpans(double sigma, double mu, double window, double band, std::array<Vec2d, 2>& span) const {
  return heightSpan(sigma, mu, window, band, 0, span[0]) && heightSpan(sigma, mu, window, band, 1, span[1]);
}

namespace {

/// Möller–Trumbore: the line o + s·dir meets triangle (a, b, c) at s, barycentric (u, v) of
/// b and c, closed test. False when it misses or runs parallel.
bool lineTriangle(const Vec3d& o, const Vec3d& dir, const Vec3d& a, const Vec3d& b, const Vec3d& c, double& s,
                  double& u, double& v) {
  const Vec3d e1 = b - a, e2 = c - a;
  const Vec3d pv = dir % e2;
  const double det = e1 | pv;
  if (std::abs(det) < 1e-14) return false;
  const double inv = 1.0 / det;
  const Vec3d tv = o - a;
  u = (tv | pv) * inv;
  if (u < -1e-9 || u > 1 + 1e-9) return false;
  const Vec3d qv = tv % e1;
  v = (dir | qv) * inv;
  if (v < -1e-9 || u + v > 1 + 1e-9) return false;
  s = (e2 | qv) * inv;
  return true;
}

}  // namespace

std::vector<double> FoldedStack::segmentHits(const Vec3d& p, const Vec3d& q) const {
  std::vector<double> out;
  const double a = std::min(p[0], q[0]), b = std::max(p[0], q[0]);
  if (b < lo_ || a > hi_) return out;
  const double muA = std::min(p[1], q[1]), muB = std::max(p[1], q[1]);
  const double hA = std::min(p[2], q[2]), hB = std::max(p[2], q[2]);
  for (int c = cell(a); c <= cell(b); ++c)
    for (int i : cells_[c]) {
      const Tri& t = tris_[i];
      if (muB < t.muLo || muA > t.muHi || hB < t.hLo || hA > t.hHi) continue;  // boxes apart
      double s, u, v;
      if (!lineTriangle(p, q - p, t.p[0], t.p[1], t.p[2], s, u, v)) continue;
      if (s >= -1e-12 && s <= 1 + 1e-12) out.push_back(s);
    }
  return out;
}

std::vector<LayerCrossing> FoldedStack::cast(const Vec3d& base, const Vec3d& axis) const {
  std::vector<LayerCrossing> out;
  if (base[0] < lo_ || base[0] > hi_) return out;
  // A needle along ±h (most) meets only triangles over its μ, one along ±μ (a crease's)
  // only those beside its h.
  const bool alongH = axis[0] == 0 && axis[1] == 0, alongMu = axis[0] == 0 && axis[2] == 0;
  for (int i : cells_[cell(base[0])]) {
    const Tri& t = tris_[i];
    if (alongH && (base[1] < t.muLo || base[1] > t.muHi)) continue;
    if (alongMu && (base[2] < t.hLo || base[2] > t.hHi)) continue;
    // The full line; the barycentric test is closed (a layer met at a shared edge is found
    // by both triangles, and merged below).
    double sLine, u, v;
    if (!lineTriangle(base, axis, t.p[0], t.p[1], t.p[2], sLine, u, v)) continue;
    const Vec3d e1 = t.p[1] - t.p[0], e2 = t.p[2] - t.p[0];
    LayerCrossing c;
    c.s = sLine;
    c.mesh = t.mesh;
    c.triangle = t.triangle;
    c.bary = Vec3d(1 - u - v, u, v);
    // The seamline frame (σ, μ, h) is mirrored relative to the pattern's (x, y, z): the
    // seamline normal points to the right of σ (out of the piece, seamline/seamline.h), so
    // the right-side normal of a counter-clockwise triangle is −(e1 × e2) here.
    c.facing = ((e1 % e2) | axis) < 0 ? 1 : -1;
    c.thickness = thickness_[t.mesh];
    out.push_back(c);
  }
  std::sort(out.begin(), out.end(), [](const LayerCrossing& a, const LayerCrossing& b) { return a.s < b.s; });
  // One crossing per layer: hits of one mesh closer than a tenth of its thickness are one
  // place on one sheet (an edge or a vertex of two or more triangles).
  std::vector<LayerCrossing> merged;
  for (const auto& c : out) {
    bool dup = false;
    for (auto it = merged.rbegin(); it != merged.rend() && c.s - it->s < 0.1 * c.thickness; ++it)
      dup = dup || it->mesh == c.mesh;
    if (!dup) merged.push_back(c);
  }
  return merged;
}

}  // namespace stitch
}  // namespace trueseams
