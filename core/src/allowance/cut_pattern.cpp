#include "trueseams/util/xml_escape.h"
#include "trueseams/allowance/cut_pattern.h"

#include <algorithm>
#include <cstdio>
#include <limits>
#include <sstream>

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

Vec2d labelPoint(const AllowanceOutline& o) {
  // Area centroid of the seam polygon (falls inside for the usual convex-ish pieces).
  const auto& p = o.seamLine.empty() ? o.cut : o.seamLine;
  double a = 0, cx = 0, cy = 0;
  for (size_t i = 0; i < p.size(); ++i) {
    const Vec2d& u = p[i];
    const Vec2d& v = p[(i + 1) % p.size()];
    const double c = u[0] * v[1] - v[0] * u[1];
    a += c;
    cx += (u[0] + v[0]) * c;
    cy += (u[1] + v[1]) * c;
  }
  if (a == 0) return p.empty() ? Vec2d(0, 0) : p[0];
  return Vec2d(cx / (3 * a), cy / (3 * a));
}

}  // namespace

std::vector<Vec2d> layoutCutPieces(const std::vector<CutPiece>& pieces, const CutPatternOptions& opt,
                                   Vec2d& pageSize) {
  std::vector<Vec2d> shift;
  double x = opt.gap, maxH = 0;
  for (const auto& p : pieces) {
    Vec2d lo(std::numeric_limits<double>::max()), hi(-std::numeric_limits<double>::max());
    for (const auto& q : p.outline.cut) {
      lo.minimize(q);
      hi.maximize(q);
    }
    if (p.outline.cut.empty()) lo = hi = Vec2d(0, 0);
    shift.emplace_back(x - lo[0], opt.gap - lo[1]);
    x += (hi[0] - lo[0]) + opt.gap;
    maxH = std::max(maxH, hi[1] - lo[1]);
  }
  pageSize = Vec2d(std::max(x, 2 * opt.gap), maxH + 2 * opt.gap);
  return shift;
}

std::string cutPatternSvg(const std::vector<CutPiece>& pieces, const CutPatternOptions& opt) {
  Vec2d page;
  const auto shift = layoutCutPieces(pieces, opt, page);
  std::ostringstream s;
  // SVG's y axis points down; pattern space's up: flip about the page height.
  auto P = [&](const Vec2d& q, size_t i) {
    const Vec2d t = q + shift[i];
    return num(t[0]) + "," + num(page[1] - t[1]);
  };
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
  s << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  s << "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" width=\"" << num(page[0]) << "mm\" height=\""
    << num(page[1]) << "mm\" viewBox=\"0 0 " << num(page[0]) << " " << num(page[1]) << "\">\n";
  s << "<title>TrueSeams cut pattern (1 unit = 1 mm)</title>\n";
  for (size_t i = 0; i < pieces.size(); ++i) {
    const auto& o = pieces[i].outline;
    s << "<g id=\"piece-" << i << "\" data-name=\"" << xmlEscape(pieces[i].name) << "\">\n";
    std::string cut = path(o.cut, i);
    for (const auto& h : o.cutHoles) cut += " " + path(h, i);
    s << "  <path class=\"cut\" d=\"" << cut << "\" fill=\"none\" fill-rule=\"evenodd\" stroke=\"#000\" stroke-width=\"0.5\"/>\n";
    std::string seam = path(o.seamLine, i);
    for (const auto& h : o.seamHoles) seam += " " + path(h, i);
    s << "  <path class=\"seam\" d=\"" << seam << "\" fill=\"none\" stroke=\"#555\" stroke-width=\"0.3\" stroke-dasharray=\"3,2\"/>\n";
    for (const auto& n : o.notches) {
      const Vec2d a = n.cutPoint, b = n.cutPoint + n.inward * n.length;
      s << "  <path class=\"notch\" d=\"M " << P(a, i) << " L " << P(b, i)
        << "\" stroke=\"#c00\" stroke-width=\"0.5\"/>\n";
    }
    const Vec2d c = labelPoint(o);
    const Vec2d t = c + shift[i];
    s << "  <text class=\"name\" x=\"" << num(t[0]) << "\" y=\"" << num(page[1] - t[1]) << "\" font-size=\""
      << num(opt.textHeight) << "\" font-family=\"sans-serif\" text-anchor=\"middle\">" << xmlEscape(pieces[i].name)
      << "</text>\n";
    s << "</g>\n";
  }
  s << "</svg>\n";
  return s.str();
}

std::string cutPatternDxf(const std::vector<CutPiece>& pieces, const CutPatternOptions& opt) {
  Vec2d page;
  const auto shift = layoutCutPieces(pieces, opt, page);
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
  g(10, num(page[0]));
  g(20, num(page[1]));
  g(0, "ENDSEC");
  g(0, "SECTION");
  g(2, "TABLES");
  g(0, "TABLE");
  g(2, "LAYER");
  g(70, "4");
  const std::pair<const char*, int> layers[] = {{"CUT", 7}, {"SEAM", 8}, {"NOTCH", 1}, {"TEXT", 5}};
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
  auto polyline = [&](const std::vector<Vec2d>& poly, const Vec2d& t, const char* layer) {
    g(0, "POLYLINE");
    g(8, layer);
    g(66, "1");
    g(10, "0");
    g(20, "0");
    g(30, "0");
    g(70, "1");  // closed
    std::string last;
    for (const auto& q : poly) {
      const std::string key = num(q[0] + t[0]) + "," + num(q[1] + t[1]);
      if (key == last) continue;  // equal at the file's precision
      last = key;
      g(0, "VERTEX");
      g(8, layer);
      g(10, num(q[0] + t[0]));
      g(20, num(q[1] + t[1]));
      g(30, "0");
    }
    g(0, "SEQEND");
    g(8, layer);
  };
  for (size_t i = 0; i < pieces.size(); ++i) {
    const auto& o = pieces[i].outline;
    const Vec2d t = shift[i];
    polyline(o.cut, t, "CUT");
    for (const auto& h : o.cutHoles) polyline(h, t, "CUT");
    polyline(o.seamLine, t, "SEAM");
    for (const auto& h : o.seamHoles) polyline(h, t, "SEAM");
    for (const auto& n : o.notches) {
      const Vec2d a = n.cutPoint + t, b = n.cutPoint + n.inward * n.length + t;
      g(0, "LINE");
      g(8, "NOTCH");
      g(10, num(a[0]));
      g(20, num(a[1]));
      g(30, "0");
      g(11, num(b[0]));
      g(21, num(b[1]));
      g(31, "0");
    }
    const Vec2d c = labelPoint(o) + t;
    std::string name = pieces[i].name;
    std::replace(name.begin(), name.end(), '\n', ' ');
    g(0, "TEXT");
    g(8, "TEXT");
    g(10, num(c[0]));
    g(20, num(c[1]));
    g(30, "0");
    g(40, num(opt.textHeight));
    g(1, name);
    g(72, "1");  // centred
    g(11, num(c[0]));
    g(21, num(c[1]));
    g(31, "0");
  }
  g(0, "ENDSEC");
  g(0, "EOF");
  return s.str();
}

}  // namespace trueseams
