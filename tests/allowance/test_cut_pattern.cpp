#include <catch2/catch.hpp>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <sys/stat.h>

#include "trueseams/allowance/allowance_plan.h"
#include "trueseams/allowance/cut_pattern.h"
#include "trueseams/fabric/fabric_mesh.h"
#include "trueseams/garment/boundary_range.h"
#include "trueseams/garment/piece.h"
#include "trueseams/plan/load_job.h"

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
  char tmpl[] = "/tmp/trueseams_allowance_XXXXXX";
  const char* d = mkdtemp(tmpl);
  REQUIRE(d != nullptr);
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
  CutPiece p{"front & <back>", computePolygonAllowance(in)};
  p.outline.notches.push_back({Vec2d(0, 0), Vec2d(0, -10), Vec2d(0, 1), 5});
  const std::string svg = cutPatternSvg({p, p});
  // Two 120 x 70 pieces with 20 mm gaps: 300 x 110 mm.
  CHECK(svg.find("width=\"300mm\" height=\"110mm\" viewBox=\"0 0 300 110\"") != std::string::npos);
  CHECK(svg.find("front &amp; &lt;back&gt;") != std::string::npos);
  CHECK(svg.find("class=\"notch\"") != std::string::npos);
  const std::string dxf = cutPatternDxf({p});
  for (const char* s : {"AC1009", "\nCUT\n", "\nSEAM\n", "\nNOTCH\n", "\nTEXT\n", "POLYLINE", "SEQEND", "LINE", "EOF"})
    CHECK(dxf.find(s) != std::string::npos);
  // The cut polyline holds the 4 corners of the 120 x 70 rectangle, translated by the gap.
  CHECK(dxf.find("10\n140\n20\n90\n") != std::string::npos);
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
