#pragma once
// The checks of trueseams-validate (issue 3): exact self-intersections, near-contacts,
// degenerate / needle triangles, non-manifold edges, inconsistent orientation, and
// thread polylines against the fabric and each other.
#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "trueseams/validate/thread_set.h"
#include "trueseams/validate/triangle_soup.h"

namespace trueseams::validate {

/// Tuning of the checks. Lengths in mm.
struct ValidationOptions {
  double thickness = 0.5;       ///< fabric thickness, mm (> 0)
  double clearanceFraction = 0.5;  ///< default clearance = clearanceFraction * thickness
  double clearance = -1;        ///< near-contact distance, mm; < 0 means clearanceFraction * thickness; 0 disables
  double needleRatio = 20;      ///< a face whose longest / shortest edge exceeds this is a needle
  double threadRadius = 0.1;    ///< thread radius, mm: two thread segments closer than 2 r cross
  double punctureTolerance = -1;  ///< a thread may cross fabric within this distance of a declared puncture, mm; < 0 means = thickness
  /// A thread point farther than this from every fabric face hangs in air (a stitch
  /// bridging a gap between layers it should hold together), mm; < 0 means thickness / 2 +
  /// 12 threadRadius: a sewn thread lies on its layers (half a thickness off a sheet plus
  /// its radius), its loops up to three thread thicknesses (6 r) further off, with 5 r to
  /// spare. 0 disables the check.
  double looseDistance = -1;
  std::size_t maxOffenders = 20;  ///< how many worst offenders each check lists
  bool parallel = true;         ///< use TBB for the box-intersection pass and the per-face checks
  /// Called now and then with a stage name and a fraction in [0, 1]; may be empty.
  std::function<void(const char* stage, double fraction)> progress;

  double effectiveClearance() const { return clearance < 0 ? clearanceFraction * thickness : clearance; }
  double effectivePunctureTolerance() const { return punctureTolerance < 0 ? thickness : punctureTolerance; }
  double effectiveLooseDistance() const { return looseDistance < 0 ? 0.5 * thickness + 12 * threadRadius : looseDistance; }
};

/// A pair of faces found by a pairwise check.
struct FacePair {
  std::uint32_t a = 0, b = 0;           ///< face ids, a < b
  int pieceA = -1, pieceB = -1;         ///< their pieces (-1 if the mesh has no pieces)
  std::array<double, 3> position{};     ///< a point between them (mean of the centroids), mm
  double distance = 0;                  ///< 0 for intersections; the approximate distance for near-contacts, mm
};

/// A face found by a per-face check.
struct FaceFinding {
  std::uint32_t face = 0;
  int piece = -1;
  std::array<double, 3> position{};     ///< centroid, mm
  double value = 0;                     ///< the measured quantity (edge ratio for needles, area mm^2 for degenerates)
};

/// An edge found by an edge check.
struct EdgeFinding {
  std::uint32_t v0 = 0, v1 = 0;         ///< welded vertex ids
  std::vector<std::uint32_t> faces;     ///< incident faces
  std::array<double, 3> position{};     ///< edge midpoint, mm
};

/// A thread finding: a thread segment crossing fabric away from a puncture, two thread
/// segments crossing, or a segment hanging in air.
struct ThreadFinding {
  std::uint32_t polyline = 0, segment = 0;  ///< the thread segment (segment i joins vertices i, i+1)
  std::int64_t otherPolyline = -1, otherSegment = -1;  ///< thread-thread: the other segment
  std::int64_t face = -1;                   ///< thread-fabric: the fabric face crossed; loose: the nearest face (-1 if no face box comes within twice the loose distance)
  int piece = -1;
  std::array<double, 3> position{};          ///< mm; loose: the segment's point farthest from the fabric
  double distance = 0;                       ///< thread-thread: segment distance; thread-fabric: distance to nearest declared puncture (inf if none); loose: that point's distance to the fabric (inf if no face box comes within twice the loose distance), mm
  std::string name;                          ///< the polyline's `g`/`o` name in the threads file ("" if none)
};

/// Counts and worst offenders of every check. Offender lists are sorted worst first and
/// hold at most ValidationOptions::maxOffenders entries; counts are complete.
struct ValidationResult {
  Status status;                       ///< BadInput if the mesh is unusable (e.g. no faces)
  /// weldedVertices: distinct positions; components: connected sheets, welded only within a
  /// piece when the mesh carries pieces (TriangleSoup::vertexPiece / facePiece).
  std::size_t vertices = 0, faces = 0, weldedVertices = 0, components = 0, pieces = 0;
  double bboxMin[3] = {0, 0, 0}, bboxMax[3] = {0, 0, 0};
  double clearance = 0, punctureTolerance = 0, looseDistance = 0;  ///< the values used, mm

