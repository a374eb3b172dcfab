#pragma once
// The draped garment as one continuous surface (§7.1: "seamed 3D pieces are treated as a
// continuous surface, merging the corresponding boundary vertices and their normals").
// Piece vertices that share a world id become one surface vertex; each piece face becomes
// one surface triangle, with its pattern-space corners kept alongside so that lifting can
// go from a support (piece, face, barycentric coordinates) to the surface and back.
#include <array>
#include <vector>

#include "trueseams/garment/garment.h"

namespace trueseams {
namespace lift {

/// A seamed world surface. Plain data; indices are 0-based.
///
/// Corner order: surface triangle `t` of piece face `f` lists the face's vertices in
/// OpenMesh's face-vertex circulator order (`mesh.fv_range(f)`, starting at the vertex the
/// face's halfedge points to). Barycentric coordinates of fabric node supports
/// (lift/lift.h) refer to that order. Triangles keep the pieces' orientation, so a
/// consistently oriented pattern (counter-clockwise in pattern space, right side +z)
/// gives normals pointing to the garment's right side (outside).
struct SeamedSurface {
  /// World-space position of each surface vertex, mm. A merged vertex takes the mean of
  /// its piece vertices' positions (they coincide for welded inputs; CLO3D-style
  /// unwelded inputs may differ by a rounding error).
  std::vector<Vec3d> points;
  /// Surface vertex indices of each triangle, in the corner order described above.
  std::vector<std::array<int, 3>> triangles;
  /// Pattern-space (2D, mm) position of each triangle corner, same order as `triangles`.
  std::vector<std::array<Vec2d, 3>> patternCorners;
  /// Piece and face each triangle comes from.
  std::vector<int> trianglePiece;
  std::vector<int> triangleFace;
  /// `pieceVertex[p][v]`: surface vertex of vertex `v` of piece `p`.
  std::vector<std::vector<int>> pieceVertex;
  /// `pieceTriangle[p][f]`: surface triangle of face `f` of piece `p`.
  std::vector<std::vector<int>> pieceTriangle;
  /// How many piece vertices were merged into each surface vertex (1 = not on a seam).
  std::vector<int> multiplicity;

  int triangleOf(int piece, int face) const { return pieceTriangle[piece][face]; }
};

/// Builds the seamed surface of `garment`: vertices with the same world id (>= 0) are
/// merged across and within pieces; a vertex with world id -1 stays on its own.
/// Triangles come piece by piece, each piece's along a Morton curve of their pattern-space
/// centroids, and vertices in the order the triangles first use them (then any a face
/// does not use): the support refinement numbers faces and vertices in the order it split
/// them, scattered over the garment, and every pass over the surface read its points at
/// random (the skirt's reference normals: 0.05-0.08 s of a frame). The order depends on
/// the connectivity and the pattern only, so every drape of a garment gets the same.
/// Precondition: the pieces' meshes have no deleted elements (garbage collected).
SeamedSurface buildSeamedSurface(const Garment& garment);

/// Re-reads world positions from `garment` into `surface` (same topology, e.g. the next
/// animation frame). Precondition: `surface` was built from a garment with the same pieces,
/// vertices and faces.
void updateSurfacePositions(SeamedSurface& surface, const Garment& garment);

/// Reference vertex normals N̄ of §7.1: the normalised sum of the incident triangles' unit
/// normals weighted by their angles at the vertex, over the merged surface so that a seam
/// vertex gets one normal from both pieces. Angles, not areas: at a cone of the drape (a
/// flat-packed shirt's armpit, whose faces turn through more than a half sphere) the
/// area-weighted normal followed whichever incident face the support refinement split
/// least, 160° from another. A vertex with no non-degenerate incident triangle gets
/// (0, 0, 1).
std::vector<Vec3d> averagedVertexNormals(const SeamedSurface& surface);

/// Smallest distance from a vertex to the line through its opposite edge, i.e. the
/// triangle's smallest altitude, in world space (mm): the `d` of Appendix A.2.
double minimumAltitude(const Vec3d& a, const Vec3d& b, const Vec3d& c);

}  // namespace lift
}  // namespace trueseams
