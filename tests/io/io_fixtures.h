#pragma once
// Small garments written as text, for the reader tests: a two-panel tube skirt (front
// and back panels sewn along both sides) in the welded layout, with knobs for scale and
// mirrored UVs.
#include <cmath>
#include <sstream>
#include <string>

#include <catch2/catch.hpp>

#include "trueseams/garment/garment.h"
#include "trueseams/io/garmentcode.h"

namespace trueseams::testio {

struct TubeOptions {
  int cols = 4;           ///< quads across each panel
  int rows = 3;           ///< quads down each panel
  double cell = 10.0;     ///< pattern cell size, file units
  bool mirrorBackUv = false;  ///< export the back panel's UVs mirrored in x
  double uvTurnDeg[2] = {0, 0};  ///< turn each panel's UVs (front, back) about the origin, degrees, after mirroring
  double taper = 0.0;  ///< pattern top edge (1 + taper) times as wide as the bottom
  double skew = 0.0;   ///< pattern shifted by skew * height in u, row by row
  const char* unitComment = "# This file uses millimeters as units";
};

/// A welded OBJ: 2·cols·(rows+1) shared positions around a cylinder whose circumference
/// equals both panels' widths, one vt set per panel; front faces under `g front`, back
/// under `g back`.
inline std::string weldedTubeObj(const TubeOptions& o = {}) {
  std::ostringstream s;
  s.precision(17);
  if (o.unitComment) s << o.unitComment << "\n";
  const int n = 2 * o.cols;
  const double R = n * o.cell / (2 * M_PI);
  for (int j = 0; j <= o.rows; ++j)
    for (int a = 0; a < n; ++a) {
      const double t = 2 * M_PI * a / n;
      // x = -R cos t: faces wound as below then face outward, as exporters write them.
      s << "v " << -R * std::cos(t) << " " << j * o.cell << " " << R * std::sin(t) << "\n";
    }
  for (int panel = 0; panel < 2; ++panel)
    for (int j = 0; j <= o.rows; ++j)
      for (int i = 0; i <= o.cols; ++i) {
        const double w = i * o.cell * (1 + o.taper * j / o.rows) + o.skew * j * o.cell;
        const double u = (panel == 1 && o.mirrorBackUv) ? -w : w, v = j * o.cell;
        const double a = o.uvTurnDeg[panel] * M_PI / 180;
        s << "vt " << std::cos(a) * u - std::sin(a) * v << " " << std::sin(a) * u + std::cos(a) * v << "\n";
      }
  auto vIndex = [&](int panel, int i, int j) { return j * n + (panel * o.cols + i) % n + 1; };
  auto tIndex = [&](int panel, int i, int j) { return panel * (o.cols + 1) * (o.rows + 1) + j * (o.cols + 1) + i + 1; };
  for (int panel = 0; panel < 2; ++panel) {
    s << "g " << (panel == 0 ? "front" : "back") << "\n";
    for (int j = 0; j < o.rows; ++j)
      for (int i = 0; i < o.cols; ++i) {
        auto c = [&](int di, int dj) {
          return std::to_string(vIndex(panel, i + di, j + dj)) + "/" + std::to_string(tIndex(panel, i + di, j + dj));
        };
        s << "f " << c(0, 0) << " " << c(1, 0) << " " << c(1, 1) << " " << c(0, 1) << "\n";  // a quad
      }
  }
  return s.str();
}

/// Two garments have the same pieces (names, connectivity, both geometries within `tol`
/// mm) and the same seams (as unordered pairs of ranges).
inline void requireSameGarment(const Garment& a, const Garment& b, double tol) {
  REQUIRE(a.pieces.size() == b.pieces.size());
  for (size_t p = 0; p < a.pieces.size(); ++p) {
    const Piece& pa = a.pieces[p];
    const Piece& pb = b.pieces[p];
    CHECK(pa.name == pb.name);
    REQUIRE(pa.mesh.n_vertices() == pb.mesh.n_vertices());
    REQUIRE(pa.mesh.n_faces() == pb.mesh.n_faces());
    for (auto v : pa.mesh.vertices()) {
      CHECK((pa.mesh.point(v) - pb.mesh.point(v)).norm() <= tol);
      CHECK((pa.pattern(v) - pb.pattern(v)).norm() <= tol);
    }
    REQUIRE(pa.boundary.size() == pb.boundary.size());
    for (size_t l = 0; l < pa.boundary.size(); ++l) CHECK(pa.boundary[l].vertices == pb.boundary[l].vertices);
  }
  REQUIRE(a.seams.size() == b.seams.size());
  for (const DetectedSeam& s : a.seams) {
    bool found = false;
    for (const DetectedSeam& t : b.seams)
      found |= (s.a == t.a && s.b == t.b) || (s.a == t.b && s.b == t.a);
    CHECK(found);
  }
}

/// Every stitch of the match is mapped, and its two ranges are one detected seam.
inline void requireStitchesAreDetectedSeams(const io::GarmentCodeMatch& m, const Garment& g) {
  for (const io::StitchMatch& st : m.stitches) {
    INFO("stitch " << st.stitch << ": " << st.a.piece << "/" << st.a.start << "+" << st.a.segments << " - " << st.b.piece
                   << "/" << st.b.start << "+" << st.b.segments);
    REQUIRE(st.mapped);
    bool found = false;
    for (const DetectedSeam& d : g.seams) found |= (d.a == st.a && d.b == st.b) || (d.a == st.b && d.b == st.a);
    CHECK(found);
  }
}

/// Each matched panel's placement puts its corners within `tol` mm of its piece's outer
/// boundary vertices, and applyInverse undoes apply.
inline void requirePanelCornersOnPieces(const io::GarmentCodeMatch& m, const io::GarmentCodePattern& pat, const Garment& g,
                                        double tol) {
  for (const io::PanelMatch& pm : m.panels) {
    INFO("panel " << pat.panels[pm.panel].name << ": RMS " << pm.placement.rms << " mm, "
                  << pm.placement.angle * 180 / M_PI << " deg" << (pm.placement.reflected ? " reflected" : ""));
    const Piece& pc = g.pieces[pm.piece];
    const BoundaryLoop* outer = nullptr;
    for (const BoundaryLoop& l : pc.boundary) if (l.outer) outer = &l;
    REQUIRE(outer);
    for (const Vec2d& v : pat.panels[pm.panel].vertices) {
      double best = 1e300;
      for (int b : outer->vertices) best = std::min(best, (pc.pattern(b) - pm.placement.apply(v)).norm());
      CHECK(best < tol);
      CHECK((pm.placement.applyInverse(pm.placement.apply(v)) - v).norm() < 1e-9 * (1 + v.norm()));
    }
  }
}

}  // namespace trueseams::testio
