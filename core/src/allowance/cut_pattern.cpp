#include "trueseams/allowance/cut_pattern.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numeric>
#include <sstream>

#include "trueseams/plan/load_job.h"
#include "trueseams/util/xml_escape.h"

namespace trueseams {
namespace {

std::string num(double v) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.4f", v);
  std::string s(buf);
  // Trim trailing zeros for compact files.
  while (!s.empty() && s.back() == '0') s.pop_back();
  if (!s.empty() && s.back() == '.') s.pop_back();
  if (s == "-0") s = "0";
  return s;
}

/// Area centroid of a polygon (its first vertex for a degenerate one).
Vec2d centroid(const std::vector<Vec2d>& p) {
  if (p.empty()) return Vec2d(0, 0);
  double a = 0, cx = 0, cy = 0;
  for (size_t i = 0; i < p.size(); ++i) {
    // Relative to p[0]: islands sit far from the origin.
    const Vec2d u = p[i] - p[0], v = p[(i + 1) % p.size()] - p[0];
    const double c = u[0] * v[1] - v[0] * u[1];
    a += c;
    cx += (u[0] + v[0]) * c;
    cy += (u[1] + v[1]) * c;
  }
  if (a == 0) return p[0];
  return p[0] + Vec2d(cx / (3 * a), cy / (3 * a));
}

/// Rotation (by at most 90°) turning the polygon's longest principal axis vertical.
PieceFrame principalFrame(const std::vector<Vec2d>& p) {
  const Vec2d c = centroid(p);
  double a = 0, xx = 0, yy = 0, xy = 0;  // second moments about the centroid (signed area weight)
  for (size_t i = 0; i < p.size(); ++i) {
    const Vec2d u = p[i] - c, v = p[(i + 1) % p.size()] - c;
    const double k = u[0] * v[1] - v[0] * u[1];
    a += k;
    xx += (u[0] * u[0] + u[0] * v[0] + v[0] * v[0]) * k;
    yy += (u[1] * u[1] + u[1] * v[1] + v[1] * v[1]) * k;
    xy += (u[0] * v[1] + 2 * u[0] * u[1] + 2 * v[0] * v[1] + v[0] * u[1]) * k;
  }
  if (a == 0) return PieceFrame{};
  if (a < 0) {  // clockwise: every moment came out negated
    xx = -xx;
    yy = -yy;
    xy = -xy;
  }
  // Unnormalised moments share one factor, which the angle does not see.
  const double phi = 0.5 * std::atan2(2 * (xy / 2), xx - yy);
  double angle = M_PI / 2 - phi;
  while (angle > M_PI / 2 + 1e-12) angle -= M_PI;
  while (angle <= -M_PI / 2 + 1e-12) angle += M_PI;
  return PieceFrame::fromAngle(angle, false, Vec2d(0, 0));
}

PieceFrame then(const PieceFrame& f, const Vec2d& t) {
  PieceFrame g = f;
  g.translation += t;
  return g;
}

/// A line from a to b with an open arrow head at both ends.
std::vector<std::array<Vec2d, 2>> grainStrokes(const std::array<Vec2d, 2>& g) {
  const Vec2d d = g[1] - g[0];
  const double len = d.norm();
  std::vector<std::array<Vec2d, 2>> out = {g};
  if (len <= 0) return out;
  const Vec2d u = d / len, n(-u[1], u[0]);
  const double h = std::min(5.0, 0.15 * len);
  for (int end = 0; end < 2; ++end) {
    const Vec2d tip = g[end];
    const Vec2d back = end == 0 ? u : Vec2d(-u);
    out.push_back({tip, tip + back * h + n * (0.5 * h)});
    out.push_back({tip, tip + back * h - n * (0.5 * h)});
  }
  return out;
}

/// The scale bar's strokes: the bar and a tick every tenth (longer at both ends and middle).
std::vector<std::array<Vec2d, 2>> scaleStrokes(const CutLayout& l) {
  const Vec2d a = l.scaleBar[0], b = l.scaleBar[1];
  std::vector<std::array<Vec2d, 2>> out = {{a, b}};
  for (int k = 0; k <= 10; ++k) {
    const Vec2d p = a + (b - a) * (k / 10.0);
    out.push_back({p, p + Vec2d(0, k % 5 == 0 ? 4.0 : 2.0)});
  }
  return out;
}

std::string scaleLabel(const CutPatternOptions& opt) { return num(opt.scaleBar) + " mm"; }

}  // namespace

