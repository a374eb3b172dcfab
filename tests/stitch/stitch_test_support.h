#pragma once
// Shared by the stitching tests: independent geometry on the lifted output (CGAL AABB tree
// over the fabric's triangles), never the stitcher's own folded-frame casts.
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Simple_cartesian.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "fold/fold_test_support.h"
#include "trueseams/stitch/stitch.h"

namespace trueseams::test {

/// The output fabric (world positions) as an AABB tree of triangles.
class FabricTree {
 public:
  using K = CGAL::Simple_cartesian<double>;
  using Tri = K::Triangle_3;
  using Prim = CGAL::AABB_triangle_primitive<K, std::vector<Tri>::const_iterator>;
  using Tree = CGAL::AABB_tree<CGAL::AABB_traits<K, Prim>>;

  FabricTree(const std::vector<Vec3d>& p, const std::vector<std::array<int, 3>>& tris) : p_(p), idx_(tris) {
    for (const auto& t : tris) tris_.push_back(Tri(pt(p[t[0]]), pt(p[t[1]]), pt(p[t[2]])));
    tree_.insert(tris_.begin(), tris_.end());
    tree_.build();
    tree_.accelerate_distance_queries();
  }

  /// Points where segment a–b meets the fabric, one per sheet (hits closer than `merge` are one).
  std::vector<Vec3d> hits(const Vec3d& a, const Vec3d& b, double merge = 1e-6) const {
    std::vector<std::vector<Tri>::const_iterator> prims;
    tree_.all_intersected_primitives(K::Segment_3(pt(a), pt(b)), std::back_inserter(prims));
    std::vector<std::pair<double, Vec3d>> out;
    for (auto it : prims) {
      const auto& t = idx_[it - tris_.begin()];
      double s;
      if (segmentTriangle(a, b, p_[t[0]], p_[t[1]], p_[t[2]], s)) out.push_back({s, a + s * (b - a)});
    }
    std::sort(out.begin(), out.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
    std::vector<Vec3d> merged;
    for (const auto& [s, x] : out)
      if (merged.empty() || (x - merged.back()).norm() > merge) merged.push_back(x);
    return merged;
  }

  /// Distance from p to the nearest fabric triangle (its mid-surface), mm.
  double distance(const Vec3d& p) const { return std::sqrt(tree_.squared_distance(pt(p))); }

 private:
  static K::Point_3 pt(const Vec3d& v) { return K::Point_3(v[0], v[1], v[2]); }
  static bool segmentTriangle(const Vec3d& a, const Vec3d& b, const Vec3d& p0, const Vec3d& p1, const Vec3d& p2,
                              double& s) {
    const Vec3d d = b - a, e1 = p1 - p0, e2 = p2 - p0, pv = d % e2;
    const double det = e1 | pv;
    if (std::abs(det) < 1e-18) return false;
    const Vec3d tv = a - p0, qv = tv % e1;
    const double u = (tv | pv) / det, v = (d | qv) / det;
    if (u < -1e-9 || v < -1e-9 || u + v > 1 + 1e-9) return false;
    s = (e2 | qv) / det;
    return s >= -1e-9 && s <= 1 + 1e-9;
  }
  const std::vector<Vec3d>& p_;
  const std::vector<std::array<int, 3>>& idx_;
  std::vector<Tri> tris_;
  Tree tree_;
};

/// Fabric of flat quads (two triangles each), one mesh a quad, in world coordinates.
struct Sheets {
  std::vector<FabricMesh> meshes;
  std::vector<int> offset;
  std::vector<Vec3d> positions;
  std::vector<std::array<int, 3>> all;  // every triangle, global node indices

  void quad(const Vec3d& a, const Vec3d& b, const Vec3d& c, const Vec3d& d) {
    FabricMesh m;
    m.piece = static_cast<int>(meshes.size());
    m.positions = {Vec2d(0, 0), Vec2d(1, 0), Vec2d(1, 1), Vec2d(0, 1)};
    m.triangles = {{{0, 1, 2}}, {{0, 2, 3}}};
    const int o = static_cast<int>(positions.size());
    offset.push_back(o);
    for (const Vec3d& p : {a, b, c, d}) positions.push_back(p);
    for (const auto& t : m.triangles) all.push_back({{o + t[0], o + t[1], o + t[2]}});
    meshes.push_back(std::move(m));
  }
  /// The parallelogram a, a + u, a + u + v, a + v as n x n quads, two triangles each, row
  /// by row (runs of consecutive triangles lie close together, as a fabric mesh's do).
  void grid(const Vec3d& a, const Vec3d& u, const Vec3d& v, int n) {
    FabricMesh m;
    m.piece = static_cast<int>(meshes.size());
    const int o = static_cast<int>(positions.size());
    offset.push_back(o);
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i <= n; ++i) {
        m.positions.push_back(Vec2d(double(i) / n, double(j) / n));
        positions.push_back(a + (double(i) / n) * u + (double(j) / n) * v);
      }
    auto at = [n](int i, int j) { return j * (n + 1) + i; };
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        m.triangles.push_back({{at(i, j), at(i + 1, j), at(i + 1, j + 1)}});
        m.triangles.push_back({{at(i, j), at(i + 1, j + 1), at(i, j + 1)}});
      }
    for (const auto& t : m.triangles) all.push_back({{o + t[0], o + t[1], o + t[2]}});
    meshes.push_back(std::move(m));
  }
};

/// A sewn case with its output as a tree.
struct StitchedCase {
  FoldedCase f;
  std::vector<std::array<int, 3>> tris;
  std::unique_ptr<FabricTree> tree;
  const stitch::StitchResult& st() const { return f.prepared.stitching; }
  const std::vector<std::vector<Vec3d>>& world() const { return f.lifted.threads; }
};

inline std::unique_ptr<StitchedCase> stitchCase(const FoldCase& c, int stitchType) {
  FoldCase cc = c;
  auto out = std::make_unique<StitchedCase>();
  Job job = foldCaseJob(cc);
  for (auto& ro : job.resolved.operations)
    if (ro.op.kind != OperationKind::PieceFold) ro.op.stitchType = stitchType;
  out->f.job = std::move(job);
  ApplyOptions o;
  o.keepCaptures = true;  // the tests read the folded nodes
  out->f.prepared = prepareFabric(out->f.job, o);
  INFO(out->f.prepared.status.message);
  REQUIRE(out->f.prepared.status.ok());
  out->f.lifted = liftFabric(out->f.prepared);
  INFO(out->f.lifted.status.message);
  REQUIRE(out->f.lifted.status.ok());
  out->tris = outputTriangles(out->f.prepared);
  out->tree = std::make_unique<FabricTree>(out->f.lifted.positions, out->tris);
  return out;
}

/// z of every layer a vertical line through (x, y) crosses, ascending (flat fixtures).
inline std::vector<double> layersAt(const FabricTree& tree, double x, double y) {
  std::vector<double> z;
  for (const auto& p : tree.hits(Vec3d(x, y, -50), Vec3d(x, y, 50), 1e-4)) z.push_back(p[2]);
  return z;
}

}  // namespace trueseams::test
