#pragma once
// The core side of the MeshLab plugins: plain arrays in, one core call, log lines and a
// Status out. Both adapters (MeshLab 2020.09, filter_trueseams.*; MeshLab 2025.07 /
// PyMeshLab, filter_trueseams_2025.*) call exactly these functions, so every filter
// behaves the same in both. No Qt and no vcglib here, and no OpenMesh in this header, so
// the MeshLab translation units can include it. Everything the filters compute is done by
// the core library `trueseams` and the validator's library `trueseams_validate_core`;
// this file only adapts types and parameters.
#include <array>
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "mesh_arrays.h"
#include "trueseams/io/garment_layout.h"
#include "trueseams/util/status.h"
#include "trueseams/util/units.h"

namespace trueseams::plugin {

/// Progress report: percent in [0, 100] and a short description of the current step.
using ProgressFn = std::function<void(int percent, const std::string& what)>;

/// What a filter hands back to MeshLab.
struct BridgeResult {
  Status status;                   ///< Ok, else code and one-line message (nothing changed)
  std::vector<std::string> lines;  ///< log lines, in order (also filled on failure when useful)
};

/// The `trueseams inspect MESH --layout L` report for one MeshLab layer, with positions
/// and texcoords in `unit` (converted to mm inside the core). `layout` (DESIGN.md §7):
/// Welded (GarmentCode: pieces are the texture-coordinate islands, seams are edges whose
/// two faces use different texcoords), Pieces (CLO3D-like: pieces unwelded, here the 3D
/// components since a MeshLab layer has no groups; seams are coincident boundaries) or
/// Auto (the reader's choice). The report text is the CLI's (inspect/inspect.h
/// inspectionText), one log line per text line. Never throws.
BridgeResult inspectMeshArrays(const MeshArrays& mesh, Unit unit,
                               io::GarmentLayout layout = io::GarmentLayout::Welded,
                               const ProgressFn& progress = {});

/// `trueseams inspect PLAN` with the layer as the plan's drape: the layer must have the
/// vertices of the garment file the plan names, in the same order, in that file's unit
/// (the garment opened in MeshLab, or a frame of it); else BadInput naming both counts and
/// the layer. Pieces are named, and seams and operations found, as the plan's garment file
/// says: names survive MeshLab, which drops the PLY comments that carry them. Never throws.
BridgeResult inspectLayerWithPlan(const MeshArrays& mesh, const std::string& planPath, const ProgressFn& progress = {});

/// Parameters of "Apply construction plan", as the user typed them.
struct ApplyRequest {
  std::string planPath;    ///< a trueseams/1 plan (docs/plan-format.md)
  std::string outDir;      ///< created if missing
  /// Overrides, as typed: empty = the plan's own; else a length in mm (> 0). `thickness`
  /// replaces the thickness of every fabric of the plan.
  std::string resolution, thickness;
  /// When set: the current layer, used as the draped garment instead of the positions in
  /// the plan's mesh file (same vertices in the same order, checked; its units are the
  /// file's). Connectivity and pattern still come from the file.
  const MeshArrays* drape = nullptr;
  /// Lay the threads of the plan's stitch types (§8); false: no threads (as `trueseams
  /// apply --no-stitch`).
  bool stitches = true;
  /// Keep the 2D work (cut, fabric mesh, folds, stitches) in OUTDIR/prepared.tscache and
  /// reuse it when the plan, its garment, the overrides and the build are unchanged
  /// (pipeline/prepared_cache.h). With `drape`, the drape is then lifted as a frame of the
  /// plan's garment, exactly as `trueseams apply PLAN --frames FRAME` lifts it: a frame bent
  /// away from the plan's drape keeps the plan's support refinement (pipeline/frames.h).
  bool reuse2D = false;
  /// With reuse2D: the cache file (created with its folder); empty = OUTDIR/prepared.tscache.
  std::string cacheFile;
};

/// What "Apply construction plan" made, besides the files.
struct ApplyOutcome {
  /// The seamed fabric as a layer (when asked): world positions in mm, per-wedge
  /// texcoords = fabric pattern (mm), per-vertex quality = piece index, per-face quality
  /// = layer index (round(mean node height / fabric thickness): 0 on the garment's
  /// surface, 1 one thickness outside it, -1 inside, ...), per-vertex colour = the
  /// fabric's right side, per-face colour = the side seen from outside (wrong where a fold
  /// turned the face over, §5.1).
  MeshArrays fabric;
  std::string layerName;   ///< "<plan file stem> fabric"
  /// The threads (§8) as a polyline layer, as threads.obj has them: world positions in mm,
  /// one edge per thread segment, per-vertex colour = the thread's; empty without threads.
  MeshArrays threads;
  std::string threadsLayerName;  ///< "<plan file stem> threads"
  std::size_t pieces = 0, nodes = 0;
};

/// `trueseams apply PLAN -o OUTDIR` (pipeline/apply.h) with the request's overrides:
/// writes OUTDIR/fabric.ply, fabric.obj, rest_angles.txt and report.json exactly as the
/// CLI does (byte-identical without overrides) and logs the CLI's summary and warnings.
/// Progress comes as each core stage ends and within the long ones (ApplyOptions::onStage,
/// onProgress), on the calling thread. When `outcome` is
/// given it receives the fabric layer. On failure nothing is written and `outcome` is
/// untouched; the message names the plan, the parameter or the mesh. Never throws.
BridgeResult applyPlan(const ApplyRequest& request, ApplyOutcome* outcome = nullptr,
                       const ProgressFn& progress = {});

/// Parameters of "Select self-intersecting faces".
struct SelectionRequest {
  /// Near-contact distance in the layer's units (mm for TrueSeams layers): faces of
  /// non-adjacent pairs closer than this that face each other are selected too; 0 selects
  /// exact intersections only. Must be >= 0.
  double clearance = 0;
};

/// Result of the validator's checks on one layer.
struct SelectionOutcome {
  std::vector<char> selected;   ///< per triangle of the input: 1 = in an intersecting or near-contact pair
  std::size_t selectedFaces = 0;
  std::size_t intersectingPairs = 0, intersectingPairsBetweenComponents = 0;
  std::size_t nearContactPairs = 0;
  std::size_t components = 0;
};

/// The exact CGAL self-intersection check of trueseams-validate (validate/validation.h
/// validateMesh) on `mesh`: every pair of faces that intersect (touching counts; pairs
/// sharing a vertex or edge only for a real overlap beyond it), within and between
/// connected components, plus near-contacts below request.clearance. Logs the counts.
/// Never throws.
BridgeResult selectSelfIntersections(const MeshArrays& mesh, const SelectionRequest& request,
                                     SelectionOutcome& outcome, const ProgressFn& progress = {});

/// Parameters of "Seam cross-section".
struct SectionRequest {
  /// Where to cut, in the layer's units: the plane passes through this point,
  /// perpendicular to the nearest boundary edge (a raw edge or fold line, which run along
  /// the seam). Ignored when `atWorstIntersection`.
  std::array<double, 3> point{0, 0, 0};
  /// Cut at the first intersecting pair the validator finds (else its closest
  /// near-contact, else the mesh centre) instead of at `point`.
  bool atWorstIntersection = false;
  double radius = 20;      ///< half-width of the plot, layer units, > 0
  double thickness = 0.5;  ///< fabric thickness, layer units, > 0 (sets the near-contact clearance, half of it)
  std::string outDir;      ///< folder for the picture (created if missing)
};

/// Draws the Fig. 9-style cross-section plot of trueseams-validate (validate/render.h:
/// the mesh cut by the plane, layers stacked along the surface normal) into
/// request.outDir/section_1.png and sets `picturePath`. Needs an X display (real, or
/// Xvfb: `xvfb-run -a`); without one it fails with the renderer's one-line reason.
/// Never throws.
BridgeResult drawCrossSection(const MeshArrays& mesh, const SectionRequest& request, std::string& picturePath,
                              const ProgressFn& progress = {});

/// Parses an override typed into a text parameter: "" -> 0 (= keep the plan's), else a
/// finite number > 0. On a bad value returns BadInput "parameter 'NAME': ...".
Status parseLengthOverride(const std::string& name, const std::string& text, double& value);

}  // namespace trueseams::plugin
