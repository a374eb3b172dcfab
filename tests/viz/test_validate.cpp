// Tests for trueseams-validate (issue 3): readers, checks, report, rendering, CLI.
#define CATCH_CONFIG_MAIN
#include <catch2/catch.hpp>

#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>

#include "trueseams/validate/cross_section.h"
#include "util/temp_folder.h"
#include "trueseams/validate/render.h"
#include "trueseams/validate/report.h"
#include "trueseams/validate/thread_set.h"
#include "trueseams/validate/triangle_soup.h"
#include "trueseams/validate/validation.h"

using namespace trueseams;
using namespace trueseams::validate;
namespace fs = std::filesystem;

namespace {

// A flat nx x ny grid of squares split into two triangles each, in the plane z = z0,
// spanning [x0, x0 + nx h] x [y0, y0 + ny h], counter-clockwise seen from +z.
void addGrid(TriangleSoup& m, int nx, int ny, double h, double x0, double y0, double z0, int piece) {
  const auto base = static_cast<std::uint32_t>(m.points.size());
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) m.points.push_back({x0 + i * h, y0 + j * h, z0});
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const std::uint32_t a = base + j * (nx + 1) + i, b = a + 1, c = a + nx + 1, d = c + 1;
      m.faces.push_back({a, b, d});
      m.faces.push_back({a, d, c});
      m.facePiece.push_back(piece);
      m.facePiece.push_back(piece);
    }
}

void addTriangle(TriangleSoup& m, std::array<double, 3> a, std::array<double, 3> b, std::array<double, 3> c,
                 int piece = 0) {
  const auto base = static_cast<std::uint32_t>(m.points.size());
  m.points.push_back(a);
  m.points.push_back(b);
  m.points.push_back(c);
  m.faces.push_back({base, base + 1, base + 2});
  if (!m.facePiece.empty() || m.faces.size() == 1) m.facePiece.push_back(piece);
}

TriangleSoup scaled(TriangleSoup m, double s) {
  for (auto& p : m.points)
    for (auto& x : p) x *= s;
  return m;
}

TriangleSoup translated(TriangleSoup m, double dx, std::size_t fromVertex) {
  for (std::size_t v = fromVertex; v < m.points.size(); ++v) m.points[v][0] += dx;
  return m;
}

// A unit square (2 faces) at z = 0 pierced by a vertical quad (2 faces) at x = 0.3,
// y in [0.1, 0.25], z in [-0.5, 0.5]: both quad faces cross the square's lower triangle
// (y < x) and neither touches the upper one, so exactly 2 intersecting pairs.
TriangleSoup piercedSquare(std::size_t* quadFirstVertex = nullptr) {
  TriangleSoup m;
  addGrid(m, 1, 1, 1.0, 0, 0, 0, 0);
  if (quadFirstVertex) *quadFirstVertex = m.points.size();
  const auto b = static_cast<std::uint32_t>(m.points.size());
  m.points.push_back({0.3, 0.1, -0.5});
  m.points.push_back({0.3, 0.25, -0.5});
  m.points.push_back({0.3, 0.25, 0.5});
  m.points.push_back({0.3, 0.1, 0.5});
  m.faces.push_back({b, b + 1, b + 2});
  m.faces.push_back({b, b + 2, b + 3});
  m.facePiece.push_back(1);
  m.facePiece.push_back(1);
  return m;
}

ValidationOptions optionsFor(double scale) {
  ValidationOptions o;
  o.thickness = 0.5 * scale;
  o.threadRadius = 0.1 * scale;
  return o;
}

fs::path tempDir(const std::string& name) {
  static const std::string root = trueseams::test::tempFolder("viz");
  fs::path p = fs::path(root) / name;
  fs::create_directories(p);
  return p;
}

void writeText(const fs::path& p, const std::string& s) {
  std::ofstream o(p, std::ios::binary);
  o << s;
}

int runCli(const std::string& args) {
  const std::string cmd = std::string("\"") + TRUESEAMS_VALIDATE_CLI + "\" " + args + " > /dev/null 2>&1";
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

std::string plyAscii(const TriangleSoup& m) {
  std::string s = "ply\nformat ascii 1.0\nelement vertex " + std::to_string(m.points.size()) +
                  "\nproperty double x\nproperty double y\nproperty double z\nelement face " +
                  std::to_string(m.faces.size()) + "\nproperty list uchar int vertex_indices\nend_header\n";
  char buf[128];
  for (const auto& p : m.points) std::snprintf(buf, sizeof buf, "%.17g %.17g %.17g\n", p[0], p[1], p[2]), s += buf;
  for (const auto& f : m.faces) s += "3 " + std::to_string(f[0]) + " " + std::to_string(f[1]) + " " + std::to_string(f[2]) + "\n";
  return s;
}

}  // namespace

