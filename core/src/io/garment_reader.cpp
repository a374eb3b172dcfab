#include "trueseams/io/garment_reader.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>

#include "trueseams/io/obj_reader.h"
#include "trueseams/io/ply_reader.h"
#include "trueseams/util/atomic_file.h"

namespace trueseams::io {
namespace {

std::string lowerExtension(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  const size_t dot = path.find_last_of('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
  std::string ext = path.substr(dot + 1);
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext;
}

}  // namespace

GarmentReadResult readGarmentFromMemory(std::string_view bytes, const std::string& filename,
                                        const GarmentReadOptions& options) {
  GarmentReadResult r;
  const std::string ext = lowerExtension(filename);
  GarmentSoup soup;
  std::optional<Unit> fileUnit;
  std::vector<std::string> parseWarnings;
  if (ext == "obj") {
    ObjData obj;
    r.status = parseObj(bytes, filename, obj);
    if (!r.status.ok()) return r;
    fileUnit = obj.unit;
    parseWarnings = std::move(obj.warnings);
    soup = soupFromObj(obj, filename);
  } else if (ext == "ply") {
    PlyData ply;
    r.status = parsePly(bytes, filename, ply);
    if (!r.status.ok()) return r;
    fileUnit = ply.unit;
    parseWarnings = std::move(ply.warnings);
    soup = soupFromPly(ply, filename);
  } else {
    r.status = Status::failure(ExitCode::BadInput,
                               formatLocated(filename, "", "unknown garment file extension '" +
                                                               (ext.empty() ? std::string("(none)") : "." + ext) +
                                                               "', expected .obj or .ply"));
    return r;
  }
  if (!options.drapedPositions.empty()) {
    // Only the 3D drape is replaced: same vertices, same order, or the faces would point
    // at the wrong places. A silent mismatch would sew the wrong garment.
    if (options.drapedPositions.size() != soup.positions.size()) {
      r.status = Status::failure(
          ExitCode::BadInput,
          formatLocated(filename, "", "the draped mesh has " + std::to_string(options.drapedPositions.size()) +
                                          " vertices, this garment file has " + std::to_string(soup.positions.size()) +
                                          "; the drape must have the same vertices in the same order"));
      return r;
    }
    soup.positions = options.drapedPositions;
  }
  Unit unit = Unit::Millimetre;
  bool assumed = false;
  if (options.unit) unit = *options.unit;
  else if (fileUnit) unit = *fileUnit;
  else assumed = true;
  AssemblyOptions ao;
  ao.layout = options.layout;
  ao.unitScale = millimetresPer(unit);
  // A drape's own vertex, not the file's line the faces name (which points at the file's
  // drape): finite in the file's unit and in millimetres (1e308 cm is not).
  for (size_t v = 0; v < options.drapedPositions.size(); ++v) {
    const Vec3d mm = options.drapedPositions[v] * ao.unitScale;
    if (std::isfinite(mm[0]) && std::isfinite(mm[1]) && std::isfinite(mm[2])) continue;
    const Vec3d& p = options.drapedPositions[v];
    char at[160];
    std::snprintf(at, sizeof at, "(%g, %g, %g)", p[0], p[1], p[2]);
    r.status = Status::failure(ExitCode::BadInput,
                               formatLocated(filename, "", "the draped mesh's vertex " + std::to_string(v + 1) + " at " + at + " " +
                                                               unitName(unit) + " is not a finite position in millimetres"));
    return r;
  }
  ao.weldTolerance = options.weldTolerance;
  Garment g;
  r.status = assembleGarment(soup, ao, g, &r.info);
  if (!r.status.ok()) return r;
  g.sourceUnit = unit;
  std::vector<std::string> w = std::move(parseWarnings);
  if (assumed) w.push_back(filename + ": the file states no unit; assuming millimetres (set the unit to override)");
  w.insert(w.end(), g.warnings.begin(), g.warnings.end());
  g.warnings = std::move(w);
  r.garment = std::move(g);
  return r;
}

GarmentReadResult readGarment(const std::string& path, const GarmentReadOptions& options) {
  GarmentReadResult r;
  const std::string ext = lowerExtension(path);
  if (ext != "obj" && ext != "ply") return readGarmentFromMemory({}, path, options);  // the extension error
  std::string bytes;
  r.status = readFileToString(path, bytes);
  if (!r.status.ok()) return r;
  return readGarmentFromMemory(bytes, path, options);
}

}  // namespace trueseams::io
