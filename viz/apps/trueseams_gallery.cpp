// trueseams-gallery -o DIR: every seam type TrueSeams knows (the shipped tables and the
// user's own, $TRUESEAMS_SEAM_TYPES), each variation sewn on the two-panel fixture, on one
// HTML page: a measured cross-section of the folded fabric (paper Fig. 9 style: layers
// coloured by piece, right side dark and wrong side light) and a 3D close-up of the seam
// from the inside. Then each stitch type (ISO 4915) on a plain seam: its threads cut by the
// section, seen from both sides, and in a close-up. The page a technical designer holds
// beside the ISO 4916 and ISO 4915 charts.
// Run under `xvfb-run -a` without a display (the close-ups need one; the sections do not).
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "trueseams/fixtures/fixture_plan.h"
#include "trueseams/io/garment_writer.h"
#include "trueseams/pipeline/apply.h"
#include "trueseams/stitch/stitch.h"
#include "trueseams/validate/thread_set.h"
#include "trueseams/plan/plan_writer.h"
#include "trueseams/util/atomic_file.h"
#include "trueseams/util/xml_escape.h"
#include "trueseams/validate/render.h"
#include "trueseams/validate/triangle_soup.h"
#include "trueseams/validate/validation.h"

namespace fs = std::filesystem;
using namespace trueseams;

namespace {

struct Args {
  std::string outDir;
  double thickness = 0.5;
  double resolution = 1.0;
  double allowance = 10.0;
  std::string only;  // comma-separated type names; empty: all
  std::string stitches = "all";  // comma-separated ISO 4915 codes, "all" or "none"
};

/// The seam of the two-panel fixture (flat) is the line x = 200 mm; cut it at y = 150.
constexpr double kSeamX = 200, kCutY = 150;

std::string hex(const Color& c) {
  char buf[8];
  std::snprintf(buf, sizeof buf, "#%02x%02x%02x", int(std::lround(c[0] * 255)), int(std::lround(c[1] * 255)),
                int(std::lround(c[2] * 255)));
  return buf;
}

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3f", v);
  return buf;
}

