#include "trueseams/io/garmentcode.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <nlohmann/json.hpp>

#include "trueseams/util/atomic_file.h"
#include "trueseams/util/error.h"

namespace trueseams::io {
namespace {

using Json = nlohmann::ordered_json;

// JSON pointer escaping (RFC 6901) for panel names in paths.
std::string escapePointer(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == '~') o += "~0";
    else if (c == '/') o += "~1";
    else o += c;
  }
  return o;
}

struct Ctx {
  const std::string& file;
  [[noreturn]] void fail(const std::string& path, const std::string& msg) const {
    throw InputError(file, path.empty() ? "/" : path, msg);
  }
  const char* typeName(const Json& j) const { return j.type_name(); }
  const Json& member(const Json& obj, const char* key, const std::string& path) const {
    if (!obj.is_object()) fail(path, std::string("expected an object, found ") + obj.type_name());
    auto it = obj.find(key);
    if (it == obj.end()) fail(path, std::string("missing member '") + key + "'");
    return *it;
  }
  double number(const Json& j, const std::string& path) const {
    if (!j.is_number()) fail(path, std::string("expected a number, found ") + j.type_name());
    const double x = j.get<double>();
    if (!std::isfinite(x)) fail(path, "number is not finite");
    return x;
  }
  long long integer(const Json& j, const std::string& path) const {
    if (!j.is_number_integer() && !(j.is_number_float() && std::floor(j.get<double>()) == j.get<double>()))
      fail(path, std::string("expected an integer, found ") + (j.is_number() ? "a fraction" : j.type_name()));
    const double x = j.get<double>();
    if (std::abs(x) > 1e9) fail(path, "integer out of range");
    return static_cast<long long>(x);
  }
  const Json& array(const Json& j, const std::string& path, size_t minSize = 0) const {
    if (!j.is_array()) fail(path, std::string("expected an array, found ") + j.type_name());
    if (j.size() < minSize) fail(path, "expected at least " + std::to_string(minSize) + " element(s), found " + std::to_string(j.size()));
    return j;
  }
  Vec2d pair(const Json& j, const std::string& path) const {
    array(j, path, 2);
    if (j.size() != 2) fail(path, "expected 2 numbers, found " + std::to_string(j.size()) + " elements");
    return Vec2d(number(j[0], path + "/0"), number(j[1], path + "/1"));
  }
};

Vec2d perp(const Vec2d& d) { return Vec2d(-d[1], d[0]); }

double segDist2(const Vec2d& p, const Vec2d& a, const Vec2d& b) {
  const Vec2d ab = b - a;
  const double l2 = ab.sqrnorm();
  double t = l2 > 0 ? ((p - a) | ab) / l2 : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  return (a + ab * t - p).sqrnorm();
}

// Squared distance from p to a polyline (closed when `closed`).
double polyDist2(const Vec2d& p, const std::vector<Vec2d>& poly, bool closed) {
  double best = std::numeric_limits<double>::infinity();
  const size_t n = poly.size();
  if (n == 1) return (poly[0] - p).sqrnorm();
  const size_t m = closed ? n : n - 1;
  for (size_t i = 0; i < m; ++i) best = std::min(best, segDist2(p, poly[i], poly[(i + 1) % n]));
  return best;
}

// Uniform resampling of a closed polyline by arc length.
std::vector<Vec2d> resampleClosed(const std::vector<Vec2d>& poly, int count) {
  std::vector<double> cum(poly.size() + 1, 0.0);
  for (size_t i = 0; i < poly.size(); ++i) cum[i + 1] = cum[i] + (poly[(i + 1) % poly.size()] - poly[i]).norm();
  const double total = cum.back();
  std::vector<Vec2d> out;
  if (total <= 0 || poly.empty()) return poly;
  size_t seg = 0;
  for (int k = 0; k < count; ++k) {
    const double s = total * k / count;
    while (seg + 1 < poly.size() && cum[seg + 1] < s) ++seg;
    const double len = cum[seg + 1] - cum[seg];
    const double t = len > 0 ? (s - cum[seg]) / len : 0.0;
    out.push_back(poly[seg] + (poly[(seg + 1) % poly.size()] - poly[seg]) * t);
  }
  return out;
}

