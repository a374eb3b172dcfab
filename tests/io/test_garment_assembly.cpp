#include <catch2/catch.hpp>

#include <cstdio>
#include <fstream>

#include "io/io_fixtures.h"
#include "trueseams/io/garment_reader.h"
#include "trueseams/io/garment_writer.h"
#include "trueseams/util/atomic_file.h"

using namespace trueseams;
using namespace trueseams::io;
using namespace trueseams::testio;

namespace {
std::string tempPath(const std::string& name) { return "/tmp/trueseams_io_test_" + name; }

GarmentReadResult readText(const std::string& text, const std::string& name, GarmentReadOptions o = {}) {
  return readGarmentFromMemory(text, name, o);
}
}  // namespace

TEST_CASE("a welded tube reads to two pieces sewn along both sides", "[io]") {
  auto r = readText(weldedTubeObj(), "tube.obj");
  REQUIRE(r.status.ok());
  const Garment& g = r.garment;
  CHECK(r.info.layout == GarmentLayout::Welded);
  REQUIRE(g.pieces.size() == 2);
  CHECK(g.pieces[0].name == "front");
  CHECK(g.pieces[1].name == "back");
  for (const Piece& p : g.pieces) {
    CHECK(p.mesh.n_faces() == 24);  // 12 quads, fan-triangulated
    CHECK(p.mesh.n_vertices() == 20);
    CHECK(p.patternArea() == Approx(1200.0));
  }
  REQUIRE(g.seams.size() == 2);
  for (const DetectedSeam& s : g.seams) {
    CHECK(s.a.piece != s.b.piece);
    CHECK(s.a.segments == 3);
    CHECK(rangeLength3d(g.pieces[s.a.piece], s.a) == Approx(30.0));
    CHECK(rangeLength2d(g.pieces[s.b.piece], s.b) == Approx(30.0));
  }
}

TEST_CASE("units: option over file comment over millimetres with a warning", "[io]") {
  TubeOptions o;
  o.unitComment = "# This file uses centimeters as units for non-parametric coordinates.";
  auto cm = readText(weldedTubeObj(o), "tube.obj");
  REQUIRE(cm.status.ok());
  CHECK(cm.garment.sourceUnit == Unit::Centimetre);
  CHECK(cm.garment.pieces[0].patternArea() == Approx(120000.0));
  GarmentReadOptions m;
  m.unit = Unit::Metre;
  auto metres = readText(weldedTubeObj(o), "tube.obj", m);
  REQUIRE(metres.status.ok());
  CHECK(metres.garment.pieces[0].patternArea() == Approx(1200.0 * 1e6));
  o.unitComment = nullptr;
  auto none = readText(weldedTubeObj(o), "tube.obj");
  REQUIRE(none.status.ok());
  CHECK(none.garment.sourceUnit == Unit::Millimetre);
  bool warned = false;
  for (const auto& w : none.garment.warnings) warned |= w.find("no unit") != std::string::npos;
  CHECK(warned);
}

TEST_CASE("welded and pieces layouts of the same garment load to the same pieces and seams", "[io]") {
  for (double scale : {1e-3, 1.0, 1e3}) {
    TubeOptions o;
    o.cell = 10.0 * scale;
    auto welded = readText(weldedTubeObj(o), "tube.obj");
    REQUIRE(welded.status.ok());
    const std::string piecesPath = tempPath("pieces.obj"), weldedPath = tempPath("welded.obj");
    REQUIRE(writeGarmentObj(welded.garment, piecesPath, GarmentLayout::Pieces, Unit::Centimetre).ok());
    REQUIRE(writeGarmentObj(welded.garment, weldedPath, GarmentLayout::Welded, Unit::Metre).ok());
    auto pieces = readGarment(piecesPath);
    REQUIRE(pieces.status.ok());
    CHECK(pieces.info.layout == GarmentLayout::Pieces);
    CHECK(pieces.garment.sourceUnit == Unit::Centimetre);
    const double tol = 1e-9 * scale * 100;
    requireSameGarment(welded.garment, pieces.garment, tol);
    auto again = readGarment(weldedPath);
    REQUIRE(again.status.ok());
    CHECK(again.info.layout == GarmentLayout::Welded);
    requireSameGarment(welded.garment, again.garment, tol);
    std::remove(piecesPath.c_str());
    std::remove(weldedPath.c_str());
  }
}

