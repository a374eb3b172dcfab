#include "trueseams/plan/plan_writer.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include <nlohmann/json.hpp>

namespace trueseams {
namespace {

using nlohmann::ordered_json;

std::string hexColor(const Color& c) {
  char buf[8];
  auto b = [](double v) { return static_cast<int>(std::lround(std::clamp(v, 0.0, 1.0) * 255.0)); };
  std::snprintf(buf, sizeof buf, "#%02x%02x%02x", b(c[0]), b(c[1]), b(c[2]));
  return buf;
}

std::string relative(const std::string& path, const std::string& folder) {
  namespace fs = std::filesystem;
  if (folder.empty()) return path;
  std::error_code ec;
  const fs::path rel = fs::path(path).lexically_relative(fs::path(folder));
  return rel.empty() ? path : rel.string();
}

}  // namespace

std::string planToJson(const Plan& plan, const std::string& planFolder) {
  const double s = 1.0 / millimetresPer(plan.unit);
  auto pt = [&](const Vec2d& p) { return ordered_json::array({p[0] * s, p[1] * s}); };
  auto chunk = [&](const ChunkRef& c) {
    ordered_json j;
    switch (c.kind) {
      case ChunkRef::Kind::Points:
        j["piece"] = c.piece;
        j["from"] = pt(c.from);
        j["to"] = pt(c.to);
        if (c.loop >= 0) j["loop"] = c.loop;
        break;
      case ChunkRef::Kind::Loop:
        j["piece"] = c.piece;
        if (c.loop >= 0) j["loop"] = c.loop;
        break;
      case ChunkRef::Kind::Between:
        j["between"] = {c.piece, c.other};
        j["index"] = c.index;
        break;
      case ChunkRef::Kind::Stitch:
        j["pattern_stitch"] = c.stitch;
        j["side"] = c.side;
        break;
      case ChunkRef::Kind::PanelEdge:
        j["panel"] = c.piece;
        j["edge"] = c.edge;
        break;
    }
    return j;
  };
  auto seamFields = [&](const Operation& op, ordered_json& j) {
    j["type"] = op.seamType;
    if (!op.variation.empty()) j["variation"] = op.variation;  // empty: the type's first, as the reader reads it
    if (op.kind == OperationKind::PieceFold) return;
    j["stitch"] = op.stitchType;
    j["stitch_length"] = op.stitchLength * s;
    if (op.threadThickness > 0) j["thread_thickness"] = op.threadThickness * s;
    if (op.threadColour) j["thread_colour"] = *op.threadColour;
    j["allowance"] = {op.allowance[0] * s, op.allowance[1] * s};
  };

  ordered_json j;
  j["format"] = "trueseams/1";
  j["units"] = unitName(plan.unit);
  ordered_json g;
  g["mesh"] = relative(plan.meshPath, planFolder);
  if (plan.meshUnit) g["mesh_units"] = unitName(*plan.meshUnit);
  g["layout"] = io::layoutName(plan.layout);
  if (plan.weldTolerance > 0) g["weld_tolerance"] = plan.weldTolerance * s;
  if (!plan.patternPath.empty()) g["pattern"] = relative(plan.patternPath, planFolder);
  j["garment"] = g;
  j["resolution"] = plan.resolution * s;
  j["fabrics"] = ordered_json::array();
  for (const auto& f : plan.fabrics)
    j["fabrics"].push_back({{"name", f.name}, {"thickness", f.thickness * s}, {"right", hexColor(f.right)}, {"wrong", hexColor(f.wrong)}});
  if (!plan.pieceFabric.empty()) {
    ordered_json ps = ordered_json::object();
    for (const auto& [piece, fabric] : plan.pieceFabric) ps[piece] = {{"fabric", plan.fabrics.at(fabric).name}};
    j["pieces"] = ps;
  }
  if (plan.defaultSeam) {
    ordered_json d;
    seamFields(*plan.defaultSeam, d);
    j["defaults"] = {{"seam", d}};
  }
  j["operations"] = ordered_json::array();
  for (const auto& op : plan.operations) {
    ordered_json o;
    o["op"] = operationKindName(op.kind);
    o["name"] = op.name;
    seamFields(op, o);
    if (op.kind == OperationKind::Seam) {
      ordered_json sides = ordered_json::array();
      for (const auto& side : op.sides) {
        ordered_json sj = ordered_json::array();
        for (const auto& c : side) sj.push_back(chunk(c));
        sides.push_back(sj);
      }
      o["sides"] = sides;
    } else if (op.kind == OperationKind::EdgeFinish) {
      ordered_json sj = ordered_json::array();
      for (const auto& c : op.sides.at(0)) sj.push_back(chunk(c));
      o["side"] = sj;
    } else {
      o["piece"] = op.foldPiece;
      o["line"] = {pt(op.foldFrom), pt(op.foldTo)};
      o["cut_on_fold"] = op.cutOnFold;
    }
    j["operations"].push_back(o);
  }
  return j.dump(2) + "\n";
}

}  // namespace trueseams
