#pragma once
// Offscreen VTK pictures for the report: the whole mesh from several sides, close-ups at
// the worst spots, and seam cross-section plots. Needs an X display (real or Xvfb:
// `xvfb-run -a trueseams-validate ...`); without one, renderImages says so and draws nothing.
#include <array>
#include <string>
#include <vector>

#include "trueseams/validate/cross_section.h"
#include "trueseams/validate/report.h"
#include "trueseams/validate/thread_set.h"
#include "trueseams/validate/validation.h"

namespace trueseams::validate {

/// A close-up at a chosen place.
struct CloseUp {
  std::array<double, 3> position{};         ///< what to look at, mm
  std::array<double, 3> direction{0, 0, 1};  ///< from where: the camera sits along it
  std::array<double, 3> up{0, 1, 0};        ///< the picture's up
  double radius = 10;                       ///< half the width shown, mm
  std::string caption;
};

/// What to draw.
struct RenderOptions {
  int width = 960, height = 720;        ///< image size, pixels
  std::size_t closeups = 4;              ///< close-ups at the worst spots (intersections first), at most
  std::vector<SectionPlane> sections;    ///< cross-sections to plot; empty: one automatic section
                                         ///< (worst spot, else the mesh centre) across the nearest boundary
  double sectionRadius = -1;             ///< half-width of a section plot, mm; < 0 means 40 x thickness
  double thickness = 0.5;                ///< fabric thickness, mm (sets the automatic section radius)
  const ThreadSet* threads = nullptr;    ///< thread polylines to draw (dark lines; declared punctures
                                         ///< green, crossings red); not owned, may be null
  bool views = true;                     ///< the six whole-mesh views (view_*.png)
  std::vector<CloseUp> closeupsAt;       ///< close-ups at chosen places (closeup_at_<k>.png), first
  bool autoSection = true;               ///< with no `sections`, one at the worst spot (else none)
};

/// True if an X display can be opened (DISPLAY set and reachable). `reason` gets a
/// one-line explanation when it cannot.
bool displayAvailable(std::string* reason = nullptr);

/// Renders PNGs into `dir` (which must exist; files are written atomically) and lists them.
/// Never throws or aborts on a missing display: returns status "no_display" with a message.
RenderOutcome renderImages(const TriangleSoup& mesh, const ValidationResult& result, const RenderOptions& options,
                           const std::string& dir);

/// Number of distinct RGB colours in a PNG file (0 if it cannot be read). Used by tests
/// and the demo to check that a picture is not blank.
std::size_t distinctColoursInPng(const std::string& path);

}  // namespace trueseams::validate