TEST_CASE("a mesh known to self-intersect gives the right count, at every scale", "[viz]") {
  for (double scale : {1.0, 1e-3, 1e3}) {
    INFO("scale " << scale);
    const TriangleSoup m = scaled(piercedSquare(), scale);
    const ValidationResult r = validateMesh(m, optionsFor(scale));
    REQUIRE(r.status.ok());
    CHECK(r.intersectingPairs == 2);
    CHECK(r.intersectingPairsBetweenComponents == 2);
    CHECK(r.components == 2);
    REQUIRE(r.intersections.size() == 2);
    for (const auto& p : r.intersections) {
      CHECK(p.pieceA == 0);  // the square's lower triangle is face 0
      CHECK(p.a == 0);
      CHECK(p.pieceB == 1);
    }
    CHECK(r.faceIntersects[1] == 0);
    CHECK(r.hasIntersections());
    CHECK(exitCodeFor(r) == ExitCode::Findings);
  }
}

TEST_CASE("the same mesh moved apart is clean, at every scale", "[viz]") {
  for (double scale : {1.0, 1e-3, 1e3}) {
    std::size_t first = 0;
    const TriangleSoup base = piercedSquare(&first);
    const TriangleSoup m = scaled(translated(base, 2.0, first), scale);
    const ValidationResult r = validateMesh(m, optionsFor(scale));
    CHECK(r.intersectingPairs == 0);
    CHECK(r.nearContactPairs == 0);
    CHECK_FALSE(r.hasIntersections());
    CHECK(exitCodeFor(r) == ExitCode::Ok);
  }
}

TEST_CASE("parallel and sequential runs agree", "[viz]") {
  TriangleSoup m;
  addGrid(m, 60, 60, 1.0, 0, 0, 0, 0);
  addGrid(m, 10, 10, 1.0, 20.5, 20.5, 0, 1);
  // Tilt the second grid so that it crosses the first along a line.
  for (std::size_t v = 61 * 61; v < m.points.size(); ++v) m.points[v][2] = (m.points[v][0] - 25.3) * 0.7;
  // Threads: a zigzag over the first grid, 5000 segments (blocks of them checked side by
  // side), now 0.3 mm above it, now 3 mm (in air), now through it (no puncture declared).
  std::string text;
  for (int i = 0; i <= 5000; ++i) {
    const double x = 1 + 0.01 * i, y = 5 + 0.008 * i, z = i % 7 == 3 ? 3.0 : i % 11 == 5 ? -0.4 : 0.3;
    text += "v " + std::to_string(x) + " " + std::to_string(y) + " " + std::to_string(z) + "\n";
  }
  text += "l";
  for (int i = 1; i <= 5001; ++i) text += " " + std::to_string(i);
  text += "\n";
  ThreadSet t;
  REQUIRE(parseThreadSet("t.obj", text, t).ok());
  ValidationOptions o = optionsFor(1);
  o.parallel = false;
  o.maxOffenders = 100000;
  const ValidationResult seq = validateMesh(m, o, &t);
  o.parallel = true;
  const ValidationResult par = validateMesh(m, o, &t);
  CHECK(seq.intersectingPairs > 10);
  CHECK(seq.intersectingPairs == par.intersectingPairs);
  CHECK(seq.nearContactPairs == par.nearContactPairs);
  CHECK(seq.faceIntersects == par.faceIntersects);
  CHECK(seq.threadFabricCrossings > 100);
  CHECK(seq.threadLooseSegments > 100);
  CHECK(seq.threadFabricCrossings == par.threadFabricCrossings);
  CHECK(seq.threadLooseSegments == par.threadLooseSegments);
  REQUIRE(seq.threadLoose.size() == par.threadLoose.size());
  for (std::size_t i = 0; i < seq.threadLoose.size(); ++i) {
    CHECK(seq.threadLoose[i].segment == par.threadLoose[i].segment);
    CHECK(seq.threadLoose[i].distance == par.threadLoose[i].distance);
  }
  REQUIRE(seq.threadFabric.size() == par.threadFabric.size());
  for (std::size_t i = 0; i < seq.threadFabric.size(); ++i) CHECK(seq.threadFabric[i].face == par.threadFabric[i].face);
}

TEST_CASE("two stacked layers below the clearance give a warning, not an error", "[viz]") {
  for (double scale : {1.0, 1e-3, 1e3}) {
    INFO("scale " << scale);
    TriangleSoup m;
    addGrid(m, 4, 4, 1.0 * scale, 0, 0, 0, 0);
    addGrid(m, 4, 4, 1.0 * scale, 0, 0, 0.1 * scale, 1);  // 0.1 mm apart, clearance 0.25 mm
    const ValidationResult r = validateMesh(m, optionsFor(scale));
    CHECK(r.intersectingPairs == 0);
    CHECK(r.nearContactPairs > 0);
    CHECK(r.minNearContactDistance == Approx(0.1 * scale).epsilon(1e-6));
    CHECK(r.hasWarnings());
    CHECK_FALSE(r.hasIntersections());
    CHECK(exitCodeFor(r) == ExitCode::Ok);
    // Above the clearance: nothing.
    TriangleSoup far;
    addGrid(far, 4, 4, 1.0 * scale, 0, 0, 0, 0);
    addGrid(far, 4, 4, 1.0 * scale, 0, 0, 0.3 * scale, 1);
    CHECK(validateMesh(far, optionsFor(scale)).nearContactPairs == 0);
  }
}

