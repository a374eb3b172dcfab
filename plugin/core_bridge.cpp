#include "core_bridge.h"

#include <exception>
#include <new>
#include <sstream>

#include "trueseams/garment/garment.h"
#include "trueseams/inspect/inspect.h"
#include "trueseams/io/garment_assembly.h"
#include "trueseams/io/ply_reader.h"
#include "trueseams/pipeline/apply.h"
#include "trueseams/plan/load_job.h"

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

// Welded garment from the layer, in mm. On failure `status` says why and `out` is untouched.
Status garmentFromArrays(const MeshArrays& mesh, Unit unit, Garment& out) {
  const io::GarmentSoup soup = io::soupFromPly(plyDataFromArrays(mesh), mesh.name);
  io::AssemblyOptions options;
  // A MeshLab layer has no groups: pieces can only be its texcoord islands.
  options.layout = io::GarmentLayout::Welded;
  options.unitScale = millimetresPer(unit);
  Garment g;
  Status s = io::assembleGarment(soup, options, g);
  if (!s.ok()) return s;
  g.sourceUnit = unit;
  out = std::move(g);
  return Status::success();
}

// The lifted fabric as one layer: each piece's fabric mesh, its nodes at their lifted
// positions (LiftedFabric::positions is indexed like PreparedFabric::nodes).
bool fabricArrays(const PreparedFabric& pf, const LiftedFabric& lf, MeshArrays& out) {
  MeshArrays m;
  m.name = "fabric";
  for (size_t pi = 0; pi < pf.fabric.size(); ++pi) {
    const FabricMesh& fm = pf.fabric[pi];
    if (pi >= pf.nodeOffset.size()) return false;
    const size_t offset = static_cast<size_t>(pf.nodeOffset[pi]);
    if (offset + fm.positions.size() > lf.positions.size()) return false;
    const int base = static_cast<int>(m.positions.size());
    for (size_t n = 0; n < fm.positions.size(); ++n) {
      const Vec3d& p = lf.positions[offset + n];
      m.positions.push_back({p[0], p[1], p[2]});
    }
    for (const auto& t : fm.triangles) {
      m.triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
      std::array<std::array<double, 2>, 3> uv{};
      for (int k = 0; k < 3; ++k) uv[k] = {fm.positions[t[k]][0], fm.positions[t[k]][1]};
      m.wedgeTexcoords.push_back(uv);
      m.faceIndex.push_back(static_cast<int>(m.faceIndex.size()));
    }
  }
  out = std::move(m);
  return true;
}

}  // namespace

BridgeResult applyPlanFile(const std::string& planPath, const std::string& outDir, MeshArrays* fabric,
                           const ProgressFn& progress) {
  BridgeResult result;
  try {
    if (planPath.empty()) {
      result.status = Status::failure(ExitCode::BadInput, "parameter 'plan': no plan file given (a trueseams/1 plan JSON)");
      return result;
    }
    if (outDir.empty()) {
      result.status = Status::failure(ExitCode::BadInput, "parameter 'outdir': no output folder given");
      return result;
    }
    report(progress, 5, "TrueSeams: loading the plan and its garment");
    JobLoadResult jr = loadJob(planPath);
    if (!jr.status.ok()) {
      result.status = jr.status;
      return result;
    }
    const ApplyOptions options;  // the CLI's defaults; the plan carries the rest
    report(progress, 25, "TrueSeams: cutting and meshing the fabric (2D)");
    const PreparedFabric pf = prepareFabric(jr.job, options);
    if (!pf.status.ok()) {
      result.status = pf.status;
      return result;
    }
    report(progress, 60, "TrueSeams: lifting the fabric onto the garment (3D)");
    const LiftedFabric lf = liftFabric(pf, options);
    if (!lf.status.ok()) {
      result.status = lf.status;
      return result;
    }
    MeshArrays layer;
    const bool haveLayer = fabric && fabricArrays(pf, lf, layer);
    report(progress, 90, "TrueSeams: writing " + outDir);
    result.status = writeApplyOutputs(outDir, jr.job, pf, lf);
    if (!result.status.ok()) return result;
    size_t nodes = 0;
    for (const auto& m : pf.fabric) nodes += m.positions.size();
    result.lines.push_back("wrote " + outDir + "/fabric.ply, fabric.obj, rest_angles.txt, report.json: " +
                           std::to_string(pf.garment.pieces.size()) + " pieces, " + std::to_string(nodes) +
                           " fabric nodes");
    for (const auto& w : jr.job.warnings) result.lines.push_back("warning: " + w);
    if (!lf.normals.status.ok()) result.lines.push_back("warning: normal field: " + lf.normals.status.message);
    if (fabric) {
      if (haveLayer) *fabric = std::move(layer);
      else result.lines.push_back("warning: the fabric could not be shown as a layer (inconsistent node counts)");
    }
    report(progress, 100, "TrueSeams: apply done");
  } catch (const std::bad_alloc&) {
    result.status = Status::failure(ExitCode::Internal, planPath + ": out of memory while applying the plan");
  } catch (const std::exception& e) {
    result.status = Status::failure(ExitCode::Internal, planPath + ": internal error (a TrueSeams bug): " + e.what());
  }
  return result;
}

BridgeResult inspectMeshArrays(const MeshArrays& mesh, Unit unit, const ProgressFn& progress) {
  BridgeResult result;
  try {
    report(progress, 10, "TrueSeams: reading the pattern from the texture coordinates");
    Garment garment;
    result.status = garmentFromArrays(mesh, unit, garment);
    if (!result.status.ok()) return result;
    report(progress, 60, "TrueSeams: inspecting pieces and seams");
    const InspectionReport rep = inspectGarment(garment);
    result.lines = splitLines(inspectionText(rep));
    report(progress, 100, "TrueSeams: inspection done");
  } catch (const std::bad_alloc&) {
    result.status = Status::failure(ExitCode::Internal, mesh.name + ": out of memory while inspecting");
  } catch (const std::exception& e) {
    result.status = Status::failure(ExitCode::Internal,
                                    mesh.name + ": internal error (a TrueSeams bug): " + e.what());
  }
  return result;
}

}  // namespace trueseams::plugin
