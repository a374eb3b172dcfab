#pragma once
// A sewing pattern piece with its 1:1 draped counterpart (§3.1, §3.3): one connectivity,
// two geometries. The mesh's points are world space (3D); pattern space (2D) is a vertex
// property. Both in millimetres.
#include <string>
#include <vector>

#include "trueseams/garment/mesh.h"

namespace trueseams {

/// A closed chain of boundary vertices (vertex indices of the piece's mesh), ordered so
/// that the piece lies on the left in pattern space: the outer loop runs
/// counter-clockwise, holes clockwise. The edge i joins vertices[i] and vertices[i+1 mod n].
struct BoundaryLoop {
  std::vector<int> vertices;
  bool outer = true;  ///< true for the loop with the largest enclosed area
};

class Piece {
 public:
  Piece();
  Piece(const Piece&) = default;
  Piece& operator=(const Piece&) = default;

  std::string name;  ///< unique within the garment
  int fabric = 0;    ///< index into the plan's fabrics (0 when no plan is applied)
  /// True when pattern() is the mirror image of the pattern in the source file: the reader
  /// mirrored it so that it runs counter-clockwise and its right side faces outward in 3D
  /// (garment/orientation.h). Plans address the pattern as read, mirrored or not.
  bool patternMirrored = false;
  TriMesh mesh;      ///< connectivity; mesh.point(v) is the world-space position (mm)

  /// Computed by finalizePiece(); indices refer to mesh vertices.
  std::vector<BoundaryLoop> boundary;

  const Vec2d& pattern(VertexHandle v) const { return mesh.property(patternHandle_, v); }
  Vec2d& pattern(VertexHandle v) { return mesh.property(patternHandle_, v); }
  const Vec2d& pattern(int v) const { return pattern(VertexHandle(v)); }

  /// Garment-wide id of the 3D point this vertex sits at. Vertices (of any pieces) that
  /// share an id are sewn together in the input: this is how seams are detected.
  int worldId(VertexHandle v) const { return mesh.property(worldHandle_, v); }
  void setWorldId(VertexHandle v, int id) { mesh.property(worldHandle_, v) = id; }

  /// 1-based index of the vertex in the source file (for messages), or -1.
  int sourceIndex(VertexHandle v) const { return mesh.property(sourceHandle_, v); }
  void setSourceIndex(VertexHandle v, int i) { mesh.property(sourceHandle_, v) = i; }

  /// Adds a vertex with both positions; world id and source index default to -1.
  VertexHandle addVertex(const Vec3d& world, const Vec2d& pattern);

  double patternArea() const;  ///< sum of signed pattern-space triangle areas, mm²
  double worldArea() const;    ///< sum of world-space triangle areas, mm²

 private:
  OpenMesh::VPropHandleT<Vec2d> patternHandle_;
  OpenMesh::VPropHandleT<int> worldHandle_;
  OpenMesh::VPropHandleT<int> sourceHandle_;
};

/// Mean pattern-space edge length of the piece's mesh, mm (0 for a mesh without edges):
/// the input's own resolution.
double meanPatternEdgeLength(const Piece& piece);

/// Recomputes `piece.boundary` from the mesh: every boundary loop, ordered with the piece
/// on the left in pattern space. Precondition: the mesh is manifold along its boundary.
void computeBoundaryLoops(Piece& piece);

}  // namespace trueseams
