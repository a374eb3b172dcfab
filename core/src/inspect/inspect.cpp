#include "trueseams/inspect/inspect.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include <nlohmann/json.hpp>

#include "trueseams/garment/area_ratio.h"

namespace trueseams {
namespace {

SeamSideReport sideReport(const Garment& g, const std::vector<BoundaryRange>& side) {
  SeamSideReport r;
  r.chunks = static_cast<int>(side.size());
  for (const auto& c : side) {
    const Piece& p = g.pieces[c.piece];
    r.pieces.push_back(p.name);
    r.segments += c.segments;
    r.length2d += rangeLength2d(p, c);
    r.length3d += rangeLength3d(p, c);
  }
  return r;
}

double relDiff(double a, double b) {
  const double m = std::max(std::abs(a), std::abs(b));
  return m > 0 ? std::abs(a - b) / m : 0.0;
}

std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

}  // namespace

InspectionReport inspectGarment(const Garment& g, const ResolvedPlan* plan,
                                const std::vector<CorrespondenceResult>* correspondence, const InspectOptions& opt) {
  InspectionReport rep;
  rep.garment = g.source;
  rep.sourceUnit = unitName(g.sourceUnit);
  rep.piecesFoundBy = g.piecesFoundBy;
  rep.detectedSeams = static_cast<int>(g.seams.size());
  rep.warnings = g.warnings;

  for (const auto& p : g.pieces) {
    PieceReport pr;
    pr.name = p.name;
    pr.vertices = static_cast<int>(p.mesh.n_vertices());
    pr.faces = static_cast<int>(p.mesh.n_faces());
    pr.area2d = p.patternArea();
    pr.area3d = p.worldArea();
    pr.areaRatio = pr.area2d > 0 ? pr.area3d / pr.area2d : 0.0;
    pr.boundaryLoops = static_cast<int>(p.boundary.size());
    for (const auto& loop : p.boundary) {
      double len = 0;
      for (size_t k = 0; k < loop.vertices.size(); ++k)
        len += (p.pattern(loop.vertices[(k + 1) % loop.vertices.size()]) - p.pattern(loop.vertices[k])).norm();
      if (loop.outer) pr.loopLengths2d.insert(pr.loopLengths2d.begin(), len);
      else pr.loopLengths2d.push_back(len);
    }
    for (auto f : p.mesh.faces()) {
      auto it = p.mesh.cfv_iter(f);
      const Vec2d a = p.pattern(*it++), b = p.pattern(*it++), c = p.pattern(*it);
      if (orient2d(a, b, c) < 0) ++pr.flippedTriangles;
    }
    if (pr.flippedTriangles > 0)
      rep.warnings.push_back("piece \"" + p.name + "\": " + std::to_string(pr.flippedTriangles) +
                             " flipped pattern triangle(s)");
    // The reader warns about the ratio (garment/area_ratio.h); the verdict is listed here.
    if (pr.area2d <= 0) rep.warnings.push_back("piece \"" + p.name + "\": pattern area is not positive");
    pr.areaVerdict = areaRatioVerdictName(checkAreaRatio(pr.areaRatio).verdict);
    pr.mirrored = p.patternMirrored;
    if (p.patternMirrored) rep.mirroredPieces.push_back(p.name);
    rep.pieces.push_back(std::move(pr));
  }

  auto addSeam = [&](SeamReport sr) {
    if (sr.sides.size() == 2) {
      sr.asymmetry2d = relDiff(sr.sides[0].length2d, sr.sides[1].length2d);
      sr.asymmetry3d = relDiff(sr.sides[0].length3d, sr.sides[1].length3d);
      if (sr.asymmetry3d > opt.asymmetry3dLimit)
        rep.warnings.push_back(sr.name + ": sides differ by " + fmt("%.2f", 100 * sr.asymmetry3d) +
                               "% in 3D length (sewn sides should match)");
    }
    rep.seams.push_back(std::move(sr));
  };

  if (plan) {
    for (size_t oi = 0; oi < plan->operations.size(); ++oi) {
      const auto& ro = plan->operations[oi];
      SeamReport sr;
      if (correspondence && oi < correspondence->size()) {
        sr.insertedA = (*correspondence)[oi].insertedA;
        sr.insertedB = (*correspondence)[oi].insertedB;
        sr.maxMove3d = (*correspondence)[oi].maxMove3d;
      }
      sr.name = ro.op.name;
      sr.kind = operationKindName(ro.op.kind);
      sr.type = ro.op.seamType;
      sr.variation = ro.op.variation;
      sr.stitch = ro.op.stitchType;
      sr.fromDefault = ro.fromDefault;
      for (const auto& side : ro.sides) sr.sides.push_back(sideReport(g, side));
      addSeam(std::move(sr));
    }
    for (int si : plan->uncoveredSeams) {
      const auto& s = g.seams[si];
      rep.warnings.push_back("detected seam " + std::to_string(si) + " (" + g.pieces[s.a.piece].name + " / " +
                             g.pieces[s.b.piece].name + ") is not covered by the plan");
    }
    for (const auto& w : plan->warnings) rep.warnings.push_back(w);
  } else {
    for (size_t si = 0; si < g.seams.size(); ++si) {
      SeamReport sr;
      sr.name = "detected seam " + std::to_string(si);
      sr.kind = "detected";
      sr.sides = {sideReport(g, {g.seams[si].a}), sideReport(g, {g.seams[si].b})};
      addSeam(std::move(sr));
    }
  }
  return rep;
}

void reportPatternMatch(InspectionReport& r, const Garment& g, const io::GarmentCodePattern& pattern,
                        const io::GarmentCodeMatch& match) {
  r.pattern = pattern.source;
  r.panels.clear();
  for (const auto& pm : match.panels) {
    PanelReport pr;
    pr.panel = pattern.panels[pm.panel].name;
    pr.piece = g.pieces[pm.piece].name;
    pr.rms = pm.placement.rms;
    pr.angleDeg = pm.placement.angle * 180.0 / M_PI;
    pr.reflected = pm.placement.reflected;
    r.panels.push_back(pr);
  }
  r.unmatchedPanels = match.unmatchedPanels;
  r.patternStitches = static_cast<int>(match.stitches.size());
  r.mappedStitches = static_cast<int>(std::count_if(match.stitches.begin(), match.stitches.end(),
                                                    [](const io::StitchMatch& s) { return s.mapped; }));
}

std::string inspectionText(const InspectionReport& r) {
  std::ostringstream o;
  o << "garment: " << r.garment << " (read in " << r.sourceUnit << ", reported in mm)\n";
  o << r.pieces.size() << " piece(s), " << r.seams.size() << " operation(s), " << r.detectedSeams
    << " detected seam(s)\n";
  if (!r.piecesFoundBy.empty()) o << "pieces found: " << r.piecesFoundBy << "\n";
  if (!r.mirroredPieces.empty()) {
    o << "mirrored (pattern mirrored to agree with its 3D faces):";
    for (const auto& n : r.mirroredPieces) o << " " << n;
    o << "\n";
  }
  o << "\npieces:\n";
  for (const auto& p : r.pieces) {
    o << "  " << p.name << ": " << p.vertices << " vertices, " << p.faces << " faces, area 2D "
      << fmt("%.1f", p.area2d) << " mm2, 3D " << fmt("%.1f", p.area3d) << " mm2, ratio " << fmt("%.4f", p.areaRatio);
    if (p.areaVerdict != "plausible") o << " (" << p.areaVerdict << ")";
    if (p.mirrored) o << ", mirrored";
    o << ", " << p.boundaryLoops << " boundary loop(s)";
    if (!p.loopLengths2d.empty()) o << " (outer " << fmt("%.1f", p.loopLengths2d.front()) << " mm)";
    o << "\n";
  }
  o << "\noperations, in construction order:\n";
  int step = 0;
  for (const auto& s : r.seams) {
    o << "  " << ++step << ". " << s.name << " [" << s.kind;
    if (!s.type.empty()) o << " " << s.type << " " << s.variation;
    if (s.stitch) o << ", stitch " << s.stitch;
    if (s.fromDefault) o << ", from default";
    o << "]\n";
    const char* label[] = {"A", "B"};
    for (size_t k = 0; k < s.sides.size(); ++k) {
      const auto& sd = s.sides[k];
      std::string pcs;
      for (const auto& p : sd.pieces) pcs += (pcs.empty() ? "" : "+") + p;
      o << "    side " << label[k] << ": " << pcs << ", " << sd.segments << " segments, 2D "
        << fmt("%.2f", sd.length2d) << " mm, 3D " << fmt("%.2f", sd.length3d) << " mm\n";
    }
    if (s.sides.size() == 2)
      o << "    asymmetry: 2D " << fmt("%.2f", 100 * s.asymmetry2d) << "%, 3D " << fmt("%.2f", 100 * s.asymmetry3d)
        << "%; resampling added " << s.insertedA << " + " << s.insertedB << " vertices (largest 3D move "
        << fmt("%.3g", s.maxMove3d) << " mm)\n";
  }
  if (!r.pattern.empty()) {
    o << "\nGarmentCode pattern " << r.pattern << ": " << r.panels.size() << " panel(s) matched, "
      << r.unmatchedPanels.size() << " unmatched; " << r.mappedStitches << " of " << r.patternStitches
      << " stitch(es) mapped\n";
    for (const auto& p : r.panels)
      o << "  " << p.panel << " -> " << p.piece << ": RMS " << fmt("%.3g", p.rms) << " mm, rotated "
        << fmt("%.1f", p.angleDeg) << " deg" << (p.reflected ? ", mirrored" : "") << "\n";
    for (const auto& p : r.unmatchedPanels) o << "  " << p << ": no piece\n";
  }
  if (r.resolution > 0)
    o << "\nfabric: about " << fmt("%.0f", r.estimatedBandNodes) << " nodes in the seam bands at the plan's "
      << fmt("%g", r.resolution) << " mm resolution\n";
  o << "\n" << r.warnings.size() << " warning(s)\n";
  for (const auto& w : r.warnings) o << "  warning: " << w << "\n";
  return o.str();
}

std::string inspectionJson(const InspectionReport& r) {
  nlohmann::json j;
  j["format"] = "trueseams/inspect/1";
  j["garment"] = r.garment;
  j["source_unit"] = r.sourceUnit;
  j["unit"] = "mm";
  j["detected_seams"] = r.detectedSeams;
  j["pieces_found_by"] = r.piecesFoundBy;
  j["mirrored_pieces"] = r.mirroredPieces;
  j["pieces"] = nlohmann::json::array();
  for (const auto& p : r.pieces)
    j["pieces"].push_back({{"name", p.name}, {"vertices", p.vertices}, {"faces", p.faces}, {"area_2d", p.area2d},
                           {"area_3d", p.area3d}, {"area_ratio", p.areaRatio}, {"area_verdict", p.areaVerdict},
                           {"mirrored", p.mirrored}, {"boundary_loops", p.boundaryLoops},
                           {"loop_lengths_2d", p.loopLengths2d}, {"flipped_triangles", p.flippedTriangles}});
  j["seams"] = nlohmann::json::array();
  for (const auto& s : r.seams) {
    nlohmann::json js = {{"name", s.name}, {"kind", s.kind}, {"type", s.type}, {"variation", s.variation},
                         {"stitch", s.stitch}, {"from_default", s.fromDefault}, {"asymmetry_2d", s.asymmetry2d},
                         {"asymmetry_3d", s.asymmetry3d}, {"inserted_a", s.insertedA},
                         {"inserted_b", s.insertedB}, {"max_move_3d", s.maxMove3d}};
    js["sides"] = nlohmann::json::array();
    for (const auto& sd : s.sides)
      js["sides"].push_back({{"pieces", sd.pieces}, {"chunks", sd.chunks}, {"segments", sd.segments},
                             {"length_2d", sd.length2d}, {"length_3d", sd.length3d}});
    j["seams"].push_back(std::move(js));
  }
  if (!r.pattern.empty()) {
    nlohmann::json panels = nlohmann::json::array();
    for (const auto& p : r.panels)
      panels.push_back({{"panel", p.panel}, {"piece", p.piece}, {"rms", p.rms}, {"angle_deg", p.angleDeg},
                        {"reflected", p.reflected}});
    j["pattern"] = {{"file", r.pattern}, {"panels", panels}, {"unmatched_panels", r.unmatchedPanels},
                    {"stitches", r.patternStitches}, {"mapped_stitches", r.mappedStitches}};
  }
  if (r.resolution > 0) j["fabric_estimate"] = {{"resolution", r.resolution}, {"band_nodes", std::llround(r.estimatedBandNodes)}};
  j["warnings"] = r.warnings;
  return j.dump(2) + "\n";
}

}  // namespace trueseams