Vec2d centroid(const std::vector<Vec2d>& pts) {
  Vec2d c(0, 0);
  for (const Vec2d& p : pts) c += p;
  return pts.empty() ? c : c / static_cast<double>(pts.size());
}

// Arc-length centroid of a closed polyline: the same for any resampling of one outline.
Vec2d lineCentroid(const std::vector<Vec2d>& p) {
  Vec2d c(0, 0);
  double total = 0;
  for (size_t i = 0; i < p.size(); ++i) {
    const Vec2d& a = p[i];
    const Vec2d& b = p[(i + 1) % p.size()];
    const double l = (b - a).norm();
    c += (a + b) * (0.5 * l);
    total += l;
  }
  return total > 0 ? c / total : centroid(p);
}

double polyArea(const std::vector<Vec2d>& p) {
  double a = 0;
  for (size_t i = 0; i < p.size(); ++i) {
    const Vec2d& u = p[i];
    const Vec2d& v = p[(i + 1) % p.size()];
    a += u[0] * v[1] - u[1] * v[0];
  }
  return 0.5 * a;
}

double perimeter(const std::vector<Vec2d>& p) {
  double l = 0;
  for (size_t i = 0; i < p.size(); ++i) l += (p[(i + 1) % p.size()] - p[i]).norm();
  return l;
}

Vec2d transformPoint(const std::array<double, 4>& m, const Vec2d& p) {
  return Vec2d(m[0] * p[0] + m[1] * p[1], m[2] * p[0] + m[3] * p[1]);
}

}  // namespace

int GarmentCodePattern::findPanel(const std::string& name) const {
  for (size_t i = 0; i < panels.size(); ++i) if (panels[i].name == name) return static_cast<int>(i);
  return -1;
}

const PanelMatch* GarmentCodeMatch::forPanel(int panel) const {
  for (const PanelMatch& m : panels) if (m.panel == panel) return &m;
  return nullptr;
}