TEST_CASE("a fine single sheet has no near-contacts with itself", "[viz]") {
  TriangleSoup m;
  addGrid(m, 40, 40, 0.05, 0, 0, 0, 0);  // triangles far smaller than the clearance
  for (auto& p : m.points) p[2] = 0.3 * std::sin(p[0]) * std::cos(p[1]);
  const ValidationResult r = validateMesh(m, optionsFor(1));
  CHECK(r.intersectingPairs == 0);
  CHECK(r.nearContactPairs == 0);
  CHECK(r.flippedEdges == 0);
  CHECK(r.nonManifoldEdges == 0);
  CHECK(r.boundaryEdges == 4 * 40);
}

TEST_CASE("adjacent faces: touching at the shared element is fine, a real fold is not", "[viz]") {
  SECTION("shared edge, not coplanar: clean") {
    TriangleSoup m;
    m.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0.5}};
    m.faces = {{0, 1, 2}, {1, 3, 2}};
    CHECK(validateMesh(m, optionsFor(1)).intersectingPairs == 0);
  }
  SECTION("shared edge, folded flat onto the neighbour: intersection") {
    TriangleSoup m;
    m.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0.2, 0.2, 0}};
    m.faces = {{0, 1, 2}, {1, 2, 3}};
    const ValidationResult r = validateMesh(m, optionsFor(1));
    CHECK(r.intersectingPairs == 1);
    CHECK(r.flippedEdges == 1);  // and the fold reverses the orientation across the edge
  }
  SECTION("shared vertex only, opposite edge piercing the other face: intersection") {
    TriangleSoup m;
    m.points = {{0, 0, 0}, {2, 0, 0}, {0, 2, 0}, {0.5, 0.5, -1}, {0.5, 0.5, 1}};
    m.faces = {{0, 1, 2}, {0, 3, 4}};
    CHECK(validateMesh(m, optionsFor(1)).intersectingPairs == 1);
  }
  SECTION("shared vertex only, fan around it: clean") {
    TriangleSoup m;
    m.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {-1, 0, 0.2}};
    m.faces = {{0, 1, 2}, {0, 2, 3}};
    CHECK(validateMesh(m, optionsFor(1)).intersectingPairs == 0);
  }
  SECTION("duplicated vertices at a seam are welded, not reported as touching") {
    TriangleSoup m;
    m.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}};
    m.faces = {{0, 1, 2}, {3, 5, 4}};
    const ValidationResult r = validateMesh(m, optionsFor(1));
    CHECK(r.intersectingPairs == 0);
    CHECK(r.weldedVertices == 4);
    CHECK(r.components == 1);
  }
  SECTION("two pieces meeting at coincident seam nodes: two sheets, manifold each, not touching") {
    // Piece 0 lies in z = 0 across the seam line x = 0 (piece and allowance), piece 1 in the
    // plane x = 0 across it: four faces on the seam edge, two per piece.
    TriangleSoup m;
    m.points = {{-1, 0, 0}, {-1, 1, 0}, {0, 0, 0}, {0, 1, 0}, {1, 0, 0}, {1, 1, 0},     // piece 0
                {0, 0, -1}, {0, 1, -1}, {0, 0, 0}, {0, 1, 0}, {0, 0, 1}, {0, 1, 1}};    // piece 1
    m.faces = {{0, 2, 3}, {0, 3, 1}, {2, 4, 5}, {2, 5, 3}, {6, 8, 9}, {6, 9, 7}, {8, 10, 11}, {8, 11, 9}};
    m.vertexPiece = {0, 0, 0, 0, 0, 0, 1, 1, 1, 1, 1, 1};
    for (double scale : {1e-3, 1.0, 1e3}) {
      const ValidationResult r = validateMesh(scaled(m, scale), optionsFor(scale));
      CHECK(r.components == 2);
      CHECK(r.pieces == 2);
      CHECK(r.nonManifoldEdges == 0);
      CHECK(r.intersectingPairs == 0);
      CHECK(r.weldedVertices == 10);
    }
    // Without piece labels the same file is one sheet with a four-face edge.
    m.vertexPiece.clear();
    const ValidationResult r = validateMesh(m, optionsFor(1));
    CHECK(r.components == 1);
    CHECK(r.nonManifoldEdges == 1);
    // Per-face pieces say the same as per-vertex ones.
    m.facePiece = {0, 0, 0, 0, 1, 1, 1, 1};
    const ValidationResult rf = validateMesh(m, optionsFor(1));
    CHECK(rf.components == 2);
    CHECK(rf.nonManifoldEdges == 0);
  }
}

