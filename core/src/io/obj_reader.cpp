#include "trueseams/io/obj_reader.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <unordered_map>

#include "trueseams/util/atomic_file.h"
#include "trueseams/util/error.h"

namespace trueseams::io {
namespace {

bool isSpace(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v'; }

std::string_view trim(std::string_view s) {
  while (!s.empty() && isSpace(s.front())) s.remove_prefix(1);
  while (!s.empty() && isSpace(s.back())) s.remove_suffix(1);
  return s;
}

// Splits off the next whitespace-separated token of `s`.
std::string_view nextToken(std::string_view& s) {
  size_t i = 0;
  while (i < s.size() && isSpace(s[i])) ++i;
  size_t j = i;
  while (j < s.size() && !isSpace(s[j])) ++j;
  std::string_view tok = s.substr(i, j - i);
  s.remove_prefix(j);
  return tok;
}

class LineParser {
 public:
  LineParser(const std::string& file, int line) : file_(file), line_(line) {}

  [[noreturn]] void fail(const std::string& msg) const {
    throw InputError(file_, "line " + std::to_string(line_), msg);
  }

  double number(std::string_view tok, const char* what) const {
    if (tok.empty()) fail(std::string("expected ") + what + ", found end of line");
    const char* b = tok.data();
    const char* e = tok.data() + tok.size();
    if (*b == '+' && e - b > 1) ++b;
    double x = 0;
    auto r = std::from_chars(b, e, x);
    if (r.ec != std::errc() || r.ptr != e)
      fail(std::string("expected ") + what + " as a number, found '" + std::string(tok.substr(0, 40)) + "'");
    if (!std::isfinite(x)) fail(std::string(what) + " is not finite ('" + std::string(tok.substr(0, 40)) + "')");
    return x;
  }

  // An OBJ index (1-based, or negative = relative to `count` elements read so far) as a
  // raw value; 0 and unparsable text are errors. Range is checked later.
  long long index(std::string_view tok, const char* what) const {
    long long i = 0;
    const char* b = tok.data();
    const char* e = tok.data() + tok.size();
    if (b != e && *b == '+') ++b;
    auto r = std::from_chars(b, e, i);
    if (tok.empty() || r.ec != std::errc() || r.ptr != e)
      fail(std::string("expected a ") + what + " index, found '" + std::string(tok.substr(0, 40)) + "'");
    if (i == 0) fail(std::string(what) + " index 0 (OBJ indices start at 1)");
    return i;
  }

 private:
  const std::string& file_;
  int line_;
};

// A corner as read, before range checking: 1-based absolute indices (relative ones are
// resolved on the spot; positive ones are checked once the whole file is read, since a
// file may define vertices after the faces that use them), 0 = absent.
struct RawCorner {
  long long v = 0, vt = 0, vn = 0;  // 1-based absolute, 0 = none
};

int internName(std::vector<std::string>& names, std::unordered_map<std::string, int>& ids,
               std::string_view name) {
  std::string n(name);
  auto it = ids.find(n);
  if (it != ids.end()) return it->second;
  const int id = static_cast<int>(names.size());
  names.push_back(n);
  ids.emplace(std::move(n), id);
  return id;
}

}  // namespace

std::optional<Unit> unitFromComment(std::string_view comment) {
  std::string lower(comment);
  std::transform(lower.begin(), lower.end(), lower.begin(), [](unsigned char c) { return std::tolower(c); });
  if (lower.find("unit") == std::string::npos) return std::nullopt;
  std::string_view rest(lower);
  while (!rest.empty()) {
    std::string_view tok = nextToken(rest);
    // Strip punctuation around the word ("units: cm.", "(centimeters)").
    while (!tok.empty() && !std::isalpha(static_cast<unsigned char>(tok.front()))) tok.remove_prefix(1);
    while (!tok.empty() && !std::isalpha(static_cast<unsigned char>(tok.back()))) tok.remove_suffix(1);
    if (tok.empty()) continue;
    if (auto u = parseUnit(std::string(tok))) return u;
  }
  return std::nullopt;
}

Status parseObj(std::string_view text, const std::string& filename, ObjData& out) {
  try {
    ObjData d;
    std::vector<std::array<RawCorner, 3>> raw;
    std::unordered_map<std::string, int> groupIds, objectIds, materialIds;
    int group = -1, object = -1, material = -1, statement = 0;
    std::vector<RawCorner> poly;
    int lineNo = 0;
    size_t pos = 0;
    while (pos < text.size()) {
      size_t eol = text.find('\n', pos);
      if (eol == std::string_view::npos) eol = text.size();
      std::string_view line = text.substr(pos, eol - pos);
      pos = eol + 1;
      ++lineNo;
      line = trim(line);
      if (line.empty()) continue;
      if (line[0] == '#') {
        if (!d.unit) d.unit = unitFromComment(line.substr(1));
        continue;
      }
      LineParser lp(filename, lineNo);
      std::string_view rest = line;
      const std::string_view key = nextToken(rest);
      if (key == "v") {
        const double x = lp.number(nextToken(rest), "x");
        const double y = lp.number(nextToken(rest), "y");
        const double z = lp.number(nextToken(rest), "z");
        d.v.emplace_back(x, y, z);
      } else if (key == "vt") {
        const double u = lp.number(nextToken(rest), "u");
        std::string_view t = nextToken(rest);
        const double w = t.empty() ? 0.0 : lp.number(t, "v");
        d.vt.emplace_back(u, w);
      } else if (key == "vn") {
        const double x = lp.number(nextToken(rest), "normal x");
        const double y = lp.number(nextToken(rest), "normal y");
        const double z = lp.number(nextToken(rest), "normal z");
        d.vn.emplace_back(x, y, z);
      } else if (key == "f") {
        poly.clear();
        int withVt = 0;
        for (std::string_view tok = nextToken(rest); !tok.empty(); tok = nextToken(rest)) {
          RawCorner c;
          const size_t s1 = tok.find('/');
          const std::string_view vs = tok.substr(0, s1);
          auto resolve = [&](long long i, size_t count, const char* what) -> long long {
            if (i > 0) return i;
            const long long abs = static_cast<long long>(count) + i + 1;  // -1 = last read
            if (abs < 1)
              lp.fail(std::string(what) + " index " + std::to_string(i) + " out of range (" +
                      std::to_string(count) + " read so far)");
            return abs;
          };
          c.v = resolve(lp.index(vs, "vertex"), d.v.size(), "vertex");
          if (s1 != std::string_view::npos) {
            std::string_view r2 = tok.substr(s1 + 1);
            const size_t s2 = r2.find('/');
            const std::string_view ts = r2.substr(0, s2);
            if (!ts.empty()) c.vt = resolve(lp.index(ts, "texture coordinate"), d.vt.size(), "texture coordinate");
            if (s2 != std::string_view::npos) {
              const std::string_view ns = r2.substr(s2 + 1);
              if (ns.find('/') != std::string_view::npos) lp.fail("corner '" + std::string(tok.substr(0, 40)) + "' has more than three indices");
              if (!ns.empty()) c.vn = resolve(lp.index(ns, "normal"), d.vn.size(), "normal");
            }
          }
          if (c.vt != 0) ++withVt;
          poly.push_back(c);
        }
        if (poly.size() < 3)
          lp.fail("face with " + std::to_string(poly.size()) + " corner(s), expected at least 3");
        if (withVt != 0 && withVt != static_cast<int>(poly.size()))
          lp.fail("face mixes corners with and without texture coordinates");
        for (size_t k = 1; k + 1 < poly.size(); ++k) {
          raw.push_back({poly[0], poly[k], poly[k + 1]});
          ObjFace f;
          f.group = group;
          f.object = object;
          f.material = material;
          f.statement = statement;
          f.line = lineNo;
          d.faces.push_back(f);
        }
      } else if (key == "g" || key == "o" || key == "usemtl") {
        // A bare statement keeps its empty name: CAD exports write one per piece.
        const std::string_view name = trim(rest);
        if (key == "g") {
          group = internName(d.groups, groupIds, name);
          ++d.groupStatements;
        } else if (key == "o") {
          object = internName(d.objects, objectIds, name);
          ++d.objectStatements;
        } else {
          material = internName(d.materials, materialIds, name);
          ++d.materialStatements;
        }
        ++statement;
      }
      // Everything else (s, mtllib, l, p, vp, curves) carries nothing a garment needs.
    }
    // Resolve and range-check corner indices now that every element is known.
    for (size_t i = 0; i < raw.size(); ++i) {
      ObjFace& f = d.faces[i];
      LineParser lp(filename, f.line);
      auto check = [&](long long idx, size_t count, const char* what) -> int {
        if (idx == 0) return -1;
        if (idx > static_cast<long long>(count))
          lp.fail(std::string(what) + " index " + std::to_string(idx) + " out of range (" +
                  std::to_string(count) + " in the file)");
        return static_cast<int>(idx - 1);
      };
      for (int k = 0; k < 3; ++k) {
        f.v[k] = check(raw[i][k].v, d.v.size(), "vertex");
        f.vt[k] = check(raw[i][k].vt, d.vt.size(), "texture coordinate");
        f.vn[k] = check(raw[i][k].vn, d.vn.size(), "normal");
      }
    }
    out = std::move(d);
    return Status::success();
  } catch (const InputError& e) {
    return Status::fromInputError(e);
  }
}

Status readObj(const std::string& path, ObjData& out) {
  std::string text;
  Status s = readFileToString(path, text);
  if (!s.ok()) return s;
  return parseObj(text, path, out);
}

}  // namespace trueseams::io
