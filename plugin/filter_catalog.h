#pragma once
// What the TrueSeams filters are called and say, once for both MeshLab adapters (2020.09
// and 2025.07): menu names, Python names, descriptions (they cite the paper), and every
// parameter's name, label, tooltip and default. The adapters turn these into MeshLab's
// RichParameters of their own API; nothing here depends on Qt or MeshLab.
#include <array>

#include "trueseams/io/garment_layout.h"
#include "trueseams/util/units.h"

namespace trueseams::plugin {

enum class FilterId { InspectGarment = 0, ApplyPlan, SelectSelfIntersections, SeamCrossSection };

/// Every filter, in menu order.
inline constexpr std::array<FilterId, 4> kFilters = {FilterId::InspectGarment, FilterId::ApplyPlan,
                                                     FilterId::SelectSelfIntersections,
                                                     FilterId::SeamCrossSection};

struct FilterText {
  const char* name;        ///< menu entry and .mlx name, "TrueSeams: ..."
  const char* pythonName;  ///< PyMeshLab name (FilterPlugin::pythonFilterName), "trueseams_..."
  const char* info;        ///< description (HTML), ending with the citation
};

/// Texts of `id`.
const FilterText& filterText(FilterId id);

/// One parameter as the user sees it. `name` is what .mlx files and Python keywords use.
struct ParamText {
  const char* name;
  const char* label;
  const char* tooltip;
};

namespace param {
inline constexpr ParamText kUnits{"units", "Units",
                                  "The unit of the mesh coordinates and of the texture coordinates (the pattern). "
                                  "Reports are in millimetres."};
inline constexpr ParamText kLayout{
    "layout", "Layout",
    "How the layer holds its pieces: welded (GarmentCode: one mesh welded at the seams, pieces are the "
    "texture-coordinate islands), pieces (CLO3D-like: each piece its own 3D component, seams are coincident "
    "boundaries) or auto (the reader decides)."};
inline constexpr ParamText kInspectPlan{
    "plan", "Plan (optional)",
    "A trueseams/1 plan whose garment this layer is (the same vertices in the same order: the garment opened in "
    "MeshLab, or a frame of it). Given: the report is trueseams inspect PLAN's, with the plan's piece names, units, "
    "operations and construction order, on this layer's positions; Units and Layout are then the plan's. Empty: "
    "the layer alone, pieces numbered piece_<k> (MeshLab drops the PLY comments that carry their names)."};
inline constexpr ParamText kPlan{"plan", "Plan",
                                 "The trueseams/1 construction plan (JSON, docs/plan-format.md). It names the "
                                 "garment mesh, its units and the seams to build."};
inline constexpr ParamText kOutDir{"outdir", "Output folder",
                                   "Where the files are written (created if missing; relative paths are taken from "
                                   "the working directory)."};
inline constexpr ParamText kResolution{"resolution", "Resolution (mm)",
                                       "Target fabric edge length near the seams, mm (§9.3). Empty: the plan's."};
inline constexpr ParamText kThickness{"thickness", "Thickness (mm)",
                                      "Thickness of one fabric layer, mm, for every fabric of the plan. Empty: the "
                                      "plan's."};
inline constexpr ParamText kUseCurrentLayer{
    "use_current_layer", "Current layer is the drape",
    "Use the current layer as the draped garment instead of the positions in the plan's mesh file: it must have "
    "the same vertices in the same order (e.g. the same file moved or re-simulated)."};
inline constexpr ParamText kStitches{"stitches", "Stitches",
                                     "Lay the threads of each operation's ISO 4915 stitch type through the folded layers "
                                     "(§8). Off: the seams are folded but not stitched, as trueseams apply --no-stitch."};
inline constexpr ParamText kReuse2D{
    "reuse_2d", "Reuse the 2D work",
    "Keep the 2D work (cut, fabric mesh, folds, stitches) in OUTDIR/prepared.tscache and reuse it while the plan, its "
    "garment, the overrides and the plugin are unchanged: with 'Current layer is the drape', each animation frame is "
    "lifted in seconds, exactly as trueseams apply PLAN --frames FRAME lifts it (a frame bent away from the plan's "
    "drape keeps the plan's support refinement). Off: the whole job on the drape, as trueseams apply on that mesh."};
inline constexpr ParamText kCacheFile{
    "cache", "2D work cache",
    "With 'Reuse the 2D work': the cache file, so that frames written to folders of their own share one (as "
    "trueseams apply --cache). Empty: OUTDIR/prepared.tscache."};
inline constexpr ParamText kLoadFabric{"load_fabric", "Add the fabric as a layer",
                                       "Show the seamed fabric as a new layer named after the plan: vertex quality = "
                                       "piece, face quality = layer index, colours = the side seen from outside. The "
                                       "threads, if the plan stitches, come as a layer of edges before it (coloured by "
                                       "thread), so the fabric is the current layer."};
inline constexpr ParamText kClearance{"clearance", "Clearance",
                                      "Also select faces of pairs closer than this that face each other "
                                      "(near-contacts), in the layer's units; 0 selects exact intersections only."};
inline constexpr ParamText kPoint{"point", "Point",
                                  "Where to cut, on the fabric layer (layer units): the plane passes through it, "
                                  "across the nearest boundary edge (a raw edge or fold line, which run along the "
                                  "seam)."};
inline constexpr ParamText kAtWorst{"at_worst_intersection", "At the worst intersection",
                                    "Cut at the first self-intersection the exact check finds (else the closest "
                                    "near-contact, else the mesh centre) instead of at the point."};
inline constexpr ParamText kRadius{"radius", "Radius", "Half-width of the plot, layer units (mm for TrueSeams layers)."};
inline constexpr ParamText kSectionThickness{"thickness", "Fabric thickness",
                                             "Thickness of one fabric layer, layer units; the near-contact clearance "
                                             "used to find the worst spot is half of it."};
}  // namespace param

/// Choices of the "units" enum, in index order (the .mlx scripts store the index).
inline constexpr std::array<Unit, 3> kUnitChoices = {Unit::Millimetre, Unit::Centimetre, Unit::Metre};
inline constexpr std::array<const char*, 3> kUnitNames = {"mm", "cm", "m"};
/// Choices of the "layout" enum, in index order.
inline constexpr std::array<io::GarmentLayout, 3> kLayoutChoices = {io::GarmentLayout::Welded,
                                                                    io::GarmentLayout::Pieces,
                                                                    io::GarmentLayout::Auto};
inline constexpr std::array<const char*, 3> kLayoutNames = {"welded", "pieces", "auto"};

/// Defaults.
inline constexpr const char* kDefaultOutDir = "trueseams-out";
inline constexpr double kDefaultClearance = 0.0;
inline constexpr double kDefaultSectionRadius = 20.0;
inline constexpr double kDefaultSectionThickness = 0.5;

}  // namespace trueseams::plugin