TEST_CASE("degenerate, needle, non-manifold and flipped faces are found", "[viz]") {
  TriangleSoup m;
  addTriangle(m, {0, 0, 0}, {1, 0, 0}, {2, 0, 0});          // collinear: degenerate
  addTriangle(m, {10, 0, 0}, {20, 0, 0}, {20, 0.2, 0});     // edge ratio ~ 50: needle
  // Three faces on one edge (30,0,0)-(31,0,0): non-manifold.
  const auto b = static_cast<std::uint32_t>(m.points.size());
  m.points.push_back({30, 0, 0});
  m.points.push_back({31, 0, 0});
  m.points.push_back({30.5, 1, 0});
  m.points.push_back({30.5, -1, 0.1});
  m.points.push_back({30.5, 0, 1});
  m.faces.push_back({b, b + 1, b + 2});
  m.faces.push_back({b + 1, b, b + 3});
  m.faces.push_back({b + 1, b, b + 4});
  // Two faces traversing their shared edge the same way: flipped neighbour.
  const auto c = static_cast<std::uint32_t>(m.points.size());
  m.points.push_back({40, 0, 0});
  m.points.push_back({41, 0, 0});
  m.points.push_back({40.5, 1, 0});
  m.points.push_back({40.5, -1, 0});
  m.faces.push_back({c, c + 1, c + 2});
  m.faces.push_back({c, c + 1, c + 3});
  m.facePiece.assign(m.faces.size(), 0);
  ValidationOptions o = optionsFor(1);
  o.clearance = 0;
  const ValidationResult r = validateMesh(m, o);
  CHECK(r.degenerateFaces == 1);
  REQUIRE(r.degenerates.size() == 1);
  CHECK(r.degenerates[0].face == 0);
  CHECK(r.needleFaces == 1);
  REQUIRE(r.needles.size() == 1);
  CHECK(r.needles[0].face == 1);
  CHECK(r.needles[0].value == Approx(std::sqrt(100.04) / 0.2).epsilon(1e-4));
  CHECK(r.nonManifoldEdges == 1);
  REQUIRE(r.nonManifold.size() == 1);
  CHECK(r.nonManifold[0].faces.size() == 3);
  CHECK(r.flippedEdges == 1);
  CHECK(r.intersectingPairs == 0);
}

TEST_CASE("a thread crossing a layer where no puncture was declared is reported", "[viz]") {
  for (double scale : {1.0, 1e-3, 1e3}) {
    INFO("scale " << scale);
    TriangleSoup m;
    addGrid(m, 10, 10, 1.0 * scale, 0, 0, 0, 0);
    const double s = scale;
    ThreadSet t;
    std::string text = "v " + std::to_string(5.3 * s) + " " + std::to_string(5.6 * s) + " " + std::to_string(1 * s) +
                       "\nv " + std::to_string(5.3 * s) + " " + std::to_string(5.6 * s) + " " + std::to_string(-1 * s) +
                       "\nl 1 2\n";
    REQUIRE(parseThreadSet("t.obj", text, t).ok());
    ValidationResult r = validateMesh(m, optionsFor(scale), &t);
    CHECK(r.threadFabricCrossings == 1);
    REQUIRE(r.threadFabric.size() == 1);
    CHECK(r.threadFabric[0].position[2] == Approx(0).margin(1e-9 * s));
    CHECK(r.hasIntersections());
    // The same thread with its puncture declared passes.
    text = "v " + std::to_string(5.3 * s) + " " + std::to_string(5.6 * s) + " " + std::to_string(1 * s) + "\nv " +
           std::to_string(5.3 * s) + " " + std::to_string(5.6 * s) + " 0\nv " + std::to_string(5.3 * s) + " " +
           std::to_string(5.6 * s) + " " + std::to_string(-1 * s) + "\nl 1 2 3\np 2\n";
    REQUIRE(parseThreadSet("t.obj", text, t).ok());
    r = validateMesh(m, optionsFor(scale), &t);
    CHECK(r.threadFabricCrossings == 0);
    CHECK(r.threadPuncturesUsed >= 1);
    CHECK_FALSE(r.hasIntersections());
  }
}

TEST_CASE("thread segments crossing each other are reported", "[viz]") {
  TriangleSoup m;
  addGrid(m, 2, 2, 1.0, 100, 100, 0, 0);  // far away
  ThreadSet t;
  REQUIRE(parseThreadSet("t.obj",
                         "v 0 0 0\nv 10 0 0\nv 5 -5 0.05\nv 5 5 0.05\nv 0 3 0\nv 10 3 0\nl 1 2\nl 3 4\ng far\nl 5 6\n", t)
              .ok());
  const ValidationResult r = validateMesh(m, optionsFor(1), &t);
  CHECK(r.threadThreadCrossings == 2);  // the 2nd thread is 0.05 mm from both others (< 2 x 0.1)
  REQUIRE_FALSE(r.threadThread.empty());
  CHECK(r.threadThread[0].distance == Approx(0.05));
  CHECK(r.threadFabricCrossings == 0);
}

