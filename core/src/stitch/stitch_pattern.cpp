#include "trueseams/stitch/stitch_pattern.h"

#include <cmath>

#include "../plan/table_json.h"
#include "stitch_pattern_reader.h"
#include <cstdio>
#include "trueseams/util/error.h"

namespace trueseams {
namespace stitch {

std::vector<double> StitchPattern::values(double L, double d, double t) const {
  std::vector<double> v = {L, d, t};
  for (const auto& e : vars) v.push_back(e.evaluate(v.data()));
  return v;
}

namespace {

using Json = nlohmann::ordered_json;

class PatternReader {
 public:
  PatternReader(const std::string& file, StitchPattern& out) : file_(file), out_(out) {}

  Expression expression(const Json& j, const std::string& path) const {
    return tableExpression(j, out_.variables, file_, path);
  }

  void checkKeys(const Json& j, const std::string& path, std::initializer_list<const char*> keys) const {
    checkTableKeys(j, file_, path, keys);
  }

  Color colour(const Json& j, const std::string& path) const {
    Color c{};
    if (j.is_string()) {
      const std::string s = j.get<std::string>();
      unsigned r = 0, g = 0, b = 0;
      if (s.size() != 7 || s[0] != '#' || std::sscanf(s.c_str() + 1, "%2x%2x%2x", &r, &g, &b) != 3)
        throw InputError(file_, path, "expected a colour \"#rrggbb\" or [r, g, b] in 0..1");
      return {r / 255.0, g / 255.0, b / 255.0};
    }
    if (!j.is_array() || j.size() != 3) throw InputError(file_, path, "expected a colour \"#rrggbb\" or [r, g, b] in 0..1");
    for (int k = 0; k < 3; ++k) {
      if (!j[k].is_number() || j[k].get<double>() < 0 || j[k].get<double>() > 1)
        throw InputError(file_, path + "/" + std::to_string(k), "expected a colour component in 0..1");
      c[k] = j[k].get<double>();
    }
    return c;
  }

  StitchAnchor anchor(const Json& j, const std::string& path) const {
    checkKeys(j, path, {"at", "along", "across", "lift", "beyond", "side", "level"});
    if (!j.contains("at") || !j.at("at").is_string())
      throw InputError(file_, path + "/at", "expected one of \"top\", \"bottom\", \"pierce\", \"interlock\", \"loop\", \"edge\"");
    const std::string at = j.at("at").get<std::string>();
    StitchAnchor a;
    a.jsonPath = path;
    if (at == "top") a.kind = AnchorKind::Top;
    else if (at == "bottom") a.kind = AnchorKind::Bottom;
    else if (at == "pierce") a.kind = AnchorKind::Pierce;
    else if (at == "interlock") a.kind = AnchorKind::Interlock;
    else if (at == "loop") a.kind = AnchorKind::Loop;
    else if (at == "edge") a.kind = AnchorKind::Edge;
    else throw InputError(file_, path + "/at", "\"" + at + "\": expected one of \"top\", \"bottom\", \"pierce\", \"interlock\", \"loop\", \"edge\"");
    if (j.contains("along")) a.along = expression(j.at("along"), path + "/along");
    if (j.contains("across")) a.across = expression(j.at("across"), path + "/across");
    if (j.contains("lift")) {
      if (a.kind == AnchorKind::Pierce) throw InputError(file_, path + "/lift", "a pierce has no lift (its heights are the layers')");
      a.lift = expression(j.at("lift"), path + "/lift");
    }
    if (j.contains("beyond") && a.kind != AnchorKind::Edge) throw InputError(file_, path + "/beyond", "only an \"edge\" anchor has \"beyond\"");
    a.beyond = j.contains("beyond") ? expression(j.at("beyond"), path + "/beyond") : expression(Json("d"), path + "/beyond");
    if (j.contains("side")) {
      if (a.kind != AnchorKind::Loop) throw InputError(file_, path + "/side", "only a \"loop\" anchor has \"side\"");
      const Json& s = j.at("side");
      if (s == "top") a.level = AnchorLevel::Top;
      else if (s == "bottom") a.level = AnchorLevel::Bottom;
      else throw InputError(file_, path + "/side", "expected \"top\" or \"bottom\"");
    }
    if (a.kind == AnchorKind::Edge) {
      a.level = AnchorLevel::Middle;
      if (j.contains("level")) {
        const Json& s = j.at("level");
        if (s == "top") a.level = AnchorLevel::Top;
        else if (s == "bottom") a.level = AnchorLevel::Bottom;
        else if (s == "middle") a.level = AnchorLevel::Middle;
        else throw InputError(file_, path + "/level", "expected \"top\", \"bottom\" or \"middle\"");
      }
    } else if (j.contains("level")) {
      throw InputError(file_, path + "/level", "only an \"edge\" anchor has \"level\"");
    }
    return a;
  }

