#pragma once
// Fabric meshing (§3.3 "Fabric nodes", §9.3): the triangle mesh of a cut piece (pattern +
// seam allowance) whose nodes the seams fold. Fine (edges <= resolution, default 1 mm)
// within each operation's capture distance of its seam line (§4.3: μ_int inside the piece,
// μ_ext in the allowance) and graded smoothly to the input's own resolution elsewhere.
//
// How: the seam bands are seeded as strips aligned with their seam line — rows at
// constant μ (offset distance from the seam line, row spacing r·√3/2, both inside the piece
// and in the allowance) and columns at constant α (spacing <= r, odd rows staggered by half
// a column), which Delaunay connects into near-equilateral triangles of edge ~r whose
// row edges run parallel to the seam and fold lines. Beyond the band the rows go on with
// the graded spacing (size r + g·(d − capture) up to the coarse size). All these points and
// the constraint points (cut outline, seam line, fold line, split to the local size) are
// bulk-inserted, spatially sorted, into a CGAL constrained Delaunay triangulation, then the
// constraints. Delaunay_mesher_2 then only repairs what the rows left (corners where strips
// meet, tight curves, overlapping graded zones) and enforces the size field and the angle
// bound everywhere. A row point closer than 0.55 × its local size to an earlier one, or
// closer than 0.35 × that size to a constraint, is dropped, so overlapping strips do not
// cram nodes.
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "trueseams/allowance/allowance.h"
#include "trueseams/fabric/support.h"
#include "trueseams/garment/mesh.h"
#include "trueseams/util/status.h"

namespace trueseams {

class Piece;

/// The fine band of one operation on one cut piece.
struct SeamBand {
  int operation = -1;  ///< operation index (stored in FabricMesh::band), >= 0
  /// The seam (or fold) line, pattern space of the cut piece, mm, piece on the left
  /// (so the allowance is on the right). At least 2 points.
  std::vector<Vec2d> seamLine;
  double captureInside = 10.0;   ///< mm, >= 0, μ_int: band width into the piece
  double captureOutside = 10.0;  ///< mm, >= 0, μ_ext: band width into the allowance
};

struct FabricMeshOptions {
  double resolution = 1.0;  ///< mm, > 0: max edge length within the bands
  /// mm, target edge length far from the bands; 0 = the piece's own mean pattern edge
  /// length (the input's resolution). Never below `resolution`.
  double coarseSize = 0.0;
  /// Growth of the target edge length per mm of distance beyond a band (dimensionless,
  /// > 0): size(d) = resolution + grading · (d − capture), capped at coarseSize.
  double grading = 0.3;
  /// Minimum angle bound of the refinement (Delaunay_mesher_2's B = sin²(min angle));
  /// 0.125 ≈ 20.7°, CGAL's default, which always terminates.
  double aspectBound = 0.125;
  bool computeSupport = true;  ///< fill FabricMesh::support (needs the piece)
  /// Constraint features (cut line, seam line, fold line vertices and segments) closer than
  /// max(featureTolerance × resolution, 2e-6 × the cut's diagonal) are merged before
  /// meshing (dimensionless, >= 0; default 1e-3: 1 µm at 1 mm). Two distinct constraints a
  /// hair apart would make the refinement resolve the hair.
  double featureTolerance = 1e-3;
  /// Work budget of the refinement: it stops with BadInput once the mesh has more than
  /// budgetFactor × (seeded nodes + coarse fill 2A / (√3 c²)) + 10 000 nodes (dimensionless,
  /// > 1; default 4). Healthy meshes end below 2x.
  double budgetFactor = 4.0;
};

/// The fabric nodes of one cut piece (§3.3).
struct FabricMesh {
  int piece = -1;
  std::vector<Vec2d> positions;                ///< pattern space, mm
  std::vector<std::array<int, 3>> triangles;   ///< counter-clockwise, indices into positions
  std::vector<NodeSupport> support;            ///< one per node (empty if not computed)
  std::vector<double> height;                  ///< h along the surface normal, mm; 0 until folded
  std::vector<int> band;                       ///< SeamBand::operation of the band a node is in, or -1
  std::vector<char> onSeamLine;  ///< the node lies on a constraint: seam line, fold line or cut line
  /// One line each. Known case: Delaunay_mesher_2 (inexact constructions) can cycle where a
  /// cut-line vertex with a seam line attached sits an ulp off the straight line through its
  /// neighbours; the refinement is then stopped after 100 000 steps without a new vertex and
  /// this says so (the mesh stays valid and conforming, a few triangles may be slivers).
  std::vector<std::string> warnings;
  Status status;
};

/// Renumbers `m`'s nodes along a Z-order curve of their pattern positions and sorts its
/// triangles by their lowest node (orientation kept), so that a triangle's nodes lie close
/// in memory for every later pass over the triangles; each per-node array that is filled
/// (positions, support, height, band, onSeamLine) is permuted alike. Deterministic (ties
/// keep the old order). Returns, per old node index, its new one.
std::vector<int> renumberForLocality(FabricMesh& m);

/// Measured facts about a fabric mesh.
struct FabricMeshStats {
  size_t nodes = 0, triangles = 0, bandNodes = 0;
  double maxBandEdge = 0;  ///< mm, longest edge with both ends in a band
  double maxEdge = 0;      ///< mm
  double area = 0;         ///< mm², sum of triangle areas
  double minAngleDeg = 0;  ///< smallest triangle angle
};

/// Meshes the cut piece `outline` (from computeAllowanceOutline) with fine bands along
/// `bands` (in the piece's pattern space; for a cut-on-fold outline their mirror images are
/// added on the mirrored half automatically). `piece` is only used for the coarse size and for support (pass the piece the
/// outline was cut from). Bad options (resolution <= 0, NaN, bands with < 2 points or
/// negative widths) give BadInput; an outline with a bad status is passed through. A
/// refinement that exceeds its work budget (FabricMeshOptions::budgetFactor) stops within
/// seconds with BadInput naming the cut-line corner where it piled up its nodes (and, with
/// a piece, the nearest boundary vertex's number in the mesh file).
FabricMesh meshFabric(const Piece& piece, const AllowanceOutline& outline,
                      const std::vector<SeamBand>& bands, const FabricMeshOptions& options = {});

/// Same without a piece (no support): for plain outlines and tests. `coarseSize` must then
/// be > 0 or it defaults to 20 × resolution.
FabricMesh meshFabricOutline(const AllowanceOutline& outline, const std::vector<SeamBand>& bands,
                             const FabricMeshOptions& options = {});

FabricMeshStats fabricMeshStats(const FabricMesh& mesh);

/// Reference node count of a mesh that is fine only in the bands: an equilateral mesh of
/// edge r has 2 / (√3 r²) nodes per unit area (each node owns two triangles of area
/// √3 r² / 4), so  N_ref = 2 A_band / (√3 r²) + 2 (A − A_band) / (√3 c²), with A the cut
/// area, A_band the band area within it and c the coarse size. The grading zone is left
/// out on purpose: it is what the comparison measures.
double referenceNodeCount(double cutArea, double bandArea, double resolution, double coarseSize);

/// Bands of one piece from its allowance specs: every spec with a width or a positive
/// capture gets a band on its range's seam line (captureInside = captureInside argument,
/// captureOutside = the spec's width, i.e. the whole allowance), numbered by spec index.
std::vector<SeamBand> bandsFromSpecs(const Piece& piece, const std::vector<AllowanceSpec>& specs,
                                     double captureInside);

}  // namespace trueseams
