#include <catch2/catch.hpp>

#include <sstream>

#include "io/io_fixtures.h"
#include "trueseams/io/garment_reader.h"
#include "trueseams/io/garmentcode.h"

using namespace trueseams;
using namespace trueseams::io;
using namespace trueseams::testio;

namespace {
// The tube's pattern as GarmentCode JSON (in mm): two tapered, skewed quadrilaterals (no
// symmetry, so the alignment is unambiguous); the front's left edge is sewn to the back's
// right edge and vice versa. `backMirrored` gives the back as the mirror image of its
// piece, listed clockwise, as GarmentCode does for mirrored panels.
std::string tubePattern(const TubeOptions& o, bool backMirrored) {
  const double W = o.cols * o.cell, H = o.rows * o.cell;
  const double x[4] = {0, W, W * (1 + o.taper) + o.skew * H, o.skew * H}, y[4] = {0, 0, H, H};
  std::ostringstream s;
  s.precision(17);
  auto panel = [&](const char* name, double z, double mirror) {
    s << '"' << name << R"(": {"translation": [0, 0, )" << z << R"(], "vertices": [)";
    for (int k = 0; k < 4; ++k) s << (k ? ", " : "") << "[" << mirror * x[k] << ", " << y[k] << "]";
    s << R"(], "edges": [{"endpoints": [0, 1]}, {"endpoints": [1, 2]}, {"endpoints": [2, 3]}, {"endpoints": [3, 0]}]})";
  };
  s << R"({"pattern": {"panels": {)";
  panel("front", 30, 1);
  s << ", ";
  panel("back", -30, backMirrored ? -1 : 1);
  s << R"(}, "stitches": [[{"panel": "front", "edge": 3}, {"panel": "back", "edge": 1}], [{"panel": "back", "edge": 3}, {"panel": "front", "edge": 1}]]}})";
  return s.str();
}
// The tube read back (two pieces sewn by two seams) and matched against its pattern.
struct TubeMatch {
  GarmentReadResult read;
  GarmentCodePattern pattern;
  GarmentCodeMatch match;
};
TubeMatch matchTube(const TubeOptions& o, bool backMirrored) {
  TubeMatch t;
  t.read = readGarmentFromMemory(weldedTubeObj(o), "tube.obj");
  REQUIRE(t.read.status.ok());
  REQUIRE(t.read.garment.seams.size() == 2);
  REQUIRE(parseGarmentCode(tubePattern(o, backMirrored), "tube.json", t.pattern, Unit::Millimetre).ok());
  t.match = matchGarmentCode(t.read.garment, t.pattern);
  return t;
}
}  // namespace

TEST_CASE("GarmentCode panels match the tube's pieces and stitches become its seams, at any scale", "[io]") {
  for (double scale : {1e-3, 1.0, 1e3})
    for (bool cw : {false, true}) {
      INFO("scale " << scale << (cw ? " mirrored back" : ""));
      TubeOptions o;
      o.cell = 10.0 * scale;
      o.taper = 0.3;
      o.skew = 0.2;
      const TubeMatch t = matchTube(o, cw);
      const GarmentReadResult& r = t.read;
      const GarmentCodePattern& pat = t.pattern;
      const GarmentCodeMatch& m = t.match;
      CHECK(m.unmatchedPanels.empty());
      CHECK(m.unmatchedPieces.empty());
      REQUIRE(m.panels.size() == 2);
      // Identical rectangles: the 3D placement (front at +z) decides.
      CHECK(r.garment.pieces[m.forPanel(pat.findPanel("front"))->piece].name == "front");
      CHECK(m.forPanel(0)->placement.rms < 1e-6 * scale);
      for (const StitchMatch& st : m.stitches) {
        REQUIRE(st.mapped);
        CHECK(st.a.segments == o.rows);
        bool found = false;
        for (const DetectedSeam& d : r.garment.seams) found |= (d.a == st.a && d.b == st.b) || (d.a == st.b && d.b == st.a);
        CHECK(found);
      }
      // Every edge maps to a range of the right length.
      for (const PanelMatch& pm : m.panels)
        for (size_t e = 0; e < pm.edges.size(); ++e) {
          const auto pts = sampleEdge(pat.panels[pm.panel], static_cast<int>(e));
          CHECK(rangeLength2d(r.garment.pieces[pm.piece], pm.edges[e]) == Approx((pts.back() - pts.front()).norm()));
        }
    }
}

TEST_CASE("GarmentCode curvature: relative quadratic and cubic control points", "[io]") {
  GarmentCodePattern p;
  REQUIRE(parseGarmentCode(R"({"pattern": {"panels": {"p": {"vertices": [[0, 0], [10, 0], [10, 10]],
      "edges": [{"endpoints": [0, 1], "curvature": [0.5, 0.2]},
                {"endpoints": [1, 2], "curvature": [[0.25, -0.1], [0.75, 0.1]]},
                {"endpoints": [2, 0], "curvature": {"type": "quadratic", "params": [[0.5, 0]]}}]}}}})",
                           "c.json", p)
              .ok());
  const auto& e = p.panels[0].edges;
  REQUIRE(e[0].controls.size() == 1);
  // (end - start) = (100, 0) mm, rotated +90 degrees = (0, 100): control at (50, 20).
  CHECK(e[0].controls[0][0] == Approx(50.0));
  CHECK(e[0].controls[0][1] == Approx(20.0));
  const auto mid = sampleEdge(p.panels[0], 0, 2)[1];
  CHECK(mid[1] == Approx(10.0));  // a quadratic's midpoint is halfway to its control point
  REQUIRE(e[1].controls.size() == 2);
  // (end - start) = (0, 100), perp = (-100, 0).
  CHECK(e[1].controls[0][0] == Approx(110.0));
  CHECK(e[1].controls[0][1] == Approx(25.0));
  CHECK(e[1].controls[1][0] == Approx(90.0));
  const auto cubic = sampleEdge(p.panels[0], 1, 16);
  CHECK(cubic.front()[1] == Approx(0.0));
  CHECK(cubic.back()[1] == Approx(100.0));
  CHECK(e[2].controls.size() == 1);
  // units_in_meter overrides the unit.
  GarmentCodePattern q;
  REQUIRE(parseGarmentCode(R"({"pattern": {"panels": {"p": {"vertices": [[0, 0], [1, 0], [1, 1]], "edges": [{"endpoints": [0, 1]}]}}},
                              "properties": {"units_in_meter": 1}})",
                           "m.json", q)
              .ok());
  CHECK(q.panels[0].vertices[1][0] == Approx(1000.0));
}