  void read(const Json& j, const std::string& path, int threads) {
    out_.variables = {"L", "d", "t"};
    if (j.contains("vars")) {
      const Json& vars = j.at("vars");
      if (!vars.is_object()) throw InputError(file_, path + "/vars", "expected an object of name: expression");
      for (auto it = vars.begin(); it != vars.end(); ++it) {
        const std::string p = path + "/vars/" + it.key();
        for (const auto& v : out_.variables)
          if (v == it.key() || it.key() == "pi") throw InputError(file_, p, "the name is taken");
        out_.vars.push_back(expression(it.value(), p));  // reads only earlier names
        out_.variables.push_back(it.key());
      }
    }
    out_.repeat = j.contains("repeat") ? expression(j.at("repeat"), path + "/repeat") : expression(Json("L"), path + "/repeat");
    if (j.contains("edge")) {
      checkKeys(j.at("edge"), path + "/edge", {"reach"});
      if (!j.at("edge").contains("reach")) throw InputError(file_, path + "/edge/reach", "missing (mm the needle looks for a raw edge)");
      out_.wrapsEdge = true;
      out_.reach = expression(j.at("edge").at("reach"), path + "/edge/reach");
    }
    if (!j.contains("paths") || !j.at("paths").is_object() || j.at("paths").empty())
      throw InputError(file_, path + "/paths", "expected an object of thread name: {\"colour\", \"path\"}");
    for (auto it = j.at("paths").begin(); it != j.at("paths").end(); ++it) {
      const std::string p = path + "/paths/" + it.key();
      checkKeys(it.value(), p, {"colour", "path", "comment"});
      ThreadPattern t;
      t.name = it.key();
      if (it.value().contains("colour")) t.colour = colour(it.value().at("colour"), p + "/colour");
      if (!it.value().contains("path") || !it.value().at("path").is_array() || it.value().at("path").size() < 2)
        throw InputError(file_, p + "/path", "expected an array of at least 2 anchors");
      const Json& arr = it.value().at("path");
      for (size_t k = 0; k < arr.size(); ++k) t.path.push_back(anchor(arr[k], p + "/path/" + std::to_string(k)));
      for (size_t k = 0; k < t.path.size(); ++k) {
        if (t.path[k].kind != AnchorKind::Pierce) continue;
        if (k == 0 || k + 1 == t.path.size())
          throw InputError(file_, t.path[k].jsonPath, "a pierce needs an anchor before and after it in the repeat");
        if (t.path[k - 1].kind == AnchorKind::Pierce || t.path[k + 1].kind == AnchorKind::Pierce)
          throw InputError(file_, t.path[k].jsonPath, "two pierces in a row: put the anchor the thread reaches between them");
      }
      if (!out_.wrapsEdge)
        for (const auto& a : t.path)
          if (a.kind == AnchorKind::Edge)
            throw InputError(file_, a.jsonPath, "an \"edge\" anchor needs the type's \"edge\": {\"reach\": mm}");
      out_.threads.push_back(std::move(t));
    }
    if (static_cast<int>(out_.threads.size()) != threads)
      throw InputError(file_, path + "/paths", "has " + std::to_string(out_.threads.size()) + " threads, the type says \"threads\": " +
                                                   std::to_string(threads));
    // Every expression must be finite for a typical stitch.
    const std::vector<double> v = out_.values(2.5, 0.2, 0.5);
    auto check = [&](const Expression& e, const std::string& p) {
      if (!std::isfinite(e.evaluate(v.data())))
        throw InputError(file_, p, "\"" + e.text() + "\" is not finite for L = 2.5, d = 0.2, t = 0.5 mm");
    };
    for (size_t k = 0; k < out_.vars.size(); ++k) check(out_.vars[k], path + "/vars/" + out_.variables[k + 3]);
    check(out_.repeat, path + "/repeat");
    if (!(out_.repeat.evaluate(v.data()) > 0)) throw InputError(file_, path + "/repeat", "must be > 0 mm");
    if (out_.wrapsEdge) check(out_.reach, path + "/edge/reach");
    for (const auto& t : out_.threads)
      for (const auto& a : t.path) {
        check(a.along, a.jsonPath + "/along");
        check(a.across, a.jsonPath + "/across");
        check(a.lift, a.jsonPath + "/lift");
        check(a.beyond, a.jsonPath + "/beyond");
      }
  }

 private:
  const std::string& file_;
  StitchPattern& out_;
};

}  // namespace

StitchPattern readStitchPattern(const nlohmann::ordered_json& j, const std::string& file, const std::string& path,
                                int threads) {
  StitchPattern p;
  PatternReader(file, p).read(j, path, threads);
  return p;
}

}  // namespace stitch
}  // namespace trueseams