TEST_CASE("PLY written by us (binary and ascii) reads back to the same garment", "[io]") {
  auto welded = readText(weldedTubeObj(), "tube.obj");
  REQUIRE(welded.status.ok());
  for (bool binary : {true, false})
    for (bool dbl : {true, false}) {
      const std::string path = tempPath(binary ? "b.ply" : "a.ply");
      PlyWriteOptions po;
      po.binary = binary;
      po.doublePrecision = dbl;
      REQUIRE(writeGarmentPly(welded.garment, path, po).ok());
      auto back = readGarment(path);
      REQUIRE(back.status.ok());
      CHECK(back.garment.sourceUnit == Unit::Millimetre);
      requireSameGarment(welded.garment, back.garment, dbl ? 1e-12 : 1e-4);
      std::remove(path.c_str());
    }
}

TEST_CASE("unwelded pieces are sewn by 3D proximity within the tolerance", "[io]") {
  // Pieces layout with the second piece's shared column displaced by 0.5 mm: sewn with a
  // 1 mm tolerance, not with 0.1 mm.
  auto welded = readText(weldedTubeObj(), "tube.obj");
  REQUIRE(welded.status.ok());
  Garment g = welded.garment;
  for (auto v : g.pieces[1].mesh.vertices()) g.pieces[1].mesh.point(v) += Vec3d(0, 0, 0.5);
  const std::string path = tempPath("gap.obj");
  REQUIRE(writeGarmentObj(g, path, GarmentLayout::Pieces).ok());
  GarmentReadOptions loose;
  loose.weldTolerance = 1.0;
  auto a = readGarment(path, loose);
  REQUIRE(a.status.ok());
  CHECK(a.garment.seams.size() == 2);
  GarmentReadOptions tight;
  tight.weldTolerance = 0.1;
  auto b = readGarment(path, tight);
  REQUIRE(b.status.ok());
  CHECK(b.garment.seams.empty());
  std::remove(path.c_str());
}

TEST_CASE("mirror-exported UVs are flipped back with a warning", "[io]") {
  TubeOptions o;
  o.mirrorBackUv = true;
  auto r = readText(weldedTubeObj(o), "tube.obj");
  REQUIRE(r.status.ok());
  REQUIRE(r.garment.pieces.size() == 2);
  CHECK(r.garment.pieces[1].patternArea() == Approx(1200.0));
  bool warned = false;
  for (const auto& w : r.garment.warnings) warned |= w.find("'back'") != std::string::npos && w.find("mirrored") != std::string::npos;
  CHECK(warned);
  // The 3D winding is untouched, so the seams still pair opposite runs.
  CHECK(r.garment.seams.size() == 2);
  for (const DetectedSeam& s : r.garment.seams) CHECK(s.a.segments == 3);
}

TEST_CASE("a file wound clockwise throughout has its faces flipped", "[io]") {
  // Reverse every face's corner order: every pattern runs clockwise.
  std::string text = weldedTubeObj(), out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("f ", 0) == 0) {
      std::istringstream ls(line.substr(2));
      std::vector<std::string> c;
      for (std::string t; ls >> t;) c.push_back(t);
      line = "f";
      for (auto it = c.rbegin(); it != c.rend(); ++it) line += " " + *it;
    }
    out += line + "\n";
  }
  auto r = readText(out, "cw.obj");
  REQUIRE(r.status.ok());
  for (const Piece& p : r.garment.pieces) CHECK(p.patternArea() == Approx(1200.0));
  CHECK(r.garment.seams.size() == 2);
}

