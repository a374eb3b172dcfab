// The real GarmentCode skirt (welded OBJ in cm + its pattern JSON), read from the shared
// data folder, never copied into the repository.
#include <catch2/catch.hpp>

#include <set>

#include "io/io_fixtures.h"
#include "trueseams/io/garment_reader.h"
#include "trueseams/io/garmentcode.h"

using namespace trueseams;
using namespace trueseams::io;
using namespace trueseams::testio;

namespace {
const std::string kSkirtDir = std::string(TRUESEAMS_SHARED_DATA_DIR) + "/garmentcode-skirt/";
}

TEST_CASE("the GarmentCode skirt loads to two pieces and two balanced seams", "[io]") {
  GarmentReadResult r = readGarment(kSkirtDir + "skirt_maya_coords_sim.obj");
  REQUIRE(r.status.ok());
  const Garment& g = r.garment;
  CHECK(r.info.layout == GarmentLayout::Welded);
  CHECK(g.sourceUnit == Unit::Centimetre);
  CHECK(r.info.unusedVertices == 80);
  REQUIRE(g.pieces.size() == 2);
  size_t faces = 0;
  for (const Piece& p : g.pieces) {
    faces += p.mesh.n_faces();
    CHECK(p.patternArea() > 0);
    REQUIRE(p.boundary.size() == 1);
  }
  CHECK(faces == 7407);
  // The pattern is in mm: the hem is 264 cm wide.
  double minX = 1e300, maxX = -1e300;
  for (auto v : g.pieces[0].mesh.vertices()) {
    minX = std::min(minX, g.pieces[0].pattern(v)[0]);
    maxX = std::max(maxX, g.pieces[0].pattern(v)[0]);
  }
  CHECK(maxX - minX == Approx(2640.0).epsilon(1e-6));
  REQUIRE(g.seams.size() == 2);
  for (const DetectedSeam& s : g.seams) {
    CHECK(s.a.piece != s.b.piece);
    CHECK(s.a.segments == s.b.segments);
    const double la = rangeLength3d(g.pieces[s.a.piece], s.a), lb = rangeLength3d(g.pieces[s.b.piece], s.b);
    CHECK(la > 1000.0);  // side seams of a skirt ~ 1.8 m long in the pattern
    CHECK(std::abs(la - lb) <= 0.01 * std::max(la, lb));
  }
}

TEST_CASE("the skirt's GarmentCode pattern matches both pieces and its stitches are the detected seams", "[io]") {
  GarmentReadResult r = readGarment(kSkirtDir + "skirt_maya_coords_sim.obj");
  REQUIRE(r.status.ok());
  GarmentCodePattern pat;
  Status s = readGarmentCode(kSkirtDir + "skirt_maya_coords.json", pat);
  REQUIRE(s.ok());
  REQUIRE(pat.panels.size() == 2);
  CHECK(pat.panels[0].name == "front");
  REQUIRE(pat.stitches.size() == 2);
  GarmentCodeMatch m = matchGarmentCode(r.garment, pat);
  for (const auto& w : m.warnings) WARN(w);
  CHECK(m.unmatchedPanels.empty());
  CHECK(m.unmatchedPieces.empty());
  REQUIRE(m.panels.size() == 2);
  CHECK(m.panels[0].piece != m.panels[1].piece);
  // The front panel (in front, z > 0 in its 3D placement) is the piece in front.
  const Piece& front = r.garment.pieces[m.forPanel(0)->piece];
  double z = 0;
  for (auto v : front.mesh.vertices()) z += front.mesh.point(v)[2];
  CHECK(z > 0);
  // The front's curved hem follows the piece's boundary: the curve sampled from the JSON
  // (with the sign of the relative curvature as documented) lies on the boundary loop.
  {
    const PanelMatch& pm = *m.forPanel(0);
    std::vector<Vec2d> hem = sampleEdge(pat.panels[0], 2);
    const auto& loop = front.boundary[pm.edges[2].loop].vertices;
    double worst = 0;
    for (const Vec2d& p : hem) {
      const Vec2d x = pm.placement.apply(p);
      double best = 1e300;
      for (int v : loop) best = std::min(best, (front.pattern(v) - x).norm());
      worst = std::max(worst, best);
    }
    CHECK(worst < 60.0);  // mm; boundary vertices are ~50 mm apart
  }
  REQUIRE(m.stitches.size() == 2);
  std::set<int> seen;
  for (const StitchMatch& st : m.stitches) {
    REQUIRE(st.mapped);
    int found = -1;
    for (size_t k = 0; k < r.garment.seams.size(); ++k) {
      const DetectedSeam& d = r.garment.seams[k];
      if ((d.a == st.a && d.b == st.b) || (d.a == st.b && d.b == st.a)) found = static_cast<int>(k);
    }
    INFO("stitch " << st.stitch << ": " << st.a.piece << "/" << st.a.start << "+" << st.a.segments << " — "
                   << st.b.piece << "/" << st.b.start << "+" << st.b.segments);
    for (const auto& d : r.garment.seams)
      INFO("seam " << d.a.piece << "/" << d.a.start << "+" << d.a.segments << " — " << d.b.piece << "/" << d.b.start << "+"
                   << d.b.segments);
    CHECK(found >= 0);
    seen.insert(found);
  }
  CHECK(seen.size() == 2);
}

TEST_CASE("the skirt's OBJ matches the older pattern it was simulated from within 1 mm, the newer back panel stays loose", "[io]") {
  GarmentReadResult r = readGarment(kSkirtDir + "skirt_maya_coords_sim.obj");
  REQUIRE(r.status.ok());
  GarmentCodePattern old, newer;
  REQUIRE(readGarmentCode(kSkirtDir + "skirt_maya_coords_43c729a.json", old).ok());
  REQUIRE(readGarmentCode(kSkirtDir + "skirt_maya_coords.json", newer).ok());
  REQUIRE(old.stitches.size() == 2);  // the {from, to} form
  const GarmentCodeMatch mo = matchGarmentCode(r.garment, old);
  CHECK(mo.warnings.empty());
  REQUIRE(mo.panels.size() == 2);
  for (const PanelMatch& pm : mo.panels) CHECK(pm.placement.rms <= 1.0);  // mm
  requirePanelCornersOnPieces(mo, old, r.garment, 1.0);
  requireStitchesAreDetectedSeams(mo, r.garment);
  // The newer JSON: the front's widened waist is off by ~6 mm RMS, the back's added hem
  // curve (the island's hem is straight) by ~110 mm: reported as a loose match.
  const GarmentCodeMatch mn = matchGarmentCode(r.garment, newer);
  REQUIRE(mn.panels.size() == 2);
  const PanelMatch& back = *mn.forPanel(newer.findPanel("back"));
  CHECK(back.placement.rms > 50.0);
  int loose = 0;
  for (const auto& w : mn.warnings) loose += w.find("'back'") != std::string::npos && w.find("loosely") != std::string::npos;
  CHECK(loose == 1);
}
