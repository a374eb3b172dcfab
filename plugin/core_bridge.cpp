#include "core_bridge.h"

#include <exception>
#include <new>
#include <sstream>

#include "trueseams/garment/garment.h"
#include "trueseams/inspect/inspect.h"
#include "trueseams/io/garment_assembly.h"
#include "trueseams/io/ply_reader.h"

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

}  // namespace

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