TEST_CASE("a thread hanging in air is reported, one lying on its layers is not, at every scale", "[viz]") {
  for (double s : {1.0, 1e-3, 1e3}) {
    INFO("scale " << s);
    // Two sheets 4 mm apart (a stack bloated by a flat plate's height, §5.2), t = 0.5 mm,
    // r = 0.1 mm: the loose distance is 0.25 + 12 x 0.1 = 1.45 mm.
    TriangleSoup m;
    addGrid(m, 10, 10, 1.0 * s, 0, 0, 0, 0);
    addGrid(m, 10, 10, 1.0 * s, 0, 0, -4 * s, 1);
    auto v = [&](double x, double y, double z) {
      return "v " + std::to_string(x * s) + " " + std::to_string(y * s) + " " + std::to_string(z * s) + "\n";
    };
    // 1: on the top face (t/2 + r = 0.35 above the sheet), a loop 3 d = 0.6 mm above it;
    // 2: an arch 3 mm over the sheet; 3: an interlock mid-gap, 2 mm from both sheets;
    // 4: a thread 20 mm above everything.
    const std::string text = v(1, 2, 0.35) + v(5, 2, 0.95) + v(9, 2, 0.35) + "g on_top\nl 1 2 3\n" +  //
                             v(2, 4, 0.35) + v(5, 4, 3.0) + v(8, 4, 0.35) + "g arch\nl 4 5 6\n" +      //
                             v(2, 7, -2) + v(8, 7, -2) + "l 7 8\n" +                         //
                             v(2, 9, 20) + v(8, 9, 20) + "l 9 10\n";
    ThreadSet t;
    REQUIRE(parseThreadSet("t.obj", text, t).ok());
    const ValidationResult r = validateMesh(m, optionsFor(s), &t);
    CHECK(r.looseDistance == Approx(1.45 * s));
    CHECK(r.threadLooseSegments == 4);
    REQUIRE(r.threadLoose.size() == 4);
    // Farthest first: the thread out of reach (no face within 2 D), the arch's apex, the
    // interlock (its nearest face on either sheet).
    CHECK(r.threadLoose[0].polyline == 3);
    CHECK(std::isinf(r.threadLoose[0].distance));
    CHECK(r.threadLoose[0].face == -1);
    for (int k : {1, 2}) {
      CHECK(r.threadLoose[k].polyline == 1);
      CHECK(r.threadLoose[k].distance == Approx(3.0 * s));
      CHECK(r.threadLoose[k].position[2] == Approx(3.0 * s));
      CHECK(r.threadLoose[k].piece == 0);
      CHECK(r.threadLoose[k].name == "arch");
    }
    CHECK(r.threadLoose[3].polyline == 2);
    CHECK(r.threadLoose[3].distance == Approx(2.0 * s));
    CHECK(r.hasWarnings());
    CHECK_FALSE(r.hasIntersections());
    // Disabled with 0; a larger distance lets the interlock pass.
    ValidationOptions o = optionsFor(s);
    o.looseDistance = 0;
    CHECK(validateMesh(m, o, &t).threadLooseSegments == 0);
    o.looseDistance = 2.5 * s;
    CHECK(validateMesh(m, o, &t).threadLooseSegments == 3);
    o.looseDistance = std::numeric_limits<double>::quiet_NaN();
    CHECK(validateMesh(m, o, &t).status.code == ExitCode::BadInput);
  }
}

TEST_CASE("a thread segment a million times the loose distance long is checked within bounds", "[viz]") {
  TriangleSoup m;
  addGrid(m, 10, 10, 1.0, 0, 0, 0, 0);
  ThreadSet t;
  REQUIRE(parseThreadSet("t.obj", "v 5 5 0.35\nv 5.2 5 0.35\nv 5.2 5 1e9\nl 1 2 3\n", t).ok());
  const ValidationResult r = validateMesh(m, optionsFor(1), &t);
  CHECK(r.threadLooseSegments == 1);
  REQUIRE(r.threadLoose.size() == 1);
  CHECK(r.threadLoose[0].segment == 1);
  CHECK(r.threadLoose[0].distance > 1e8);
}

