#pragma once
// Support of fabric nodes (§3.3 "Support"): a node is carried by a triangle of a pattern
// piece through barycentric coordinates in pattern space, so that when the piece is lifted
// to world space (§7) the node follows its triangle. Folding (§5.3) later moves nodes from
// one support to another; a NodeSupport is plain data so that it can.
#include <array>
#include <optional>
#include <vector>

#include "trueseams/garment/mesh.h"

namespace trueseams {

class Piece;

/// Where a fabric node sits on the pattern.
///
/// Nodes of the seam allowance lie outside every triangle of the piece: they are supported
/// by the boundary triangle whose boundary edge is nearest, and their barycentric
/// coordinates extrapolate (some are negative, they still sum to 1), which is the affine
/// continuation of that triangle. This keeps pattern position = Σ bary_i · pattern(v_i)
/// exact for every node, inside or out.
///
/// Cut-on-fold pieces: nodes on the mirrored half are supported by the triangle holding
/// their mirror image, with `mirrored` set; their pattern position is the reflection, across
/// the fold line, of the supporting point.
struct NodeSupport {
  int piece = -1;     ///< index into Garment::pieces
  int triangle = -1;  ///< face index of the piece's mesh
  std::array<double, 3> bary{0, 0, 0};  ///< w.r.t. the face's vertices in OpenMesh order
  bool outside = false;   ///< the node is outside the piece (allowance): bary extrapolate
  bool mirrored = false;  ///< the node lies on the mirrored half of a cut-on-fold piece
};

/// Point location over one piece's pattern (precompute once, query many times).
class SupportLocator {
 public:
  /// `fold`: the fold line of a cut-on-fold piece (see AllowanceOutline::foldLine), or none.
  /// Precondition: the piece has at least one face and its boundary loops are computed.
  SupportLocator(const Piece& piece, int pieceIndex,
                 std::optional<std::array<Vec2d, 2>> fold = std::nullopt);

  /// The support of a node at pattern point `p` (mm). Inside the piece: the containing
  /// triangle (ties broken by the first found), bary in [0, 1] up to rounding. Outside: the
  /// nearest boundary edge's triangle, bary extrapolated.
  NodeSupport locate(const Vec2d& p) const;

  /// Pattern-space position of a support (the inverse of locate).
  Vec2d position(const NodeSupport& s) const;

 private:
  const Piece* piece_;
  int pieceIndex_;
  std::optional<std::array<Vec2d, 2>> fold_;
  double foldSide_ = 1;  // sign of the piece side of the fold line
  Vec2d lo_, hi_;
  double cell_ = 1;
  int nx_ = 1, ny_ = 1;
  // Per cell, the faces overlapping it (ascending) and the boundary edges (indices into
  // bEdges_), in one array each: cell c's are [start[c], start[c + 1]).
  std::vector<int> faceStart_, faceCells_;
  std::vector<int> edgeStart_, edgeCells_;
  struct BoundaryEdge {
    int a, b, face;
  };
  std::vector<BoundaryEdge> bEdges_;
  std::vector<std::array<int, 3>> faces_;
  std::vector<Vec2d> pts_;

  NodeSupport locateOnPiece(const Vec2d& p) const;
  std::array<double, 3> barycentric(int face, const Vec2d& p) const;
};

}  // namespace trueseams