Vec2d PieceFrame::apply(const Vec2d& p) const {
  return Vec2d(rotation[0] * p[0] + rotation[1] * p[1], rotation[2] * p[0] + rotation[3] * p[1]) + translation;
}

PieceFrame PieceFrame::fromAngle(double angle, bool reflected, const Vec2d& t) {
  const double c = std::cos(angle), s = std::sin(angle), m = reflected ? -1.0 : 1.0;
  // R(angle) · diag(1, m)
  return PieceFrame{{c, -s * m, s, c * m}, t};
}

PieceFrame PieceFrame::inverse() const {
  // Orthogonal: the inverse is the transpose.
  PieceFrame f{{rotation[0], rotation[2], rotation[1], rotation[3]}, Vec2d(0, 0)};
  f.translation = -(f.apply(translation));
  return f;
}

CutPiecesResult cutPiecesOfJob(const Job& job, const AllowancePlanOptions& planOptions,
                               const AllowanceOptions& outlineOptions) {
  CutPiecesResult out;
  const AllowancePlan ap = allowanceSpecsFromPlan(job.garment, job.resolved, planOptions);
  if (!ap.status.ok()) {
    out.status = Status::failure(ap.status.code, job.plan.path + ": " + ap.status.message);
    return out;
  }
  for (size_t i = 0; i < job.garment.pieces.size(); ++i) {
    const Piece& p = job.garment.pieces[i];
    AllowanceOutline o = computeAllowanceOutline(p, static_cast<int>(i), ap.pieces[i].allowance, outlineOptions);
    if (!o.status.ok()) {
      out.status = Status::failure(o.status.code, job.plan.path + ": " + o.status.message);
      out.pieces.clear();
      return out;
    }
    out.pieces.push_back({p.name, std::move(o), std::nullopt});
  }
  for (const auto& pm : job.patternMatch.panels)
    if (pm.piece >= 0 && pm.piece < static_cast<int>(out.pieces.size()))
      out.pieces[pm.piece].frame =
          PieceFrame::fromAngle(pm.placement.angle, pm.placement.reflected, pm.placement.translation).inverse();
  return out;
}

CutLayout layoutCutPieces(const std::vector<CutPiece>& pieces, const CutPatternOptions& opt) {
  CutLayout out;
  const double gap = opt.gap > 0 ? opt.gap : 20.0;
  const double sheet = opt.sheetWidth > 0 ? opt.sheetWidth : 1500.0;
  const double bar = opt.scaleBar > 0 ? opt.scaleBar : 100.0;
  // Turn every piece into its frame and measure its box there.
  std::vector<PieceFrame> turn(pieces.size());
  std::vector<Vec2d> lo(pieces.size(), Vec2d(0, 0)), hi(pieces.size(), Vec2d(0, 0));
  out.pieces.resize(pieces.size());
  for (size_t i = 0; i < pieces.size(); ++i) {
    const auto& cut = pieces[i].outline.cut;
    out.pieces[i].principalAxes = !pieces[i].frame;
    turn[i] = pieces[i].frame ? *pieces[i].frame : principalFrame(cut);
    if (cut.empty()) continue;
    lo[i] = Vec2d(std::numeric_limits<double>::max());
    hi[i] = Vec2d(-std::numeric_limits<double>::max());
    for (const auto& q : cut) {
      lo[i].minimize(turn[i].apply(q));
      hi[i].maximize(turn[i].apply(q));
    }
  }
  // Rows across the sheet, tallest pieces first, above the scale bar's band.
  std::vector<size_t> order(pieces.size());
  std::iota(order.begin(), order.end(), size_t(0));
  std::stable_sort(order.begin(), order.end(),
                   [&](size_t a, size_t b) { return hi[a][1] - lo[a][1] > hi[b][1] - lo[b][1]; });
  const double band = gap + 4.0 + 0.6 * opt.textHeight;
  double x = gap, y = band + gap, rowH = 0, width = gap + bar + gap + 4 * opt.textHeight;
  for (size_t i : order) {
    const Vec2d size = hi[i] - lo[i];
    if (x > gap && x + size[0] + gap > sheet) {
      y += rowH + gap;
      x = gap;
      rowH = 0;
    }
    LaidPiece& lp = out.pieces[i];
    lp.placement = then(turn[i], Vec2d(x, y) - lo[i]);
    lp.lo = Vec2d(x, y);
    lp.hi = lp.lo + size;
    x += size[0] + gap;
    rowH = std::max(rowH, size[1]);
    width = std::max(width, x);
    // The grain through the piece's centre, along the sheet's vertical, 60% of its height.
    const auto& o = pieces[i].outline;
    const Vec2d c = lp.placement.apply(centroid(o.seamLine.empty() ? o.cut : o.seamLine));
    const double half = 0.3 * size[1];
    const double cy = std::clamp(c[1], lp.lo[1] + half, lp.hi[1] - half);
    lp.grain = {Vec2d(c[0], cy - half), Vec2d(c[0], cy + half)};
    lp.label = Vec2d(c[0] + 0.5 * opt.textHeight, c[1] - 0.35 * opt.textHeight);
  }
  out.page = Vec2d(width, pieces.empty() ? band + gap : y + rowH + gap);
  out.scaleBar = {Vec2d(gap, gap), Vec2d(gap + bar, gap)};
  return out;
}

