#include "filter_catalog.h"

namespace trueseams::plugin {
namespace {

#define TRUESEAMS_CITATION                                                                     \
  "<br>See: <i>Rodr&iacute;guez, Cirio</i>, <b>\"True Seams: Modeling Seams in Digital Garments\"</b>, " \
  "ACM TOG 41(4), SIGGRAPH 2022."

const FilterText kTexts[] = {
    {"TrueSeams: Inspect garment", "trueseams_inspect_garment",
     "Reads the current mesh as a garment and reports what TrueSeams sees in it, as <tt>trueseams inspect MESH "
     "--layout L</tt> does (paper §3.1): the pieces, with their vertex and face counts, 2D and 3D areas and ratio "
     "and boundary loops, the seams, with their 2D and 3D lengths and asymmetry, and every warning. The sewing "
     "pattern is the texture coordinates (per wedge, else per vertex), the drape is the 3D mesh: welded at the "
     "seams (pieces = texture-coordinate islands) or as separate pieces (pieces = 3D components, seams = "
     "coincident boundaries). Nothing is changed." TRUESEAMS_CITATION},
    {"TrueSeams: Apply construction plan", "trueseams_apply_plan",
     "Runs a TrueSeams construction plan, as <tt>trueseams apply PLAN -o OUTDIR</tt> does: reads the plan (a "
     "<tt>trueseams/1</tt> JSON, docs/plan-format.md) and the garment mesh it names (or takes the current layer as "
     "the drape), cuts each piece with its seam allowances (§3.3), meshes the fabric finely near the seams (§9.3), "
     "folds every seam by its ISO 4916 profile in construction order (§4-5) and lifts it onto the draped garment "
     "(§7). Writes <tt>fabric.ply</tt>, <tt>fabric.obj</tt>, <tt>rest_angles.txt</tt> and <tt>report.json</tt> "
     "into the output folder and, if asked, adds the seamed fabric as a layer named after the plan (vertex "
     "quality = piece, face quality = layer index, face colour = the fabric side seen from outside)."
     TRUESEAMS_CITATION},
    {"TrueSeams: Select self-intersecting faces", "trueseams_select_self_intersections",
     "Selects every face of the current layer that intersects another, with the exact (CGAL) check of "
     "<tt>trueseams-validate</tt>: within a sheet and between components (stacked seam layers), touching "
     "included; faces sharing a vertex or edge only when they overlap beyond it. With a clearance, faces of "
     "non-adjacent pairs closer than it that face each other (near-contacts) are selected too. Logs the counts. "
     "TrueSeams output is intersection-free by construction (§5.1, disjoint plates): this is how to check it."
     TRUESEAMS_CITATION},
    {"TrueSeams: Seam cross-section", "trueseams_seam_cross_section",
     "Cuts the current layer by a plane across the seam, through a point (or at the worst intersection the exact "
     "check finds) and draws the layered profile, like the paper's Fig. 9, as <tt>trueseams-validate</tt> draws "
     "it: each piece's cut as a polyline, layers stacked along the surface normal. Writes "
     "<tt>OUTDIR/section_1.png</tt> and logs its path. Needs an X display (<tt>xvfb-run -a</tt> headless)."
     TRUESEAMS_CITATION},
};

#undef TRUESEAMS_CITATION

}  // namespace

const FilterText& filterText(FilterId id) { return kTexts[static_cast<int>(id)]; }

}  // namespace trueseams::plugin