TEST_CASE("a panel with no counterpart is reported unmatched", "[io]") {
  auto r = readGarmentFromMemory(weldedTubeObj(), "tube.obj");
  REQUIRE(r.status.ok());
  GarmentCodePattern pat;
  REQUIRE(parseGarmentCode(R"({"pattern": {"panels": {"front": {"vertices": [[0, 0], [40, 0], [40, 30], [0, 30]],
      "edges": [{"endpoints": [0, 1]}, {"endpoints": [1, 2]}, {"endpoints": [2, 3]}, {"endpoints": [3, 0]}]},
      "triangle": {"vertices": [[0, 0], [400, 0], [0, 300]], "edges": [{"endpoints": [0, 1]}, {"endpoints": [1, 2]}, {"endpoints": [2, 0]}]}},
      "stitches": [[{"panel": "front", "edge": 1}, {"panel": "triangle", "edge": 0}]]}})",
                           "u.json", pat, Unit::Millimetre)
              .ok());
  GarmentCodeMatch m = matchGarmentCode(r.garment, pat);
  CHECK(m.panels.size() == 1);
  CHECK(m.unmatchedPanels == std::vector<std::string>{"triangle"});
  CHECK(m.unmatchedPieces.size() == 1);
  REQUIRE(m.stitches.size() == 1);
  CHECK(!m.stitches[0].mapped);
  CHECK(!m.warnings.empty());
}

TEST_CASE("GarmentCode matching under any rotation and reflection of the vt islands", "[io]") {
  for (double turnFront : {37.0, 168.5, -101.0})
    for (bool mirrored : {false, true}) {
      INFO("front turned " << turnFront << (mirrored ? ", back mirrored" : ""));
      TubeOptions o;
      o.taper = 0.3;
      o.skew = 0.2;
      o.uvTurnDeg[0] = turnFront;
      o.uvTurnDeg[1] = 54.4;
      o.mirrorBackUv = mirrored;
      const TubeMatch t = matchTube(o, false);
      const GarmentReadResult& r = t.read;
      const GarmentCodePattern& pat = t.pattern;
      const GarmentCodeMatch& m = t.match;
      CHECK(m.warnings.empty());
      REQUIRE(m.panels.size() == 2);
      const PanelMatch& front = *m.forPanel(pat.findPanel("front"));
      CHECK(r.garment.pieces[front.piece].name == "front");
      CHECK_FALSE(front.placement.reflected);
      CHECK(std::remainder(front.placement.angle - turnFront * M_PI / 180, 2 * M_PI) == Approx(0).margin(1e-6));
      for (const PanelMatch& pm : m.panels) CHECK(pm.placement.rms < 1e-6);
      requirePanelCornersOnPieces(m, pat, r.garment, 1e-6);
      requireStitchesAreDetectedSeams(m, r.garment);
    }
}

TEST_CASE("GarmentCode's older stitch form {from, to} reads like the pair form", "[io]") {
  const std::string panels = R"("panels": {"p": {"vertices": [[0, 0], [10, 0], [10, 10]],
      "edges": [{"endpoints": [0, 1]}, {"endpoints": [1, 2]}, {"endpoints": [2, 0]}]}})";
  GarmentCodePattern a, b;
  REQUIRE(parseGarmentCode(R"({"pattern": {)" + panels + R"(, "stitches": [[{"panel": "p", "edge": 0}, {"panel": "p", "edge": 2}]]}})", "a.json", a).ok());
  REQUIRE(parseGarmentCode(R"({"pattern": {)" + panels + R"(, "stitches": [{"to": {"edge": 2, "panel": "p"}, "from": {"edge": 0, "panel": "p"}}]}})", "b.json", b).ok());
  REQUIRE(b.stitches.size() == 1);
  CHECK(b.stitches[0].a.edge == a.stitches[0].a.edge);
  CHECK(b.stitches[0].b.edge == a.stitches[0].b.edge);
  GarmentCodePattern c;
  const Status s = parseGarmentCode(R"({"pattern": {)" + panels + R"(, "stitches": [{"from": {"edge": 0, "panel": "p"}, "to": {"edge": 9, "panel": "p"}}]}})", "c.json", c);
  CHECK(s.message.find("/pattern/stitches/0/to/edge") != std::string::npos);
}