std::string cutPatternSvg(const std::vector<CutPiece>& pieces, const CutPatternOptions& opt) {
  const CutLayout layout = layoutCutPieces(pieces, opt);
  const Vec2d page = layout.page;
  std::ostringstream s;
  // SVG's y axis points down; the sheet's up: flip about the page height.
  auto S = [&](const Vec2d& t) { return num(t[0]) + "," + num(page[1] - t[1]); };
  auto P = [&](const Vec2d& q, size_t i) { return S(layout.pieces[i].placement.apply(q)); };
  auto path = [&](const std::vector<Vec2d>& poly, size_t i) {
    std::string d = "M", last;
    for (size_t k = 0; k < poly.size(); ++k) {
      const std::string q = P(poly[k], i);
      if (q == last) continue;  // equal at the file's 0.1 µm precision
      d += (k ? " L " : " ") + q;
      last = q;
    }
    return d + " Z";
  };
  auto strokes = [&](const std::vector<std::array<Vec2d, 2>>& lines) {
    std::string d;
    for (const auto& l : lines) d += (d.empty() ? "M " : " M ") + S(l[0]) + " L " + S(l[1]);
    return d;
  };
  s << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  s << "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" width=\"" << num(page[0]) << "mm\" height=\""
    << num(page[1]) << "mm\" viewBox=\"0 0 " << num(page[0]) << " " << num(page[1]) << "\">\n";
  s << "<title>TrueSeams cut pattern (1 unit = 1 mm)</title>\n";
  for (size_t i = 0; i < pieces.size(); ++i) {
    const auto& o = pieces[i].outline;
    const LaidPiece& lp = layout.pieces[i];
    s << "<g id=\"piece-" << i << "\" data-name=\"" << xmlEscape(pieces[i].name) << "\" data-layout=\""
      << (lp.principalAxes ? "principal-axes" : "pattern-frame") << "\">\n";
    std::string cut = path(o.cut, i);
    for (const auto& h : o.cutHoles) cut += " " + path(h, i);
    s << "  <path class=\"cut\" d=\"" << cut << "\" fill=\"none\" fill-rule=\"evenodd\" stroke=\"#000\" stroke-width=\"0.5\"/>\n";
    std::string seam = path(o.seamLine, i);
    for (const auto& h : o.seamHoles) seam += " " + path(h, i);
    s << "  <path class=\"seam\" d=\"" << seam << "\" fill=\"none\" stroke=\"#555\" stroke-width=\"0.3\" stroke-dasharray=\"3,2\"/>\n";
    for (const auto& n : o.notches)
      s << "  <path class=\"notch\" d=\"M " << P(n.cutPoint, i) << " L " << P(n.cutPoint + n.inward * n.length, i)
        << "\" stroke=\"#c00\" stroke-width=\"0.5\"/>\n";
    s << "  <path class=\"grain\" d=\"" << strokes(grainStrokes(lp.grain))
      << "\" fill=\"none\" stroke=\"#06c\" stroke-width=\"0.4\"/>\n";
    s << "  <text class=\"name\" x=\"" << num(lp.label[0]) << "\" y=\"" << num(page[1] - lp.label[1]) << "\" font-size=\""
      << num(opt.textHeight) << "\" font-family=\"sans-serif\">" << xmlEscape(pieces[i].name) << "</text>\n";
    s << "</g>\n";
  }
  const Vec2d b = layout.scaleBar[1];
  s << "<g class=\"scale\">\n  <path d=\"" << strokes(scaleStrokes(layout)) << "\" fill=\"none\" stroke=\"#000\" stroke-width=\"0.4\"/>\n"
    << "  <text x=\"" << num(b[0] + 0.5 * opt.textHeight) << "\" y=\"" << num(page[1] - b[1]) << "\" font-size=\""
    << num(0.6 * opt.textHeight) << "\" font-family=\"sans-serif\">" << scaleLabel(opt) << "</text>\n</g>\n";
  s << "</svg>\n";
  return s.str();
}

