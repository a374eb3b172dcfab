#include "trueseams/plan/plan_reader.h"

#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <set>

#include <nlohmann/json.hpp>

#include "trueseams/util/atomic_file.h"

namespace trueseams {
namespace {

using nlohmann::json;

class Parser {
 public:
  Parser(std::string file, const Catalog& catalog) : file_(std::move(file)), catalog_(catalog) {}

  [[noreturn]] void fail(const std::string& path, const std::string& what) const {
    throw InputError(file_, path.empty() ? "/" : path, what);
  }

  static const char* typeName(const json& j) {
    switch (j.type()) {
      case json::value_t::null: return "null";
      case json::value_t::boolean: return "a boolean";
      case json::value_t::string: return "a string";
      case json::value_t::array: return "an array";
      case json::value_t::object: return "an object";
      case json::value_t::discarded: return "invalid";
      default: return "a number";
    }
  }

  void allowKeys(const json& j, const std::string& path, std::initializer_list<const char*> keys) const {
    for (auto it = j.begin(); it != j.end(); ++it) {
      bool ok = false;
      for (const char* k : keys) ok = ok || it.key() == k;
      if (!ok) {
        std::string list;
        for (const char* k : keys) list += std::string(list.empty() ? "" : ", ") + k;
        fail(path + "/" + it.key(), "unknown key (expected one of: " + list + ")");
      }
    }
  }

  const json& object(const json& j, const std::string& path) const {
    if (!j.is_object()) fail(path, std::string("expected an object, found ") + typeName(j));
    return j;
  }

  std::string string(const json& j, const std::string& path) const {
    if (!j.is_string()) fail(path, std::string("expected a string, found ") + typeName(j));
    return j.get<std::string>();
  }

  double number(const json& j, const std::string& path) const {
    if (!j.is_number()) fail(path, std::string("expected a number, found ") + typeName(j));
    const double v = j.get<double>();
    if (!std::isfinite(v)) fail(path, "expected a finite number");
    return v;
  }

  int integer(const json& j, const std::string& path) const {
    if (!j.is_number_integer() && !j.is_number_unsigned())
      fail(path, std::string("expected an integer, found ") + typeName(j));
    const auto v = j.get<long long>();
    if (v < -1000000000LL || v > 1000000000LL) fail(path, "integer out of range");
    return static_cast<int>(v);
  }

  /// A length in plan units, returned in mm; must be >= 0 (or > 0 when `positive`).
  double length(const json& j, const std::string& path, bool positive) const {
    const double v = number(j, path);
    if (positive ? !(v > 0) : v < 0) fail(path, positive ? "expected a length > 0" : "expected a length >= 0");
    return v * scale_;
  }

  Vec2d point(const json& j, const std::string& path) const {
    if (!j.is_array() || j.size() != 2) fail(path, "expected a point [x, y]");
    return Vec2d(number(j[0], path + "/0") * scale_, number(j[1], path + "/1") * scale_);
  }

  Color color(const json& j, const std::string& path) const {
    if (j.is_string()) {
      const std::string s = j.get<std::string>();
      if (s.size() == 7 && s[0] == '#') {
        Color c{};
        for (int k = 0; k < 3; ++k) {
          const std::string hex = s.substr(1 + 2 * k, 2);
          if (hex.find_first_not_of("0123456789abcdefABCDEF") != std::string::npos) break;
          c[k] = std::stoi(hex, nullptr, 16) / 255.0;
          if (k == 2) return c;
        }
      }
      fail(path, "expected a colour \"#rrggbb\" or [r, g, b] in 0..1");
    }
    if (!j.is_array() || j.size() != 3) fail(path, "expected a colour \"#rrggbb\" or [r, g, b] in 0..1");
    Color c{};
    for (int k = 0; k < 3; ++k) {
      c[k] = number(j[k], path + "/" + std::to_string(k));
      if (c[k] < 0 || c[k] > 1) fail(path + "/" + std::to_string(k), "colour components must be in 0..1");
    }
    return c;
  }

  std::string resolvePath(const std::string& rel) const {
    namespace fs = std::filesystem;
    fs::path p(rel);
    if (p.is_absolute()) return p.string();
    return (fs::path(file_).parent_path() / p).lexically_normal().string();
  }