TEST_CASE("readers: PLY ascii and binary, OBJ groups, STL ascii and binary", "[viz]") {
  const fs::path dir = tempDir("readers");
  SECTION("PLY ascii with attributes") {
    writeText(dir / "a.ply",
              "ply\nformat ascii 1.0\ncomment x\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
              "property uchar red\nproperty uchar green\nproperty uchar blue\nproperty float h\nproperty int piece\n"
              "element face 1\nproperty list uchar int vertex_indices\nproperty int piece\nproperty int side\nend_header\n"
              "0 0 0 255 0 0 0.5 3\n1 0 0 0 255 0 0.5 3\n1 1 0 0 0 255 0.5 3\n0 1 0 9 9 9 0.25 3\n4 0 1 2 3 7 1\n");
    TriangleSoup m;
    const Status s = readTriangleSoup((dir / "a.ply").string(), m);
    REQUIRE(s.ok());
    CHECK(m.format == "ply-ascii");
    CHECK(m.points.size() == 4);
    CHECK(m.faces.size() == 2);  // quad fan-triangulated
    REQUIRE(m.facePiece.size() == 2);
    CHECK(m.facePiece[1] == 7);
    CHECK(m.faceSide[0] == 1);
    REQUIRE(m.vertexColor.size() == 4);
    CHECK(m.vertexColor[2][2] == 255);
    CHECK(m.vertexHeight[3] == Approx(0.25));
    CHECK(m.vertexPiece[0] == 3);
  }
  SECTION("PLY binary little endian equals the ascii one") {
    TriangleSoup grid;
    addGrid(grid, 3, 2, 0.5, 1, 2, 3, 0);
    std::string bin = "ply\nformat binary_little_endian 1.0\nelement vertex " + std::to_string(grid.points.size()) +
                      "\nproperty double x\nproperty double y\nproperty double z\nelement face " +
                      std::to_string(grid.faces.size()) + "\nproperty list uchar uint vertex_indices\nend_header\n";
    for (const auto& p : grid.points) bin.append(reinterpret_cast<const char*>(p.data()), 24);
    for (const auto& f : grid.faces) {
      bin.push_back(3);
      bin.append(reinterpret_cast<const char*>(f.data()), 12);
    }
    writeText(dir / "b.ply", bin);
    writeText(dir / "c.ply", plyAscii(grid));
    TriangleSoup b, c;
    REQUIRE(readTriangleSoup((dir / "b.ply").string(), b).ok());
    REQUIRE(readTriangleSoup((dir / "c.ply").string(), c).ok());
    CHECK(b.format == "ply-binary");
    CHECK(b.points == grid.points);
    CHECK(c.points == grid.points);
    CHECK(b.faces == grid.faces);
    CHECK(c.faces == grid.faces);
  }
  SECTION("OBJ groups become pieces; negative indices; colours") {
    writeText(dir / "g.obj",
              "# test\nmtllib x.mtl\nv 0 0 0 1 0 0\nv 1 0 0 0 1 0\nv 0 1 0 0 0 1\nv 1 1 0 1 1 1\nvn 0 0 1\n"
              "g front\nf 1//1 2//1 3//1\ng back\nf -3/1 -1/2 -2/3\ng front\nf 1 2 4 3\n");
    TriangleSoup m;
    REQUIRE(readTriangleSoup((dir / "g.obj").string(), m).ok());
    CHECK(m.faces.size() == 4);
    REQUIRE(m.pieceNames.size() == 2);
    CHECK(m.pieceNames[1] == "back");
    CHECK(m.facePiece == std::vector<std::int32_t>{0, 1, 0, 0});
    CHECK(m.faces[1] == std::array<std::uint32_t, 3>{1, 3, 2});
    CHECK(m.vertexColor[0][0] == 255);
  }
  SECTION("STL ascii and binary are welded into an indexed mesh") {
    writeText(dir / "a.stl",
              "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\n"
              "facet normal 0 0 1\nouter loop\nvertex 1 0 0\nvertex 1 1 0\nvertex 0 1 0\nendloop\nendfacet\nendsolid t\n");
    std::string bin(80, ' ');
    std::uint32_t n = 2;
    bin.append(reinterpret_cast<const char*>(&n), 4);
    const float tri[2][12] = {{0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0}, {0, 0, 1, 1, 0, 0, 1, 1, 0, 0, 1, 0}};
    for (const auto& t : tri) {
      bin.append(reinterpret_cast<const char*>(t), 48);
      bin.append(2, '\0');
    }
    writeText(dir / "b.stl", bin);
    TriangleSoup a, b;
    REQUIRE(readTriangleSoup((dir / "a.stl").string(), a).ok());
    REQUIRE(readTriangleSoup((dir / "b.stl").string(), b).ok());
    CHECK(a.format == "stl-ascii");
    CHECK(b.format == "stl-binary");
    CHECK(a.points.size() == 4);
    CHECK(b.points.size() == 4);
    CHECK(a.faces == b.faces);
    CHECK(validateMesh(a, optionsFor(1)).boundaryEdges == 4);
  }
}

