#include "trueseams/fabric/support.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "trueseams/allowance/allowance.h"
#include "trueseams/garment/piece.h"
#include "trueseams/util/error.h"

namespace trueseams {

SupportLocator::SupportLocator(const Piece& piece, int pieceIndex,
                               std::optional<std::array<Vec2d, 2>> fold)
    : piece_(&piece), pieceIndex_(pieceIndex), fold_(fold) {
  TRUESEAMS_ASSERT(piece.mesh.n_faces() > 0, "support locator needs a piece with faces");
  pts_.resize(piece.mesh.n_vertices());
  lo_ = Vec2d(std::numeric_limits<double>::max());
  hi_ = Vec2d(-std::numeric_limits<double>::max());
  for (auto v : piece.mesh.vertices()) {
    pts_[v.idx()] = piece.pattern(v);
    lo_.minimize(pts_[v.idx()]);
    hi_.maximize(pts_[v.idx()]);
  }
  double meanEdge = 0;
  faces_.reserve(piece.mesh.n_faces());
  for (auto f : piece.mesh.faces()) {
    std::array<int, 3> t{};
    int k = 0;
    for (auto v : piece.mesh.fv_range(f)) t[k++] = v.idx();
    faces_.push_back(t);
    meanEdge += (pts_[t[0]] - pts_[t[1]]).norm();
  }
  meanEdge /= static_cast<double>(faces_.size());
  const Vec2d ext = hi_ - lo_;
  cell_ = std::max({meanEdge * 2, ext[0] / 512, ext[1] / 512, 1e-300});
  nx_ = std::max(1, static_cast<int>(std::ceil(ext[0] / cell_)) + 1);
  ny_ = std::max(1, static_cast<int>(std::ceil(ext[1] / cell_)) + 1);
  const size_t cells = static_cast<size_t>(nx_) * ny_;
  auto cellRange = [&](Vec2d a, Vec2d b, int& x0, int& x1, int& y0, int& y1) {
    x0 = std::clamp(static_cast<int>((a[0] - lo_[0]) / cell_), 0, nx_ - 1);
    x1 = std::clamp(static_cast<int>((b[0] - lo_[0]) / cell_), 0, nx_ - 1);
    y0 = std::clamp(static_cast<int>((a[1] - lo_[1]) / cell_), 0, ny_ - 1);
    y1 = std::clamp(static_cast<int>((b[1] - lo_[1]) / cell_), 0, ny_ - 1);
  };
  // Counted, then filled: one array per kind instead of a vector per cell (the locator is
  // built for every piece by several stages; a vector per cell was an allocation each).
  auto bucket = [&](size_t items, auto&& box, std::vector<int>& start, std::vector<int>& index) {
    auto forCells = [&](size_t i, auto&& visit) {
      Vec2d a, b;
      box(i, a, b);
      int x0, x1, y0, y1;
      cellRange(a, b, x0, x1, y0, y1);
      for (int y = y0; y <= y1; ++y)
        for (int x = x0; x <= x1; ++x) visit(static_cast<size_t>(y) * nx_ + x);
    };
    start.assign(cells + 1, 0);
    for (size_t i = 0; i < items; ++i) forCells(i, [&](size_t c) { ++start[c + 1]; });
    for (size_t c = 0; c < cells; ++c) start[c + 1] += start[c];
    index.resize(static_cast<size_t>(start[cells]));
    std::vector<int> fill(start.begin(), start.end() - 1);
    for (size_t i = 0; i < items; ++i) forCells(i, [&](size_t c) { index[static_cast<size_t>(fill[c]++)] = static_cast<int>(i); });
  };
  bucket(
      faces_.size(),
      [&](size_t f, Vec2d& a, Vec2d& b) {
        a = b = pts_[faces_[f][0]];
        for (int k = 1; k < 3; ++k) {
          a.minimize(pts_[faces_[f][k]]);
          b.maximize(pts_[faces_[f][k]]);
        }
      },
      faceStart_, faceCells_);
  for (auto h : piece.mesh.halfedges()) {
    if (!piece.mesh.is_boundary(h)) continue;
    const auto opp = piece.mesh.opposite_halfedge_handle(h);
    const auto f = piece.mesh.face_handle(opp);
    if (!f.is_valid()) continue;
    bEdges_.push_back({piece.mesh.from_vertex_handle(h).idx(), piece.mesh.to_vertex_handle(h).idx(), f.idx()});
  }
  bucket(
      bEdges_.size(),
      [&](size_t e, Vec2d& a, Vec2d& b) {
        a = b = pts_[bEdges_[e].a];
        a.minimize(pts_[bEdges_[e].b]);
        b.maximize(pts_[bEdges_[e].b]);
      },
      edgeStart_, edgeCells_);
  if (fold_) {
    // The piece lies on one side of its fold line: find which from its area centroid.
    const Vec2d a = (*fold_)[0], d = (*fold_)[1] - a;
    double s = 0;
    for (const auto& t : faces_) {
      const Vec2d c = (pts_[t[0]] + pts_[t[1]] + pts_[t[2]]) / 3.0;
      s += d[0] * (c[1] - a[1]) - d[1] * (c[0] - a[0]);
    }
    foldSide_ = s >= 0 ? 1.0 : -1.0;
  }
}

std::array<double, 3> SupportLocator::barycentric(int face, const Vec2d& p) const {
  const Vec2d& a = pts_[faces_[face][0]];
  const Vec2d& b = pts_[faces_[face][1]];
  const Vec2d& c = pts_[faces_[face][2]];
  const double det = orient2d(a, b, c);
  if (det == 0) return {1.0 / 3, 1.0 / 3, 1.0 / 3};
  const double l0 = orient2d(p, b, c) / det;
  const double l1 = orient2d(a, p, c) / det;
  return {l0, l1, 1.0 - l0 - l1};
}

NodeSupport SupportLocator::locateOnPiece(const Vec2d& p) const {
  NodeSupport s;
  s.piece = pieceIndex_;
  const int cx = static_cast<int>(std::floor((p[0] - lo_[0]) / cell_));
  const int cy = static_cast<int>(std::floor((p[1] - lo_[1]) / cell_));
  // Containing triangle, with a small tolerance so boundary points stay inside.
  if (cx >= 0 && cy >= 0 && cx < nx_ && cy < ny_) {
    int best = -1;
    double bestMin = -std::numeric_limits<double>::max();
    const size_t c = static_cast<size_t>(cy) * nx_ + cx;
    for (int k = faceStart_[c]; k < faceStart_[c + 1]; ++k) {
      const int f = faceCells_[static_cast<size_t>(k)];
      const auto b = barycentric(f, p);
      const double m = std::min({b[0], b[1], b[2]});
      if (m > bestMin) {
        bestMin = m;
        best = f;
      }
      if (m >= 0) break;
    }
    if (best >= 0 && bestMin >= -1e-9) {
      s.triangle = best;
      s.bary = barycentric(best, p);
      return s;
    }
  }
  // Outside: nearest boundary edge, searched in growing rings of cells.
  const int ccx = std::clamp(cx, 0, nx_ - 1), ccy = std::clamp(cy, 0, ny_ - 1);
  double bestD = std::numeric_limits<double>::max();
  int bestE = -1;
  const int maxRing = std::max(nx_, ny_);
  for (int ring = 0; ring <= maxRing; ++ring) {
    for (int y = ccy - ring; y <= ccy + ring; ++y)
      for (int x = ccx - ring; x <= ccx + ring; ++x) {
        if (std::max(std::abs(x - ccx), std::abs(y - ccy)) != ring) continue;
        if (x < 0 || y < 0 || x >= nx_ || y >= ny_) continue;
        const size_t c = static_cast<size_t>(y) * nx_ + x;
        for (int k = edgeStart_[c]; k < edgeStart_[c + 1]; ++k) {
          const int e = edgeCells_[static_cast<size_t>(k)];
          const Vec2d a = pts_[bEdges_[e].a], b = pts_[bEdges_[e].b];
          const Vec2d d = b - a;
          const double l2 = d.sqrnorm();
          const double t = l2 > 0 ? std::clamp(((p - a) | d) / l2, 0.0, 1.0) : 0.0;
          const double dist = (p - (a + d * t)).norm();
          if (dist < bestD) {
            bestD = dist;
            bestE = e;
          }
        }
      }
    // Cells beyond this ring are at least ring × cell away from p.
    if (bestE >= 0 && bestD <= ring * cell_) break;
  }
  TRUESEAMS_ASSERT(bestE >= 0, "piece has no boundary edge");
  s.triangle = bEdges_[bestE].face;
  s.bary = barycentric(s.triangle, p);
  s.outside = true;
  return s;
}

NodeSupport SupportLocator::locate(const Vec2d& p) const {
  if (fold_) {
    const Vec2d a = (*fold_)[0], d = (*fold_)[1] - a;
    const double side = d[0] * (p[1] - a[1]) - d[1] * (p[0] - a[0]);
    if (side * foldSide_ < 0) {
      NodeSupport s = locateOnPiece(reflectAcross(p, (*fold_)[0], (*fold_)[1]));
      s.mirrored = true;
      return s;
    }
  }
  return locateOnPiece(p);
}

Vec2d SupportLocator::position(const NodeSupport& s) const {
  TRUESEAMS_ASSERT(s.triangle >= 0 && s.triangle < static_cast<int>(faces_.size()), "support names no triangle");
  const auto& t = faces_[s.triangle];
  Vec2d p = pts_[t[0]] * s.bary[0] + pts_[t[1]] * s.bary[1] + pts_[t[2]] * s.bary[2];
  if (s.mirrored && fold_) p = reflectAcross(p, (*fold_)[0], (*fold_)[1]);
  return p;
}

}  // namespace trueseams