  ChunkRef chunk(const json& j, const std::string& path) const {
    object(j, path);
    ChunkRef c;
    c.jsonPath = path;
    if (j.contains("between")) {
      allowKeys(j, path, {"between", "index"});
      const json& b = j["between"];
      if (!b.is_array() || b.size() != 2) fail(path + "/between", "expected two piece names [\"a\", \"b\"]");
      c.kind = ChunkRef::Kind::Between;
      c.piece = string(b[0], path + "/between/0");
      c.other = string(b[1], path + "/between/1");
      if (j.contains("index")) c.index = integer(j["index"], path + "/index");
      if (c.index < 0) fail(path + "/index", "expected an index >= 0");
    } else if (j.contains("pattern_stitch")) {
      allowKeys(j, path, {"pattern_stitch", "side"});
      c.kind = ChunkRef::Kind::Stitch;
      c.stitch = integer(j["pattern_stitch"], path + "/pattern_stitch");
      if (c.stitch < 0) fail(path + "/pattern_stitch", "expected a stitch index >= 0");
      if (j.contains("side")) c.side = integer(j["side"], path + "/side");
      if (c.side != 0 && c.side != 1) fail(path + "/side", "expected 0 or 1");
    } else if (j.contains("panel")) {
      allowKeys(j, path, {"panel", "edge"});
      c.kind = ChunkRef::Kind::PanelEdge;
      c.piece = string(j["panel"], path + "/panel");
      if (!j.contains("edge")) fail(path, "a panel chunk needs \"edge\": the index of the edge in the panel's \"edges\"");
      c.edge = integer(j["edge"], path + "/edge");
      if (c.edge < 0) fail(path + "/edge", "expected an edge index >= 0");
    } else if (j.contains("piece")) {
      allowKeys(j, path, {"piece", "from", "to", "loop"});
      c.piece = string(j["piece"], path + "/piece");
      if (j.contains("loop")) {
        c.loop = integer(j["loop"], path + "/loop");
        if (c.loop < 0) fail(path + "/loop", "expected a loop index >= 0");
      }
      if (j.contains("from") || j.contains("to")) {
        if (!j.contains("from") || !j.contains("to")) fail(path, "a chunk needs both \"from\" and \"to\"");
        c.kind = ChunkRef::Kind::Points;
        c.from = point(j["from"], path + "/from");
        c.to = point(j["to"], path + "/to");
      } else {
        c.kind = ChunkRef::Kind::Loop;
      }
    } else {
      fail(path, "a chunk needs \"piece\" (with \"from\"/\"to\" or \"loop\"), \"between\", \"pattern_stitch\" or \"panel\" (with \"edge\")");
    }
    return c;
  }

  std::vector<ChunkRef> side(const json& j, const std::string& path) const {
    if (j.is_object()) return {chunk(j, path)};
    if (!j.is_array() || j.empty()) fail(path, "expected a chunk or a non-empty array of chunks");
    std::vector<ChunkRef> out;
    for (size_t i = 0; i < j.size(); ++i) out.push_back(chunk(j[i], path + "/" + std::to_string(i)));
    // The same chunk twice in a side would sew the same fabric twice.
    for (size_t a = 0; a < out.size(); ++a)
      for (size_t b = a + 1; b < out.size(); ++b)
        if (sameChunk(out[a], out[b])) fail(out[b].jsonPath, "repeats chunk " + out[a].jsonPath);
    return out;
  }

  static bool sameChunk(const ChunkRef& a, const ChunkRef& b) {
    if (a.kind != b.kind) return false;
    switch (a.kind) {
      // A piece sewn to itself names the same pair on both sides; resolution tells them apart.
      case ChunkRef::Kind::Between:
        return a.piece != a.other && a.piece == b.piece && a.other == b.other && a.index == b.index;
      case ChunkRef::Kind::Stitch: return a.stitch == b.stitch && a.side == b.side;
      case ChunkRef::Kind::PanelEdge: return a.piece == b.piece && a.edge == b.edge;
      case ChunkRef::Kind::Loop: return a.piece == b.piece && a.loop == b.loop;
      case ChunkRef::Kind::Points:
        return a.piece == b.piece && a.loop == b.loop && (a.from - b.from).norm() == 0 && (a.to - b.to).norm() == 0;
    }
    return false;
  }

