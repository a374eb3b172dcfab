#pragma once
// Everything a run needs before any seam is built: the plan, the garment it names (and
// its GarmentCode pattern, if any), and the plan resolved against that garment (§3.1).
// One call shared by `trueseams inspect`, `allowance`, `apply` and the MeshLab plugin.
#include <string>
#include <vector>

#include "trueseams/garment/garment.h"
#include "trueseams/io/garmentcode.h"
#include "trueseams/plan/plan.h"
#include "trueseams/plan/resolve.h"
#include "trueseams/seam/correspondence.h"
#include "trueseams/util/status.h"

namespace trueseams {

struct Job {
  Plan plan;
  Garment garment;        ///< pieces carry their plan fabric index
  ResolvedPlan resolved;  ///< operations in construction order
  PatternStitchRanges patternStitches;  ///< GarmentCode stitches on the garment, if a pattern was given
  PatternPanelEdges patternEdges;       ///< GarmentCode panel edges on the garment, if a pattern was given
  std::vector<std::string> unmatchedPanels;  ///< GarmentCode panels that matched no piece
  /// The GarmentCode pattern the plan names (empty without one) and how its panels were
  /// matched to the pieces: per matched panel its piece and its placement (rigid motion
  /// from the panel's frame to the piece's pattern, io/garmentcode.h), so a cut pattern can
  /// lay each piece out in its panel's own frame. Piece indices are the garment's; the
  /// match's boundary ranges are as read, before the seams were resampled.
  io::GarmentCodePattern pattern;
  io::GarmentCodeMatch patternMatch;
  std::vector<std::string> warnings;         ///< reader, pattern and resolution warnings, one line each
  /// Per resolved operation, the side correspondence of a seam (§3.1) after resampling;
  /// empty results for hems and folds. resolved.operations' ranges are the resampled ones.
  std::vector<CorrespondenceResult> correspondence;
};

struct JobLoadOptions {
  /// Resample both sides of every seam so each segment has a partner (seam/correspondence.h).
  bool resample = true;
  /// Another drape of the plan's garment (io::GarmentReadOptions::drapedPositions): 3D
  /// positions in the mesh file's unit, one per file vertex; empty = the file's own.
  std::vector<Vec3d> drapedPositions;
};

struct JobLoadResult {
  Job job;        ///< valid when status.ok()
  Status status;  ///< the first error met, "file: where: what", BadInput
};

/// A note for a garment whose 3D bounding box is no size clothing comes in (over 10 m or
/// under 5 cm across, as read): its mesh was most likely read in the wrong unit, and a plan
/// on it fails later naming its resolution or the memory budget. Empty for any other size.
/// loadJob adds it to the job's warnings at /garment/mesh_units.
std::string garmentSizeNote(const Garment& garment);

/// Reads `planPath`, the garment mesh it names (units, layout, weld tolerance as the plan
/// says), the GarmentCode pattern if any, and resolves the plan. Pieces named in the
/// plan's /pieces must exist. Then, unless options.resample is off, resamples every seam's
/// sides to matching segments, splitting edges in 2D and 3D together.
JobLoadResult loadJob(const std::string& planPath, const JobLoadOptions& options = {});

}  // namespace trueseams
