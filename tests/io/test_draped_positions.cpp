// [io] GarmentReadOptions::drapedPositions: another drape of the same file (the MeshLab
// filters' "current layer is the drape").
#include <catch2/catch.hpp>

#include "io/io_fixtures.h"
#include "trueseams/io/garment_reader.h"

using namespace trueseams;
using namespace trueseams::io;
using namespace trueseams::testio;

namespace {

// The file's own positions, in file order, from an OBJ's `v` lines.
std::vector<Vec3d> objPositions(const std::string& text) {
  std::vector<Vec3d> v;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);)
    if (line.rfind("v ", 0) == 0) {
      std::istringstream l(line.substr(2));
      double x, y, z;
      l >> x >> y >> z;
      v.push_back(Vec3d(x, y, z));
    }
  return v;
}

}  // namespace

TEST_CASE("a drape with the file's vertices replaces the 3D positions, not the pattern", "[io]") {
  const std::string obj = weldedTubeObj();
  const GarmentReadResult base = readGarmentFromMemory(obj, "tube.obj");
  REQUIRE(base.status.ok());
  GarmentReadOptions o;
  o.drapedPositions = objPositions(obj);
  REQUIRE_FALSE(o.drapedPositions.empty());
  for (Vec3d& p : o.drapedPositions) p += Vec3d(0, 0, 10);  // moved up by 10 mm
  const GarmentReadResult moved = readGarmentFromMemory(obj, "tube.obj", o);
  REQUIRE(moved.status.ok());
  REQUIRE(moved.garment.pieces.size() == base.garment.pieces.size());
  for (size_t p = 0; p < base.garment.pieces.size(); ++p) {
    const Piece& a = base.garment.pieces[p];
    const Piece& b = moved.garment.pieces[p];
    REQUIRE(a.mesh.n_vertices() == b.mesh.n_vertices());
    for (auto v : a.mesh.vertices()) {
      CHECK((b.mesh.point(v) - a.mesh.point(v) - Vec3d(0, 0, 10)).norm() < 1e-9);
      CHECK(b.pattern(v) == a.pattern(v));
    }
  }
  CHECK(moved.garment.seams.size() == base.garment.seams.size());
}

TEST_CASE("a drape with another vertex count is BadInput naming both counts", "[io]") {
  const std::string obj = weldedTubeObj();
  GarmentReadOptions o;
  o.drapedPositions = objPositions(obj);
  const size_t n = o.drapedPositions.size();
  o.drapedPositions.pop_back();
  const GarmentReadResult r = readGarmentFromMemory(obj, "tube.obj", o);
  CHECK(r.status.code == ExitCode::BadInput);
  CHECK(r.status.message.find("tube.obj") != std::string::npos);
  CHECK(r.status.message.find("the draped mesh has " + std::to_string(n - 1) + " vertices, this garment file has " +
                              std::to_string(n)) != std::string::npos);
}

TEST_CASE("a drape's vertex that is no finite length in millimetres is BadInput naming it", "[io]") {
  const std::string obj = weldedTubeObj();
  GarmentReadOptions o;
  o.unit = Unit::Metre;
  o.drapedPositions = objPositions(obj);
  o.drapedPositions[2][1] = 1e306;  // a number in metres, none in millimetres
  const GarmentReadResult r = readGarmentFromMemory(obj, "tube.obj", o);
  CHECK(r.status.code == ExitCode::BadInput);
  CHECK(r.status.message.find("tube.obj: the draped mesh's vertex 3 at") != std::string::npos);
  o.unit = Unit::Millimetre;
  CHECK(readGarmentFromMemory(obj, "tube.obj", o).status.ok());  // far, but a length
}