  /// Seam/hem fields shared by operations and the default seam.
  void seamFields(const json& j, const std::string& path, Operation& op, bool isDefault) const {
    const SeamTypeInfo* type = nullptr;
    if (!j.contains("type")) fail(path + "/type", "missing (an ISO 4916 seam type such as \"SSa 1.01\")");
    const std::string t = string(j["type"], path + "/type");
    type = catalog_.findSeamType(t);
    if (!type) {
      std::string known;
      for (const auto& s : catalog_.seamTypes) known += (known.empty() ? "" : ", ") + s.names.front();
      fail(path + "/type", "unknown seam type \"" + t + "\" (known: " + known + ")");
    }
    op.seamType = type->code;
    const int wantSides = type->sides;
    if (op.kind == OperationKind::Seam && wantSides != 2)
      fail(path + "/type", "\"" + t + "\" is not a two-sided seam type; use op \"hem\" or \"fold\"");
    if (op.kind == OperationKind::EdgeFinish && wantSides != 1)
      fail(path + "/type", "\"" + t + "\" is not an edge finish type");
    if (op.kind == OperationKind::PieceFold && wantSides != 0)
      fail(path + "/type", "\"" + t + "\" is not a piece fold type");
    op.variation = type->variations.front();
    if (j.contains("variation")) {
      op.variation = string(j["variation"], path + "/variation");
      bool known = false;
      for (const auto& v : type->variations) known = known || v == op.variation;
      if (!known) {
        std::string list;
        for (const auto& v : type->variations) list += (list.empty() ? "" : ", ") + v;
        fail(path + "/variation", "unknown variation \"" + op.variation + "\" for " + type->names.front() +
                                      " (expected one of: " + list + ")");
      }
    }
    if (op.kind != OperationKind::PieceFold) {
      op.stitchType = 301;
      if (j.contains("stitch")) op.stitchType = integer(j["stitch"], path + "/stitch");
      const StitchTypeInfo* st = catalog_.findStitchType(op.stitchType);
      if (!st) fail(path + "/stitch", "unknown ISO 4915 stitch type " + std::to_string(op.stitchType));
      op.stitchLength = st->length;
      if (j.contains("stitch_length")) op.stitchLength = length(j["stitch_length"], path + "/stitch_length", true);
      op.threadThickness = st->thread;
      if (j.contains("thread_thickness")) op.threadThickness = length(j["thread_thickness"], path + "/thread_thickness", true);
      if (j.contains("thread_colour")) op.threadColour = color(j["thread_colour"], path + "/thread_colour");
      op.allowance = {10.0, 10.0};
      if (j.contains("allowance")) {
        const json& a = j["allowance"];
        if (a.is_array()) {
          if (a.size() != 2) fail(path + "/allowance", "expected a width or [width A, width B]");
          op.allowance = {length(a[0], path + "/allowance/0", false), length(a[1], path + "/allowance/1", false)};
        } else {
          const double w = length(a, path + "/allowance", false);
          op.allowance = {w, w};
        }
      }
    } else {
      op.stitchType = 0;
    }
    (void)isDefault;
  }

