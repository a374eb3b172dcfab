#pragma once
// Capture regions (§4.3): around every segment of a seamline side, the region swept by
// Eq. 2 for α over the segment (and its end extensions) and u in [−μ_int, μ_ext]. A point
// of a piece is captured by the side when it lies in the region of one of the side's
// segments on that piece; its coordinates come from Eq. 5 (§4.4). Precompute once per
// side, query per fabric node.
#include <optional>
#include <vector>

#include "trueseams/seamline/seamline.h"

namespace trueseams {
namespace seamline {

class SeamlineLocator {
 public:
  /// Indexes `side` (normals set, finalize() called) with capture widths `inside` (μ_int)
  /// and `outside` (μ_ext), mm, both finite and >= 0. Keeps its own copy of `side`.
  SeamlineLocator(const SeamlineSide& side, double inside, double outside);

  /// The coordinates of pattern point `p` of piece `piece` in the capture region, or none.
  /// Of several segments whose regions hold p, the one with the smallest |u|.
  std::optional<SeamlineCoordinates> locate(int piece, const Vec2d& p) const;

  double inside() const { return inside_; }
  double outside() const { return outside_; }

 private:
  struct PieceGrid {
    int piece = -1;
    Vec2d lo{0, 0};
    double cell = 1;
    int nx = 0, ny = 0;
    std::vector<std::vector<int>> cells;  // segment indices
  };
  struct Box {
    Vec2d lo, hi;
  };
  SeamlineSide side_;
  double inside_, outside_;
  std::vector<PieceGrid> grids_;
  /// Per segment, a box around its region: locate() solves Eq. 5 only for segments whose
  /// box holds the point (a cell holds many more, most of them far from it).
  std::vector<Box> boxes_;
};

}  // namespace seamline
}  // namespace trueseams