std::string cutPatternDxf(const std::vector<CutPiece>& pieces, const CutPatternOptions& opt) {
  const CutLayout layout = layoutCutPieces(pieces, opt);
  std::ostringstream s;
  auto g = [&](int code, const std::string& value) { s << code << "\n" << value << "\n"; };
  g(0, "SECTION");
  g(2, "HEADER");
  g(9, "$ACADVER");
  g(1, "AC1009");
  g(9, "$INSUNITS");
  g(70, "4");
  g(9, "$MEASUREMENT");
  g(70, "1");
  g(9, "$EXTMIN");
  g(10, "0");
  g(20, "0");
  g(9, "$EXTMAX");
  g(10, num(layout.page[0]));
  g(20, num(layout.page[1]));
  g(0, "ENDSEC");
  g(0, "SECTION");
  g(2, "TABLES");
  g(0, "TABLE");
  g(2, "LAYER");
  g(70, "6");
  const std::pair<const char*, int> layers[] = {{"CUT", 7}, {"SEAM", 8}, {"NOTCH", 1}, {"GRAIN", 5}, {"SCALE", 7}, {"TEXT", 5}};
  for (const auto& [name, colour] : layers) {
    g(0, "LAYER");
    g(2, name);
    g(70, "0");
    g(62, std::to_string(colour));
    g(6, std::string(name) == "SEAM" ? "DASHED" : "CONTINUOUS");
  }
  g(0, "ENDTAB");
  g(0, "ENDSEC");
  g(0, "SECTION");
  g(2, "ENTITIES");
  auto polyline = [&](const std::vector<Vec2d>& poly, const PieceFrame& f, const char* layer) {
    g(0, "POLYLINE");
    g(8, layer);
    g(66, "1");
    g(10, "0");
    g(20, "0");
    g(30, "0");
    g(70, "1");  // closed
    std::string last;
    for (const auto& q0 : poly) {
      const Vec2d q = f.apply(q0);
      const std::string key = num(q[0]) + "," + num(q[1]);
      if (key == last) continue;  // equal at the file's precision
      last = key;
      g(0, "VERTEX");
      g(8, layer);
      g(10, num(q[0]));
      g(20, num(q[1]));
      g(30, "0");
    }
    g(0, "SEQEND");
    g(8, layer);
  };
  auto line = [&](const Vec2d& a, const Vec2d& b, const char* layer) {
    g(0, "LINE");
    g(8, layer);
    g(10, num(a[0]));
    g(20, num(a[1]));
    g(30, "0");
    g(11, num(b[0]));
    g(21, num(b[1]));
    g(31, "0");
  };
  auto text = [&](const Vec2d& at, double height, std::string t) {
    std::replace(t.begin(), t.end(), '\n', ' ');
    g(0, "TEXT");
    g(8, "TEXT");
    g(10, num(at[0]));
    g(20, num(at[1]));
    g(30, "0");
    g(40, num(height));
    g(1, t);
  };
  for (size_t i = 0; i < pieces.size(); ++i) {
    const auto& o = pieces[i].outline;
    const LaidPiece& lp = layout.pieces[i];
    polyline(o.cut, lp.placement, "CUT");
    for (const auto& h : o.cutHoles) polyline(h, lp.placement, "CUT");
    polyline(o.seamLine, lp.placement, "SEAM");
    for (const auto& h : o.seamHoles) polyline(h, lp.placement, "SEAM");
    for (const auto& n : o.notches)
      line(lp.placement.apply(n.cutPoint), lp.placement.apply(n.cutPoint + n.inward * n.length), "NOTCH");
    for (const auto& l : grainStrokes(lp.grain)) line(l[0], l[1], "GRAIN");
    text(lp.label, opt.textHeight, pieces[i].name);
  }
  for (const auto& l : scaleStrokes(layout)) line(l[0], l[1], "SCALE");
  text(layout.scaleBar[1] + Vec2d(0.5 * opt.textHeight, 0), 0.6 * opt.textHeight, scaleLabel(opt));
  g(0, "ENDSEC");
  g(0, "EOF");
  return s.str();
}

}  // namespace trueseams