/// The cross-section at y = kCutY as SVG: each cut segment drawn as the fabric's thickness,
/// the half towards the face normal (the right side) in the right colour, the other half in
/// the wrong colour, outlined in the piece's colour.
std::string sectionSvg(const validate::TriangleSoup& soup, const Fabric& fabric, double halfWidth, int& segments,
                       const stitch::StitchResult* threads = nullptr, const std::vector<std::vector<Vec3d>>* world = nullptr,
                       double shift = 0) {
  const double scale = 40;  // px per mm
  const double hRange = 5;  // mm above and below
  const double w = 2 * halfWidth * scale, h = 2 * hRange * scale;
  const char* pieceStroke[] = {"#c0392b", "#2471a3", "#229954", "#7d3c98"};
  std::ostringstream o;
  o << "<svg xmlns='http://www.w3.org/2000/svg' width='" << w << "' height='" << h << "' viewBox='0 0 " << w << " " << h
    << "'><rect width='100%' height='100%' fill='white'/>";
  auto X = [&](double x) { return (x - (kSeamX - halfWidth)) * scale; };
  auto Y = [&](double z) { return (hRange - z) * scale; };
  // Axes: the seamline and the garment surface.
  o << "<line x1='" << X(kSeamX) << "' y1='0' x2='" << X(kSeamX) << "' y2='" << h << "' stroke='#bbb' stroke-dasharray='4 4'/>";
  o << "<line x1='0' y1='" << Y(0) << "' x2='" << w << "' y2='" << Y(0) << "' stroke='#ddd'/>";
  const double t = 0.5 * fabric.thickness;
  segments = 0;
  for (size_t f = 0; f < soup.faces.size(); ++f) {
    std::array<double, 3> p[3];
    for (int k = 0; k < 3; ++k) p[k] = soup.points[soup.faces[f][k]];
    std::vector<std::array<double, 2>> cut;
    for (int k = 0; k < 3; ++k) {
      const auto& a = p[k];
      const auto& b = p[(k + 1) % 3];
      const double da = a[1] - kCutY, db = b[1] - kCutY;
      if ((da > 0) == (db > 0)) continue;
      const double s = da / (da - db);
      cut.push_back({a[0] + s * (b[0] - a[0]), a[2] + s * (b[2] - a[2])});
    }
    if (cut.size() != 2) continue;
    if (std::abs(cut[0][0] - kSeamX) > halfWidth && std::abs(cut[1][0] - kSeamX) > halfWidth) continue;
    // The face normal's (x, z) part: the right side of the fabric.
    const std::array<double, 3> u{p[1][0] - p[0][0], p[1][1] - p[0][1], p[1][2] - p[0][2]};
    const std::array<double, 3> v{p[2][0] - p[0][0], p[2][1] - p[0][1], p[2][2] - p[0][2]};
    double nx = u[1] * v[2] - u[2] * v[1], nz = u[0] * v[1] - u[1] * v[0];
    const double nl = std::hypot(nx, nz);
    if (!(nl > 0)) continue;
    nx /= nl;
    nz /= nl;
    auto quad = [&](double from, double to, const std::string& fill) {
      o << "<polygon fill='" << fill << "' points='";
      for (auto [c, off] : {std::pair{0, from}, {1, from}, {1, to}, {0, to}})
        o << num(X(cut[c][0] + off * nx)) << "," << num(Y(cut[c][1] + off * nz)) << " ";
      o << "'/>";
    };
    quad(0, t, hex(fabric.right));
    quad(-t, 0, hex(fabric.wrong));
    const int piece = soup.pieceOf(f);
    o << "<line x1='" << num(X(cut[0][0])) << "' y1='" << num(Y(cut[0][1])) << "' x2='" << num(X(cut[1][0])) << "' y2='"
      << num(Y(cut[1][1])) << "' stroke='" << pieceStroke[std::max(0, piece) % 4] << "' stroke-width='0.6'/>";
    ++segments;
  }
  // Threads cut by the plane: discs of the thread's thickness in its colour.
  if (threads && world)
    for (size_t k = 0; k < threads->threads.size(); ++k) {
      const auto& w = (*world)[k];
      for (size_t i = 0; i + 1 < w.size(); ++i) {
        const double da = w[i][1] - kCutY, db = w[i + 1][1] - kCutY;
        if ((da > 0) == (db > 0)) continue;
        const double f = da / (da - db);
        const double x = w[i][0] + f * (w[i + 1][0] - w[i][0]) + shift, z = w[i][2] + f * (w[i + 1][2] - w[i][2]);
        if (std::abs(x - kSeamX) > halfWidth) continue;
        o << "<circle cx='" << num(X(x)) << "' cy='" << num(Y(z)) << "' r='" << num(0.5 * threads->threads[k].thickness * scale)
          << "' fill='" << hex(threads->threads[k].colour) << "' stroke='#333' stroke-width='0.8'/>";
      }
    }
  // Scale: 1 mm.
  o << "<line x1='10' y1='" << h - 10 << "' x2='" << 10 + scale << "' y2='" << h - 10
    << "' stroke='black' stroke-width='2'/><text x='10' y='" << h - 14 << "' font-size='11'>1 mm</text>";
  o << "</svg>";
  return o.str();
}