Status parseGarmentCode(std::string_view text, const std::string& filename, GarmentCodePattern& out, Unit unit) {
  try {
    Ctx c{filename};
    Json root;
    try {
      root = Json::parse(text.begin(), text.end());
    } catch (const nlohmann::json::parse_error& e) {
      // Line of the failing byte, for a message a person can act on.
      const size_t at = std::min<size_t>(e.byte > 0 ? e.byte - 1 : 0, text.size());
      const int line = 1 + static_cast<int>(std::count(text.begin(), text.begin() + at, '\n'));
      std::string what = e.what();
      const size_t colon = what.find("syntax error");
      throw InputError(filename, "line " + std::to_string(line),
                       "invalid JSON: " + (colon != std::string::npos ? what.substr(colon) : what));
    }
    double scale = millimetresPer(unit);
    bool relative = true;
    if (root.is_object() && root.contains("properties")) {
      const Json& props = root["properties"];
      if (props.is_object()) {
        if (props.contains("curvature_coords")) {
          const Json& cc = props["curvature_coords"];
          if (!cc.is_string() || (cc != "relative" && cc != "absolute"))
            c.fail("/properties/curvature_coords", "expected \"relative\" or \"absolute\"");
          relative = cc == "relative";
        }
        if (props.contains("units_in_meter")) {
          const double u = c.number(props["units_in_meter"], "/properties/units_in_meter");
          if (u <= 0) c.fail("/properties/units_in_meter", "must be positive");
          scale = 1000.0 / u;
        }
      }
    }
    const Json& pattern = c.member(root, "pattern", "");
    const Json& panels = c.member(pattern, "panels", "/pattern");
    if (!panels.is_object()) c.fail("/pattern/panels", std::string("expected an object of panels, found ") + panels.type_name());
    if (panels.empty()) c.fail("/pattern/panels", "no panels");
    GarmentCodePattern pat;
    pat.source = filename;
    for (auto it = panels.begin(); it != panels.end(); ++it) {
      const std::string base = "/pattern/panels/" + escapePointer(it.key());
      const Json& pj = it.value();
      GarmentCodePanel panel;
      panel.name = it.key();
      const Json& vs = c.array(c.member(pj, "vertices", base), base + "/vertices", 2);
      for (size_t i = 0; i < vs.size(); ++i) {
        const std::string vp = base + "/vertices/" + std::to_string(i);
        const Vec2d v = c.pair(vs[i], vp) * scale;
        // Beyond this a product of two coordinates (areas, distances) would overflow.
        if (!(std::abs(v[0]) < 1e100 && std::abs(v[1]) < 1e100)) c.fail(vp, "coordinate too large");
        panel.vertices.push_back(v);
      }
      auto vec3 = [&](const char* key, double s) {
        Vec3d r(0, 0, 0);
        if (!pj.contains(key)) return r;
        const std::string p = base + "/" + key;
        const Json& a = c.array(pj[key], p, 3);
        for (int k = 0; k < 3; ++k) r[k] = c.number(a[k], p + "/" + std::to_string(k)) * s;
        return r;
      };
      panel.translation = vec3("translation", scale);
      panel.rotation = vec3("rotation", 1.0);
      const Json& es = c.array(c.member(pj, "edges", base), base + "/edges", 1);
      for (size_t i = 0; i < es.size(); ++i) {
        const std::string ep = base + "/edges/" + std::to_string(i);
        GarmentCodeEdge e;
        const std::string endp = ep + "/endpoints";
        const Json& ends = c.array(c.member(es[i], "endpoints", ep), endp, 2);
        if (ends.size() != 2) c.fail(endp, "expected 2 vertex indices, found " + std::to_string(ends.size()));
        const int nvert = static_cast<int>(panel.vertices.size());
        for (int k = 0; k < 2; ++k) {
          const long long idx = c.integer(ends[k], endp + "/" + std::to_string(k));
          if (idx < 0 || idx >= nvert)
            c.fail(endp, "index " + std::to_string(idx) + " out of range (" + std::to_string(nvert) + " vertices)");
          (k == 0 ? e.start : e.end) = static_cast<int>(idx);
        }
        if (e.start == e.end) c.fail(endp, "edge starts and ends at the same vertex " + std::to_string(e.start));
        if (es[i].contains("curvature")) {
          const std::string cp = ep + "/curvature";
          const Json* cv = &es[i]["curvature"];
          std::string cpath = cp;
          if (cv->is_object()) {
            const Json& type = c.member(*cv, "type", cp);
            if (!type.is_string()) c.fail(cp + "/type", "expected a string");
            const std::string t = type.get<std::string>();
            if (t != "quadratic" && t != "cubic")
              c.fail(cp + "/type", "unsupported curvature type '" + t + "', expected quadratic or cubic");
            cv = &c.member(*cv, "params", cp);
            cpath = cp + "/params";
          }
          const Json& arr = c.array(*cv, cpath, 1);
          std::vector<Vec2d> params;
          if (arr[0].is_array()) {
            if (arr.size() > 2) c.fail(cpath, "expected 1 or 2 control points, found " + std::to_string(arr.size()));
            for (size_t k = 0; k < arr.size(); ++k) params.push_back(c.pair(arr[k], cpath + "/" + std::to_string(k)));
          } else {
            params.push_back(c.pair(arr, cpath));
          }
          const Vec2d a = panel.vertices[e.start], b = panel.vertices[e.end];
          for (const Vec2d& q : params) {
            const Vec2d ctl = relative ? Vec2d(a + (b - a) * q[0] + perp(b - a) * q[1]) : Vec2d(q * scale);
            if (!(std::abs(ctl[0]) < 1e100 && std::abs(ctl[1]) < 1e100)) c.fail(cpath, "control point too large");
            e.controls.push_back(ctl);
          }
        }
        panel.edges.push_back(std::move(e));
      }
      pat.panels.push_back(std::move(panel));
    }
    if (pattern.contains("stitches")) {
      const Json& st = c.array(pattern["stitches"], "/pattern/stitches");
      for (size_t i = 0; i < st.size(); ++i) {
        const std::string sp = "/pattern/stitches/" + std::to_string(i);
        const Json& pairJ = c.array(st[i], sp, 2);
        if (pairJ.size() != 2) c.fail(sp, "expected 2 sides, found " + std::to_string(pairJ.size()));
        GarmentCodeStitch s;
        for (int k = 0; k < 2; ++k) {
          const std::string sidePath = sp + "/" + std::to_string(k);
          const Json& side = pairJ[k];
          const Json& pn = c.member(side, "panel", sidePath);
          if (!pn.is_string()) c.fail(sidePath + "/panel", std::string("expected a panel name, found ") + pn.type_name());
          GarmentCodeStitchSide ss;
          ss.panel = pn.get<std::string>();
          const int pi = pat.findPanel(ss.panel);
          if (pi < 0) c.fail(sidePath + "/panel", "no panel named '" + ss.panel + "'");
          const long long e = c.integer(c.member(side, "edge", sidePath), sidePath + "/edge");
          const int ne = static_cast<int>(pat.panels[pi].edges.size());
          if (e < 0 || e >= ne)
            c.fail(sidePath + "/edge", "edge " + std::to_string(e) + " out of range (panel '" + ss.panel + "' has " + std::to_string(ne) + " edges)");
          ss.edge = static_cast<int>(e);
          (k == 0 ? s.a : s.b) = ss;
        }
        pat.stitches.push_back(s);
      }
    }
    out = std::move(pat);
    return Status::success();
  } catch (const InputError& e) {
    return Status::fromInputError(e);
  } catch (const nlohmann::json::exception& e) {
    // Type errors we did not anticipate still come back as bad input, never a crash.
    return Status::failure(ExitCode::BadInput, formatLocated(filename, "", std::string("malformed JSON content: ") + e.what()));
  }
}

