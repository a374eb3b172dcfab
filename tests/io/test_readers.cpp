// OBJ and PLY parsing: what each syntax form gives, and binary/ascii agreement.
#include <catch2/catch.hpp>

#include <cstring>

#include "trueseams/io/obj_reader.h"
#include "trueseams/io/ply_reader.h"

using namespace trueseams;
using namespace trueseams::io;

TEST_CASE("OBJ corner forms, negative indices, polygons and groups", "[io]") {
  const char* text =
      "# This file uses centimeters as units\n"
      "v 0 0 0\nv 1 0 0\nv 1 1 0 1.0\nv 0 1 0 0.5 0.5 0.5\n"
      "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n"
      "vn 0 0 1\n"
      "g first\n"
      "f 1 2 3\n"
      "usemtl cloth\n"
      "f 1/1 2/2 3/3\r\n"
      "o obj\n"
      "f 1//1 3//1 4//1\n"
      "g second\n"
      "f -4/-4/-1 -3/-3/-1 -2/-2/-1 -1/-1/-1\n";
  ObjData d;
  Status s = parseObj(text, "t.obj", d);
  REQUIRE(s.ok());
  CHECK(d.unit == Unit::Centimetre);
  CHECK(d.v.size() == 4);
  CHECK(d.vt.size() == 4);
  REQUIRE(d.faces.size() == 5);  // the quad gives two triangles
  CHECK(d.faces[0].vt[0] == -1);
  CHECK(d.faces[1].vt == std::array<int, 3>{0, 1, 2});
  CHECK(d.faces[2].vn == std::array<int, 3>{0, 0, 0});
  CHECK(d.faces[2].vt[1] == -1);
  CHECK(d.faces[3].v == std::array<int, 3>{0, 1, 2});
  CHECK(d.faces[4].v == std::array<int, 3>{0, 2, 3});
  CHECK(d.faces[4].line == d.faces[3].line);
  CHECK(d.groups == std::vector<std::string>{"first", "second"});
  CHECK(d.faces[0].group == 0);
  CHECK(d.faces[3].group == 1);
  CHECK(d.faces[1].material == 0);
  CHECK(d.faces[0].material == -1);
  CHECK(d.faces[2].object == 0);
}

TEST_CASE("OBJ unit comments", "[io]") {
  CHECK(unitFromComment(" This file uses centimeters as units for non-parametric coordinates.") == Unit::Centimetre);
  CHECK(unitFromComment(" units: mm") == Unit::Millimetre);
  CHECK(unitFromComment(" Units (metres)") == Unit::Metre);
  CHECK(!unitFromComment(" made in cm by hand"));  // no "unit": not a unit statement
  CHECK(!unitFromComment(" units unknown"));
}

namespace {
// The same two-triangle mesh as PLY in every encoding.
std::string plyBytes(const char* format, bool bigEndian, const char* countType, const char* indexType) {
  std::string h = std::string("ply\nformat ") + format + " 1.0\ncomment units cm\n"
                  "element vertex 4\nproperty double x\nproperty double y\nproperty double z\n"
                  "property float texture_u\nproperty float texture_v\n"
                  "element face 1\nproperty list " + countType + " " + indexType + " vertex_indices\n"
                  "property list uchar float texcoord\nproperty int piece\nend_header\n";
  const double P[4][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0.5}, {0, 1, 0}};
  const float UV[4][2] = {{0, 0}, {2, 0}, {2, 2}, {0, 2}};
  if (std::strcmp(format, "ascii") == 0) {
    for (int i = 0; i < 4; ++i)
      h += std::to_string(P[i][0]) + " " + std::to_string(P[i][1]) + " " + std::to_string(P[i][2]) + " " +
           std::to_string(UV[i][0]) + " " + std::to_string(UV[i][1]) + "\n";
    h += "4 0 1 2 3 8 0 0 3 0 3 3 0 3 7\n";
    return h;
  }
  auto put = [&](const void* p, size_t n) {
    std::string b(static_cast<const char*>(p), n);
    if (bigEndian) std::reverse(b.begin(), b.end());
    h += b;
  };
  for (int i = 0; i < 4; ++i) {
    for (int k = 0; k < 3; ++k) put(&P[i][k], 8);
    put(&UV[i][0], 4);
    put(&UV[i][1], 4);
  }
  if (std::strcmp(countType, "uchar") == 0) { unsigned char c = 4; put(&c, 1); }
  else { int32_t c = 4; put(&c, 4); }
  for (int32_t i = 0; i < 4; ++i) put(&i, 4);
  unsigned char n = 8;
  put(&n, 1);
  const float w[8] = {0, 0, 3, 0, 3, 3, 0, 3};
  for (float x : w) put(&x, 4);
  int32_t piece = 7;
  put(&piece, 4);
  return h;
}
}  // namespace

TEST_CASE("PLY ascii, binary little and big endian give the same data", "[io]") {
  struct Case { const char* format; bool be; const char* count; const char* index; };
  for (const Case& c : {Case{"ascii", false, "uchar", "int"}, Case{"binary_little_endian", false, "uchar", "int"},
                        Case{"binary_little_endian", false, "int", "uint"}, Case{"binary_big_endian", true, "uchar", "uint"}}) {
    INFO(c.format << " " << c.count << " " << c.index);
    PlyData d;
    Status s = parsePly(plyBytes(c.format, c.be, c.count, c.index), "t.ply", d);
    REQUIRE(s.ok());
    CHECK(d.unit == Unit::Centimetre);
    REQUIRE(d.positions.size() == 4);
    CHECK(d.positions[2][2] == Approx(0.5));
    REQUIRE(d.vertexTexcoords.size() == 4);
    CHECK(d.vertexTexcoords[1][0] == Approx(2.0));
    REQUIRE(d.triangles.size() == 2);
    CHECK(d.triangles[1] == std::array<int, 3>{0, 2, 3});
    REQUIRE(d.wedgeTexcoords.size() == 2);
    CHECK(d.wedgeTexcoords[1][1][0] == Approx(3.0));
    CHECK(d.wedgeTexcoords[1][2][1] == Approx(3.0));
    REQUIRE(d.facePiece.size() == 2);
    CHECK(d.facePiece[1] == 7);
    CHECK(d.faceIndex == std::vector<int>{0, 0});
  }
}

TEST_CASE("PLY vertex texcoord names and an integer quality as the piece label", "[io]") {
  for (const char* names : {"s t", "u v", "texture_s texture_t"}) {
    std::string a(names);
    const std::string u = a.substr(0, a.find(' ')), v = a.substr(a.find(' ') + 1);
    const std::string text = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                             "property float " + u + "\nproperty float " + v + "\nproperty float quality\n"
                             "element face 1\nproperty list uchar int vertex_index\nend_header\n"
                             "0 0 0 0 0 1\n1 0 0 1 0 1\n0 1 0 0 1 1\n3 0 1 2\n";
    PlyData d;
    REQUIRE(parsePly(text, "q.ply", d).ok());
    REQUIRE(d.vertexTexcoords.size() == 3);
    CHECK(d.vertexTexcoords[2][1] == 1.0);
    CHECK(d.vertexPiece == std::vector<int>{1, 1, 1});
  }
  // A real-valued quality is not a label.
  PlyData d;
  REQUIRE(parsePly("ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                   "property float quality\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
                   "0 0 0 0.5\n1 0 0 1\n0 1 0 0\n3 0 1 2\n", "q.ply", d).ok());
  CHECK(d.vertexPiece.empty());
  CHECK(!d.warnings.empty());
}
