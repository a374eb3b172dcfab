// The seams a seamster sews (garment/cyclic_seams.h): closed chains of detected seams round
// pieces already joined to each other become one cyclic multi-chunk seam, sewn after the
// seams that join those pieces; open chains stay single seams.
#include <catch2/catch.hpp>

#include <map>
#include <set>
#include <tuple>

#include "fixtures/read_exported.h"
#include "trueseams/fixtures/fixtures.h"
#include "trueseams/fixtures/shirt.h"
#include "trueseams/garment/cyclic_seams.h"
#include "trueseams/garment/seam_detection.h"
#include "trueseams/io/garment_reader.h"
#include "trueseams/plan/plan_reader.h"
#include "trueseams/plan/resolve.h"

using namespace trueseams;

namespace {

Vec3d endPoint(const Garment& g, const BoundaryRange& r, bool last) {
  const auto vs = rangeVertices(g.pieces[r.piece], r);
  return g.pieces[r.piece].mesh.point(VertexHandle(last ? vs.back() : vs.front()));
}

// Side A's chunks follow each other round the loop and close; side B's do the same the
// other way; side A's start meets side B's end.
void requireClosedSides(const Garment& g, const std::array<std::vector<BoundaryRange>, 2>& sides) {
  for (const auto& side : sides) {
    REQUIRE(side.size() >= 2);
    for (size_t k = 0; k < side.size(); ++k)
      CHECK((endPoint(g, side[k], true) - endPoint(g, side[(k + 1) % side.size()], false)).norm() < 1e-9);
  }
  CHECK((endPoint(g, sides[0].front(), false) - endPoint(g, sides[1].back(), true)).norm() < 1e-9);
}

std::set<std::string> pieceNames(const Garment& g, const std::vector<BoundaryRange>& side) {
  std::set<std::string> out;
  for (const auto& r : side) out.insert(g.pieces[r.piece].name);
  return out;
}

// A box bag without a lid: four 100 x 80 mm walls sewn to each other at the corners and a
// 100 x 100 mm base sewn to the four walls' bottoms, 25 mm cells (exact in binary, so
// shared corners coincide bit for bit), outward normals.
Garment makeBox() {
  const int n = 4, m = 3;
  const double h = 25.0, side = n * h;
  Garment g;
  std::map<std::tuple<long, long, long>, int> ids;
  auto add = [&](Piece& p, const Vec2d& pattern, const Vec3d& world) {
    const auto key = std::make_tuple(std::lround(world[0]), std::lround(world[1]), std::lround(world[2]));
    const int id = ids.emplace(key, static_cast<int>(ids.size())).first->second;
    VertexHandle v = p.addVertex(world, pattern);
    p.setWorldId(v, id);
    return v;
  };
  auto grid = [&](Piece& p, int nx, int ny, const std::function<Vec3d(double, double)>& world) {
    std::vector<std::vector<VertexHandle>> v(nx + 1, std::vector<VertexHandle>(ny + 1));
    for (int i = 0; i <= nx; ++i)
      for (int j = 0; j <= ny; ++j) v[i][j] = add(p, Vec2d(i * h, j * h), world(i * h, j * h));
    for (int i = 0; i < nx; ++i)
      for (int j = 0; j < ny; ++j) {
        p.mesh.add_face(v[i][j], v[i + 1][j], v[i + 1][j + 1]);
        p.mesh.add_face(v[i][j], v[i + 1][j + 1], v[i][j + 1]);
      }
  };
  // Walls run counter-clockwise round the base seen from above; (u, v) -> corner + u dir +
  // v z has normal dir x z, outward.
  const Vec3d corner[4] = {Vec3d(0, 0, 0), Vec3d(side, 0, 0), Vec3d(side, side, 0), Vec3d(0, side, 0)};
  for (int k = 0; k < 4; ++k) {
    Piece p;
    p.name = "wall" + std::to_string(k);
    const Vec3d dir = (corner[(k + 1) % 4] - corner[k]) / side;
    grid(p, n, m, [&](double u, double v) { return corner[k] + u * dir + Vec3d(0, 0, v); });
    g.pieces.push_back(std::move(p));
  }
  Piece base;
  base.name = "base";
  // Pattern (a, b) -> world (b, a, 0): mirrored, so the base's normal points down, out.
  grid(base, n, n, [&](double a, double b) { return Vec3d(b, a, 0); });
  g.pieces.push_back(std::move(base));
  detectSeams(g);
  return g;
}

std::vector<int> allSeams(const Garment& g) {
  std::vector<int> v;
  for (int s = 0; s < static_cast<int>(g.seams.size()); ++s) v.push_back(s);
  return v;
}

Plan defaultPlan() {
  auto r = parsePlan(R"({"format": "trueseams/1", "garment": {"mesh": "g.obj"},
                         "defaults": {"seam": {"type": "SSa 1.01"}}})", "p.json");
  INFO(r.status.message);
  REQUIRE(r.status.ok());
  return r.plan;
}

