#pragma once
// Seam cross-sections: the mesh cut by a plane perpendicular to a seam, as 2D polylines
// in the plane's frame, for plots of the layered profile like the paper's Fig. 9.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "trueseams/validate/thread_set.h"
#include "trueseams/validate/triangle_soup.h"

namespace trueseams::validate {

/// A cut plane. `normal` need not be unit length but must be non-zero.
struct SectionPlane {
  std::array<double, 3> point{};   ///< a point on the plane (the section's centre), mm
  std::array<double, 3> normal{1, 0, 0};  ///< plane normal = the seam's direction there
  std::string label;               ///< caption for the plot ("face 12", "worst intersection", ...)
};

/// The cut, in plane coordinates: u across the seam, v along the mean surface normal of
/// the cut faces (so stacked layers appear one above the other, as in Fig. 9).
struct CrossSection {
  SectionPlane plane;
  std::array<double, 3> uAxis{}, vAxis{};  ///< unit in-plane axes, mm per unit
  double radius = 0;                       ///< only the cut within this distance of plane.point is kept, mm
  struct Polyline {
    int piece = -1;                        ///< piece of the faces cut (-1 if none)
    std::vector<std::array<double, 2>> points;  ///< (u, v) in mm relative to plane.point
  };
  std::vector<Polyline> polylines;         ///< chained cut segments, longest first
  std::size_t segments = 0;                ///< number of face cuts kept
  /// Where threads cross the plane within `radius`, (u, v) mm (addThreadCuts).
  std::vector<std::array<double, 2>> threadPoints;
};

/// Cuts `mesh` with `plane`, keeping segments within `radius` (mm, > 0) of plane.point.
/// Faces lying in the plane are skipped (their edges are cut by the neighbours).
CrossSection computeCrossSection(const TriangleSoup& mesh, const SectionPlane& plane, double radius);

/// Adds to `cs` where the segments of `threads` cross its plane within its radius.
void addThreadCuts(CrossSection& cs, const ThreadSet& threads);

/// A plane through `point`, perpendicular to the mesh's boundary edge nearest to it: in
/// TrueSeams output, a seam allowance's raw edge and fold lines run along the seam, so
/// this cuts across it. Meshes without boundary fall back to the longest edge of the
/// nearest face. Precondition: the mesh has faces.
SectionPlane sectionAcrossNearestBoundary(const TriangleSoup& mesh, const std::array<double, 3>& point,
                                          std::string label);

}  // namespace trueseams::validate