/// The threads of a 10 mm run of the seam around y = kCutY seen from above (`fromAbove`) or
/// below: segments drawn from the far side to the near one, each in its thread's colour, a
/// thread's thickness wide, outlined.
std::string planSvg(const stitch::StitchResult& st, const std::vector<std::vector<Vec3d>>& world, double halfWidth,
                    bool fromAbove, double shift) {
  const double scale = 30, halfLength = 5;
  const double w = 2 * halfWidth * scale, h = 2 * halfLength * scale;
  struct Seg {
    double z;
    Vec3d a, b;
    const stitch::Thread* t;
  };
  std::vector<Seg> segs;
  for (size_t k = 0; k < st.threads.size(); ++k)
    for (size_t i = 0; i + 1 < world[k].size(); ++i) {
      const Vec3d &a = world[k][i], &b = world[k][i + 1];
      if (std::abs(a[1] - kCutY) > halfLength && std::abs(b[1] - kCutY) > halfLength) continue;
      segs.push_back({0.5 * (a[2] + b[2]), a, b, &st.threads[k]});
    }
  std::sort(segs.begin(), segs.end(), [&](const Seg& x, const Seg& y) { return fromAbove ? x.z < y.z : x.z > y.z; });
  std::ostringstream o;
  o << "<svg xmlns='http://www.w3.org/2000/svg' width='" << w << "' height='" << h << "' viewBox='0 0 " << w << " " << h
    << "'><rect width='100%' height='100%' fill='#f4f4f4'/>";
  // Seen from below, x is mirrored.
  auto X = [&](double x) { return (fromAbove ? x + shift - (kSeamX - halfWidth) : (kSeamX + halfWidth) - x - shift) * scale; };
  auto Y = [&](double y) { return (kCutY + halfLength - y) * scale; };
  for (const auto& sg : segs) {
    const double r = sg.t->thickness * scale;
    o << "<line x1='" << num(X(sg.a[0])) << "' y1='" << num(Y(sg.a[1])) << "' x2='" << num(X(sg.b[0])) << "' y2='"
      << num(Y(sg.b[1])) << "' stroke='#333' stroke-width='" << num(r + 1.2) << "' stroke-linecap='round'/>";
    o << "<line x1='" << num(X(sg.a[0])) << "' y1='" << num(Y(sg.a[1])) << "' x2='" << num(X(sg.b[0])) << "' y2='"
      << num(Y(sg.b[1])) << "' stroke='" << hex(sg.t->colour) << "' stroke-width='" << num(r) << "' stroke-linecap='round'/>";
  }
  o << "<text x='6' y='14' font-size='11'>" << (fromAbove ? "from above (outside)" : "from below (inside)") << "</text></svg>";
  return o.str();
}

struct Row {
  std::string type, variation, name, svg, closeup, error;
  int layers = -1, nodes = 0;
  size_t intersections = 0;
  std::vector<double> rows;
  // Stitch rows:
  int stitch = 0, repeats = 0, skipped = 0, stitchNodes = 0;
  size_t threadFabric = 0, threadThread = 0;
  std::string above, below, warning;
};