Garment readShirt(bool sweatshirt = false) {
  ShirtOptions so;
  so.sweatshirt = sweatshirt;
  Garment g = test::readExported(makeShirt(so));
  // The reader names the pieces piece_<k>; matching the pattern would give them the panel
  // names, in this order (fixtures/shirt.h).
  const char* panels[] = {"front", "back", "rfsleeve", "rbsleeve", "lfsleeve", "lbsleeve",
                          "rfcuff", "rbcuff", "lfcuff", "lbcuff", "fcollar", "bcollar"};
  const size_t n = sweatshirt ? 12 : 6;
  REQUIRE(g.pieces.size() == n);
  for (size_t p = 0; p < n; ++p) g.pieces[p].name = panels[p];
  return g;
}

}  // namespace

TEST_CASE("a bag's base sewn to four walls joined at the corners is one cyclic seam of four chunks", "[garment]") {
  const Garment g = makeBox();
  REQUIRE(g.pieces.size() == 5);
  REQUIRE(g.seams.size() == 8);  // four corners, four wall bottoms
  const auto cycles = findCyclicSeams(g, allSeams(g));
  REQUIRE(cycles.size() == 1);
  const CyclicSeam& c = cycles[0];
  CHECK(c.seams.size() == 4);
  std::set<std::string> a = pieceNames(g, c.sides[0]), b = pieceNames(g, c.sides[1]);
  if (a.count("base")) std::swap(a, b);
  CHECK(a == std::set<std::string>{"wall0", "wall1", "wall2", "wall3"});
  CHECK(b == std::set<std::string>{"base"});
  requireClosedSides(g, c.sides);

  // Without the corner seams the walls are not joined: no cycle (four separate seams).
  std::vector<int> bottoms;
  for (int s : allSeams(g))
    if (g.pieces[g.seams[s].a.piece].name == "base" || g.pieces[g.seams[s].b.piece].name == "base") bottoms.push_back(s);
  REQUIRE(bottoms.size() == 4);
  Garment unjoined = g;
  std::vector<DetectedSeam> kept;
  for (int s : bottoms) kept.push_back(g.seams[s]);
  unjoined.seams = kept;
  CHECK(findCyclicSeams(unjoined, {0, 1, 2, 3}).empty());
}

TEST_CASE("the shirt's armholes are cyclic seams sewn after the body and sleeve seams", "[garment][plan]") {
  const Garment g = readShirt();
  REQUIRE(g.seams.size() == 12);
  const auto cycles = findCyclicSeams(g, allSeams(g));
  REQUIRE(cycles.size() == 2);
  for (const auto& c : cycles) {
    CHECK(c.seams.size() == 2);
    std::set<std::string> a = pieceNames(g, c.sides[0]), b = pieceNames(g, c.sides[1]);
    if (a.count("front") == 0) std::swap(a, b);
    CHECK(a == std::set<std::string>{"front", "back"});
    CHECK((b == std::set<std::string>{"rfsleeve", "rbsleeve"} || b == std::set<std::string>{"lfsleeve", "lbsleeve"}));
    requireClosedSides(g, c.sides);
  }

  const ResolvedPlan r = resolvePlan(defaultPlan(), g);
  INFO(r.status.message);
  REQUIRE(r.status.ok());
  REQUIRE(r.operations.size() == 10);  // 4 body + 4 sleeve seams, 2 armholes
  std::multiset<int> sewn;
  for (size_t k = 0; k < r.operations.size(); ++k) {
    const ResolvedOperation& ro = r.operations[k];
    CHECK(ro.fromDefault);
    sewn.insert(ro.detectedSeams.begin(), ro.detectedSeams.end());
    const bool armhole = k >= 8;
    CHECK(ro.sides[0].size() == (armhole ? 2u : 1u));
    CHECK(ro.detectedSeams.size() == (armhole ? 2u : 1u));
  }
  for (int s = 0; s < 12; ++s) CHECK(sewn.count(s) == 1);  // every detected seam exactly once

  ResolveOptions single;
  single.groupCyclicSeams = false;
  CHECK(resolvePlan(defaultPlan(), g, nullptr, single).operations.size() == 12);
}

