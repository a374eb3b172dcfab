// Pieces as exporters lay them out: one per g/o/usemtl statement whatever the names
// (empty, repeated), one per 3D component without grouping; unique names; how they were
// found; pieces mirrored against their 3D faces made consistent; the 3D/2D area ratio.
#include <catch2/catch.hpp>

#include <sstream>

#include "trueseams/io/garment_reader.h"
#include "trueseams/io/obj_reader.h"

using namespace trueseams;
using namespace trueseams::io;

namespace {

// Two 2 x 2 quad panels side by side in the plane z = 0 (normals +z), unwelded, sewn along
// x = 20 mm. `header(k)` is written before panel k's vertices; `mirror[k]` exports panel
// k mirrored (UVs x -> -x and faces reversed: UVs still counter-clockwise, normal -z);
// `uvScale` multiplies the UVs (a unit mix-up when != 1).
std::string twoPanels(const std::string& header0, const std::string& header1, std::array<bool, 2> mirror = {false, false},
                      double uvScale = 1.0) {
  std::ostringstream s;
  int base = 0;
  for (int k = 0; k < 2; ++k) {
    s << (k == 0 ? header0 : header1);
    for (int j = 0; j <= 2; ++j)
      for (int i = 0; i <= 2; ++i) s << "v " << 20 * k + 10 * i << " " << 10 * j << " 0\n";
    for (int j = 0; j <= 2; ++j)
      for (int i = 0; i <= 2; ++i) s << "vt " << (mirror[k] ? -1 : 1) * uvScale * (10 * i - 10) << " " << uvScale * 10 * j << "\n";
    for (int j = 0; j < 2; ++j)
      for (int i = 0; i < 2; ++i) {
        int c[4] = {base + j * 3 + i + 1, base + j * 3 + i + 2, base + (j + 1) * 3 + i + 2, base + (j + 1) * 3 + i + 1};
        if (mirror[k]) std::swap(c[1], c[3]);
        s << "f";
        for (int q : c) s << " " << q << "/" << q;
        s << "\n";
      }
    base += 9;
  }
  return s.str();
}

GarmentReadResult read(const std::string& text) {
  GarmentReadOptions o;
  o.unit = Unit::Millimetre;
  GarmentReadResult r = readGarmentFromMemory(text, "t.obj", o);
  INFO(r.status.message);
  REQUIRE(r.status.ok());
  return r;
}

std::vector<std::string> names(const GarmentReadResult& r) {
  std::vector<std::string> out;
  for (const Piece& p : r.garment.pieces) out.push_back(p.name);
  return out;
}

}  // namespace

TEST_CASE("OBJ statements: empty names are kept empty and every statement is counted", "[io]") {
  ObjData d;
  REQUIRE(parseObj("v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\nusemtl\ng \nf 1/1 2/2 3/3\ng\nf 1/1 2/2 3/3\n", "e.obj", d).ok());
  CHECK(d.groups == std::vector<std::string>{""});
  CHECK(d.materials == std::vector<std::string>{""});
  CHECK(d.groupStatements == 2);
  CHECK(d.materialStatements == 1);
  REQUIRE(d.faces.size() == 2);
  CHECK(d.faces[0].statement != d.faces[1].statement);
  CHECK(d.faces[0].group == d.faces[1].group);
}