  std::size_t intersectingPairs = 0;   ///< exact triangle-triangle intersections (touching counts)
  std::size_t intersectingPairsBetweenComponents = 0;
  std::vector<FacePair> intersections;
  std::vector<std::uint8_t> faceIntersects;  ///< per face: 1 if in any intersecting pair

  std::size_t nearContactPairs = 0;    ///< non-adjacent, non-intersecting pairs closer than the clearance
  double minNearContactDistance = 0;
  std::vector<FacePair> nearContacts;  ///< closest first
  std::vector<std::uint8_t> faceNearContact;

  std::size_t degenerateFaces = 0;     ///< repeated (welded) vertex or exactly collinear corners
  std::vector<FaceFinding> degenerates;
  std::size_t needleFaces = 0;         ///< longest / shortest edge > needleRatio (non-degenerate)
  std::vector<FaceFinding> needles;    ///< largest ratio first
  std::size_t nonManifoldEdges = 0;    ///< edges with more than two faces
  std::vector<EdgeFinding> nonManifold;
  std::size_t boundaryEdges = 0;       ///< edges with one face (informational)
  std::size_t flippedEdges = 0;        ///< manifold edges whose two faces traverse them in the same direction
  std::vector<EdgeFinding> flipped;

  bool threadsChecked = false;
  std::size_t threadPolylines = 0, threadSegments = 0, threadPunctures = 0;
  std::size_t threadFabricCrossings = 0;  ///< segment-face crossings not near a declared puncture
  std::size_t threadPuncturesUsed = 0;    ///< segment-face crossings explained by a declared puncture
  std::vector<ThreadFinding> threadFabric;
  std::size_t threadThreadCrossings = 0;  ///< non-consecutive segment pairs closer than 2 threadRadius
  std::vector<ThreadFinding> threadThread;
  /// Segments with a point farther than the loose distance from every fabric face, sampled
  /// every quarter of that distance along the segment.
  std::size_t threadLooseSegments = 0;
  std::vector<ThreadFinding> threadLoose;  ///< farthest first

  std::vector<std::pair<std::string, double>> timings;  ///< stage name, seconds (in order)

  /// True if the mesh (or threads) intersect: the CLI exits 1.
  bool hasIntersections() const {
    return intersectingPairs > 0 || threadFabricCrossings > 0 || threadThreadCrossings > 0;
  }
  /// True if anything short of an intersection was found.
  bool hasWarnings() const {
    return nearContactPairs > 0 || degenerateFaces > 0 || needleFaces > 0 || nonManifoldEdges > 0 ||
           flippedEdges > 0 || threadLooseSegments > 0;
  }
};

/// Runs every check on `mesh` (and on `threads` when given). Exact predicates (CGAL Epick,
/// filtered) decide intersections; distances are computed in double. Pairs of faces that
/// share a (welded) vertex or edge are reported only for a real overlap beyond the shared
/// element (a coplanar fold onto the neighbour, or an opposite edge piercing it).
/// Near-contacts are pairs that share no vertex, do not intersect, are closer than the
/// clearance, and face each other: the closest-point direction makes an angle below 60
/// degrees with the normal of either face, or the faces lie in different connected
/// components. This keeps neighbours a few rings apart on a fine mesh (side by side in
/// the tangent plane) out of the list, and keeps folds and stacked layers in it.
ValidationResult validateMesh(const TriangleSoup& mesh, const ValidationOptions& options,
                              const ThreadSet* threads = nullptr);

}  // namespace trueseams::validate