Row sewOne(const Args& a, const SeamTypeInfo& type, const std::string& variation, const fs::path& dir, int stitchType = 0) {
  Row row;
  row.type = type.names.front();
  row.variation = variation;
  row.name = type.name;
  fs::create_directories(dir);
  auto fx = buildFixture("two_panels", {});
  const std::string mesh = (dir / "two_panels.obj").string();
  Status st = io::writeGarmentObj(fx->garment, mesh);
  FixturePlanOptions po;
  po.thickness = a.thickness;
  po.resolution = a.resolution;
  po.allowance = a.allowance;
  if (stitchType) po.stitchType = stitchType;
  const bool seam = type.sides == 2;
  if (seam) {
    po.seamType = type.code;
    po.variation = variation;
  }
  Plan plan = fixturePlan(*fx, mesh, po);
  if (type.sides == 1) addTwoPanelHem(plan, type.code, variation, a.allowance);
  if (type.sides == 0) addTwoPanelFold(plan, variation);
  const std::string planPath = (dir / "plan.json").string();
  if (st.ok()) st = writeFileAtomic(planPath, planToJson(plan, dir.string()));
  if (!st.ok()) {
    row.error = st.message;
    return row;
  }
  const JobLoadResult jr = loadJob(planPath);
  if (!jr.status.ok()) {
    row.error = jr.status.message;
    return row;
  }
  const PreparedFabric pf = prepareFabric(jr.job);
  if (!pf.status.ok()) {
    row.error = pf.status.message;
    return row;
  }
  const LiftedFabric lf = liftFabric(pf);
  if (!lf.status.ok()) {
    row.error = lf.status.message;
    return row;
  }
  st = writeApplyOutputs((dir / "out").string(), jr.job, pf, lf);
  if (!st.ok()) {
    row.error = st.message;
    return row;
  }
  for (const auto& op : pf.sewing.operations) {
    const auto& ro = pf.resolved.operations[op.operation];
    if (ro.op.seamType == type.code) {
      row.layers = op.figures.maxLayers;
      row.rows = op.figures.rows;
    }
  }
  row.nodes = static_cast<int>(pf.nodes.size());
  validate::TriangleSoup soup;
  st = validate::readTriangleSoup((dir / "out" / "fabric.ply").string(), soup);
  if (!st.ok()) {
    row.error = st.message;
    return row;
  }
  validate::ValidationOptions vo;
  vo.thickness = a.thickness;
  validate::ThreadSet threads;
  const bool stitched = stitchType && !pf.stitching.threads.empty() &&
                        validate::readThreadSet((dir / "out" / "threads.obj").string(), threads).ok();
  const validate::ValidationResult vr = validate::validateMesh(soup, vo, stitched ? &threads : nullptr);
  row.intersections = vr.intersectingPairs;
  row.stitch = stitchType;
  for (const auto& so : pf.stitching.operations) {
    row.repeats += so.repeats;
    row.skipped += so.skipped;
    row.stitchNodes += so.stitchNodes;
    if (!so.warnings.empty() && row.warning.empty()) row.warning = so.warnings.front();
  }
  row.threadFabric = vr.threadFabricCrossings;
  row.threadThread = vr.threadThreadCrossings;
  // Hems are on A's left edge (x = 0), folds on B's middle (x = 300): cut there.
  double centre = kSeamX;
  if (type.sides == 1) centre = 0;
  if (type.sides == 0) centre = 300;
  validate::TriangleSoup shifted = soup;
  for (auto& p : shifted.points) p[0] += kSeamX - centre;
  int segments = 0;
  const bool drawThreads = stitchType && !pf.stitching.threads.empty();
  row.svg = sectionSvg(shifted, jr.job.plan.fabrics.front(), 16, segments, drawThreads ? &pf.stitching : nullptr,
                       drawThreads ? &lf.threads : nullptr, kSeamX - centre);
  if (drawThreads) {
    row.above = planSvg(pf.stitching, lf.threads, 14, true, kSeamX - centre);
    row.below = planSvg(pf.stitching, lf.threads, 14, false, kSeamX - centre);
  }
  // The close-up shows the seam cut open: only the fabric before the cut and near the seam,
  // seen from beyond the cut and a little below (the inside, where allowances lie), with
  // the validator's near-contact marks off (tight folds are near-contacts by nature).
  validate::TriangleSoup piece;
  piece.format = soup.format;
  std::vector<int> keep(soup.points.size(), -1);
  for (size_t f = 0; f < soup.faces.size(); ++f) {
    bool inside = true;
    for (auto v : soup.faces[f]) inside = inside && soup.points[v][1] < kCutY && std::abs(soup.points[v][0] - centre) < 18;
    if (!inside) continue;
    std::array<std::uint32_t, 3> t{};
    for (int k = 0; k < 3; ++k) {
      const auto v = soup.faces[f][k];
      if (keep[v] < 0) {
        keep[v] = static_cast<int>(piece.points.size());
        piece.points.push_back(soup.points[v]);
        if (!soup.vertexPiece.empty()) piece.vertexPiece.push_back(soup.vertexPiece[v]);
      }
      t[k] = static_cast<std::uint32_t>(keep[v]);
    }
    piece.faces.push_back(t);
  }
  validate::ValidationResult shown;
  validate::RenderOptions ro;
  ro.views = false;
  ro.closeups = 0;
  ro.autoSection = false;
  ro.thickness = a.thickness;
  // The threads cut like the fabric: the polylines' runs before the cut and near the seam.
  validate::ThreadSet cutThreads;
  if (stitched) {
    for (const auto& pl : threads.polylines) {
      std::vector<std::uint32_t> run;
      auto flushRun = [&] {
        if (run.size() >= 2) {
          cutThreads.polylines.emplace_back();
          for (auto v : run) {
            cutThreads.polylines.back().push_back(static_cast<std::uint32_t>(cutThreads.points.size()));
            cutThreads.points.push_back(threads.points[v]);
            cutThreads.isPuncture.push_back(threads.isPuncture[v]);
          }
          cutThreads.names.emplace_back();
        }
        run.clear();
      };
      for (auto v : pl) {
        const auto& q = threads.points[v];
        if (q[1] < kCutY && std::abs(q[0] - centre) < 18) run.push_back(v);
        else flushRun();
      }
      flushRun();
    }
    ro.threads = &cutThreads;
  }
  validate::CloseUp cu;
  cu.position = {centre, kCutY, 0};
  cu.direction = {0.2, 1.0, -0.3};
  cu.up = {0, 0, 1};
  cu.radius = 5;
  cu.caption = row.type + " " + variation;
  ro.closeupsAt = {cu};
  const validate::RenderOutcome out = validate::renderImages(piece, shown, ro, dir.string());
  if (out.status == "ok" && !out.images.empty()) row.closeup = (dir.filename() / out.images.front().file).string();
  return row;
}

