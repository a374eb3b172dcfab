#include "trueseams/plan/seam_profile.h"

#include <cmath>

#include "seam_profile_reader.h"
#include "table_json.h"
#include "trueseams/util/error.h"

namespace trueseams {

const std::vector<std::string>& profileVariableNames() {
  static const std::vector<std::string> names = {"upA", "downA", "TA", "wA", "upB", "downB", "TB",
                                                 "wB", "c", "t", "spanA", "spanB", "depthA", "depthB", "thread"};
  return names;
}

const ProfileVariation* SeamProfile::findVariation(const std::string& name) const {
  for (const auto& v : variations)
    if (v.name == name) return &v;
  return nullptr;
}

namespace {

using Json = nlohmann::ordered_json;

class ProfileReader {
 public:
  ProfileReader(const std::string& file, SeamProfile& out) : file_(file), out_(out) {}

  Expression expression(const Json& j, const std::string& path) const {
    return tableExpression(j, out_.variables, file_, path);
  }

  const Json& member(const Json& j, const char* key, const std::string& path) const {
    if (!j.is_object() || !j.contains(key)) throw InputError(file_, path + "/" + key, "missing");
    return j.at(key);
  }

  void checkKeys(const Json& j, const std::string& path, std::initializer_list<const char*> keys) const {
    checkTableKeys(j, file_, path, keys);
  }

  ProfilePrimitive primitive(const Json& j, const std::string& path) const {
    ProfilePrimitive p;
    if (j.is_object() && j.contains("line")) {
      checkKeys(j, path, {"line"});
      p.kind = ProfilePrimitive::Kind::Line;
      p.length = expression(j.at("line"), path + "/line");
    } else if (j.is_object() && j.contains("arc")) {
      checkKeys(j, path, {"arc", "angle"});
      p.kind = ProfilePrimitive::Kind::Arc;
      p.radius = expression(j.at("arc"), path + "/arc");
      p.angleDeg = expression(member(j, "angle", path), path + "/angle");
    } else {
      throw InputError(file_, path, "expected {\"line\": length} or {\"arc\": radius, \"angle\": degrees}");
    }
    return p;
  }

  std::vector<ProfileRequirement> requirements(const Json& j, const std::string& path) const {
    if (!j.is_array()) throw InputError(file_, path, "expected an array of {\"check\": expression, \"message\": text}");
    std::vector<ProfileRequirement> out;
    for (size_t i = 0; i < j.size(); ++i) {
      const std::string p = path + "/" + std::to_string(i);
      checkKeys(j[i], p, {"check", "message"});
      ProfileRequirement r;
      r.value = expression(member(j[i], "check", p), p + "/check");
      const Json& m = member(j[i], "message", p);
      if (!m.is_string()) throw InputError(file_, p + "/message", "expected a string");
      r.message = m.get<std::string>();
      out.push_back(std::move(r));
    }
    return out;
  }

  CaptureWidth captureWidth(const Json& j, const std::string& path) const {
    CaptureWidth w;
    if (j.is_string() && j.get<std::string>() == "all") w.kind = CaptureWidth::Kind::All;
    else if (j.is_string() && j.get<std::string>() == "auto") w.kind = CaptureWidth::Kind::Automatic;
    else {
      w.kind = CaptureWidth::Kind::Given;
      w.width = expression(j, path);
    }
    return w;
  }

  ProfilePath path(const std::string& name, const Json& j, const std::string& p) const {
    checkKeys(j, p, {"start", "at", "heading", "then", "capture", "requires", "comment"});
    ProfilePath pp;
    pp.name = name;
    pp.start = expression(member(j, "start", p), p + "/start");
    if (j.contains("at")) {
      const Json& at = j.at("at");
      if (!at.is_array() || at.size() != 2) throw InputError(file_, p + "/at", "expected [u, h]");
      pp.hasOrigin = true;
      pp.originU = expression(at[0], p + "/at/0");
      pp.originH = expression(at[1], p + "/at/1");
      pp.headingDeg = j.contains("heading") ? expression(j.at("heading"), p + "/heading") : Expression::constant(0);
    } else if (j.contains("heading")) {
      throw InputError(file_, p + "/heading", "needs \"at\"");
    }
    if (j.contains("then")) {
      const Json& then = j.at("then");
      if (!then.is_array()) throw InputError(file_, p + "/then", "expected an array of primitives");
      for (size_t i = 0; i < then.size(); ++i) pp.primitives.push_back(primitive(then[i], p + "/then/" + std::to_string(i)));
    }
    if (j.contains("capture")) {
      const Json& c = j.at("capture");
      checkKeys(c, p + "/capture", {"inside", "outside"});
      if (c.contains("inside")) pp.inside = captureWidth(c.at("inside"), p + "/capture/inside");
      if (c.contains("outside")) pp.outside = captureWidth(c.at("outside"), p + "/capture/outside");
    }
    if (j.contains("requires")) pp.requires = requirements(j.at("requires"), p + "/requires");
    return pp;
  }