TEST_CASE("non-manifold and degenerate faces are skipped with warnings, never a crash", "[io]") {
  std::string text =
      "# units: mm\n"
      "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 -1 0\nv 0 0 1\nv 5 5 5\n"
      "vt 0 0\nvt 1 0\nvt 0 1\nvt 0 -1\nvt 0.5 0.5\n"
      "f 1/1 2/2 3/3\n"
      "f 2/2 1/1 4/4\n"
      "f 1/1 2/2 5/5\n"   // third face on edge 1-2, same direction as the first: non-manifold
      "f 1/1 1/1 3/3\n";  // repeats a vertex: degenerate
  auto r = readText(text, "nm.obj");
  REQUIRE(r.status.ok());
  size_t faces = 0;
  for (const Piece& p : r.garment.pieces) faces += p.mesh.n_faces();
  CHECK(faces == 2);
  bool nonManifold = false, degenerate = false;
  for (const auto& w : r.garment.warnings) {
    nonManifold |= w.find("non-manifold") != std::string::npos;
    degenerate |= w.find("degenerate") != std::string::npos;
  }
  CHECK(nonManifold);
  CHECK(degenerate);
  CHECK(r.info.unusedVertices == 1);
}

TEST_CASE("Auto layout: groups that share no vertex are pieces, a shared vertex means welded", "[io]") {
  const std::string twoGroupsApart =
      "g a\nv 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\nf 1/1 2/2 3/3\n"
      "g b\nv 1 0 0\nv 2 0 0\nv 1 1 0\nvt 0 0\nvt 1 0\nvt 0 1\nf 4/4 5/5 6/6\n";
  auto r = readText(twoGroupsApart, "t.obj");
  REQUIRE(r.status.ok());
  CHECK(r.info.layout == GarmentLayout::Pieces);
  REQUIRE(r.garment.pieces.size() == 2);
  CHECK(r.garment.pieces[1].name == "b");
  // The two triangles touch at (1,0,0) only: one sewn vertex, no sewn edge.
  CHECK(r.garment.seams.empty());
  const std::string shared =
      "g a\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nvt 0 0\nvt 1 0\nvt 0 1\nvt 1 1\nvt 5 0\nvt 5 1\n"
      "f 1/1 2/2 3/3\ng b\nf 2/5 4/6 3/3\n";
  auto w = readText(shared, "w.obj");
  REQUIRE(w.status.ok());
  CHECK(w.info.layout == GarmentLayout::Welded);
  // vt 3 is shared by both faces: they form one island.
  CHECK(w.garment.pieces.size() == 1);
}

TEST_CASE("a CLO3D-style export (usemtl per piece, overlapping UVs, 3D/2D scale 1.02) reads as pieces", "[io]") {
  auto r = readGarment(std::string(TRUESEAMS_TEST_DATA_DIR) + "/io/clo_style_pieces.obj");
  REQUIRE(r.status.ok());
  CHECK(r.info.layout == GarmentLayout::Pieces);
  REQUIRE(r.garment.pieces.size() == 2);
  CHECK(r.garment.pieces[0].name == "Body_Front");
  CHECK(r.garment.pieces[1].name == "Body_Side");
  REQUIRE(r.garment.seams.size() == 1);
  const DetectedSeam& s = r.garment.seams[0];
  CHECK(s.a.segments == 2);
  const double l2 = rangeLength2d(r.garment.pieces[s.a.piece], s.a);
  const double l3 = rangeLength3d(r.garment.pieces[s.a.piece], s.a);
  CHECK(l2 == Approx(40.0));
  CHECK(l3 == Approx(40.8).epsilon(1e-3));
  // The 0.003 mm export noise is far inside the automatic tolerance (1e-3 of the diagonal).
  CHECK(r.info.weldTolerance == Approx(1e-3 * std::sqrt(122.4 * 122.4 + 40.8 * 40.8)).epsilon(1e-6));
}
