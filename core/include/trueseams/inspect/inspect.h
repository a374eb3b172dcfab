#pragma once
// What `trueseams inspect` reports: a garment's pieces and seams as TrueSeams sees them,
// and everything suspicious about them, before any seam is built.
#include <string>
#include <vector>

#include "trueseams/garment/garment.h"
#include "trueseams/io/garmentcode.h"
#include "trueseams/plan/resolve.h"
#include "trueseams/seam/correspondence.h"

namespace trueseams {

struct PieceReport {
  std::string name;
  int vertices = 0;
  int faces = 0;
  double area2d = 0;          ///< pattern-space area, mm²
  double area3d = 0;          ///< world-space area, mm²
  double areaRatio = 0;       ///< area3d / area2d (1 for an unstretched drape)
  /// What the ratio looks like (garment/area_ratio.h): "plausible", "stretch", "unit
  /// error" or "unexplained"; the reader warns about all but the first.
  std::string areaVerdict;
  bool mirrored = false;      ///< pattern mirrored relative to the file (Piece::patternMirrored)
  int boundaryLoops = 0;
  std::vector<double> loopLengths2d;  ///< mm, outer loop first
  int flippedTriangles = 0;   ///< pattern triangles with negative signed area
};

struct SeamSideReport {
  std::vector<std::string> pieces;  ///< piece of each chunk
  int chunks = 0;
  int segments = 0;                 ///< boundary edges on this side
  double length2d = 0;              ///< mm
  double length3d = 0;              ///< mm
};

struct SeamReport {
  std::string name;        ///< operation name, or "detected seam k" without a plan
  std::string kind;        ///< "seam", "hem", "fold" or "detected"
  std::string type;        ///< ISO 4916 code ("" for detected seams without a plan)
  std::string variation;
  int stitch = 0;          ///< ISO 4915 code
  bool fromDefault = false;
  std::vector<SeamSideReport> sides;  ///< 2 for seams, 1 for hems, 0 for folds
  double asymmetry2d = 0;  ///< |L2d(A) - L2d(B)| / max, seams only
  double asymmetry3d = 0;  ///< |L3d(A) - L3d(B)| / max, seams only (sewn sides: ~0)
  int insertedA = 0;       ///< vertices the correspondence added to side A (§3.1)
  int insertedB = 0;       ///< ... and to side B
  double maxMove3d = 0;    ///< mm, largest 3D move to pair a vertex with its partner
};

/// How a GarmentCode panel sits on its piece (io/garmentcode.h PanelPlacement).
struct PanelReport {
  std::string panel;       ///< panel name in the pattern JSON
  std::string piece;       ///< the piece it matched
  double rms = 0;          ///< mm, RMS boundary distance once placed
  double angleDeg = 0;     ///< rotation from the panel's frame to the piece's pattern, degrees
  bool reflected = false;  ///< the panel is mirrored on the piece
};

struct InspectionReport {
  std::string garment;  ///< mesh file
  std::string sourceUnit;
  std::string piecesFoundBy;  ///< how the reader found the pieces (Garment::piecesFoundBy)
  std::vector<std::string> mirroredPieces;  ///< names of the pieces whose pattern was mirrored
  std::vector<PieceReport> pieces;
  std::vector<SeamReport> seams;
  int detectedSeams = 0;
  /// With a plan: its resolution (mm) and the fabric nodes `trueseams apply` will put in
  /// the seam bands at it (pipeline/apply.h estimateBandNodes); 0 without a plan.
  double resolution = 0;
  double estimatedBandNodes = 0;
  /// With a GarmentCode pattern (reportPatternMatch): its file, the matched panels, the
  /// panels that matched nothing, and how many of its stitches were mapped to the garment.
  std::string pattern;
  std::vector<PanelReport> panels;
  std::vector<std::string> unmatchedPanels;
  int patternStitches = 0;
  int mappedStitches = 0;
  std::vector<std::string> warnings;
};

struct InspectOptions {
  /// Sewn sides whose 3D lengths differ by more than this fraction are reported.
  double asymmetry3dLimit = 0.01;
};

/// Inspects `garment` and, when given, the resolved plan (its operations become the seam
/// list, and detected seams it leaves uncovered are warned about). Without a plan the
/// detected seams are listed.
/// `correspondence`, when given, holds one result per plan operation (plan/load_job.h).
InspectionReport inspectGarment(const Garment& garment, const ResolvedPlan* plan = nullptr,
                                const std::vector<CorrespondenceResult>* correspondence = nullptr,
                                const InspectOptions& options = {});

/// Adds the GarmentCode match to `report` (panels, stitches; warnings are the loader's).
void reportPatternMatch(InspectionReport& report, const Garment& garment, const io::GarmentCodePattern& pattern,
                        const io::GarmentCodeMatch& match);

/// Human-readable multi-line text, as `trueseams inspect` prints it.
std::string inspectionText(const InspectionReport& report);

/// Stable machine-readable form, as `trueseams inspect --json` prints it.
std::string inspectionJson(const InspectionReport& report);

}  // namespace trueseams
