// Cross-check: our pair pipeline (hashed grid + cheap exact rejections + do_intersect)
// must find exactly the face pairs CGAL's Polygon_mesh_processing::self_intersections
// finds, on crumpled meshes full of folds and crossings.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Surface_mesh.h>

#include <catch2/catch.hpp>
#include <random>
#include <set>

#include "trueseams/validate/validation.h"

using namespace trueseams::validate;

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Mesh = CGAL::Surface_mesh<K::Point_3>;

TriangleSoup crumpled(int n, double jitter, unsigned seed, int layers) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  TriangleSoup m;
  for (int L = 0; L < layers; ++L) {
    const auto base = static_cast<std::uint32_t>(m.points.size());
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i <= n; ++i)
        m.points.push_back({i + jitter * u(rng), j + jitter * u(rng), 0.3 * L + jitter * u(rng)});
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const std::uint32_t a = base + j * (n + 1) + i, b = a + 1, c = a + n + 1, d = c + 1;
        m.faces.push_back({a, b, d});
        m.faces.push_back({a, d, c});
      }
  }
  return m;
}

std::set<std::pair<std::uint32_t, std::uint32_t>> cgalPairs(const TriangleSoup& s) {
  Mesh mesh;
  std::vector<Mesh::Vertex_index> v;
  for (const auto& p : s.points) v.push_back(mesh.add_vertex(K::Point_3(p[0], p[1], p[2])));
  for (const auto& f : s.faces) mesh.add_face(v[f[0]], v[f[1]], v[f[2]]);
  REQUIRE(mesh.number_of_faces() == s.faces.size());
  std::vector<std::pair<Mesh::Face_index, Mesh::Face_index>> out;
  CGAL::Polygon_mesh_processing::self_intersections(mesh, std::back_inserter(out));
  std::set<std::pair<std::uint32_t, std::uint32_t>> pairs;
  for (const auto& [a, b] : out) {
    std::uint32_t x = static_cast<std::uint32_t>(a.idx()), y = static_cast<std::uint32_t>(b.idx());
    pairs.insert({std::min(x, y), std::max(x, y)});
  }
  return pairs;
}

}  // namespace

TEST_CASE("self-intersections agree with CGAL Polygon_mesh_processing on crumpled meshes", "[viz]") {
  for (unsigned seed : {1u, 2u, 3u}) {
    for (double scale : {1.0, 1e-3, 1e3}) {
      INFO("seed " << seed << ", scale " << scale);
      TriangleSoup m = crumpled(24, 0.45, seed, 2);
      for (auto& p : m.points)
        for (auto& x : p) x *= scale;
      ValidationOptions o;
      o.thickness = 0.5 * scale;
      const ValidationResult r = validateMesh(m, o);
      REQUIRE(r.degenerateFaces == 0);
      const auto expected = cgalPairs(m);
      CHECK(expected.size() > 20);  // the test means something
      CHECK(r.intersectingPairs == expected.size());
      // Same faces flagged.
      std::vector<std::uint8_t> flagged(m.faces.size(), 0);
      for (const auto& [a, b] : expected) flagged[a] = flagged[b] = 1;
      CHECK(flagged == r.faceIntersects);
    }
  }
}

TEST_CASE("huge triangles beside tiny ones are checked too (big-box path)", "[viz]") {
  TriangleSoup m = crumpled(40, 0.2, 7, 1);
  for (auto& p : m.points) p[0] *= 0.1, p[1] *= 0.1, p[2] *= 0.1;  // a 4 x 4 sheet of 0.1 cells
  const auto b = static_cast<std::uint32_t>(m.points.size());
  // Three big triangles, each far larger than 512 cells of the grid: two cross the sheet,
  // one lies well above the sheet.
  m.points.push_back({-10, 2.05, -10});
  m.points.push_back({30, 2.05, -10});
  m.points.push_back({-10, 2.05, 30});
  m.points.push_back({1.55, -10, -10});
  m.points.push_back({1.55, 30, -10});
  m.points.push_back({1.55, -10, 30});
  m.points.push_back({-10, -10, 5});
  m.points.push_back({30, -10, 5});
  m.points.push_back({-10, 30, 5});
  m.faces.push_back({b, b + 1, b + 2});
  m.faces.push_back({b + 3, b + 4, b + 5});
  m.faces.push_back({b + 6, b + 7, b + 8});
  const ValidationResult r = validateMesh(m, ValidationOptions{});
  const auto expected = cgalPairs(m);
  std::size_t withBig = 0;
  for (const auto& [x, y] : expected) withBig += y >= m.faces.size() - 3;
  CHECK(withBig > 40);
  CHECK(r.intersectingPairs == expected.size());
  // The third lies above the sheet: it meets only the other two big triangles.
  for (const auto& [x, y] : expected)
    if (y == m.faces.size() - 1) CHECK(x >= m.faces.size() - 3);
  CHECK(r.faceIntersects[m.faces.size() - 2] == 1);
  CHECK(r.faceIntersects[m.faces.size() - 3] == 1);
}
