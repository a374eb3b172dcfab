#include "trueseams/plan/load_job.h"

#include <cstdlib>
#include <filesystem>
#include <limits>

#include "trueseams/io/garment_reader.h"
#include "trueseams/io/garmentcode.h"
#include "trueseams/plan/plan_reader.h"

namespace trueseams {

std::string garmentSizeNote(const Garment& garment) {
  const double inf = std::numeric_limits<double>::infinity();
  Vec3d lo(inf, inf, inf), hi(-inf, -inf, -inf);
  for (const Piece& p : garment.pieces)
    for (auto v : p.mesh.vertices()) {
      lo.minimize(p.mesh.point(v));
      hi.maximize(p.mesh.point(v));
    }
  if (!(hi[0] >= lo[0])) return "";
  const double across = (hi - lo).norm();
  if (across <= 1e4 && across >= 50) return "";
  return "the garment is " + shortLength(across / 1000) + " m across, its mesh read in " + unitName(garment.sourceUnit) +
         " (garments are 0.1 to 3 m): is that the mesh's unit?";
}

JobLoadResult loadJob(const std::string& planPath, const JobLoadOptions& options) {
  JobLoadResult out;
  if (!defaultCatalogStatus().ok()) {
    out.status = defaultCatalogStatus();
    return out;
  }
  PlanReadResult pr = readPlan(planPath);
  if (!pr.status.ok()) {
    out.status = pr.status;
    return out;
  }
  Job job;
  job.plan = std::move(pr.plan);

  // A plan copied away from its garment (the commonest first error) is told by the plan's
  // key, not only by a path the user never wrote in that form.
  for (const auto& [file, key] : {std::pair<const std::string&, const char*>{job.plan.meshPath, "/garment/mesh"},
                                  {job.plan.patternPath, "/garment/pattern"}}) {
    std::error_code ec;
    if (file.empty() || std::filesystem::exists(file, ec)) continue;
    out.status = Status::failure(ExitCode::BadInput,
                                 formatLocated(job.plan.path, key, "no file " + file +
                                                                       " (a relative path is taken from the plan's folder)"));
    return out;
  }
  io::GarmentReadOptions ro;
  ro.unit = job.plan.meshUnit;
  ro.layout = job.plan.layout;
  ro.weldTolerance = job.plan.weldTolerance;
  ro.drapedPositions = options.drapedPositions;
  io::GarmentReadResult gr = io::readGarment(job.plan.meshPath, ro);
  if (!gr.status.ok()) {
    out.status = gr.status;
    return out;
  }
  job.garment = std::move(gr.garment);
  job.warnings = job.garment.warnings;
  if (const std::string note = garmentSizeNote(job.garment); !note.empty())
    job.warnings.push_back(formatLocated(job.plan.path, "/garment/mesh_units", note));

  const PatternStitchRanges* stitches = nullptr;
  if (!job.plan.patternPath.empty()) {
    io::GarmentCodePattern pattern;
    Status st = io::readGarmentCode(job.plan.patternPath, pattern);
    if (!st.ok()) {
      out.status = st;
      return out;
    }
    io::GarmentCodeMatch match = io::matchGarmentCode(job.garment, pattern);
    job.unmatchedPanels = match.unmatchedPanels;
    for (const auto& p : match.unmatchedPanels) job.warnings.push_back("GarmentCode panel \"" + p + "\" matched no piece");
    for (const auto& p : match.unmatchedPieces) job.warnings.push_back("piece \"" + p + "\" matched no GarmentCode panel");
    for (const auto& w : match.warnings) job.warnings.push_back(w);
    // A matched piece takes its panel's name (readers can only number vt islands), unless
    // the plan addresses pieces by the mesh's own names or a name would repeat.
    for (const auto& pm : match.panels) {
      const std::string& panelName = pattern.panels[pm.panel].name;
      Piece& piece = job.garment.pieces[pm.piece];
      if (piece.name == panelName || job.garment.findPiece(panelName) >= 0) continue;
      if (job.plan.pieceFabric.count(piece.name)) continue;
      piece.name = panelName;
    }
    for (const auto& s : match.stitches) {
      std::array<BoundaryRange, 2> sides{s.a, s.b};
      if (!s.mapped) sides = {BoundaryRange{}, BoundaryRange{}};
      job.patternStitches.push_back(sides);
    }
    for (const auto& pm : match.panels) job.patternEdges[pattern.panels[pm.panel].name] = pm.edges;
    job.pattern = std::move(pattern);
    job.patternMatch = std::move(match);
    stitches = &job.patternStitches;
  }

  for (const auto& [name, fabric] : job.plan.pieceFabric) {
    const int pi = job.garment.findPiece(name);
    if (pi < 0) {
      std::string names;
      for (const auto& p : job.garment.pieces) names += (names.empty() ? "" : ", ") + p.name;
      out.status = Status::failure(ExitCode::BadInput, formatLocated(job.plan.path, "/pieces/" + name,
                                                                     "no such piece in " + job.garment.source +
                                                                         " (pieces: " + names + ")"));
      return out;
    }
    job.garment.pieces[pi].fabric = fabric;
  }

  job.resolved = resolvePlan(job.plan, job.garment, stitches, {}, stitches ? &job.patternEdges : nullptr);
  if (!job.resolved.status.ok()) {
    out.status = job.resolved.status;
    return out;
  }
  for (const auto& w : job.resolved.warnings) job.warnings.push_back(w);

  job.correspondence.resize(job.resolved.operations.size());
  if (options.resample) {
    std::vector<SeamSides> seams;
    std::vector<size_t> seamOps;
    for (size_t i = 0; i < job.resolved.operations.size(); ++i) {
      const auto& ro = job.resolved.operations[i];
      if (ro.op.kind != OperationKind::Seam) continue;
      seams.push_back(SeamSides{ro.sides[0], ro.sides[1]});
      seamOps.push_back(i);
    }
    AllCorrespondenceResult cr = resampleAllSeams(job.garment, seams);
    if (!cr.status.ok()) {
      // "seam <k>: ..." -> the operation's plan path.
      std::string msg = cr.status.message;
      const size_t colon = msg.find(": ");
      int k = -1;
      if (msg.rfind("seam ", 0) == 0 && colon != std::string::npos) k = std::atoi(msg.c_str() + 5);
      const std::string where =
          k >= 0 && k < static_cast<int>(seamOps.size()) ? job.resolved.operations[seamOps[k]].op.jsonPath : "";
      out.status = Status::failure(ExitCode::BadInput,
                                   formatLocated(job.plan.path, where,
                                                 "cannot pair the seam's sides: " +
                                                     (colon != std::string::npos ? msg.substr(colon + 2) : msg)));
      return out;
    }
    for (size_t s = 0; s < seams.size(); ++s) {
      auto& ro = job.resolved.operations[seamOps[s]];
      ro.sides = {seams[s].a, seams[s].b};
      job.correspondence[seamOps[s]] = cr.seams[s];
    }
    // Hems keep pointing at the same boundary edges through the seams' insertions.
    for (auto& ro : job.resolved.operations) {
      if (ro.op.kind == OperationKind::Seam) continue;
      for (auto& side : ro.sides)
        for (auto& r : side)
          for (const auto& c : cr.seams)
            for (const auto& ins : c.insertions) shiftRange(r, ins);
    }
  }
  out.job = std::move(job);
  return out;
}

}  // namespace trueseams
