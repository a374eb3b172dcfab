#include "core_bridge.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <new>
#include <sstream>

#include "trueseams/garment/garment.h"
#include "trueseams/inspect/inspect.h"
#include "trueseams/inspect/inspect_job.h"
#include "trueseams/io/garment_assembly.h"
#include "trueseams/io/ply_reader.h"
#include "trueseams/pipeline/apply.h"
#include "trueseams/pipeline/frames.h"
#include "trueseams/pipeline/prepared_cache.h"
#include "trueseams/plan/load_job.h"
#include "trueseams/validate/cross_section.h"
#include "trueseams/validate/render.h"
#include "trueseams/validate/triangle_soup.h"
#include "trueseams/validate/validation.h"

namespace trueseams::plugin {
namespace {

void report(const ProgressFn& progress, int percent, const std::string& what) {
  if (progress) progress(percent, what);
}

std::vector<std::string> splitLines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

// Runs `body` and turns anything it throws into a one-line Status: no exception may
// leave the bridge into MeshLab (or, through PyMeshLab, into Python).
template <class Body>
BridgeResult guarded(const std::string& what, Body&& body) {
  BridgeResult result;
  try {
    body(result);
  } catch (const std::bad_alloc&) {
    result.status = Status::failure(ExitCode::Internal, what + ": out of memory");
  } catch (const std::exception& e) {
    result.status = Status::failure(ExitCode::Internal, what + ": internal error (a TrueSeams bug): " + e.what());
  }
  return result;
}

// A MeshLab layer is what MeshLab's PLY importer made of a PLY file, so it goes through
// the core's own PLY-to-soup step: the wedge texcoord sharing rule (same vertex, same
// exact (u, v) = same pattern vertex) is then the CLI's, not a second copy of it.
io::PlyData plyDataFromArrays(const MeshArrays& mesh) {
  io::PlyData ply;
  ply.positions.reserve(mesh.positions.size());
  for (const auto& p : mesh.positions) ply.positions.push_back(Vec3d(p[0], p[1], p[2]));
  for (const auto& t : mesh.vertexTexcoords) ply.vertexTexcoords.push_back(Vec2d(t[0], t[1]));
  ply.triangles = mesh.triangles;
  for (const auto& w : mesh.wedgeTexcoords)
    ply.wedgeTexcoords.push_back(
        {Vec2d(w[0][0], w[0][1]), Vec2d(w[1][0], w[1][1]), Vec2d(w[2][0], w[2][1])});
  ply.faceIndex = mesh.faceIndex;
  return ply;
}

// Garment from the layer, in mm. On failure `status` says why and `out` is untouched.
Status garmentFromArrays(const MeshArrays& mesh, Unit unit, io::GarmentLayout layout, Garment& out) {
  const io::GarmentSoup soup = io::soupFromPly(plyDataFromArrays(mesh), mesh.name);
  io::AssemblyOptions options;
  options.layout = layout;
  options.unitScale = millimetresPer(unit);
  Garment g;
  Status s = io::assembleGarment(soup, options, g);
  if (!s.ok()) return s;
  g.sourceUnit = unit;
  out = std::move(g);
  return Status::success();
}

std::array<unsigned char, 3> rgb(const Color& c) {
  std::array<unsigned char, 3> out{};
  for (int k = 0; k < 3; ++k)
    out[k] = static_cast<unsigned char>(std::lround(std::clamp(c[k], 0.0, 1.0) * 255.0));
  return out;
}

// The lifted fabric as one layer (see ApplyOutcome::fabric). LiftedFabric::positions is
// indexed like PreparedFabric::nodes, piece after piece from nodeOffset.
// `drape`: the garment `lf` was lifted onto (pf.garment, or a frame's drape of it).
bool fabricArrays(const Job& job, const PreparedFabric& pf, const Garment& drape, const LiftedFabric& lf, MeshArrays& out) {
  MeshArrays m;
  m.name = "fabric";
  if (job.plan.fabrics.empty()) return false;
  for (size_t pi = 0; pi < pf.fabric.size(); ++pi) {
    const FabricMesh& fm = pf.fabric[pi];
    if (pi >= pf.nodeOffset.size() || pi >= pf.garment.pieces.size() || pi >= drape.pieces.size()) return false;
    const size_t offset = static_cast<size_t>(pf.nodeOffset[pi]);
    if (offset + fm.positions.size() > lf.positions.size() || offset + fm.positions.size() > pf.nodes.size() ||
        fm.height.size() != fm.positions.size())
      return false;
    const Piece& piece = drape.pieces[pi];
    const Fabric& fab = job.plan.fabrics[std::clamp(piece.fabric, 0, int(job.plan.fabrics.size()) - 1)];
    const int base = static_cast<int>(m.positions.size());
    for (size_t n = 0; n < fm.positions.size(); ++n) {
      const Vec3d& p = lf.positions[offset + n];
      m.positions.push_back({p[0], p[1], p[2]});
      m.vertexQuality.push_back(double(pi));
      m.vertexColor.push_back(rgb(fab.right));
    }
    for (const auto& t : fm.triangles) {
      m.triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
      std::array<std::array<double, 2>, 3> uv{};
      for (int k = 0; k < 3; ++k) uv[k] = {fm.positions[t[k]][0], fm.positions[t[k]][1]};
      m.wedgeTexcoords.push_back(uv);
      m.faceIndex.push_back(static_cast<int>(m.faceIndex.size()));
      // Layer index: the fold stacks whole thicknesses (§5.1: h' = h + layers x T), so the
      // mean height in thicknesses, rounded, says which layer of the stack the face is.
      const double h = (fm.height[t[0]] + fm.height[t[1]] + fm.height[t[2]]) / 3.0;
      m.faceQuality.push_back(double(std::lround(h / fab.thickness)));
      // Side seen from outside: the lifted face against the garment's own normal at the
      // face's support. A fold turns the fabric over (180° turn of the profile path), so
      // there the wrong side faces out.
      const Vec3d& a = lf.positions[offset + t[0]];
      const Vec3d& b = lf.positions[offset + t[1]];
      const Vec3d& c = lf.positions[offset + t[2]];
      const Vec3d faceNormal = (b - a) % (c - a);
      const lift::FabricNodeSupport& s = pf.nodes[offset + t[0]];
      bool turned = false;
      if (s.piece >= 0 && s.piece < int(drape.pieces.size())) {
        const TriMesh& gm = drape.pieces[s.piece].mesh;
        if (s.face >= 0 && s.face < int(gm.n_faces()))
          turned = (faceNormal | gm.calc_face_normal(gm.face_handle(s.face))) < 0;
      }
      m.faceColor.push_back(rgb(turned ? fab.wrong : fab.right));
    }
  }
  out = std::move(m);
  return true;
}

validate::TriangleSoup soupFromArrays(const MeshArrays& mesh) {
  validate::TriangleSoup soup;
  soup.points = mesh.positions;
  soup.faces.reserve(mesh.triangles.size());
  for (const auto& t : mesh.triangles)
    soup.faces.push_back({std::uint32_t(t[0]), std::uint32_t(t[1]), std::uint32_t(t[2])});
  // A TrueSeams fabric layer carries its piece as vertex quality: pieces then count as
  // components for "between components" even where they touch.
  if (mesh.vertexQuality.size() == mesh.positions.size() && !mesh.positions.empty()) {
    soup.vertexPiece.reserve(mesh.positions.size());
    for (double q : mesh.vertexQuality) soup.vertexPiece.push_back(std::int32_t(std::lround(q)));
  }
  soup.format = "meshlab layer";
  return soup;
}

Status checkTriangles(const MeshArrays& mesh) {
  if (mesh.triangles.empty())
    return Status::failure(ExitCode::BadInput, "layer '" + mesh.name + "' has no faces");
  for (size_t f = 0; f < mesh.triangles.size(); ++f)
    for (int k = 0; k < 3; ++k)
      if (mesh.triangles[f][k] < 0 || size_t(mesh.triangles[f][k]) >= mesh.positions.size())
        return Status::failure(ExitCode::BadInput, "layer '" + mesh.name + "': face " + std::to_string(f) +
                                                       " uses vertex " + std::to_string(mesh.triangles[f][k]) +
                                                       ", the layer has " + std::to_string(mesh.positions.size()));
  return Status::success();
}

// A layer as a plan's drape: its positions, after checking its faces.
Status drapeFrom(const MeshArrays& mesh, std::vector<Vec3d>& positions) {
  Status s = checkTriangles(mesh);
  if (!s.ok()) return s;
  positions.reserve(mesh.positions.size());
  for (const auto& p : mesh.positions) positions.push_back(Vec3d(p[0], p[1], p[2]));
  return s;
}

// The core names the plan's mesh file when a drape has other vertices; say which layer.
Status namingLayer(Status st, const MeshArrays& layer) {
  if (st.message.find("the draped mesh has") != std::string::npos) st.message += " (current layer '" + layer.name + "')";
  return st;
}

// The layer as the validator's mesh, after checking its indices; BadInput naming the layer.
Status layerSoup(const MeshArrays& mesh, validate::TriangleSoup& soup) {
  Status s = checkTriangles(mesh);
  if (s.ok()) soup = soupFromArrays(mesh);
  return s;
}

// validateMesh on the layer; its failure names the layer.
Status validateLayer(const MeshArrays& mesh, const validate::TriangleSoup& soup, const validate::ValidationOptions& vo,
                     validate::ValidationResult& vr) {
  vr = validate::validateMesh(soup, vo);
  if (vr.status.ok()) return vr.status;
  return Status::failure(vr.status.code, "layer '" + mesh.name + "': " + vr.status.message);
}

std::string shortNumber(double v) {
  std::ostringstream out;
  out << v;
  return out.str();
}

std::string fileStem(const std::string& path) { return std::filesystem::path(path).stem().string(); }

}  // namespace

Status parseLengthOverride(const std::string& name, const std::string& text, double& value) {
  const auto first = text.find_first_not_of(" \t");
  if (first == std::string::npos) {
    value = 0;
    return Status::success();
  }
  const std::string t = text.substr(first, text.find_last_not_of(" \t") - first + 1);
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(t.c_str(), &end);
  if (end != t.c_str() + t.size() || errno == ERANGE || !std::isfinite(v) || !(v > 0))
    return Status::failure(ExitCode::BadInput, "parameter '" + name + "': '" + t +
                                                   "' is not a length in mm > 0 (leave it empty for the plan's)");
  value = v;
  return Status::success();
}

BridgeResult applyPlan(const ApplyRequest& request, ApplyOutcome* outcome, const ProgressFn& progress) {
  const std::string& planPath = request.planPath;
  return guarded(planPath.empty() ? "apply" : planPath, [&](BridgeResult& result) {
    if (planPath.empty()) {
      result.status = Status::failure(ExitCode::BadInput, "parameter 'plan': no plan file given (a trueseams/1 plan JSON; in MeshLab's dialog, choose it with '...': a typed path is not kept)");
      return;
    }
    if (request.outDir.empty()) {
      result.status = Status::failure(ExitCode::BadInput, "parameter 'outdir': no output folder given");
      return;
    }
    double resolution = 0, thickness = 0;
    result.status = parseLengthOverride("resolution", request.resolution, resolution);
    if (result.status.ok()) result.status = parseLengthOverride("thickness", request.thickness, thickness);
    if (!result.status.ok()) return;

    report(progress, 2, "TrueSeams: loading the plan and its garment");
    std::vector<Vec3d> drapePositions;
    if (request.drape && !(result.status = drapeFrom(*request.drape, drapePositions)).ok()) return;
    // A full run loads the drape in place of the file's positions. Reusing the 2D work, the
    // job is the plan's own garment (whose 2D work the cache keeps) and the drape is lifted
    // as a frame of it, as `trueseams apply --frames` does (pipeline/frames.h).
    JobLoadOptions lo;
    if (request.drape && !request.reuse2D) lo.drapedPositions = drapePositions;
    JobLoadResult jr = loadJob(planPath, lo);
    if (!jr.status.ok()) {
      result.status = request.drape ? namingLayer(jr.status, *request.drape) : jr.status;
      return;
    }
    Job& job = jr.job;
    if (resolution > 0) job.plan.resolution = resolution;
    if (thickness > 0)
      for (Fabric& f : job.plan.fabrics) f.thickness = thickness;

    ApplyOptions options;  // the CLI's defaults; the plan carries the rest
    options.stitch = request.stitches;
    // The stages of pipeline/apply.h end one after the other: each moves the bar by a step
    // (10 % to 90 %), and the long ones move it within their step as their units finish
    // (the core calls on this thread, so MeshLab's callback may repaint).
    int stagesDone = 0;
    options.onStage = [&](const StageTiming& st) {
      ++stagesDone;
      report(progress, std::min(90, 10 + 10 * stagesDone), "TrueSeams: " + st.stage + " done");
    };
    options.onProgress = [&](const Progress& p) {
      // Iterations have no known total: approach the step's end without reaching it.
      const double fraction = p.total > 0 ? double(p.done) / double(p.total) : double(p.done) / double(p.done + 8);
      const std::string units = p.total > 0 ? std::to_string(p.done) + " of " + std::to_string(p.total)
                                            : "iteration " + std::to_string(p.done);
      report(progress, std::min(90, 10 + 10 * stagesDone + static_cast<int>(9.0 * fraction)),
             "TrueSeams: " + p.stage + " (" + units + ")");
    };
    // A frame is checked against the garment file before any work, as `apply --frames` does.
    FrameDrape frame;
    if (request.reuse2D && request.drape) {
      FrameReference reference;
      if (!(result.status = readFrameReference(job, reference)).ok()) return;
      frame.path = "layer '" + request.drape->name + "'";
      frame.positions = std::move(drapePositions);
      if (!(result.status = checkFrame(frame, {}, reference)).ok()) return;
    }
    report(progress, 10, "TrueSeams: cutting, meshing and folding the fabric (2D)");
    PreparedFabric pf;
    std::vector<std::string> cacheLines;
    if (request.reuse2D) {
      const std::string cachePath =
          request.cacheFile.empty() ? (std::filesystem::path(request.outDir) / "prepared.tscache").string() : request.cacheFile;
      CachedPreparation cp = prepareCached(job, options, cachePath);
      pf = std::move(cp.prepared);
      if (cp.used)
        cacheLines.push_back("2D work reused from " + cachePath + " (" + std::to_string(cp.load.bytes) + " bytes, read in " +
                             shortNumber(cp.readSeconds) + " s)");
      else if (cp.checked && pf.status.ok())
        cacheLines.push_back("2D work prepared (cache " + std::string(cacheStateName(cp.load.state)) +
                             (cp.load.reason.empty() ? "" : ": " + cp.load.reason) + ")" +
                             (cp.written.ok() ? ", kept in " + cachePath : "; warning: not kept: " + cp.written.message));
    } else {
      pf = prepareFabric(job, options);
    }
    if (!pf.status.ok()) {
      result.status = pf.status;
      return;
    }
    report(progress, std::min(90, 10 + 10 * stagesDone), "TrueSeams: lifting the fabric onto the garment (3D)");
    LiftedFabric lf;
    Garment frameDrape;  // the drape lifted as a frame (reuse2D)
    const Garment* drape = &pf.garment;
    std::string framePath;
    if (request.reuse2D && request.drape) {
      LiftedFrame lfr = liftFrame(job, pf, frame, options);
      if (!lfr.status.ok()) {
        result.status = lfr.status;  // names the layer (frame.path)
        return;
      }
      lf = std::move(lfr.lifted);
      frameDrape = std::move(lfr.drape);
      drape = &frameDrape;
      framePath = request.drape->name;
    } else {
      lf = liftFabric(pf, options);
    }
    if (!lf.status.ok()) {
      result.status = lf.status;
      return;
    }
    ApplyOutcome made;
    const bool haveLayer = outcome && fabricArrays(job, pf, *drape, lf, made.fabric);
    report(progress, 92, "TrueSeams: writing " + request.outDir);
    result.status = writeApplyOutputs(request.outDir, job, pf, lf, {}, false, framePath);
    if (!result.status.ok()) return;
    result.lines.insert(result.lines.end(), cacheLines.begin(), cacheLines.end());
    for (const auto& m : pf.fabric) made.nodes += m.positions.size();
    made.pieces = pf.garment.pieces.size();
    made.layerName = fileStem(planPath) + " fabric";
    made.threadsLayerName = fileStem(planPath) + " threads";
    made.threads.name = made.threadsLayerName;
    for (size_t t = 0; t < lf.threads.size() && t < pf.stitching.threads.size(); ++t) {
      const std::array<unsigned char, 3> colour = rgb(pf.stitching.threads[t].colour);
      for (const auto& [from, to] : stitch::keptRuns(lf.threadClearance.kept, t, lf.threads[t].size())) {
        const int first = static_cast<int>(made.threads.positions.size());
        for (int i = from; i < to; ++i) {
          const Vec3d& p = lf.threads[t][i];
          made.threads.positions.push_back({p[0], p[1], p[2]});
          made.threads.vertexColor.push_back(colour);
        }
        for (int k = first + 1; k < static_cast<int>(made.threads.positions.size()); ++k) made.threads.edges.push_back({k - 1, k});
      }
    }
    result.lines.push_back("wrote " + request.outDir + "/fabric.ply, fabric.obj, rest_angles.txt, report.json: " +
                           std::to_string(made.pieces) + " pieces, " + std::to_string(made.nodes) + " fabric nodes");
    if (resolution > 0) result.lines.push_back("resolution " + shortNumber(resolution) + " mm (parameter, not the plan's)");
    if (thickness > 0) result.lines.push_back("thickness " + shortNumber(thickness) + " mm for every fabric (parameter, not the plan's)");
    if (request.drape) result.lines.push_back("draped garment: layer '" + request.drape->name + "'");
    for (const auto& w : job.warnings) result.lines.push_back("warning: " + w);
    for (const auto& op : pf.sewing.operations)
      for (const auto& w : op.warnings) result.lines.push_back("warning: " + w);
    for (const auto& w : liftWarnings(lf)) result.lines.push_back("warning: " + w);
    if (outcome) {
      if (!haveLayer) {
        made.fabric = MeshArrays{};
        result.lines.push_back("warning: the fabric could not be shown as a layer (inconsistent node counts)");
      }
      *outcome = std::move(made);
    }
    report(progress, 100, "TrueSeams: apply done");
  });
}

BridgeResult inspectMeshArrays(const MeshArrays& mesh, Unit unit, io::GarmentLayout layout, const ProgressFn& progress) {
  return guarded(mesh.name, [&](BridgeResult& result) {
    report(progress, 10, "TrueSeams: reading the pattern from the texture coordinates");
    Garment garment;
    result.status = garmentFromArrays(mesh, unit, layout, garment);
    if (!result.status.ok()) return;
    report(progress, 60, "TrueSeams: inspecting pieces and seams");
    const InspectionReport rep = inspectGarment(garment);
    result.lines = splitLines(inspectionText(rep));
    report(progress, 100, "TrueSeams: inspection done");
  });
}

BridgeResult inspectLayerWithPlan(const MeshArrays& mesh, const std::string& planPath, const ProgressFn& progress) {
  return guarded(planPath, [&](BridgeResult& result) {
    report(progress, 10, "TrueSeams: loading the plan with the layer as its drape");
    JobLoadOptions lo;
    if (!(result.status = drapeFrom(mesh, lo.drapedPositions)).ok()) return;
    JobLoadResult jr = loadJob(planPath, lo);
    if (!jr.status.ok()) {
      result.status = namingLayer(jr.status, mesh);
      return;
    }
    report(progress, 60, "TrueSeams: inspecting pieces and seams");
    const InspectionReport rep = inspectJob(jr.job);
    result.lines = splitLines(inspectionText(rep));
    result.lines.push_back("draped garment: layer '" + mesh.name + "'");
    report(progress, 100, "TrueSeams: inspection done");
  });
}

BridgeResult selectSelfIntersections(const MeshArrays& mesh, const SelectionRequest& request,
                                     SelectionOutcome& outcome, const ProgressFn& progress) {
  return guarded(mesh.name, [&](BridgeResult& result) {
    if (!(request.clearance >= 0) || !std::isfinite(request.clearance)) {
      result.status = Status::failure(ExitCode::BadInput, "parameter 'clearance': must be a distance >= 0 (0 = exact intersections only)");
      return;
    }
    validate::TriangleSoup soup;
    result.status = layerSoup(mesh, soup);
    if (!result.status.ok()) return;
    validate::ValidationOptions vo;
    vo.clearance = request.clearance;  // 0 disables the near-contact pass
    vo.maxOffenders = 1;
    vo.progress = [&](const char* stage, double fraction) {
      report(progress, int(std::lround(100 * std::clamp(fraction, 0.0, 1.0))), std::string("TrueSeams: ") + stage);
    };
    validate::ValidationResult vr;
    result.status = validateLayer(mesh, soup, vo, vr);
    if (!result.status.ok()) return;
    SelectionOutcome out;
    out.selected.assign(mesh.triangles.size(), 0);
    for (size_t f = 0; f < out.selected.size(); ++f) {
      const bool hit = (f < vr.faceIntersects.size() && vr.faceIntersects[f]) ||
                       (request.clearance > 0 && f < vr.faceNearContact.size() && vr.faceNearContact[f]);
      out.selected[f] = hit ? 1 : 0;
      out.selectedFaces += hit ? 1 : 0;
    }
    out.intersectingPairs = vr.intersectingPairs;
    out.intersectingPairsBetweenComponents = vr.intersectingPairsBetweenComponents;
    out.nearContactPairs = vr.nearContactPairs;
    out.components = vr.components;
    std::ostringstream line;
    line << "selected " << out.selectedFaces << " of " << mesh.triangles.size() << " faces: " << out.intersectingPairs
         << " intersecting pairs (" << out.intersectingPairsBetweenComponents << " between components, "
         << out.components << " components)";
    if (request.clearance > 0) line << ", " << out.nearContactPairs << " near-contact pairs closer than " << request.clearance;
    result.lines.push_back(line.str());
    outcome = std::move(out);
  });
}

BridgeResult drawCrossSection(const MeshArrays& mesh, const SectionRequest& request, std::string& picturePath,
                              const ProgressFn& progress) {
  return guarded(mesh.name, [&](BridgeResult& result) {
    if (!(request.radius > 0) || !(request.thickness > 0)) {
      result.status = Status::failure(ExitCode::BadInput, "parameters 'radius' and 'thickness' must be > 0");
      return;
    }
    if (request.outDir.empty()) {
      result.status = Status::failure(ExitCode::BadInput, "parameter 'outdir': no output folder given");
      return;
    }
    validate::TriangleSoup soup;
    result.status = layerSoup(mesh, soup);
    if (!result.status.ok()) return;
    validate::ValidationOptions vo;
    vo.thickness = request.thickness;
    vo.maxOffenders = 1;
    validate::ValidationResult vr;
    validate::RenderOptions ro;
    ro.views = false;
    ro.closeups = 0;
    ro.thickness = request.thickness;
    ro.sectionRadius = request.radius;
    if (request.atWorstIntersection) {
      // The renderer's automatic section: first intersection, else closest near-contact,
      // else the mesh centre; it needs the validator's findings.
      report(progress, 10, "TrueSeams: finding the worst intersection");
      result.status = validateLayer(mesh, soup, vo, vr);
      if (!result.status.ok()) return;
      ro.autoSection = true;
    } else {
      for (double c : request.point)
        if (!std::isfinite(c)) {
          result.status = Status::failure(ExitCode::BadInput, "parameter 'point': not a finite point");
          return;
        }
      ro.sections.push_back(validate::sectionAcrossNearestBoundary(soup, request.point, "at the picked point"));
      ro.autoSection = false;
    }
    std::error_code ec;
    std::filesystem::create_directories(request.outDir, ec);
    if (ec) {
      result.status = Status::failure(ExitCode::WriteFailed, request.outDir + ": cannot create the folder: " + ec.message());
      return;
    }
    report(progress, 60, "TrueSeams: drawing the cross-section");
    const validate::RenderOutcome ren = validate::renderImages(soup, vr, ro, request.outDir);
    if (ren.status != "ok") {
      result.status = Status::failure(ren.status == "failed" ? ExitCode::WriteFailed : ExitCode::BadInput,
                                      "cross-section: " + ren.message);
      return;
    }
    for (const auto& img : ren.images)
      if (img.kind == "section") {
        picturePath = (std::filesystem::path(request.outDir) / img.file).string();
        result.lines.push_back("wrote " + picturePath + ": " + img.caption);
        break;
      }
    if (picturePath.empty()) result.status = Status::failure(ExitCode::Internal, "cross-section: the renderer drew no section");
    report(progress, 100, "TrueSeams: cross-section done");
  });
}

}  // namespace trueseams::plugin
