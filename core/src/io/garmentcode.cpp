#include "trueseams/io/garmentcode.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include <Eigen/Dense>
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
        // Two forms: [{panel, edge}, {panel, edge}], or the older {"from": ..., "to": ...}.
        const Json* sides[2];
        std::string sidePaths[2];
        if (st[i].is_object()) {
          sides[0] = &c.member(st[i], "from", sp);
          sides[1] = &c.member(st[i], "to", sp);
          sidePaths[0] = sp + "/from";
          sidePaths[1] = sp + "/to";
        } else {
          const Json& pairJ = c.array(st[i], sp, 2);
          if (pairJ.size() != 2) c.fail(sp, "expected 2 sides, found " + std::to_string(pairJ.size()));
          for (int k = 0; k < 2; ++k) {
            sides[k] = &pairJ[k];
            sidePaths[k] = sp + "/" + std::to_string(k);
          }
        }
        GarmentCodeStitch s;
        for (int k = 0; k < 2; ++k) {
          const std::string& sidePath = sidePaths[k];
          const Json& side = *sides[k];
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

namespace {

constexpr double kTwoPi = 6.283185307179586;

PanelPlacement makePlacement(double angle, bool reflected, const Vec2d& t) {
  PanelPlacement p;
  p.angle = std::remainder(angle, kTwoPi);
  if (p.angle <= -0.5 * kTwoPi) p.angle += kTwoPi;
  p.reflected = reflected;
  p.translation = t;
  return p;
}

// A closed polyline with the boxes of runs of its segments, for nearest-point queries:
// the fits ask it for every panel sample in every iteration, and a run whose box lies
// farther than the best point so far cannot hold a nearer one.
struct ClosedPolyline {
  static constexpr size_t kRun = 16;
  const std::vector<Vec2d>* points = nullptr;
  std::vector<std::array<double, 4>> runBoxes;  // lo x, lo y, hi x, hi y of segments [kRun r, kRun (r + 1))

  explicit ClosedPolyline(const std::vector<Vec2d>& poly) : points(&poly) {
    for (size_t r = 0; r * kRun < poly.size(); ++r) {
      const double inf = std::numeric_limits<double>::infinity();
      std::array<double, 4> b{{inf, inf, -inf, -inf}};
      for (size_t s = r * kRun; s < std::min(poly.size(), (r + 1) * kRun); ++s)
        for (const Vec2d& p : {poly[s], poly[(s + 1) % poly.size()]}) {
          b[0] = std::min(b[0], p[0]);
          b[1] = std::min(b[1], p[1]);
          b[2] = std::max(b[2], p[0]);
          b[3] = std::max(b[3], p[1]);
        }
      runBoxes.push_back(b);
    }
  }
};

// Nearest point on a closed polyline, and the unit normal of the boundary there (the first
// nearest segment, in order, as a scan of every segment finds it).
Vec2d nearestOnClosed(const Vec2d& x, const ClosedPolyline& line, double* dist2, Vec2d* normal = nullptr) {
  const std::vector<Vec2d>& poly = *line.points;
  double best = std::numeric_limits<double>::infinity();
  Vec2d bestPt = x;
  size_t bestSeg = 0;
  for (size_t r = 0; r < line.runBoxes.size(); ++r) {
    const auto& b = line.runBoxes[r];
    const double dx = std::max({0.0, b[0] - x[0], x[0] - b[2]}), dy = std::max({0.0, b[1] - x[1], x[1] - b[3]});
    if (dx * dx + dy * dy >= best) continue;  // no segment of the run is nearer
    for (size_t s = r * ClosedPolyline::kRun; s < std::min(poly.size(), (r + 1) * ClosedPolyline::kRun); ++s) {
      const Vec2d& a = poly[s];
      const Vec2d ab = poly[(s + 1) % poly.size()] - a;
      const double l2 = ab.sqrnorm();
      const double t = l2 > 0 ? std::clamp(((x - a) | ab) / l2, 0.0, 1.0) : 0.0;
      const Vec2d y = a + ab * t;
      const double d2 = (y - x).sqrnorm();
      if (d2 < best) { best = d2; bestPt = y; bestSeg = s; }
    }
  }
  if (dist2) *dist2 = best;
  if (normal) {
    const Vec2d ab = poly[(bestSeg + 1) % poly.size()] - poly[bestSeg];
    *normal = ab.norm() > 0 ? Vec2d(-ab[1], ab[0]) / ab.norm() : Vec2d(0, 0);
  }
  return bestPt;
}

// Every k-th point, for the cheap passes.
std::vector<Vec2d> subsample(const std::vector<Vec2d>& pts, size_t count) {
  if (pts.size() <= count) return pts;
  std::vector<Vec2d> out;
  for (size_t k = 0; k < count; ++k) out.push_back(pts[k * pts.size() / count]);
  return out;
}

// Rigid ICP of panel samples `q` (panel frame) onto the closed polyline `target`, the
// reflection fixed: nearest points, the worst 30% left out (an edge the mesh lacks, a
// curve exported straight, must not drag the rest), then the least-squares motion:
// point to point (2D Procrustes; robust from far) or point to line (linearised, fast to
// converge once close: point to point creeps along the outline).
void rigidIcp(const std::vector<Vec2d>& q, const std::vector<Vec2d>& target, int iterations, bool pointToLine,
              double diag, PanelPlacement& pl) {
  std::vector<std::pair<double, size_t>> order(q.size());
  std::vector<Vec2d> x(q.size()), y(q.size()), nrm(q.size());
  if (q.size() < 3 || target.size() < 2) return;
  const ClosedPolyline line(target);
  const size_t keep = std::max<size_t>(3, q.size() * 7 / 10);
  for (int it = 0; it < iterations; ++it) {
    for (size_t k = 0; k < q.size(); ++k) {
      double d2;
      x[k] = pl.apply(q[k]);
      y[k] = nearestOnClosed(x[k], line, &d2, &nrm[k]);
      order[k] = {d2, k};
    }
    std::nth_element(order.begin(), order.begin() + (keep - 1), order.end());
    Vec2d cx(0, 0), cy(0, 0);
    for (size_t i = 0; i < keep; ++i) {
      cx += x[order[i].second];
      cy += y[order[i].second];
    }
    cx /= static_cast<double>(keep);
    cy /= static_cast<double>(keep);
    // The update: rotate by `delta` about cx, then move by `shift`.
    double delta = 0;
    Vec2d shift(0, 0);
    if (pointToLine) {
      Eigen::Matrix3d jtj = Eigen::Matrix3d::Zero();
      Eigen::Vector3d jtr = Eigen::Vector3d::Zero();
      for (size_t i = 0; i < keep; ++i) {
        const size_t k = order[i].second;
        const Vec2d r = x[k] - cx;
        const Eigen::Vector3d j(nrm[k][0] * -r[1] + nrm[k][1] * r[0], nrm[k][0], nrm[k][1]);
        jtj += j * j.transpose();
        jtr += j * ((x[k] - y[k]) | nrm[k]);
      }
      const Eigen::Vector3d z = jtj.ldlt().solve(-jtr);
      if (!z.allFinite()) break;
      delta = z[0];
      shift = Vec2d(z[1], z[2]);
    } else {
      double sxx = 0, sxy = 0;  // sums of a.b and a x b over the centred pairs
      for (size_t i = 0; i < keep; ++i) {
        const Vec2d a = x[order[i].second] - cx, b = y[order[i].second] - cy;
        sxx += a[0] * b[0] + a[1] * b[1];
        sxy += a[0] * b[1] - a[1] * b[0];
      }
      delta = std::atan2(sxy, sxx);
      shift = cy - cx;
    }
    const double c = std::cos(delta), sn = std::sin(delta);
    const Vec2d t = pl.translation - cx;
    pl = makePlacement(pl.angle + delta, pl.reflected, Vec2d(c * t[0] - sn * t[1], sn * t[0] + c * t[1]) + cx + shift);
    if (shift.norm() + std::abs(delta) * diag < 1e-10 * std::max(diag, 1e-300)) break;
  }
}

}  // namespace

Vec2d PanelPlacement::apply(const Vec2d& p) const {
  const double c = std::cos(angle), s = std::sin(angle);
  const double x = p[0], y = reflected ? -p[1] : p[1];
  return Vec2d(c * x - s * y + translation[0], s * x + c * y + translation[1]);
}

Vec2d PanelPlacement::applyInverse(const Vec2d& q) const {
  const double c = std::cos(angle), s = std::sin(angle);
  const Vec2d d = q - translation;
  const double x = c * d[0] + s * d[1], y = -s * d[0] + c * d[1];
  return Vec2d(x, reflected ? -y : y);
}

GarmentCodeMatch matchGarmentCode(const Garment& garment, const GarmentCodePattern& pattern,
                                  const GarmentCodeMatchOptions& opt) {
  TRUESEAMS_ASSERT(opt.rotationSeeds >= 1 && opt.tolerance > 0, "GarmentCode match options out of range");
  GarmentCodeMatch result;
  constexpr int kSamples = 256;
  const size_t np = pattern.panels.size(), nq = garment.pieces.size();

  // Panel outlines: edges chained in file order, each without its last point.
  std::vector<std::vector<Vec2d>> panelPoly(np), panelSamples(np);
  std::vector<double> panelDiag(np, 0.0);
  for (size_t i = 0; i < np; ++i) {
    const GarmentCodePanel& pn = pattern.panels[i];
    for (int e = 0; e < static_cast<int>(pn.edges.size()); ++e) {
      auto smp = sampleEdge(pn, e);
      panelPoly[i].insert(panelPoly[i].end(), smp.begin(), smp.end() - 1);
    }
    panelSamples[i] = resampleClosed(panelPoly[i], kSamples);
    Vec2d lo(1e300, 1e300), hi(-1e300, -1e300);
    for (const Vec2d& p : panelPoly[i]) { lo.minimize(p); hi.maximize(p); }
    panelDiag[i] = (hi - lo).norm();
  }
  // Piece outlines: the outer boundary loop in pattern space; resampled copies for ICP.
  std::vector<std::vector<Vec2d>> piecePoly(nq), pieceSamples(nq), pieceDense(nq);
  std::vector<int> outerLoop(nq, -1);
  for (size_t j = 0; j < nq; ++j) {
    const Piece& pc = garment.pieces[j];
    for (size_t l = 0; l < pc.boundary.size(); ++l) if (pc.boundary[l].outer) outerLoop[j] = static_cast<int>(l);
    if (outerLoop[j] < 0) continue;
    for (int v : pc.boundary[outerLoop[j]].vertices) piecePoly[j].push_back(pc.pattern(v));
    pieceSamples[j] = resampleClosed(piecePoly[j], kSamples);
    pieceDense[j] = piecePoly[j].size() > 4 * kSamples ? resampleClosed(piecePoly[j], 4 * kSamples) : piecePoly[j];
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

  struct Candidate {
    double cost;
    int panel, piece;
    std::vector<PanelPlacement> fits;  // best first; the others fit (almost) as well
  };
  std::vector<Candidate> cands;
  for (size_t i = 0; i < np; ++i) {
    const double signedAreaP = polyArea(panelPoly[i]);
    const double areaP = std::abs(signedAreaP), perP = perimeter(panelPoly[i]);
    const double diag = std::max(panelDiag[i], 1e-300);
    const std::vector<Vec2d> coarseQ = subsample(panelSamples[i], 64), midQ = subsample(panelSamples[i], 128);
    const Vec2d cp = lineCentroid(panelPoly[i]);
    for (size_t j = 0; j < nq; ++j) {
      if (piecePoly[j].size() < 3) continue;
      const double areaQ = std::abs(polyArea(piecePoly[j])), perQ = perimeter(piecePoly[j]);
      // Cheap rejection: far different sizes cannot be the same panel.
      if (areaP <= 0 || areaQ <= 0 || std::abs(areaQ / areaP - 1) > 0.5 || std::abs(perQ / perP - 1) > 0.5) continue;
      const Vec2d cq = lineCentroid(piecePoly[j]);
      const std::vector<Vec2d> coarseTarget = subsample(pieceSamples[j], 128);
      // Seeds: centroids aligned, every rotation step, both reflections; scored cheaply.
      struct Seed { double score; PanelPlacement pl; };
      std::vector<Seed> seeds;
      const int nSeeds = opt.rigid ? opt.rotationSeeds : 1;
      for (int refl = 0; refl < (opt.rigid ? 2 : 1); ++refl)
        for (int k = 0; k < nSeeds; ++k) {
          PanelPlacement pl = makePlacement(kTwoPi * k / nSeeds, refl == 1, Vec2d(0, 0));
          pl.translation = cq - pl.apply(cp);
          double sum = 0;
          for (const Vec2d& q : coarseQ) {
            const Vec2d x = pl.apply(q);
            double best = std::numeric_limits<double>::infinity();
            for (const Vec2d& y : coarseTarget) best = std::min(best, (y - x).sqrnorm());
            sum += best;
          }
          seeds.push_back({sum / coarseQ.size(), pl});
        }
      // Refine the two best seeds of each reflection.
      std::vector<PanelPlacement> fits;
      for (int refl = 0; refl < (opt.rigid ? 2 : 1); ++refl) {
        std::vector<Seed> mine;
        for (const Seed& sd : seeds) if (sd.pl.reflected == (refl == 1)) mine.push_back(sd);
        std::sort(mine.begin(), mine.end(), [](const Seed& x, const Seed& y) { return x.score < y.score; });
        for (size_t k = 0; k < std::min<size_t>(2, mine.size()); ++k) {
          PanelPlacement pl = mine[k].pl;
          if (opt.rigid) {
            rigidIcp(midQ, coarseTarget, 20, false, diag, pl);
            rigidIcp(panelSamples[i], pieceDense[j], 20, true, diag, pl);
          } else {
            // Translation only: trimmed mean shift.
            const ClosedPolyline line(pieceDense[j]);
            for (int it = 0; it < 15; ++it) {
              std::vector<std::pair<double, Vec2d>> corr;
              for (const Vec2d& q : panelSamples[i]) {
                double d2;
                const Vec2d x = pl.apply(q);
                corr.push_back({0, nearestOnClosed(x, line, &d2) - x});
                corr.back().first = d2;
              }
              const size_t keep = std::max<size_t>(1, corr.size() * 7 / 10);
              std::nth_element(corr.begin(), corr.begin() + (keep - 1), corr.end(),
                               [](const auto& x, const auto& y) { return x.first < y.first; });
              Vec2d shift(0, 0);
              for (size_t m = 0; m < keep; ++m) shift += corr[m].second;
              pl.translation += shift / static_cast<double>(keep);
            }
          }
          // Symmetric distance once aligned: piece samples against the panel outline too,
          // so a panel matching only part of a larger piece does not score well.
          // (Against the full outlines, not their samples, which cut corners.)
          std::vector<Vec2d> placed(panelPoly[i].size());
          for (size_t m = 0; m < placed.size(); ++m) placed[m] = pl.apply(panelPoly[i][m]);
          double fwd = 0, back = 0;
          for (const Vec2d& q : panelSamples[i]) fwd += polyDist2(pl.apply(q), piecePoly[j], true);
          for (const Vec2d& p : pieceSamples[j]) back += polyDist2(p, placed, true);
          pl.rms = std::sqrt(0.5 * (fwd / panelSamples[i].size() + back / pieceSamples[j].size()));
          fits.push_back(pl);
        }
      }
      // Near-symmetric panels fit a rotation and a mirror almost equally well; the panel's
      // own winding orders them: pieces run counter-clockwise, so a clockwise panel
      // (GarmentCode lists mirrored panels so) is a mirror of its piece. Stitches decide
      // between them later.
      auto score = [&](const PanelPlacement& pl) {
        return pl.rms / diag + (pl.reflected == (signedAreaP > 0) ? 1e-3 : 0.0);
      };
      std::sort(fits.begin(), fits.end(), [&](const PanelPlacement& x, const PanelPlacement& y) { return score(x) < score(y); });
      const double rel = fits.empty() ? std::numeric_limits<double>::infinity() : fits.front().rms / diag;
      if (!(rel <= opt.tolerance)) continue;  // also drops NaN from degenerate outlines
      // Keep the alternatives that fit about as well and really differ.
      std::vector<PanelPlacement> distinct;
      const double slack = std::max(1.5 * fits.front().rms, fits.front().rms + 2e-3 * diag);
      for (const PanelPlacement& f : fits) {
        if (f.rms > slack) continue;
        bool same = false;
        for (const PanelPlacement& d : distinct)
          same |= d.reflected == f.reflected && std::abs(std::remainder(d.angle - f.angle, kTwoPi)) < 0.1 &&
                  (d.translation - f.translation).norm() < 0.05 * diag;
        if (!same) distinct.push_back(f);
      }
      // Tie-break between pieces of one shape by where they sit in 3D.
      double hint = 0;
      const Vec3d a = pattern.panels[i].translation - panelMean, b = pieceCentre[j] - pieceMean;
      if (a.norm() > 0 && b.norm() > 0) hint = 0.5 * (1 - (a | b) / (a.norm() * b.norm()));
      if (!std::isfinite(hint)) hint = 0;
      cands.push_back({rel + 0.01 * hint, static_cast<int>(i), static_cast<int>(j), std::move(distinct)});
    }
  }
  std::sort(cands.begin(), cands.end(), [](const Candidate& x, const Candidate& y) {
    return x.cost < y.cost || (x.cost == y.cost && (x.panel < y.panel || (x.panel == y.panel && x.piece < y.piece)));
  });

  // Panel edges -> ranges on the piece's outer loop, for one placement.
  auto mapEdges = [&](PanelMatch& m, std::vector<std::string>* warnings) {
    const GarmentCodePanel& pn = pattern.panels[m.panel];
    const Piece& pc = garment.pieces[m.piece];
    const int loop = outerLoop[m.piece];
    const auto& lv = pc.boundary[loop].vertices;
    const int n = static_cast<int>(lv.size());
    m.edges.clear();
    m.edgeReversed.clear();
    std::vector<int> nearest(pn.vertices.size(), 0);
    for (size_t k = 0; k < pn.vertices.size(); ++k) {
      const Vec2d x = m.placement.apply(pn.vertices[k]);
      double best = std::numeric_limits<double>::infinity();
      for (int sv = 0; sv < n; ++sv) {
        const double d2 = (pc.pattern(lv[sv]) - x).sqrnorm();
        if (d2 < best) { best = d2; nearest[k] = sv; }
      }
    }
    for (int e = 0; e < static_cast<int>(pn.edges.size()); ++e) {
      std::vector<Vec2d> curve = sampleEdge(pn, e);
      for (Vec2d& p : curve) p = m.placement.apply(p);
      const int ps = nearest[pn.edges[e].start], pe = nearest[pn.edges[e].end];
      BoundaryRange r{-1, -1, 0, 0};
      bool reversed = false;
      if (ps == pe) {
        if (warnings)
          warnings->push_back("panel '" + pn.name + "' edge " + std::to_string(e) +
                              ": both endpoints map to the same boundary vertex; edge left unmapped");
      } else {
        // Two candidate runs between the endpoint vertices; keep the one on the curve.
        auto meanDist = [&](int from, int segs) {
          double sum = 0;
          for (int k = 0; k <= segs; ++k) sum += std::sqrt(polyDist2(pc.pattern(lv[(from + k) % n]), curve, false));
          return sum / (segs + 1);
        };
        const int fwd = ((pe - ps) % n + n) % n, bwd = n - fwd;
        if (meanDist(ps, fwd) <= meanDist(pe, bwd)) r = BoundaryRange{m.piece, loop, ps, fwd};
        else { r = BoundaryRange{m.piece, loop, pe, bwd}; reversed = true; }
      }
      m.edges.push_back(r);
      m.edgeReversed.push_back(reversed);
    }
  };

  std::vector<char> panelDone(np, 0), pieceDone(nq, 0);
  std::vector<std::vector<PanelPlacement>> alternatives;
  for (Candidate& c : cands) {
    if (panelDone[c.panel] || pieceDone[c.piece]) continue;
    panelDone[c.panel] = pieceDone[c.piece] = 1;
    PanelMatch m;
    m.panel = c.panel;
    m.piece = c.piece;
    m.placement = c.fits.front();
    result.panels.push_back(m);
    alternatives.push_back(std::move(c.fits));
  }
  std::vector<int> matchOf(np, -1);
  for (size_t k = 0; k < result.panels.size(); ++k) {
    matchOf[result.panels[k].panel] = static_cast<int>(k);
    mapEdges(result.panels[k], nullptr);
  }

  // A stitch holds when its two ranges meet end to end in 3D (sewn sides run opposite).
  auto sideRange = [&](const GarmentCodeStitchSide& ss) {
    const int k = matchOf[pattern.findPanel(ss.panel)];
    if (k < 0) return BoundaryRange{-1, -1, 0, 0};
    const PanelMatch& m = result.panels[k];
    return ss.edge >= 0 && ss.edge < static_cast<int>(m.edges.size()) ? m.edges[ss.edge] : BoundaryRange{-1, -1, 0, 0};
  };
  auto holds = [&](const GarmentCodeStitch& st) {
    const BoundaryRange a = sideRange(st.a), b = sideRange(st.b);
    if (a.piece < 0 || b.piece < 0) return false;
    const Piece& pa = garment.pieces[a.piece];
    const Piece& pb = garment.pieces[b.piece];
    const auto va = rangeVertices(pa, a), vb = rangeVertices(pb, b);
    auto at = [](const Piece& p, int v) { return p.mesh.point(VertexHandle(v)); };
    const double gap = std::max((at(pa, va.front()) - at(pb, vb.back())).norm(), (at(pa, va.back()) - at(pb, vb.front())).norm());
    return gap <= 0.05 * std::max(rangeLength3d(pa, a), rangeLength3d(pb, b));
  };
  for (int round = 0; round < 3; ++round) {
    bool changed = false;
    for (size_t k = 0; k < result.panels.size(); ++k) {
      if (alternatives[k].size() < 2) continue;
      PanelMatch& m = result.panels[k];
      const std::string& name = pattern.panels[m.panel].name;
      auto held = [&]() {
        int n = 0;
        for (const auto& st : pattern.stitches) if ((st.a.panel == name || st.b.panel == name) && holds(st)) ++n;
        return n;
      };
      const PanelPlacement current = m.placement;
      int bestHeld = held();
      PanelPlacement best = current;
      for (const PanelPlacement& alt : alternatives[k]) {
        m.placement = alt;
        mapEdges(m, nullptr);
        const int h = held();
        if (h > bestHeld) { bestHeld = h; best = alt; }
      }
      m.placement = best;
      mapEdges(m, nullptr);
      changed |= best.angle != current.angle || best.reflected != current.reflected;
    }
    if (!changed) break;
  }
  for (PanelMatch& m : result.panels) {
    mapEdges(m, &result.warnings);
    const GarmentCodePanel& pn = pattern.panels[m.panel];
    if (m.placement.rms > 0.01 * panelDiag[m.panel])
      result.warnings.push_back("panel '" + pn.name + "' matches piece '" + garment.pieces[m.piece].name +
                                "' only loosely (RMS boundary distance " + std::to_string(m.placement.rms) +
                                " mm): the pattern and the mesh may differ");
  }
  std::sort(result.panels.begin(), result.panels.end(), [](const PanelMatch& x, const PanelMatch& y) { return x.panel < y.panel; });
  for (size_t i = 0; i < np; ++i) if (!panelDone[i]) result.unmatchedPanels.push_back(pattern.panels[i].name);
  for (size_t j = 0; j < nq; ++j) if (!pieceDone[j]) result.unmatchedPieces.push_back(garment.pieces[j].name);
  for (size_t si = 0; si < pattern.stitches.size(); ++si) {
    const GarmentCodeStitch& st = pattern.stitches[si];
    StitchMatch sm;
    sm.stitch = static_cast<int>(si);
    auto side = [&](const GarmentCodeStitchSide& ss) {
      const PanelMatch* m = result.forPanel(pattern.findPanel(ss.panel));
      if (!m || ss.edge < 0 || ss.edge >= static_cast<int>(m->edges.size())) return BoundaryRange{-1, -1, 0, 0};
      return m->edges[ss.edge];
    };
    sm.a = side(st.a);
    sm.b = side(st.b);
    sm.mapped = sm.a.piece >= 0 && sm.b.piece >= 0;
    if (!sm.mapped)
      result.warnings.push_back("stitch " + std::to_string(si) + " (" + st.a.panel + " edge " + std::to_string(st.a.edge) + ", " +
                                st.b.panel + " edge " + std::to_string(st.b.edge) + "): a side is on an unmatched panel or edge");
    result.stitches.push_back(sm);
  }
  return result;
}

}  // namespace trueseams::io