int run(const Args& a) {
  const Catalog& cat = defaultCatalog();
  if (!defaultCatalogStatus().ok()) {
    std::cerr << "error: " << defaultCatalogStatus().message << "\n";
    return 2;
  }
  if (!(a.thickness > 0) || !(a.resolution > 0) || !(a.allowance > 0)) {
    std::cerr << "error: --thickness, --resolution and --allowance must be > 0\n";
    return 2;
  }
  std::error_code ec;
  fs::create_directories(a.outDir, ec);
  if (ec) {
    std::cerr << "error: " << a.outDir << ": cannot create folder: " << ec.message() << "\n";
    return 3;
  }
  std::vector<Row> rows;
  for (const auto& t : cat.seamTypes) {
    if (!t.profile) continue;
    if (!a.only.empty()) {
      bool wanted = false;
      std::stringstream ss(a.only);
      for (std::string item; std::getline(ss, item, ',');)
        wanted = wanted || cat.findSeamType(item) == &t;
      if (!wanted) continue;
    }
    for (const auto& v : t.variations) {
      std::string slug = t.code + "_" + v;
      for (char& c : slug)
        if (c == '/' || c == ' ') c = '_';
      std::cout << "sewing " << t.names.front() << " " << v << "\n" << std::flush;
      rows.push_back(sewOne(a, t, v, fs::path(a.outDir) / slug));
    }
  }
  // Each stitch type on a plain seam: SSa 1.01 pressed to side A, whose flat stack beside
  // the crease shows every thread.
  std::vector<Row> stitchRows;
  const SeamTypeInfo* plain = cat.findSeamType("SSa 1.01");
  if (plain && a.stitches != "none") {
    for (const auto& stt : cat.stitchTypes) {
      if (!stt.pattern) continue;
      if (a.stitches != "all") {
        bool wanted = false;
        std::stringstream ss(a.stitches);
        for (std::string item; std::getline(ss, item, ',');) wanted = wanted || item == std::to_string(stt.code);
        if (!wanted) continue;
      }
      std::cout << "stitching " << stt.code << " on " << plain->names.front() << " side-a/inside\n" << std::flush;
      const fs::path dir = fs::path(a.outDir) / ("stitch_" + std::to_string(stt.code));
      Row r = sewOne(a, *plain, "side-a/inside", dir, stt.code);
      r.variation = plain->names.front() + " side-a/inside";
      // A stitch too wide for the plain seam's flat stack (its repeats all refused): shown on
      // the topstitched lapped seam instead, and the page says so.
      const SeamTypeInfo* lapped = cat.findSeamType("LSb 2.02.01");
      if (r.error.empty() && r.repeats == 0 && lapped) {
        std::cout << "  none sewn (" << r.warning << "); on " << lapped->names.front() << " a-over-b\n" << std::flush;
        const std::string why = r.warning;
        r = sewOne(a, *lapped, "a-over-b", dir / "lapped", stt.code);
        r.variation = lapped->names.front() + " a-over-b (on SSa 1.01 side-a/inside: " + why + ")";
      }
      r.name = stt.name;
      stitchRows.push_back(std::move(r));
    }
  }
  std::ostringstream html;
  html << "<!doctype html><html><head><meta charset='utf-8'><title>TrueSeams seam gallery</title><style>"
          "body{font-family:sans-serif;margin:2em}table{border-collapse:collapse}td,th{border:1px solid #ccc;"
          "padding:6px;vertical-align:top}img{width:420px}</style></head><body><h1>TrueSeams seam gallery</h1>"
          "<p>Every seam type and variation sewn on the two-panel fixture (200 x 300 mm panels, "
       << a.thickness << " mm fabric, " << a.allowance << " mm allowances, " << a.resolution
       << " mm resolution). Cross-sections cut the lifted fabric across the seam at mid-height, "
          "1 mm = 40 px: each layer drawn as its thickness, right side dark, wrong side light, "
          "outlined by piece (red A, blue B). Close-ups look at the seam from the garment's inside.</p>"
          "<table><tr><th>type</th><th>cross-section</th><th>close-up (inside)</th></tr>";
  int failures = 0;
  for (const auto& r : rows) {
    html << "<tr><td><b>" << xmlEscape(r.type) << "</b><br>" << xmlEscape(r.variation) << "<br><small>" << xmlEscape(r.name)
         << "</small><br>";
    if (!r.error.empty()) {
      ++failures;
      html << "<b>failed:</b> " << xmlEscape(r.error) << "</td><td></td><td></td></tr>";
      continue;
    }
    html << "layers (measured): " << r.layers << "<br>self-intersections: " << r.intersections << "<br>fabric nodes: " << r.nodes;
    if (!r.rows.empty()) {
      html << "<br>needle rows at &mu; =";
      for (double m : r.rows) html << " " << num(m);
      html << " mm";
    }
    html << "</td><td>" << r.svg << "</td><td>";
    if (!r.closeup.empty()) html << "<img src='" << xmlEscape(r.closeup) << "'>";
    else html << "(no display: run under xvfb-run -a)";
    html << "</td></tr>";
    if (r.intersections > 0) ++failures;
  }
  html << "</table>";
  if (!stitchRows.empty()) {
    html << "<h2>Stitch types on a plain seam</h2><p>Each ISO 4915 stitch type of the tables on SSa 1.01 pressed to side A "
            "(same panels), threads drawn at their thickness in their colour: the cross-section with the threads it cuts, "
            "10 mm of the seam seen from the outside and from the inside (mirrored), and a close-up. Crossings are "
            "trueseams-validate's (thread through fabric away from a puncture, threads closer than a thread).</p>"
            "<table><tr><th>stitch</th><th>cross-section</th><th>from above</th><th>from below</th><th>close-up</th></tr>";
    for (const auto& r : stitchRows) {
      html << "<tr><td><b>" << r.stitch << "</b><br><small>" << xmlEscape(r.name) << "</small><br>on " << xmlEscape(r.variation)
           << "<br>";
      if (!r.error.empty()) {
        ++failures;
        html << "<b>failed:</b> " << xmlEscape(r.error) << "</td><td></td><td></td><td></td><td></td></tr>";
        continue;
      }
      html << "repeats sewn: " << r.repeats << "<br>not sewn: " << r.skipped << "<br>stitch nodes: " << r.stitchNodes
           << "<br>thread-fabric crossings: " << r.threadFabric << "<br>thread-thread crossings: " << r.threadThread;
      if (!r.warning.empty() && r.skipped > 0) html << "<br><small>" << xmlEscape(r.warning) << "</small>";
      html << "</td><td>" << r.svg << "</td><td>" << r.above << "</td><td>" << r.below << "</td><td>";
      if (!r.closeup.empty()) html << "<img src='" << xmlEscape(r.closeup) << "'>";
      else html << "(no display: run under xvfb-run -a)";
      html << "</td></tr>";
      if (r.intersections > 0 || r.threadFabric > 0 || r.threadThread > 0) ++failures;
    }
    html << "</table>";
  }
  html << "</body></html>\n";
  const std::string page = (fs::path(a.outDir) / "gallery.html").string();
  const Status st = writeFileAtomic(page, html.str());
  if (!st.ok()) {
    std::cerr << "error: " << st.message << "\n";
    return 3;
  }
  std::cout << "wrote " << page << ": " << rows.size() << " seams, " << stitchRows.size() << " stitch types, " << failures
            << " failed, self-intersecting or with crossing threads\n";
  return failures ? 1 : 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"trueseams-gallery: every seam type and variation, sewn, cut and drawn on one page"};
  Args a;
  app.add_option("-o,--output", a.outDir, "Output folder (created if missing)")->required();
  app.add_option("--thickness", a.thickness, "Fabric thickness, mm")->capture_default_str();
  app.add_option("--resolution", a.resolution, "Fabric resolution near the seams, mm")->capture_default_str();
  app.add_option("--allowance", a.allowance, "Seam and hem allowance, mm")->capture_default_str();
  app.add_option("--types", a.only, "Only these types (comma-separated names or codes)");
  app.add_option("--stitches", a.stitches, "Stitch types to show on a plain seam: comma-separated ISO 4915 codes, all or none")
      ->capture_default_str();
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  try {
    return run(a);
  } catch (const std::exception& e) {
    std::cerr << "internal error: " << e.what() << "\n";
    return 4;
  }
}
