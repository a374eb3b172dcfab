#include "trueseams/seamline/seamline_locator.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "trueseams/util/error.h"

namespace trueseams {
namespace seamline {

SeamlineLocator::SeamlineLocator(const SeamlineSide& side, double inside, double outside)
    : side_(side), inside_(inside), outside_(outside) {
  TRUESEAMS_ASSERT(std::isfinite(inside) && std::isfinite(outside) && inside >= 0 && outside >= 0,
                   "capture widths must be finite and >= 0");
  TRUESEAMS_ASSERT(side.normals.size() == side.points.size(), "seamline normals must be set before capture");
  // The region of a segment is the quadrilateral between its two capture lines (the lines
  // along the normals do not cross within the widths, §4.2); with extensions, its bounding
  // box covers the extended segment too.
  std::vector<Box> boxes(side.segments());
  for (int k = 0; k < side.segments(); ++k) {
    Box b{Vec2d(std::numeric_limits<double>::max()), Vec2d(-std::numeric_limits<double>::max())};
    for (double a : {side.alphaMin(k), side.alphaMax(k)})
      for (double u : {-inside, outside}) {
        const Vec2d p = side.position(k, a, u);
        b.lo.minimize(p);
        b.hi.maximize(p);
      }
    boxes[k] = b;
  }
  // Between the corners, the region's long sides are arcs: u·N(α) with N the normalised
  // blend of the end normals (at angle φ) bulges up to |u|(1 − cos(φ/2)) past the chord.
  boxes_ = boxes;
  for (int k = 0; k < side.segments(); ++k) {
    const Vec2d& n0 = side.normals[side.segmentStart[k]];
    const Vec2d& n1 = side.normals[side.segmentStart[k] + 1];
    const double phi = std::atan2(std::abs(n0[0] * n1[1] - n0[1] * n1[0]), n0 | n1);
    const Vec2d ext = boxes[k].hi - boxes[k].lo;
    const double margin = std::max(inside, outside) * (1 - std::cos(0.5 * phi)) + 1e-6 * (ext[0] + ext[1] + 1);
    boxes_[k].lo -= Vec2d(margin, margin);
    boxes_[k].hi += Vec2d(margin, margin);
  }
  std::vector<int> pieces(side.vertexPiece.begin(), side.vertexPiece.end());
  std::sort(pieces.begin(), pieces.end());
  pieces.erase(std::unique(pieces.begin(), pieces.end()), pieces.end());
  for (int piece : pieces) {
    PieceGrid g;
    g.piece = piece;
    Vec2d lo(std::numeric_limits<double>::max()), hi(-std::numeric_limits<double>::max());
    double meanLength = 0;
    int count = 0;
    for (int k = 0; k < side.segments(); ++k) {
      if (side.pieceOf(k) != piece) continue;
      lo.minimize(boxes[k].lo);
      hi.maximize(boxes[k].hi);
      meanLength += side.segmentLength(k);
      ++count;
    }
    if (count == 0) continue;
    meanLength /= count;
    const Vec2d ext = hi - lo;
    // Cells about a segment long (or a capture width, whichever is larger), at most 512
    // a side: a query meets a handful of segments.
    g.cell = std::max({meanLength, 0.5 * (inside + outside), ext[0] / 512, ext[1] / 512, 1e-9});
    g.lo = lo;
    g.nx = static_cast<int>(ext[0] / g.cell) + 1;
    g.ny = static_cast<int>(ext[1] / g.cell) + 1;
    g.cells.assign(static_cast<size_t>(g.nx) * g.ny, {});
    for (int k = 0; k < side.segments(); ++k) {
      if (side.pieceOf(k) != piece) continue;
      const int x0 = std::clamp(static_cast<int>((boxes[k].lo[0] - lo[0]) / g.cell), 0, g.nx - 1);
      const int x1 = std::clamp(static_cast<int>((boxes[k].hi[0] - lo[0]) / g.cell), 0, g.nx - 1);
      const int y0 = std::clamp(static_cast<int>((boxes[k].lo[1] - lo[1]) / g.cell), 0, g.ny - 1);
      const int y1 = std::clamp(static_cast<int>((boxes[k].hi[1] - lo[1]) / g.cell), 0, g.ny - 1);
      for (int y = y0; y <= y1; ++y)
        for (int x = x0; x <= x1; ++x) g.cells[static_cast<size_t>(y) * g.nx + x].push_back(k);
    }
    grids_.push_back(std::move(g));
  }
}

std::optional<SeamlineCoordinates> SeamlineLocator::locate(int piece, const Vec2d& p) const {
  const PieceGrid* g = nullptr;
  for (const auto& q : grids_)
    if (q.piece == piece) g = &q;
  if (!g) return std::nullopt;
  const int cx = static_cast<int>(std::floor((p[0] - g->lo[0]) / g->cell));
  const int cy = static_cast<int>(std::floor((p[1] - g->lo[1]) / g->cell));
  if (cx < 0 || cy < 0 || cx >= g->nx || cy >= g->ny) return std::nullopt;
  std::optional<SeamlineCoordinates> best;
  for (int k : g->cells[static_cast<size_t>(cy) * g->nx + cx]) {
    const Box& b = boxes_[k];
    if (p[0] < b.lo[0] || p[0] > b.hi[0] || p[1] < b.lo[1] || p[1] > b.hi[1]) continue;
    auto c = segmentCoordinates(side_, k, p);
    if (!c || c->u < -inside_ || c->u > outside_) continue;
    if (!best || std::abs(c->u) < std::abs(best->u)) best = c;
  }
  return best;
}

}  // namespace seamline
}  // namespace trueseams