Status readGarmentCode(const std::string& path, GarmentCodePattern& out, Unit unit) {
  std::string text;
  Status s = readFileToString(path, text);
  if (!s.ok()) return s;
  return parseGarmentCode(text, path, out, unit);
}

std::vector<Vec2d> sampleEdge(const GarmentCodePanel& panel, int edge, int curveSegments) {
  TRUESEAMS_ASSERT(edge >= 0 && edge < static_cast<int>(panel.edges.size()), "edge index out of range");
  const GarmentCodeEdge& e = panel.edges[edge];
  const Vec2d a = panel.vertices[e.start], b = panel.vertices[e.end];
  std::vector<Vec2d> out;
  if (e.controls.empty()) return {a, b};
  const int n = std::max(2, curveSegments);
  for (int k = 0; k <= n; ++k) {
    const double t = static_cast<double>(k) / n, u = 1 - t;
    if (e.controls.size() == 1) {
      out.push_back(a * (u * u) + e.controls[0] * (2 * u * t) + b * (t * t));
    } else {
      out.push_back(a * (u * u * u) + e.controls[0] * (3 * u * u * t) + e.controls[1] * (3 * u * t * t) + b * (t * t * t));
    }
  }
  return out;
}

GarmentCodeMatch matchGarmentCode(const Garment& garment, const GarmentCodePattern& pattern,
                                  const GarmentCodeMatchOptions& opt) {
  GarmentCodeMatch result;
  constexpr int kSamples = 256;
  const size_t np = pattern.panels.size(), nq = garment.pieces.size();

  // Panel outlines: edges chained in file order, each without its last point.
  std::vector<std::vector<Vec2d>> panelPoly(np), panelSamples(np);
  std::vector<double> panelDiag(np, 0.0);
  for (size_t i = 0; i < np; ++i) {
    const GarmentCodePanel& pn = pattern.panels[i];
    for (int e = 0; e < static_cast<int>(pn.edges.size()); ++e) {
      auto s = sampleEdge(pn, e);
      panelPoly[i].insert(panelPoly[i].end(), s.begin(), s.end() - 1);
    }
    panelSamples[i] = resampleClosed(panelPoly[i], kSamples);
    Vec2d lo(1e300, 1e300), hi(-1e300, -1e300);
    for (const Vec2d& p : panelPoly[i]) { lo.minimize(p); hi.maximize(p); }
    panelDiag[i] = (hi - lo).norm();
  }
  // Piece outlines: the outer boundary loop in pattern space.
  std::vector<std::vector<Vec2d>> piecePoly(nq), pieceSamples(nq);
  std::vector<int> outerLoop(nq, -1);
  for (size_t j = 0; j < nq; ++j) {
    const Piece& pc = garment.pieces[j];
    for (size_t l = 0; l < pc.boundary.size(); ++l) if (pc.boundary[l].outer) outerLoop[j] = static_cast<int>(l);
    if (outerLoop[j] < 0) continue;
    for (int v : pc.boundary[outerLoop[j]].vertices) piecePoly[j].push_back(pc.pattern(v));
    pieceSamples[j] = resampleClosed(piecePoly[j], kSamples);
  }
  // 3D hints: where each panel and piece sits relative to the garment's centre.
  Vec3d panelMean(0, 0, 0), pieceMean(0, 0, 0);
  for (const auto& pn : pattern.panels) panelMean += pn.translation / static_cast<double>(std::max<size_t>(np, 1));
  std::vector<Vec3d> pieceCentre(nq, Vec3d(0, 0, 0));
  for (size_t j = 0; j < nq; ++j) {
    const Piece& pc = garment.pieces[j];
    for (auto v : pc.mesh.vertices()) pieceCentre[j] += pc.mesh.point(v);
    if (pc.mesh.n_vertices() > 0) pieceCentre[j] /= static_cast<double>(pc.mesh.n_vertices());
    pieceMean += pieceCentre[j] / static_cast<double>(nq);
  }

  std::vector<std::array<double, 4>> transforms = {{1, 0, 0, 1}};
  if (opt.allowAxisFlips)
    transforms = {{1, 0, 0, 1}, {1, 0, 0, -1}, {-1, 0, 0, 1}, {-1, 0, 0, -1},
                  {0, -1, 1, 0}, {0, 1, -1, 0}, {0, 1, 1, 0}, {0, -1, -1, 0}};

  struct Candidate {
    double cost;
    int panel, piece, transform;
    Vec2d offset;
    double rms;
  };
  std::vector<Candidate> cands;
  for (size_t i = 0; i < np; ++i) {
    const double signedAreaP = polyArea(panelPoly[i]);
    const double areaP = std::abs(signedAreaP), perP = perimeter(panelPoly[i]);
    for (size_t j = 0; j < nq; ++j) {
      if (piecePoly[j].size() < 3) continue;
      const double areaQ = std::abs(polyArea(piecePoly[j])), perQ = perimeter(piecePoly[j]);
      // Cheap rejection: far different sizes cannot be the same panel.
      if (areaP <= 0 || areaQ <= 0 || std::abs(areaQ / areaP - 1) > 0.5 || std::abs(perQ / perP - 1) > 0.5) continue;
      const Vec2d cq = lineCentroid(piecePoly[j]);
      double bestRms = std::numeric_limits<double>::infinity(), bestScore = bestRms;
      int bestT = 0;
      Vec2d bestOff(0, 0);
      for (size_t t = 0; t < transforms.size(); ++t) {
        std::vector<Vec2d> q(panelSamples[i].size());
        for (size_t k = 0; k < q.size(); ++k) q[k] = transformPoint(transforms[t], panelSamples[i][k]);
        std::vector<Vec2d> qPoly(panelPoly[i].size());
        for (size_t k = 0; k < qPoly.size(); ++k) qPoly[k] = transformPoint(transforms[t], panelPoly[i][k]);
        Vec2d off = cq - lineCentroid(qPoly);
        // Refine the translation (ICP, translation only, trimmed): sampled centroids
        // differ when the outlines do, and an edge the mesh lacks (a curve exported
        // straight) must not drag the rest out of place, so the worst 30% of
        // correspondences do not vote.
        double rms = 0;
        std::vector<std::pair<double, Vec2d>> corr(q.size());
        for (int iter = 0; iter < 12; ++iter) {
          const auto& poly = piecePoly[j];
          for (size_t k = 0; k < q.size(); ++k) {
            const Vec2d x = q[k] + off;
            double best = std::numeric_limits<double>::infinity();
            Vec2d bestPt = x;
            for (size_t s = 0; s < poly.size(); ++s) {
              const Vec2d& a = poly[s];
              const Vec2d& b = poly[(s + 1) % poly.size()];
              const Vec2d ab = b - a;
              const double l2 = ab.sqrnorm();
              const double tt = l2 > 0 ? std::clamp(((x - a) | ab) / l2, 0.0, 1.0) : 0.0;
              const Vec2d y = a + ab * tt;
              const double d2 = (y - x).sqrnorm();
              if (d2 < best) { best = d2; bestPt = y; }
            }
            corr[k] = {best, bestPt - x};
          }
          double sum2 = 0;
          for (const auto& cpair : corr) sum2 += cpair.first;
          rms = sum2 / q.size();  // forward part; the symmetric part is added below
          const size_t keep = std::max<size_t>(1, corr.size() * 7 / 10);
          std::nth_element(corr.begin(), corr.begin() + (keep - 1), corr.end(),
                           [](const auto& x, const auto& y) { return x.first < y.first; });
          Vec2d shift(0, 0);
          for (size_t k = 0; k < keep; ++k) shift += corr[k].second;
          shift /= static_cast<double>(keep);
          if (iter == 11 || shift.norm() < 1e-9 * std::max(panelDiag[i], 1e-12)) break;
          off += shift;
        }
        {
          // Symmetric distance once aligned: piece samples against the panel outline too,
          // so a panel matching only part of a larger piece does not score well.
          // (Against the full outline, not its samples, which cut corners.)
          std::vector<Vec2d> aligned(qPoly.size());
          for (size_t k = 0; k < qPoly.size(); ++k) aligned[k] = qPoly[k] + off;
          double back2 = 0;
          for (const Vec2d& p : pieceSamples[j]) back2 += polyDist2(p, aligned, true);
          rms = std::sqrt(0.5 * (rms + back2 / pieceSamples[j].size()));
        }
        // Near-symmetric panels fit a rotation and a mirror almost equally well; then the
        // panel's own winding decides: pieces run counter-clockwise, so a clockwise panel
        // (GarmentCode lists mirrored panels so) is a mirror of its piece.
        const double det = transforms[t][0] * transforms[t][3] - transforms[t][1] * transforms[t][2];
        const double score = rms / std::max(panelDiag[i], 1e-12) + ((det > 0) == (signedAreaP > 0) ? 0.0 : 1e-3);
        if (score < bestScore) { bestScore = score; bestRms = rms; bestT = static_cast<int>(t); bestOff = off; }
      }
      const double rel = bestRms / std::max(panelDiag[i], 1e-12);
      if (!(rel <= opt.tolerance)) continue;  // also drops NaN from degenerate outlines
      // Tie-break between mirror-identical panels by where they sit in 3D.
      double hint = 0;
      const Vec3d a = pattern.panels[i].translation - panelMean, b = pieceCentre[j] - pieceMean;
      if (a.norm() > 0 && b.norm() > 0) hint = 0.5 * (1 - (a | b) / (a.norm() * b.norm()));
      if (!std::isfinite(hint)) hint = 0;
      cands.push_back({rel + 0.01 * hint, static_cast<int>(i), static_cast<int>(j), bestT, bestOff, bestRms});
    }
  }
  std::sort(cands.begin(), cands.end(), [](const Candidate& x, const Candidate& y) {
    return x.cost < y.cost || (x.cost == y.cost && (x.panel < y.panel || (x.panel == y.panel && x.piece < y.piece)));
  });
  std::vector<char> panelDone(np, 0), pieceDone(nq, 0);
  for (const Candidate& c : cands) {
    if (panelDone[c.panel] || pieceDone[c.piece]) continue;
    panelDone[c.panel] = pieceDone[c.piece] = 1;
    PanelMatch m;
    m.panel = c.panel;
    m.piece = c.piece;
    m.transform = transforms[c.transform];
    m.offset = c.offset;
    m.rmsDistance = c.rms;
    const GarmentCodePanel& pn = pattern.panels[c.panel];
    const Piece& pc = garment.pieces[c.piece];
    if (c.rms > 0.01 * panelDiag[c.panel])
      result.warnings.push_back("panel '" + pn.name + "' matches piece '" + pc.name + "' only loosely (RMS boundary distance " +
                                std::to_string(c.rms) + " mm): the pattern and the mesh may differ");
    // Edges → ranges on the outer loop.
    const int loop = outerLoop[c.piece];
    const auto& lv = pc.boundary[loop].vertices;
    const int n = static_cast<int>(lv.size());
    auto toPiece = [&](const Vec2d& p) { return transformPoint(m.transform, p) + m.offset; };
    std::vector<int> nearest(pn.vertices.size(), 0);
    for (size_t k = 0; k < pn.vertices.size(); ++k) {
      const Vec2d x = toPiece(pn.vertices[k]);
      double best = std::numeric_limits<double>::infinity();
      for (int s = 0; s < n; ++s) {
        const double d2 = (pc.pattern(lv[s]) - x).sqrnorm();
        if (d2 < best) { best = d2; nearest[k] = s; }
      }
    }
    for (int e = 0; e < static_cast<int>(pn.edges.size()); ++e) {
      std::vector<Vec2d> curve = sampleEdge(pn, e);
      for (Vec2d& p : curve) p = toPiece(p);
      const int ps = nearest[pn.edges[e].start], pe = nearest[pn.edges[e].end];
      BoundaryRange r{-1, -1, 0, 0};
      bool reversed = false;
      if (ps == pe) {
        result.warnings.push_back("panel '" + pn.name + "' edge " + std::to_string(e) +
                                  ": both endpoints map to the same boundary vertex; edge left unmapped");
      } else {
        // Two candidate runs between the endpoint vertices; keep the one on the curve.
        auto meanDist = [&](int from, int segs) {
          double sum = 0;
          for (int s = 0; s <= segs; ++s) sum += std::sqrt(polyDist2(pc.pattern(lv[(from + s) % n]), curve, false));
          return sum / (segs + 1);
        };
        const int fwd = ((pe - ps) % n + n) % n, bwd = n - fwd;
        const double df = meanDist(ps, fwd), db = meanDist(pe, bwd);
        if (df <= db) r = BoundaryRange{c.piece, loop, ps, fwd};
        else { r = BoundaryRange{c.piece, loop, pe, bwd}; reversed = true; }
      }
      m.edges.push_back(r);
      m.edgeReversed.push_back(reversed);
    }
    result.panels.push_back(std::move(m));
  }
  std::sort(result.panels.begin(), result.panels.end(), [](const PanelMatch& x, const PanelMatch& y) { return x.panel < y.panel; });
  for (size_t i = 0; i < np; ++i) if (!panelDone[i]) result.unmatchedPanels.push_back(pattern.panels[i].name);
  for (size_t j = 0; j < nq; ++j) if (!pieceDone[j]) result.unmatchedPieces.push_back(garment.pieces[j].name);
  for (size_t s = 0; s < pattern.stitches.size(); ++s) {
    const GarmentCodeStitch& st = pattern.stitches[s];
    StitchMatch sm;
    sm.stitch = static_cast<int>(s);
    auto side = [&](const GarmentCodeStitchSide& ss) {
      const PanelMatch* m = result.forPanel(pattern.findPanel(ss.panel));
      if (!m || ss.edge < 0 || ss.edge >= static_cast<int>(m->edges.size())) return BoundaryRange{-1, -1, 0, 0};
      return m->edges[ss.edge];
    };
    sm.a = side(st.a);
    sm.b = side(st.b);
    sm.mapped = sm.a.piece >= 0 && sm.b.piece >= 0;
    if (!sm.mapped)
      result.warnings.push_back("stitch " + std::to_string(s) + " (" + st.a.panel + " edge " + std::to_string(st.a.edge) + ", " +
                                st.b.panel + " edge " + std::to_string(st.b.edge) + "): a side is on an unmatched panel or edge");
    result.stitches.push_back(sm);
  }
  return result;
}

}  // namespace trueseams::io
