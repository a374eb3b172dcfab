#include "trueseams/validate/thread_set.h"

#include <charconv>
#include <cmath>
#include <sstream>

#include "trueseams/util/atomic_file.h"
#include "trueseams/util/error.h"

namespace trueseams::validate {
namespace {

long long resolveIndex(const std::string& tok, std::size_t n, const std::string& file, std::size_t line) {
  long long idx = 0;
  const char* b = tok.data();
  const char* e = b + tok.size();
  auto r = std::from_chars(b, e, idx);
  if (r.ec != std::errc() || (r.ptr != e && *r.ptr != '/'))
    throw InputError(file, "line " + std::to_string(line), "expected a vertex index, found '" + tok + "'");
  const long long v = idx > 0 ? idx - 1 : static_cast<long long>(n) + idx;
  if (idx == 0 || v < 0 || v >= static_cast<long long>(n))
    throw InputError(file, "line " + std::to_string(line),
                     "vertex index " + tok + " out of range (" + std::to_string(n) + " vertices so far)");
  return v;
}

}  // namespace

Status parseThreadSet(const std::string& name, const std::string& text, ThreadSet& out) {
  try {
    ThreadSet ts;
    std::istringstream in(text);
    std::string line, current;
    std::size_t lineNo = 0;
    while (std::getline(in, line)) {
      ++lineNo;
      if (!line.empty() && line.back() == '\r') line.pop_back();
      std::istringstream ls(line);
      std::string kw;
      if (!(ls >> kw) || kw[0] == '#') continue;
      const std::string where = "line " + std::to_string(lineNo);
      if (kw == "v") {
        std::array<double, 3> q;
        for (int k = 0; k < 3; ++k) {
          std::string t;
          if (!(ls >> t)) throw InputError(name, where, "expected 3 coordinates after 'v'");
          auto r = std::from_chars(t.data() + (t[0] == '+'), t.data() + t.size(), q[k]);
          if (r.ec != std::errc() || r.ptr != t.data() + t.size() || !std::isfinite(q[k]))
            throw InputError(name, where, "expected a finite number, found '" + t + "'");
        }
        ts.points.push_back(q);
        ts.isPuncture.push_back(0);
      } else if (kw == "l") {
        std::vector<std::uint32_t> pl;
        std::string t;
        while (ls >> t) pl.push_back(static_cast<std::uint32_t>(resolveIndex(t, ts.points.size(), name, lineNo)));
        if (pl.size() < 2) throw InputError(name, where, "a polyline 'l' needs at least 2 vertices");
        ts.polylines.push_back(std::move(pl));
        ts.names.push_back(current);
      } else if (kw == "p") {
        std::string t;
        bool any = false;
        while (ls >> t) ts.isPuncture[resolveIndex(t, ts.points.size(), name, lineNo)] = 1, any = true;
        if (!any) throw InputError(name, where, "'p' needs at least one vertex index");
      } else if (kw == "g" || kw == "o") {
        std::getline(ls >> std::ws, current);
      } else if (kw == "mtllib" || kw == "usemtl") {
        // Colours of `trueseams apply`'s threads.obj: for viewers, no geometry.
      } else {
        throw InputError(name, where, "unknown statement '" + kw + "', expected v, l, p, g, o, mtllib, usemtl or #");
      }
    }
    if (ts.polylines.empty()) throw InputError(name, "", "no thread polylines ('l' lines) found");
    out = std::move(ts);
    return Status::success();
  } catch (const InputError& e) {
    return Status::fromInputError(e);
  }
}

Status readThreadSet(const std::string& path, ThreadSet& out) {
  std::string text;
  Status s = readFileToString(path, text);
  if (!s.ok()) return s;
  return parseThreadSet(path, text, out);
}

}  // namespace trueseams::validate