  Operation operation(const json& j, const std::string& path, const Plan& plan) const {
    object(j, path);
    Operation op;
    op.jsonPath = path;
    if (!j.contains("op")) fail(path + "/op", "missing (\"seam\", \"hem\" or \"fold\")");
    const std::string kind = string(j["op"], path + "/op");
    if (kind == "seam") {
      op.kind = OperationKind::Seam;
      allowKeys(j, path, {"op", "name", "type", "variation", "stitch", "stitch_length", "thread_thickness", "thread_colour", "allowance", "sides", "between", "index", "pattern_stitch"});
    } else if (kind == "hem" || kind == "edge_finish") {
      op.kind = OperationKind::EdgeFinish;
      allowKeys(j, path, {"op", "name", "type", "variation", "stitch", "stitch_length", "thread_thickness", "thread_colour", "allowance", "side"});
    } else if (kind == "fold") {
      op.kind = OperationKind::PieceFold;
      allowKeys(j, path, {"op", "name", "type", "variation", "piece", "line", "cut_on_fold"});
    } else {
      fail(path + "/op", "unknown operation \"" + kind + "\" (expected \"seam\", \"hem\" or \"fold\")");
    }
    if (j.contains("name")) op.name = string(j["name"], path + "/name");
    if (op.kind == OperationKind::PieceFold && !j.contains("type")) {
      op.seamType = "fold";
      op.stitchType = 0;
      const SeamTypeInfo* t = catalog_.findSeamType("fold");
      op.variation = t ? t->variations.front() : "right-side-out";
      if (j.contains("variation")) {
        json copy = j;
        copy["type"] = "fold";
        seamFields(copy, path, op, false);
      }
    } else {
      seamFields(j, path, op, false);
    }
    switch (op.kind) {
      case OperationKind::Seam: {
        const int forms = int(j.contains("sides")) + int(j.contains("between")) + int(j.contains("pattern_stitch"));
        if (forms != 1) fail(path, "a seam needs exactly one of \"sides\", \"between\" or \"pattern_stitch\"");
        if (j.contains("sides")) {
          const json& s = j["sides"];
          if (!s.is_array() || s.size() != 2) fail(path + "/sides", "expected two sides [side A, side B]");
          op.sides.push_back(side(s[0], path + "/sides/0"));
          op.sides.push_back(side(s[1], path + "/sides/1"));
        } else if (j.contains("between")) {
          json a = {{"between", j["between"]}};
          if (j.contains("index")) a["index"] = j["index"];
          op.sides.push_back({chunk(a, path)});
          ChunkRef b = op.sides[0][0];
          std::swap(b.piece, b.other);
          op.sides.push_back({b});
        } else {
          const int k = integer(j["pattern_stitch"], path + "/pattern_stitch");
          if (k < 0) fail(path + "/pattern_stitch", "expected a stitch index >= 0");
          for (int s = 0; s < 2; ++s) {
            ChunkRef c;
            c.kind = ChunkRef::Kind::Stitch;
            c.stitch = k;
            c.side = s;
            c.jsonPath = path + "/pattern_stitch";
            op.sides.push_back({c});
          }
        }
        for (const auto& ca : op.sides[0])
          for (const auto& cb : op.sides[1])
            if (sameChunk(ca, cb)) fail(cb.jsonPath, "side B repeats side A's chunk " + ca.jsonPath);
        break;
      }
      case OperationKind::EdgeFinish:
        if (!j.contains("side")) fail(path + "/side", "missing (the edge to finish: a chunk or array of chunks)");
        op.sides.push_back(side(j["side"], path + "/side"));
        break;
      case OperationKind::PieceFold: {
        if (!j.contains("piece")) fail(path + "/piece", "missing (the piece to fold)");
        op.foldPiece = string(j["piece"], path + "/piece");
        if (!j.contains("line")) fail(path + "/line", "missing (the fold line [[x0, y0], [x1, y1]])");
        const json& l = j["line"];
        if (!l.is_array() || l.size() != 2) fail(path + "/line", "expected [[x0, y0], [x1, y1]]");
        op.foldFrom = point(l[0], path + "/line/0");
        op.foldTo = point(l[1], path + "/line/1");
        if ((op.foldTo - op.foldFrom).norm() <= 0) fail(path + "/line", "the fold line's two points coincide");
        if (j.contains("cut_on_fold")) {
          if (!j["cut_on_fold"].is_boolean()) fail(path + "/cut_on_fold", "expected true or false");
          op.cutOnFold = j["cut_on_fold"].get<bool>();
        }
        break;
      }
    }
    (void)plan;
    return op;
  }