TEST_CASE("the sweatshirt's armholes, cuffs and collar are cyclic two-chunk seams, each after the seams joining its pieces",
          "[garment][plan]") {
  const Garment g = readShirt(true);
  REQUIRE(g.seams.size() == 24);
  const auto cycles = findCyclicSeams(g, allSeams(g));
  REQUIRE(cycles.size() == 5);
  std::multiset<std::set<std::string>> loops;
  for (const auto& c : cycles) {
    CHECK(c.seams.size() == 2);
    for (const auto& side : c.sides) loops.insert(pieceNames(g, side));
    requireClosedSides(g, c.sides);
  }
  const std::multiset<std::set<std::string>> expected = {
      {"front", "back"}, {"front", "back"}, {"front", "back"},  // two armholes, the neckline
      {"rfsleeve", "rbsleeve"}, {"rfsleeve", "rbsleeve"},       // the right armhole, the right sleeve's end
      {"lfsleeve", "lbsleeve"}, {"lfsleeve", "lbsleeve"},
      {"rfcuff", "rbcuff"}, {"lfcuff", "lbcuff"}, {"fcollar", "bcollar"}};
  CHECK(loops == expected);

  const ResolvedPlan r = resolvePlan(defaultPlan(), g);
  INFO(r.status.message);
  REQUIRE(r.status.ok());
  REQUIRE(r.operations.size() == 19);  // 14 seams of two pieces, 5 cyclic
  std::multiset<int> sewn;
  for (size_t k = 0; k < r.operations.size(); ++k) {
    const ResolvedOperation& ro = r.operations[k];
    sewn.insert(ro.detectedSeams.begin(), ro.detectedSeams.end());
    if (ro.sides[0].size() == 1) continue;
    // A cyclic seam comes after every seam joining the pieces of either of its sides.
    for (const auto& side : ro.sides) {
      std::set<int> pieces;
      for (const auto& c : side) pieces.insert(c.piece);
      for (size_t j = 0; j < r.operations.size(); ++j) {
        const ResolvedOperation& other = r.operations[j];
        if (other.sides[0].size() != 1) continue;
        if (pieces.count(other.sides[0][0].piece) && pieces.count(other.sides[1][0].piece)) CHECK(j < k);
      }
    }
  }
  for (int s = 0; s < 24; ++s) CHECK(sewn.count(s) == 1);
}

TEST_CASE("the round bag's base, sewn to two panels joined at two side seams, is one cyclic seam", "[garment]") {
  const Garment g = makeBag();
  REQUIRE(g.seams.size() == 4);
  const auto cycles = findCyclicSeams(g, allSeams(g));
  REQUIRE(cycles.size() == 1);
  CHECK(cycles[0].seams.size() == 2);
  std::set<std::string> a = pieceNames(g, cycles[0].sides[0]), b = pieceNames(g, cycles[0].sides[1]);
  if (a.count("base")) std::swap(a, b);
  CHECK(a == std::set<std::string>{"front", "back"});
  CHECK(b == std::set<std::string>{"base"});
  requireClosedSides(g, cycles[0].sides);
}

TEST_CASE("open chains stay single seams: the T shape's bar bottom, the two-panel fixture", "[garment]") {
  // A|C and B|C meet end to end where A|B ends, but do not close: a construction choice
  // (the plan sews them as one two-chunk seam), not a cycle.
  const Garment t = makeTShape();
  CHECK(findCyclicSeams(t, allSeams(t)).empty());
  const Garment two = makeTwoPanels();
  CHECK(findCyclicSeams(two, allSeams(two)).empty());
  const Garment tube = makeTube();
  CHECK(findCyclicSeams(tube, allSeams(tube)).empty());
}