TEST_CASE("pieces layout: one piece per statement, empty or repeated names numbered and made unique", "[io]") {
  SECTION("empty usemtl and g names") {
    const auto r = read(twoPanels("usemtl \ng \n", "usemtl \ng \n"));
    CHECK(r.info.layout == GarmentLayout::Pieces);
    CHECK(r.info.pieceSource == PieceSource::Groups);
    CHECK(names(r) == std::vector<std::string>{"piece_0", "piece_1"});
    CHECK(r.garment.piecesFoundBy.find("g/usemtl statements") != std::string::npos);
    CHECK(r.garment.piecesFoundBy.find("numbered") != std::string::npos);
    REQUIRE(r.garment.seams.size() == 1);
    CHECK(r.garment.seams[0].a.segments == 2);
  }
  SECTION("one material for every piece: the group names win") {
    CHECK(names(read(twoPanels("usemtl FABRIC\ng left\n", "usemtl FABRIC\ng right\n"))) ==
          std::vector<std::string>{"left", "right"});
  }
  SECTION("a name repeated by two pieces") {
    CHECK(names(read(twoPanels("g panel\n", "g panel\n"))) == std::vector<std::string>{"panel", "panel_1"});
  }
  SECTION("a material change inside a piece does not split it") {
    // The second panel's faces split by a usemtl: they share corners, so one piece.
    std::string text = twoPanels("g a\n", "g b\n");
    const size_t at = text.rfind("f ");
    text.insert(at, "usemtl trim\n");
    CHECK(names(read(text)) == std::vector<std::string>{"a", "b"});
  }
}

TEST_CASE("without any grouping, unwelded 3D components are the pieces", "[io]") {
  const auto r = read(twoPanels("", ""));
  CHECK(r.info.layout == GarmentLayout::Pieces);
  CHECK(r.info.pieceSource == PieceSource::Components);
  REQUIRE(r.garment.pieces.size() == 2);
  CHECK(r.garment.piecesFoundBy.find("components") != std::string::npos);
  CHECK(r.garment.seams.size() == 1);
  // A single welded component stays one piece per vt island.
  const auto w = read("v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nvt 0 0\nvt 1 0\nvt 0 1\nvt 1 1\nf 1/1 2/2 3/3\nf 2/2 4/4 3/3\n");
  CHECK(w.info.layout == GarmentLayout::Welded);
  CHECK(w.info.pieceSource == PieceSource::Islands);
}

TEST_CASE("a piece mirrored against its 3D faces is made consistent with the piece sewn to it", "[io]") {
  const auto plain = read(twoPanels("g a\n", "g b\n"));
  for (int k = 0; k < 2; ++k) {
    INFO("mirrored piece " << k);
    std::array<bool, 2> mirror{k == 0, k == 1};
    const auto r = read(twoPanels("g a\n", "g b\n", mirror));
    // A flat garment cannot tell outside from inside; the areas being equal, the first
    // piece stays as it is and the second turns round, mirrored either way.
    const Garment& g = r.garment;
    CHECK_FALSE(g.pieces[0].patternMirrored);
    CHECK(g.pieces[1].patternMirrored);
    // Whichever turned, both now face the same way and the seam is whole.
    REQUIRE(g.seams.size() == 1);
    CHECK(g.seams[0].a.segments == 2);
    CHECK(r.info.reversedPieces == 1);
    for (const Piece& p : g.pieces) CHECK(p.patternArea() == Approx(400.0));
  }
  // Without the fix the seam would be two one-segment fragments; unmirrored it is whole.
  REQUIRE(plain.garment.seams.size() == 1);
  CHECK(plain.info.reversedPieces == 0);
}

TEST_CASE("a 3D/2D area ratio outside 1 +- 10 % is warned about as stretch or a unit error", "[io]") {
  auto warningWith = [](const GarmentReadResult& r, const std::string& what) {
    int n = 0;
    for (const auto& w : r.garment.warnings) n += w.find(what) != std::string::npos;
    return n;
  };
  const auto ok = read(twoPanels("g a\n", "g b\n"));
  CHECK(warningWith(ok, "area ratio") == 0);
  const auto stretch = read(twoPanels("g a\n", "g b\n", {false, false}, 1 / 1.1));  // area x 1.21
  CHECK(warningWith(stretch, "stretch") == 2);
  const auto units = read(twoPanels("g a\n", "g b\n", {false, false}, 0.1));  // pattern in cm
  CHECK(warningWith(units, "unit error") == 2);
  CHECK(warningWith(units, "as if the 3D were in mm and the pattern in cm") == 2);
}