  Plan parse(std::string_view text) {
    json j;
    try {
      j = json::parse(text.begin(), text.end());
    } catch (const json::parse_error& e) {
      // Byte offset -> line:column, so the user can find it.
      size_t line = 1, col = 1;
      for (size_t i = 0; i + 1 < e.byte && i < text.size(); ++i) {
        if (text[i] == '\n') { ++line; col = 1; } else { ++col; }
      }
      // The commonest first try: the garment mesh itself given as the plan.
      std::string ext = std::filesystem::path(file_).extension().string();
      for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
      if (ext == ".obj" || ext == ".ply")
        throw InputError(file_, "", "a garment mesh, not a plan: give a trueseams/1 plan (JSON) that names it in /garment/mesh "
                                    "(the smallest: {\"format\": \"trueseams/1\", \"garment\": {\"mesh\": \"" +
                                        std::filesystem::path(file_).filename().string() +
                                        "\"}, \"defaults\": {\"seam\": {\"type\": \"SSa 1.01\"}}}; "
                                        "docs/plan-format.md); `trueseams inspect` reads the mesh alone");
      throw InputError(file_, "line " + std::to_string(line) + ", column " + std::to_string(col),
                       "not valid JSON");
    } catch (const json::exception&) {
      // The parser's other failures (a number beyond double's range: out_of_range 406)
      // carry no position. Found by fuzz_plan.
      throw InputError(file_, "", "not valid JSON (a number out of range, or bad UTF-8)");
    }
    object(j, "");
    // A GarmentCode pattern (its panels under /pattern) given for the plan that names it.
    if (!j.contains("format") && j.contains("pattern") && j["pattern"].is_object() && j["pattern"].contains("panels"))
      throw InputError(file_, "", "a GarmentCode pattern, not a plan: give a trueseams/1 plan (JSON) that names it in /garment/pattern "
               "beside the mesh simulated from it in /garment/mesh (docs/plan-format.md)");
    allowKeys(j, "", {"format", "units", "garment", "resolution", "fabrics", "pieces", "defaults", "operations", "comment"});
    if (!j.contains("format")) fail("/format", "missing (expected \"trueseams/1\")");
    if (string(j["format"], "/format") != "trueseams/1")
      fail("/format", "unsupported format \"" + j["format"].get<std::string>() + "\" (expected \"trueseams/1\")");

    Plan plan;
    plan.path = file_;
    if (j.contains("units")) {
      const std::string u = string(j["units"], "/units");
      auto unit = parseUnit(u);
      if (!unit) fail("/units", "unknown unit \"" + u + "\" (expected mm, cm or m)");
      plan.unit = *unit;
    }
    scale_ = millimetresPer(plan.unit);

    if (!j.contains("garment")) fail("/garment", "missing (the garment's mesh file)");
    const json& g = object(j["garment"], "/garment");
    allowKeys(g, "/garment", {"mesh", "mesh_units", "layout", "weld_tolerance", "pattern"});
    if (!g.contains("mesh")) fail("/garment/mesh", "missing (path of an OBJ or PLY file)");
    plan.meshPath = resolvePath(string(g["mesh"], "/garment/mesh"));
    if (g.contains("mesh_units")) {
      const std::string u = string(g["mesh_units"], "/garment/mesh_units");
      plan.meshUnit = parseUnit(u);
      if (!plan.meshUnit) fail("/garment/mesh_units", "unknown unit \"" + u + "\" (expected mm, cm or m)");
    }
    if (g.contains("layout")) {
      const std::string l = string(g["layout"], "/garment/layout");
      if (l == "auto") plan.layout = io::GarmentLayout::Auto;
      else if (l == "welded") plan.layout = io::GarmentLayout::Welded;
      else if (l == "pieces") plan.layout = io::GarmentLayout::Pieces;
      else fail("/garment/layout", "unknown layout \"" + l + "\" (expected auto, welded or pieces)");
    }
    if (g.contains("weld_tolerance")) plan.weldTolerance = length(g["weld_tolerance"], "/garment/weld_tolerance", false);
    if (g.contains("pattern")) plan.patternPath = resolvePath(string(g["pattern"], "/garment/pattern"));

    if (j.contains("resolution")) plan.resolution = length(j["resolution"], "/resolution", true);

    if (j.contains("fabrics")) {
      const json& fs = j["fabrics"];
      if (!fs.is_array() || fs.empty()) fail("/fabrics", "expected a non-empty array of fabrics");
      std::set<std::string> names;
      for (size_t i = 0; i < fs.size(); ++i) {
        const std::string p = "/fabrics/" + std::to_string(i);
        object(fs[i], p);
        allowKeys(fs[i], p, {"name", "thickness", "right", "wrong"});
        Fabric f;
        if (!fs[i].contains("name")) fail(p + "/name", "missing");
        f.name = string(fs[i]["name"], p + "/name");
        if (!names.insert(f.name).second) fail(p + "/name", "duplicate fabric name \"" + f.name + "\"");
        if (!fs[i].contains("thickness")) fail(p + "/thickness", "missing (one layer's thickness)");
        f.thickness = length(fs[i]["thickness"], p + "/thickness", true);
        // Felts, battings and foam laminates stay below ~30 mm; more is a unit slip.
        if (f.thickness > kMaxFabricThickness) {
          char buf[128];
          std::snprintf(buf, sizeof buf, "\" would be %g mm thick, more than any sewn fabric (at most %g mm; check /units)",
                        f.thickness, kMaxFabricThickness);
          fail(p + "/thickness", "fabric \"" + f.name + buf);
        }
        if (fs[i].contains("right")) f.right = color(fs[i]["right"], p + "/right");
        if (fs[i].contains("wrong")) f.wrong = color(fs[i]["wrong"], p + "/wrong");
        plan.fabrics.push_back(f);
      }
    } else {
      plan.fabrics.push_back(Fabric{});
    }

    if (j.contains("pieces")) {
      const json& ps = object(j["pieces"], "/pieces");
      for (auto it = ps.begin(); it != ps.end(); ++it) {
        const std::string p = "/pieces/" + it.key();
        object(it.value(), p);
        allowKeys(it.value(), p, {"fabric"});
        if (!it.value().contains("fabric")) fail(p + "/fabric", "missing");
        const std::string fname = string(it.value()["fabric"], p + "/fabric");
        int idx = -1;
        for (size_t k = 0; k < plan.fabrics.size(); ++k)
          if (plan.fabrics[k].name == fname) idx = static_cast<int>(k);
        if (idx < 0) fail(p + "/fabric", "unknown fabric \"" + fname + "\" (not in /fabrics)");
        plan.pieceFabric[it.key()] = idx;
      }
    }

    if (j.contains("defaults")) {
      const json& d = object(j["defaults"], "/defaults");
      allowKeys(d, "/defaults", {"seam"});
      if (d.contains("seam")) {
        const json& s = object(d["seam"], "/defaults/seam");
        allowKeys(s, "/defaults/seam", {"type", "variation", "stitch", "stitch_length", "thread_thickness", "thread_colour", "allowance"});
        Operation op;
        op.kind = OperationKind::Seam;
        op.jsonPath = "/defaults/seam";
        op.name = "default seam";
        seamFields(s, "/defaults/seam", op, true);
        plan.defaultSeam = op;
      }
    }

    if (j.contains("operations")) {
      const json& ops = j["operations"];
      if (!ops.is_array()) fail("/operations", std::string("expected an array, found ") + typeName(ops));
      for (size_t i = 0; i < ops.size(); ++i) {
        Operation op = operation(ops[i], "/operations/" + std::to_string(i), plan);
        if (op.name.empty())
          op.name = std::string(op.kind == OperationKind::Seam ? "seam" : op.kind == OperationKind::EdgeFinish ? "hem" : "fold") +
                    " " + std::to_string(i);
        plan.operations.push_back(std::move(op));
      }
    }
    if (plan.operations.empty() && !plan.defaultSeam)
      fail("/operations", "the plan has no operations and no default seam: nothing to sew");
    return plan;
  }

 private:
  std::string file_;
  const Catalog& catalog_;
  double scale_ = 1.0;
};

}  // namespace

PlanReadResult parsePlan(std::string_view text, const std::string& path, const Catalog& catalog) {
  PlanReadResult r;
  try {
    Parser p(path, catalog);
    r.plan = p.parse(text);
  } catch (const InputError& e) {
    r.status = Status::fromInputError(e);
    r.plan = Plan{};
  }
  return r;
}

PlanReadResult readPlan(const std::string& path, const Catalog& catalog) {
  std::string text;
  Status st = readFileToString(path, text);
  if (!st.ok()) return {Plan{}, st};
  return parsePlan(text, path, catalog);
}

}  // namespace trueseams
