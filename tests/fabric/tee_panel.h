#pragma once
// A tee-like body panel as simulators export it, for stress tests of the allowance outline
// and the fabric mesher (issue 7: a GarmentCode tee ran away in fabric meshing): straight hem
// and side seams sampled every `step` mm (collinear vertices), curved armholes and a
// neckline (quadratic Béziers, GarmentCode's convention) that meet the shoulder seams at
// acute angles, the whole turned by `rotationDeg` and offset as a simulator's UV island,
// coordinates rounded to `quantum` mm (an OBJ in cm with 4 decimals: 0.001), and optionally
// a near-duplicate vertex just after the right neck point.
#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Delaunay_mesh_face_base_2.h>
#include <CGAL/Delaunay_mesh_size_criteria_2.h>
#include <CGAL/Delaunay_mesh_vertex_base_2.h>
#include <CGAL/Delaunay_mesher_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <cmath>
#include <map>
#include <vector>

#include "trueseams/allowance/allowance.h"
#include "trueseams/garment/piece.h"

namespace trueseams::test {

struct TeePanelOptions {
  double rotationDeg = 0;    ///< island rotation
  double quantum = 0;        ///< mm, coordinate rounding (0: none)
  double step = 10;          ///< mm, boundary sampling
  double neckDip = 0.3;      ///< neckline Bézier control offset, fraction of its chord
  double shoulderDrop = 30;  ///< mm
  double dupDistance = 0;    ///< mm, > 0: a vertex this far from the right neck point
  double dupAngleDeg = 250;  ///< its direction (before rotation)
};

struct TeePanel {
  Piece piece;
  /// The seamed runs (side seams, armholes, shoulders) as boundary ranges of loop 0; hem
  /// and neckline are free.
  std::vector<BoundaryRange> seams;
  Vec2d rightNeck{0, 0};  ///< the right neck point, pattern space, mm
};

inline TeePanel makeTeePanel(const TeePanelOptions& o) {
  auto bezier = [&](Vec2d a, Vec2d b, Vec2d rel) {
    const Vec2d d = b - a, n(-d[1], d[0]);
    const Vec2d c = a + d * rel[0] + n * rel[1];
    const int k = std::max(1, static_cast<int>(std::ceil(d.norm() / o.step)));
    std::vector<Vec2d> out;
    for (int i = 0; i < k; ++i) {
      const double t = static_cast<double>(i) / k;
      out.push_back(a * ((1 - t) * (1 - t)) + c * (2 * t * (1 - t)) + b * (t * t));
    }
    return out;
  };
  const double sd = o.shoulderDrop;
  const Vec2d bl(0, 0), br(500, 0), arR(500, 450), shR(440, 680 - sd), nkR(320, 680), nkL(180, 680),
      shL(60, 680 - sd), arL(0, 450);
  const std::vector<std::vector<Vec2d>> runs = {
      bezier(bl, br, {0.5, 0}),          bezier(br, arR, {0.5, 0}),  bezier(arR, shR, {0.5, -0.15}),
      bezier(shR, nkR, {0.5, 0}),        bezier(nkR, nkL, {0.5, o.neckDip}),
      bezier(nkL, shL, {0.5, 0}),        bezier(shL, arL, {0.5, -0.15}), bezier(arL, bl, {0.5, 0})};
  const double a = o.rotationDeg * M_PI / 180;
  auto place = [&](const Vec2d& q) {
    Vec2d w(std::cos(a) * q[0] - std::sin(a) * q[1] + 1234.5, std::sin(a) * q[0] + std::cos(a) * q[1] - 321.7);
    if (o.quantum > 0) w = Vec2d(std::round(w[0] / o.quantum) * o.quantum, std::round(w[1] / o.quantum) * o.quantum);
    return w;
  };
  std::vector<Vec2d> poly;
  std::vector<size_t> runStart;
  for (size_t r = 0; r < runs.size(); ++r) {
    runStart.push_back(poly.size());
    for (size_t i = 0; i < runs[r].size(); ++i) {
      poly.push_back(place(runs[r][i]));
      if (r == 4 && i == 0 && o.dupDistance > 0) {
        const double b = o.dupAngleDeg * M_PI / 180;
        poly.push_back(place(runs[r][0] + Vec2d(std::cos(b), std::sin(b)) * o.dupDistance));
      }
    }
  }

  // Triangulate (CGAL, size criterion only, so any input terminates).
  using K = CGAL::Exact_predicates_inexact_constructions_kernel;
  using Tds = CGAL::Triangulation_data_structure_2<CGAL::Delaunay_mesh_vertex_base_2<K>, CGAL::Delaunay_mesh_face_base_2<K>>;
  using CDT = CGAL::Constrained_Delaunay_triangulation_2<K, Tds, CGAL::Exact_predicates_tag>;
  CDT cdt;
  std::vector<CDT::Vertex_handle> vh;
  for (const auto& p : poly) vh.push_back(cdt.insert(K::Point_2(p[0], p[1])));
  for (size_t i = 0; i < vh.size(); ++i) cdt.insert_constraint(vh[i], vh[(i + 1) % vh.size()]);
  CGAL::refine_Delaunay_mesh_2(cdt, CGAL::Delaunay_mesh_size_criteria_2<CDT>(0.0, 40.0));
  TeePanel out;
  out.piece.name = "back";
  std::map<CDT::Vertex_handle, VertexHandle> ids;
  for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f) {
    if (!f->is_in_domain()) continue;
    VertexHandle v[3];
    for (int k = 0; k < 3; ++k) {
      auto it = ids.find(f->vertex(k));
      if (it == ids.end()) {
        const Vec2d q(f->vertex(k)->point().x(), f->vertex(k)->point().y());
        it = ids.emplace(f->vertex(k), out.piece.addVertex(Vec3d(q[0], q[1], 0), q)).first;
      }
      v[k] = it->second;
    }
    out.piece.mesh.add_face(v[0], v[1], v[2]);
  }
  computeBoundaryLoops(out.piece);
  const auto& loop = out.piece.boundary[0].vertices;
  const int n = static_cast<int>(loop.size());
  auto position = [&](const Vec2d& q) {
    for (int k = 0; k < n; ++k)
      if ((out.piece.pattern(loop[k]) - q).norm() == 0) return k;
    return -1;
  };
  for (size_t r : {1, 2, 3, 5, 6, 7}) {
    const int s = position(poly[runStart[r]]), e = position(poly[r + 1 < runs.size() ? runStart[r + 1] : 0]);
    out.seams.push_back({0, 0, s, ((e - s) % n + n) % n});
  }
  out.rightNeck = poly[runStart[4]];
  return out;
}

/// The allowance input of the panel as `trueseams apply` makes it for a default SSa 1.01
/// plan: every seam 10 mm, folded back; free edges cut on the line.
inline PieceAllowanceInput teeAllowance(const TeePanel& t, double width = 10) {
  PieceAllowanceInput in;
  for (const auto& r : t.seams) in.specs.push_back({r, width, AllowanceCorner::Mitre, true});
  return in;
}

}  // namespace trueseams::test