TEST_CASE("bad input files give a located one-line error and exit 2", "[viz]") {
  const fs::path dir = tempDir("bad");
  struct Case {
    const char* name;
    std::string content;
    const char* where;
  };
  std::string truncated = "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                          "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";
  truncated.append(20, '\0');
  const Case cases[] = {
      {"magic.ply", "plx\nformat ascii 1.0\n", "line 1"},
      {"header.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty flot x\nend_header\n", "line 4"},
      {"number.ply",
       "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nelement face 1\n"
       "property list uchar int vertex_indices\nend_header\n0 0 0\n1 0 zero\n0 1 0\n3 0 1 2\n",
       "line 11"},
      {"index.ply",
       "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nelement face 1\n"
       "property list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 5\n",
       "line 13"},
      {"truncated.ply", truncated, "byte"},
      {"index.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n", "line 4"},
      {"number.obj", "v 0 0 0\nv 1 nan? 0\n", "line 2"},
      {"empty.obj", "# nothing\n", ""},
      {"garbage.stl", "this is not an stl file at all, not even close to one\n", "line 1"},
      {"facet.stl", "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nendloop\nendfacet\n", "line 7"},
      {"mesh.xyz", "1 2 3\n", ""},
  };
  for (const Case& c : cases) {
    INFO(c.name);
    const fs::path p = dir / c.name;
    writeText(p, c.content);
    TriangleSoup m;
    m.format = "untouched";
    const Status s = readTriangleSoup(p.string(), m);
    CHECK(s.code == ExitCode::BadInput);
    CHECK(s.message.find(p.string()) != std::string::npos);
    CHECK(s.message.find(c.where) != std::string::npos);
    CHECK(s.message.find('\n') == std::string::npos);
    CHECK(m.format == "untouched");
    CHECK(runCli("\"" + p.string() + "\"") == 2);
  }
  CHECK(runCli("\"" + (dir / "missing.ply").string() + "\"") == 2);
  // A bad threads file.
  writeText(dir / "ok.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  writeText(dir / "bad_threads.obj", "v 0 0 0\nv 1 0 0\nl 1 3\n");
  ThreadSet t;
  const Status ts = readThreadSet((dir / "bad_threads.obj").string(), t);
  CHECK(ts.code == ExitCode::BadInput);
  CHECK(ts.message.find("line 3") != std::string::npos);
  CHECK(runCli("\"" + (dir / "ok.obj").string() + "\" --threads \"" + (dir / "bad_threads.obj").string() + "\"") == 2);
  CHECK(runCli("\"" + (dir / "ok.obj").string() + "\" --section 1,2,3") == 2);
}

TEST_CASE("the command line exits 1 on intersections and 0 when clean", "[viz]") {
  const fs::path dir = tempDir("cli");
  std::size_t first = 0;
  const TriangleSoup bad = piercedSquare(&first);
  writeText(dir / "bad.ply", plyAscii(bad));
  writeText(dir / "good.ply", plyAscii(translated(bad, 2.0, first)));
  CHECK(runCli("\"" + (dir / "bad.ply").string() + "\" --no-render --report \"" + (dir / "bad_report").string() + "\"") == 1);
  CHECK(runCli("\"" + (dir / "good.ply").string() + "\" -q") == 0);
  std::ifstream in(dir / "bad_report" / "report.json");
  REQUIRE(in.good());
  const nlohmann::json j = nlohmann::json::parse(in);
  CHECK(j["summary"]["self_intersections"] == 2);
  CHECK(j["summary"]["exit_code"] == 1);
  CHECK(j["render"]["status"] == "skipped");
  CHECK(fs::exists(dir / "bad_report" / "report.html"));
}

TEST_CASE("the report writer produces report.json with the expected keys", "[viz]") {
  const fs::path dir = tempDir("report");
  const TriangleSoup m = piercedSquare();
  const ValidationOptions o = optionsFor(1);
  const ValidationResult r = validateMesh(m, o);
  ReportInputs in;
  in.meshPath = "pierced.ply";
  in.mesh = &m;
  in.options = &o;
  in.result = &r;
  in.render.status = "skipped";
  REQUIRE(writeReport(dir.string(), in).ok());
  std::ifstream f(dir / "report.json");
  const nlohmann::json j = nlohmann::json::parse(f);
  CHECK(j["schema"] == "trueseams-validate/1");
  for (const char* k : {"schema", "input", "options", "summary", "checks", "timings_s", "render"}) CHECK(j.contains(k));
  for (const char* k : {"status", "exit_code", "self_intersections", "near_contacts", "degenerate_faces", "needle_faces",
                        "non_manifold_edges", "flipped_edges", "boundary_edges", "thread_fabric_crossings",
                        "thread_thread_crossings", "loose_thread_segments"})
    CHECK(j["summary"].contains(k));
  for (const char* k : {"self_intersections", "near_contacts", "degenerate_faces", "needle_faces", "non_manifold_edges",
                        "flipped_normals", "threads"})
    CHECK(j["checks"].contains(k));
  for (const char* k : {"read", "weld", "faces", "edges", "pairs", "total"}) CHECK(j["timings_s"].contains(k));
  CHECK(j["summary"]["status"] == "intersections");
  CHECK(j["checks"]["self_intersections"]["worst"].size() == 2);
  CHECK(j["checks"]["self_intersections"]["worst"][0]["position"].size() == 3);
  std::ifstream h(dir / "report.html");
  const std::string html((std::istreambuf_iterator<char>(h)), std::istreambuf_iterator<char>());
  CHECK(html.find("<table>") != std::string::npos);
  CHECK(html.find("Intersections found") != std::string::npos);
}

TEST_CASE("cross-sections of stacked layers give one polyline per layer", "[viz]") {
  for (double scale : {1.0, 1e-3, 1e3}) {
    TriangleSoup m;
    addGrid(m, 10, 4, 1.0 * scale, 0, 0, 0, 0);
    addGrid(m, 10, 4, 1.0 * scale, 0, 0, 0.5 * scale, 1);
    addGrid(m, 10, 4, 1.0 * scale, 0, 0, 1.0 * scale, 2);
    // Cut across x = 5.25 (the seam would run along x): three polylines, at v = 0, 0.5, 1.
    const SectionPlane plane{{5.25 * scale, 2.1 * scale, 0.5 * scale}, {1, 0, 0}, "test"};
    const CrossSection cs = computeCrossSection(m, plane, 100 * scale);
    REQUIRE(cs.polylines.size() == 3);
    std::vector<double> heights;
    for (const auto& pl : cs.polylines) {
      CHECK(pl.points.size() >= 5);
      double lo = 1e300, hi = -1e300;
      for (const auto& q : pl.points) lo = std::min(lo, q[0]), hi = std::max(hi, q[0]);
      CHECK((hi - lo) == Approx(4 * scale));
      heights.push_back(pl.points.front()[1]);
    }
    std::sort(heights.begin(), heights.end());
    CHECK(heights[1] - heights[0] == Approx(0.5 * scale));
    CHECK(heights[2] - heights[1] == Approx(0.5 * scale));
    const SectionPlane auto_ = sectionAcrossNearestBoundary(m, {5.25 * scale, 0.1 * scale, 0}, "auto");
    CHECK(std::abs(auto_.normal[0]) == Approx(1));  // nearest boundary edge runs along x
  }
}

TEST_CASE("rendered pictures are written and not blank", "[viz][render]") {
  std::string why;
  if (!displayAvailable(&why)) {
    WARN("skipping the rendering test: " << why);
    SUCCEED();
    return;
  }
  const fs::path dir = tempDir("render");
  TriangleSoup m = piercedSquare();
  addGrid(m, 6, 6, 0.2, -0.6, -0.6, -0.05, 2);
  const ValidationOptions o = optionsFor(1);
  ThreadSet t;
  REQUIRE(parseThreadSet("t.obj", "v 0.8 0.6 1\nv 0.8 0.6 0\nv 0.8 0.6 -1\nl 1 2 3\nv 0.6 0.8 1\nv 0.6 0.8 -1\nl 4 5\np 2\n", t).ok());
  const ValidationResult r = validateMesh(m, o, &t);
  CHECK(r.threadFabricCrossings == 1);  // the second thread has no puncture
  RenderOptions ro;
  ro.threads = &t;
  ro.width = 320;
  ro.height = 240;
  ro.closeups = 2;
  const RenderOutcome out = renderImages(m, r, ro, dir.string());
  INFO(out.message);
  REQUIRE(out.status == "ok");
  CHECK(out.images.size() >= 8);  // 6 views + close-ups + a section
  bool anySection = false;
  for (const auto& im : out.images) {
    INFO(im.file);
    CHECK(fs::exists(dir / im.file));
    CHECK(distinctColoursInPng((dir / im.file).string()) > 20);
    anySection |= im.kind == "section";
  }
  CHECK(anySection);
}

TEST_CASE("a sheet folded back onto itself within the clearance is a near-contact", "[viz]") {
  for (double scale : {1.0, 1e-3, 1e3}) {
    INFO("scale " << scale);
    // A U-turn: bottom sheet at z = 0, a one-row turn band at x = 10, top sheet at
    // z = 0.1 coming back; one connected component.
    TriangleSoup m;
    const int nx = 10, ny = 2;
    auto id = [&](int layer, int i, int j) { return static_cast<std::uint32_t>(layer * (nx + 1) * (ny + 1) + j * (nx + 1) + i); };
    for (int layer = 0; layer < 2; ++layer)
      for (int j = 0; j <= ny; ++j)
        for (int i = 0; i <= nx; ++i) m.points.push_back({i * scale, j * scale, layer * 0.1 * scale});
    for (int j = 0; j < ny; ++j) {
      for (int i = 0; i < nx; ++i) {
        m.faces.push_back({id(0, i, j), id(0, i + 1, j), id(0, i + 1, j + 1)});
        m.faces.push_back({id(0, i, j), id(0, i + 1, j + 1), id(0, i, j + 1)});
        m.faces.push_back({id(1, i, j), id(1, i + 1, j + 1), id(1, i + 1, j)});
        m.faces.push_back({id(1, i, j), id(1, i, j + 1), id(1, i + 1, j + 1)});
      }
      m.faces.push_back({id(0, nx, j), id(1, nx, j), id(1, nx, j + 1)});
      m.faces.push_back({id(0, nx, j), id(1, nx, j + 1), id(0, nx, j + 1)});
    }
    const ValidationResult r = validateMesh(m, optionsFor(scale));
    CHECK(r.components == 1);
    CHECK(r.intersectingPairs == 0);
    CHECK(r.nearContactPairs > 0);
    CHECK(r.minNearContactDistance <= 0.1 * scale * (1 + 1e-9));  // turn-band faces may be a bit closer
    CHECK(r.minNearContactDistance > 0.05 * scale);
    CHECK(exitCodeFor(r) == ExitCode::Ok);
  }
}

TEST_CASE("without a display the renderer says so instead of crashing", "[viz]") {
  const char* old = std::getenv("DISPLAY");
  const std::string saved = old ? old : "";
  ::unsetenv("DISPLAY");
  const TriangleSoup m = piercedSquare();
  const ValidationResult r = validateMesh(m, optionsFor(1));
  const fs::path dir = tempDir("nodisplay");
  const RenderOutcome out = renderImages(m, r, RenderOptions{}, dir.string());
  CHECK(out.status == "no_display");
  CHECK(out.message.find("xvfb-run") != std::string::npos);
  CHECK(out.images.empty());
  std::string why;
  CHECK_FALSE(displayAvailable(&why));
  // The command line still writes the report, and keeps the checks' exit code.
  writeText(dir / "bad.ply", plyAscii(m));
  CHECK(runCli("\"" + (dir / "bad.ply").string() + "\" --report \"" + (dir / "report").string() + "\"") == 1);
  std::ifstream in(dir / "report" / "report.json");
  REQUIRE(in.good());
  const nlohmann::json j = nlohmann::json::parse(in);
  CHECK(j["render"]["status"] == "no_display");
  if (!saved.empty()) ::setenv("DISPLAY", saved.c_str(), 1);
}
