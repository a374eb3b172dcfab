#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <sys/stat.h>

#include "allowance/polygon_checks.h"
#include "trueseams/allowance/allowance_plan.h"
#include "trueseams/allowance/cut_pattern.h"
#include "trueseams/fabric/fabric_mesh.h"
#include "trueseams/garment/boundary_range.h"
#include "trueseams/fixtures/shirt.h"
#include "trueseams/garment/piece.h"
#include "trueseams/plan/load_job.h"
#include "util/temp_folder.h"

using namespace trueseams;

namespace {

const std::string kSkirtPlan = std::string(TRUESEAMS_SOURCE_DIR) + "/tests/data/plans/garmentcode-skirt.json";

bool fileExists(const std::string& p) {
  struct stat st;
  return stat(p.c_str(), &st) == 0;
}

std::string slurp(const std::string& p) {
  std::ifstream f(p);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

std::string tempDir() {
  const std::string d = trueseams::test::tempFolder("allowance");
  REQUIRE(!d.empty());
  return d;
}

int runCli(const std::string& args, const std::string& errFile) {
  const std::string cmd = std::string(TRUESEAMS_CLI) + " " + args + " >/dev/null 2>" + errFile;
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

bool haveSkirt() { return fileExists(std::string(TRUESEAMS_SHARED_DATA_DIR) + "/garmentcode-skirt/skirt_maya_coords_sim.obj"); }

}  // namespace

TEST_CASE("skirt: allowance outlines are simple and fabric bands are fine", "[allowance][fabric]") {
  if (!haveSkirt()) {
    WARN("shared skirt data missing: skipped");
    return;
  }
  JobLoadResult jr = loadJob(kSkirtPlan);
  REQUIRE(jr.status.ok());
  const Job& job = jr.job;
  for (double freeWidth : {0.0, 15.0}) {
    AllowancePlanOptions po;
    po.freeEdgeWidth = freeWidth;
    const AllowancePlan ap = allowanceSpecsFromPlan(job.garment, job.resolved, po);
    REQUIRE(ap.status.ok());
    REQUIRE(ap.pieces.size() == job.garment.pieces.size());
    for (size_t i = 0; i < job.garment.pieces.size(); ++i) {
      const Piece& p = job.garment.pieces[i];
      CHECK(!ap.pieces[i].allowance.specs.empty());
      const auto o = computeAllowanceOutline(p, static_cast<int>(i), ap.pieces[i].allowance);
      INFO(p.name << ": " << o.status.message);
      REQUIRE(o.status.ok());
      CHECK(isSimplePolygon(o.cut));
      CHECK(o.area > std::abs(p.patternArea()));
      CHECK(o.notches.size() == 2 * ap.pieces[i].allowance.specs.size());
      if (freeWidth == 0) {
        // Only the sewn and hemmed edges get their allowance (10 mm seams and hems): the
        // gain is about length x width plus corners.
        double gain = 0;
        for (const auto& s : ap.pieces[i].allowance.specs) gain += rangeLength2d(p, s.range) * s.width;
        CHECK(o.area - std::abs(p.patternArea()) == Approx(gain).epsilon(0.05));
        // 2 mm bands on the sewn sides (1 mm is measured in the report; 2 mm keeps the
        // suite fast). Reference: band area ≈ Σ length × (μ_int + μ_ext) for these
        // straight side seams and gently curved hems.
        FabricMeshOptions fo;
        fo.resolution = 2.0;
        const auto m = meshFabric(p, o, ap.pieces[i].bands, fo);
        REQUIRE(m.status.ok());
        CHECK(m.warnings.empty());
        const auto st = fabricMeshStats(m);
        CHECK(st.maxBandEdge <= 2.0 + 1e-9);
        CHECK(st.area == Approx(o.area).epsilon(1e-9));
        double bandArea = 0;
        for (const auto& b : ap.pieces[i].bands) {
          double len = 0;
          for (size_t k = 0; k + 1 < b.seamLine.size(); ++k) len += (b.seamLine[k + 1] - b.seamLine[k]).norm();
          bandArea += len * (b.captureInside + b.captureOutside);
        }
        const double coarse = meanPatternEdgeLength(p);
        const double ref = referenceNodeCount(o.area, bandArea, fo.resolution, coarse);
        CHECK(st.nodes < 3 * ref);
        CHECK(st.bandNodes > 0.8 * 2 * bandArea / (std::sqrt(3.0) * 4.0));
        REQUIRE(m.support.size() == m.positions.size());
      }
    }
  }
}

TEST_CASE("cut pattern SVG and DXF writers", "[allowance]") {
  PolygonAllowanceInput in;
  in.polygon = {{0, 0}, {100, 0}, {100, 50}, {0, 50}};
  in.width = {10, 10, 10, 10};
  CutPiece p{"front & <back>", computePolygonAllowance(in), std::nullopt};
  p.outline.notches.push_back({Vec2d(0, 0), Vec2d(0, -10), Vec2d(0, 1), 5});
  const std::string svg = cutPatternSvg({p, p});
  // Two 120 x 70 pieces stood on end (longest axis vertical) with 20 mm gaps, above the
  // scale bar's band (20 + 4 + 6 mm): 200 x 190 mm.
  CHECK(svg.find("width=\"200mm\" height=\"190mm\" viewBox=\"0 0 200 190\"") != std::string::npos);
  CHECK(svg.find("front &amp; &lt;back&gt;") != std::string::npos);
  for (const char* c : {"class=\"notch\"", "class=\"grain\"", "class=\"scale\"", ">100 mm<", "principal-axes"})
    CHECK(svg.find(c) != std::string::npos);
  const std::string dxf = cutPatternDxf({p});
  for (const char* s : {"AC1009", "\nCUT\n", "\nSEAM\n", "\nNOTCH\n", "\nGRAIN\n", "\nSCALE\n", "\nTEXT\n", "POLYLINE",
                        "SEQEND", "LINE", "100 mm", "EOF"})
    CHECK(dxf.find(s) != std::string::npos);
}

namespace {

/// Second moments of a polygon about its centroid: (xx, yy, xy), area-weighted.
std::array<double, 3> moments(const std::vector<Vec2d>& p) {
  Vec2d c(0, 0);
  for (const auto& q : p) c += q;
  c /= static_cast<double>(p.size());
  double a = 0, cx = 0, cy = 0;
  for (size_t i = 0; i < p.size(); ++i) {
    const Vec2d u = p[i] - c, v = p[(i + 1) % p.size()] - c;
    const double k = u[0] * v[1] - v[0] * u[1];
    a += k;
    cx += (u[0] + v[0]) * k;
    cy += (u[1] + v[1]) * k;
  }
  c += Vec2d(cx / (3 * a), cy / (3 * a));
  double xx = 0, yy = 0, xy = 0;
  for (size_t i = 0; i < p.size(); ++i) {
    const Vec2d u = p[i] - c, v = p[(i + 1) % p.size()] - c;
    const double k = u[0] * v[1] - v[0] * u[1];
    xx += (u[0] * u[0] + u[0] * v[0] + v[0] * v[0]) * k / 12;
    yy += (u[1] * u[1] + u[1] * v[1] + v[1] * v[1]) * k / 12;
    xy += (u[0] * v[1] + 2 * u[0] * u[1] + 2 * v[0] * v[1] + v[0] * u[1]) * k / 24;
  }
  const double s = a < 0 ? -1 : 1;
  return {s * xx, s * yy, s * xy};
}

std::vector<Vec2d> turned(const std::vector<Vec2d>& p, double deg, const Vec2d& t) {
  const double a = deg * M_PI / 180;
  std::vector<Vec2d> out;
  for (const auto& q : p) out.emplace_back(std::cos(a) * q[0] - std::sin(a) * q[1] + t[0], std::sin(a) * q[0] + std::cos(a) * q[1] + t[1]);
  return out;
}

}  // namespace

TEST_CASE("cut layout: pieces apart, congruent to their pattern, grain along the chosen axis", "[allowance]") {
  // Islands as simulators leave them: turned by odd angles, far from the origin, one
  // mirrored (clockwise); one with its pattern frame known.
  const std::vector<Vec2d> rect = {{0, 0}, {300, 0}, {300, 80}, {0, 80}};
  const std::vector<Vec2d> ell = {{0, 0}, {200, 0}, {200, 40}, {60, 40}, {60, 420}, {0, 420}};
  const std::vector<Vec2d> tee = {{0, 0}, {500, 0}, {500, 450}, {440, 650}, {320, 680}, {250, 620},
                                  {180, 680}, {60, 650}, {0, 450}};
  std::vector<CutPiece> pieces;
  auto add = [&](const std::string& name, std::vector<Vec2d> poly, bool mirror) {
    if (mirror)
      for (auto& q : poly) q[0] = -q[0];
    if (signedArea(poly) < 0) std::reverse(poly.begin(), poly.end());
    PolygonAllowanceInput in;
    in.polygon = poly;
    in.width.assign(poly.size(), 10);
    CutPiece p{name, computePolygonAllowance(in), std::nullopt};
    REQUIRE(p.outline.status.ok());
    pieces.push_back(p);
  };
  add("band", turned(rect, 37, {1234.5, -321.7}), false);
  add("ell", turned(ell, 168.5, {-500, 900}), true);
  add("back", turned(tee, 54.4, {80, 80}), false);
  add("front", turned(tee, -121, {3000, 2000}), false);
  // The front's pattern frame is known: it turns the island back by 121° (and shifts it).
  pieces.back().frame = PieceFrame::fromAngle(121 * M_PI / 180, false, Vec2d(-7, 3));
  for (double sheet : {1500.0, 400.0}) {
    CutPatternOptions opt;
    opt.sheetWidth = sheet;
    const CutLayout l = layoutCutPieces(pieces, opt);
    REQUIRE(l.pieces.size() == pieces.size());
    std::vector<std::vector<Vec2d>> laid;
    for (size_t i = 0; i < pieces.size(); ++i) {
      std::vector<Vec2d> q;
      for (const auto& p : pieces[i].outline.cut) q.push_back(l.pieces[i].placement.apply(p));
      laid.push_back(q);
      // Congruent: every distance between cut vertices kept.
      const auto& c = pieces[i].outline.cut;
      double worst = 0;
      for (size_t a = 0; a < c.size(); ++a)
        for (size_t b = a + 1; b < c.size(); ++b)
          worst = std::max(worst, std::abs((q[a] - q[b]).norm() - (c[a] - c[b]).norm()));
      CHECK(worst < 1e-9);
      // On the page, inside its own box.
      for (const auto& p : q) {
        CHECK(p[0] >= l.pieces[i].lo[0] - 1e-9);
        CHECK(p[1] >= l.pieces[i].lo[1] - 1e-9);
        CHECK(p[0] <= l.pieces[i].hi[0] + 1e-9);
        CHECK(p[1] <= l.pieces[i].hi[1] + 1e-9);
        CHECK(p[0] >= opt.gap - 1e-9);
        CHECK(p[0] <= l.page[0] - opt.gap + 1e-9);
        CHECK(p[1] <= l.page[1] - opt.gap + 1e-9);
        CHECK(p[1] > l.scaleBar[0][1]);
      }
      // The grain line runs along the sheet's vertical, inside the box.
      const Vec2d g = l.pieces[i].grain[1] - l.pieces[i].grain[0];
      CHECK(g[1] > 0);
      CHECK(std::abs(g[0]) < 1e-9 * g.norm());
      if (pieces[i].frame) {
        CHECK_FALSE(l.pieces[i].principalAxes);
        // The pattern frame up to a shift: the front stands as the tee was drawn.
        const Vec2d d0 = l.pieces[i].placement.apply(c[0]) - pieces[i].frame->apply(c[0]);
        for (const auto& p : c) CHECK((l.pieces[i].placement.apply(p) - pieces[i].frame->apply(p) - d0).norm() < 1e-9);
      } else {
        // Principal axes: no product moment left, the longest axis vertical.
        const auto m = moments(q);
        CHECK(std::abs(m[2]) < 1e-9 * (m[0] + m[1]));
        CHECK(m[1] >= m[0]);
      }
    }
    for (size_t a = 0; a < laid.size(); ++a)
      for (size_t b = a + 1; b < laid.size(); ++b) {
        CHECK_FALSE(test::overlap(laid[a], laid[b]));
        const bool apart = l.pieces[a].hi[0] + opt.gap <= l.pieces[b].lo[0] + 1e-9 ||
                           l.pieces[b].hi[0] + opt.gap <= l.pieces[a].lo[0] + 1e-9 ||
                           l.pieces[a].hi[1] + opt.gap <= l.pieces[b].lo[1] + 1e-9 ||
                           l.pieces[b].hi[1] + opt.gap <= l.pieces[a].lo[1] + 1e-9;
        CHECK(apart);
      }
    CHECK((l.scaleBar[1] - l.scaleBar[0]).norm() == Approx(opt.scaleBar));
  }
}

TEST_CASE("trueseams allowance CLI: svg, dxf, bad plans", "[allowance]") {
  const std::string dir = tempDir();
  const std::string err = dir + "/err.txt";
  if (haveSkirt()) {
    CHECK(runCli("allowance " + kSkirtPlan + " -o " + dir + "/cut.svg", err) == 0);
    const std::string svg = slurp(dir + "/cut.svg");
    CHECK(svg.find("mm\" height=\"") != std::string::npos);
    CHECK(svg.find("class=\"cut\"") != std::string::npos);
    CHECK(runCli("allowance " + kSkirtPlan + " -o " + dir + "/cut.DXF --free-allowance 15", err) == 0);
    CHECK(slurp(dir + "/cut.DXF").find("AC1009") != std::string::npos);
  }
  // A malformed plan: exit 2, one line on stderr, nothing written.
  {
    std::ofstream(dir + "/bad.json") << "{\"format\": \"trueseams/1\", \"operations\": 7";
  }
  CHECK(runCli("allowance " + dir + "/bad.json -o " + dir + "/bad.svg", err) == 2);
  const std::string msg = slurp(err);
  CHECK(!msg.empty());
  CHECK(std::count(msg.begin(), msg.end(), '\n') == 1);
  CHECK(!fileExists(dir + "/bad.svg"));
  CHECK(runCli("allowance " + dir + "/missing.json -o " + dir + "/m.svg", err) == 2);
  CHECK(runCli("allowance " + kSkirtPlan + " -o " + dir + "/cut.png", err) == 2);
  CHECK(!fileExists(dir + "/cut.png"));
  CHECK(runCli("allowance " + kSkirtPlan + " -o " + dir + "/cut.svg --free-allowance -3", err) == 2);
  std::system(("rm -rf " + dir).c_str());
}

TEST_CASE("cut pattern of a GarmentCode shirt: every piece laid as its panel is drawn", "[allowance]") {
  // The vt islands are turned by 12-202° and some mirrored; the pattern JSON draws the
  // panels upright.
  const ExportedGarment shirt = makeShirt();
  const std::string dir = tempDir();
  REQUIRE(writeExportedGarment(shirt, dir).ok());
  JobLoadResult jr = loadJob(dir + "/" + shirt.name + ".json");
  INFO(jr.status.message);
  REQUIRE(jr.status.ok());
  const Job& job = jr.job;
  const CutPiecesResult cut = cutPiecesOfJob(job);
  INFO(cut.status.message);
  REQUIRE(cut.status.ok());
  REQUIRE(cut.pieces.size() == 6);
  REQUIRE(job.patternMatch.panels.size() == 6);
  for (const auto& pm : job.patternMatch.panels) {
    const CutPiece& cp = cut.pieces[pm.piece];
    INFO(cp.name);
    REQUIRE(cp.frame);
    const auto& panel = job.pattern.panels[pm.panel];
    std::vector<Vec2d> drawn;
    for (int e = 0; e < static_cast<int>(panel.edges.size()); ++e) {
      const auto pts = io::sampleEdge(panel, e);
      drawn.insert(drawn.end(), pts.begin(), pts.end() - 1);
    }
    double worst = 0;
    for (const auto& p : cp.outline.seamLine) worst = std::max(worst, test::distToPolygon(cp.frame->apply(p), drawn));
    CHECK(worst < 3 * pm.placement.rms + 1.0);
  }
  const CutLayout l = layoutCutPieces(cut.pieces);
  for (const auto& lp : l.pieces) CHECK_FALSE(lp.principalAxes);
  std::system(("rm -rf " + dir).c_str());
}