  int pathIndex(const Json& j, const std::string& p) const {
    if (!j.is_string()) throw InputError(file_, p, "expected a path name or \"flat\"");
    const std::string name = j.get<std::string>();
    if (name == "flat") return -1;
    for (size_t i = 0; i < out_.paths.size(); ++i)
      if (out_.paths[i].name == name) return static_cast<int>(i);
    std::string known = "flat";
    for (const auto& q : out_.paths) known += ", " + q.name;
    throw InputError(file_, p, "unknown path \"" + name + "\" (known: " + known + ")");
  }

  bool boolean(const Json& j, const std::string& p) const {
    if (!j.is_boolean()) throw InputError(file_, p, "expected true or false");
    return j.get<bool>();
  }

 private:
  const std::string& file_;
  SeamProfile& out_;
};

/// Every expression a variation uses, evaluated for a typical thin plate, must be finite:
/// catches a division by zero or a misplaced sqrt at load time, not in the middle of a
/// garment.
void checkTypical(const SeamProfile& p, const ProfileVariation& v, const std::string& file, const std::string& path) {
  std::vector<double> values(p.variables.size(), 0.0);
  const double t = 0.5;
  values[kUpA] = values[kDownA] = values[kUpB] = values[kDownB] = 0.5 * t;
  values[kTA] = values[kTB] = t;
  values[kWA] = values[kWB] = 10;
  values[kClearance] = 0.1 * t;
  values[kThickness] = t;
  values[kSpanA] = values[kSpanB] = values[kDepthA] = values[kDepthB] = 40;
  values[kThread] = 0.2;
  for (size_t k = 0; k < p.definitions.size(); ++k) {
    const double x = p.definitions[k].evaluate(values.data());
    if (!std::isfinite(x))
      throw InputError(file, path, "variable " + p.variables[kBuiltinVariables + k] + " = \"" +
                                       p.definitions[k].text() + "\" is not finite for a 0.5 mm fabric");
    values[kBuiltinVariables + k] = x;
  }
  auto check = [&](const Expression& e, const std::string& what) {
    if (!std::isfinite(e.evaluate(values.data())))
      throw InputError(file, path, what + " \"" + e.text() + "\" is not finite for a 0.5 mm fabric");
  };
  for (int s = 0; s < 2; ++s) {
    if (v.path[s] < 0) continue;
    const ProfilePath& pp = p.paths[v.path[s]];
    check(pp.start, "start of path " + pp.name);
    if (pp.hasOrigin) {
      check(pp.originU, "origin of path " + pp.name);
      check(pp.originH, "origin of path " + pp.name);
      check(pp.headingDeg, "heading of path " + pp.name);
    }
    for (const auto& pr : pp.primitives) {
      if (pr.kind == ProfilePrimitive::Kind::Line) check(pr.length, "line of path " + pp.name);
      else {
        check(pr.radius, "arc radius of path " + pp.name);
        check(pr.angleDeg, "arc angle of path " + pp.name);
      }
    }
    for (const CaptureWidth* w : {&pp.inside, &pp.outside})
      if (w->kind == CaptureWidth::Kind::Given) check(w->width, "capture width of path " + pp.name);
    for (const auto& r : pp.requires) check(r.value, "requirement of path " + pp.name);
  }
  for (const auto& r : v.rows) check(r, "row");
}

}  // namespace

SeamProfile readSeamProfile(const Json& j, const std::string& file, const std::string& path,
                            const std::vector<std::string>& variations, int sides) {
  SeamProfile out;
  out.variables = profileVariableNames();
  ProfileReader rd(file, out);
  rd.checkKeys(j, path, {"vars", "paths", "variations", "comment"});
  if (j.contains("vars")) {
    const Json& vars = j.at("vars");
    if (!vars.is_object()) throw InputError(file, path + "/vars", "expected an object of name: expression");
    for (auto it = vars.begin(); it != vars.end(); ++it) {
      const std::string p = path + "/vars/" + it.key();
      for (const auto& existing : out.variables)
        if (existing == it.key()) throw InputError(file, p, "redefines variable " + it.key());
      if (it.key() == "pi") throw InputError(file, p, "redefines the constant pi");
      // Parsed before its own name is declared: a variable reads only earlier ones.
      out.definitions.push_back(rd.expression(it.value(), p));
      out.variables.push_back(it.key());
    }
  }
  if (j.contains("paths")) {
    const Json& paths = j.at("paths");
    if (!paths.is_object()) throw InputError(file, path + "/paths", "expected an object of name: path");
    for (auto it = paths.begin(); it != paths.end(); ++it) {
      if (it.key() == "flat") throw InputError(file, path + "/paths/flat", "\"flat\" is the built-in identity path");
      out.paths.push_back(rd.path(it.key(), it.value(), path + "/paths/" + it.key()));
    }
  }

  const Json& vs = rd.member(j, "variations", path);
  if (!vs.is_object()) throw InputError(file, path + "/variations", "expected an object of variation: profile");
  for (auto it = vs.begin(); it != vs.end(); ++it) {
    const std::string p = path + "/variations/" + it.key();
    bool listed = false;
    for (const auto& v : variations) listed = listed || v == it.key();
    if (!listed) throw InputError(file, p, "is not one of the type's variations");
    if (out.findVariation(it.key())) throw InputError(file, p, "given twice");
    const Json& vj = it.value();
    rd.checkKeys(vj, p, {"A", "B", "like", "flip", "mirror", "rows", "top", "comment"});
    ProfileVariation v;
    const bool like = vj.contains("like");
    if (like) {
      const Json& l = vj.at("like");
      const ProfileVariation* base = l.is_string() ? out.findVariation(l.get<std::string>()) : nullptr;
      if (!base) throw InputError(file, p + "/like", "expected the name of a variation given before this one");
      v = *base;
    }
    v.name = it.key();
    if (vj.contains("A")) v.path[0] = rd.pathIndex(vj.at("A"), p + "/A");
    else if (!like) throw InputError(file, p + "/A", "missing (a path name, or \"flat\")");
    if (vj.contains("B")) {
      if (sides < 2) throw InputError(file, p + "/B", "a one-sided type has no side B");
      v.path[1] = rd.pathIndex(vj.at("B"), p + "/B");
    } else if (sides == 2 && !like) {
      throw InputError(file, p + "/B", "missing (a path name, or \"flat\")");
    }
    // flip and mirror toggle what `like` gave.
    if (vj.contains("flip")) v.flip = rd.boolean(vj.at("flip"), p + "/flip") != v.flip;
    if (vj.contains("mirror")) {
      if (sides < 2) throw InputError(file, p + "/mirror", "a one-sided type has no sides to exchange");
      v.mirror = rd.boolean(vj.at("mirror"), p + "/mirror") != v.mirror;
    }
    if (vj.contains("rows")) {
      const Json& rows = vj.at("rows");
      if (!rows.is_array()) throw InputError(file, p + "/rows", "expected an array of expressions");
      v.rows.clear();
      for (size_t i = 0; i < rows.size(); ++i) v.rows.push_back(rd.expression(rows[i], p + "/rows/" + std::to_string(i)));
    }
    if (vj.contains("top")) {
      const Json& top = vj.at("top");
      if (!top.is_string() || (top != "A" && top != "B" && top != "none"))
        throw InputError(file, p + "/top", "expected \"A\", \"B\" or \"none\"");
      v.top = top.get<std::string>();
    }
    checkTypical(out, v, file, p);
    out.variations.push_back(std::move(v));
  }
  for (const auto& name : variations)
    if (!out.findVariation(name)) throw InputError(file, path + "/variations", "no profile for variation \"" + name + "\"");
  return out;
}

}  // namespace trueseams
