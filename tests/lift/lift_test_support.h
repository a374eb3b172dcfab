#pragma once
// Curved test garments built in code for the lift tests, and a CGAL intersection check of
// lifted layers. (The shared fixture library is used elsewhere; these shapes are tuned to
// the lift: a sharp crease where naive offsets cross, smooth cylinders and caps.)
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Surface_mesh.h>

#include <cmath>
#include <functional>
#include <map>
#include <tuple>

#include "trueseams/garment/garment.h"
#include "trueseams/garment/seam_detection.h"
#include "trueseams/lift/lift.h"
#include "trueseams/lift/surface.h"

namespace lifttest {

using namespace trueseams;
using Map3 = std::function<Vec3d(const Vec2d&)>;

/// A cols x rows grid piece with pattern corner `origin` and cell size `cell` (mm); world
/// position = map(pattern - origin + worldOrigin2d); world id = idBase + lattice index in a
/// garment-wide lattice of width `latticeWidth` starting at column `latticeCol`.
inline Piece gridPiece(const std::string& name, int cols, int rows, double cell, Vec2d origin,
                       const Map3& map, Vec2d worldOrigin2d, int latticeCol, int latticeWidth,
                       int wrapCols = -1) {
  Piece p;
  p.name = name;
  std::vector<VertexHandle> vh;
  for (int j = 0; j <= rows; ++j)
    for (int i = 0; i <= cols; ++i) {
      const Vec2d local(i * cell, j * cell);
      auto v = p.addVertex(map(local + worldOrigin2d), local + origin);
      int col = latticeCol + i;
      if (wrapCols > 0) col %= wrapCols;
      p.setWorldId(v, col + latticeWidth * j);
      vh.push_back(v);
    }
  auto at = [&](int i, int j) { return vh[j * (cols + 1) + i]; };
  for (int j = 0; j < rows; ++j)
    for (int i = 0; i < cols; ++i) {
      // Alternate the diagonal so the mesh has no preferred direction.
      if ((i + j) % 2 == 0) {
        p.mesh.add_face(at(i, j), at(i + 1, j), at(i + 1, j + 1));
        p.mesh.add_face(at(i, j), at(i + 1, j + 1), at(i, j + 1));
      } else {
        p.mesh.add_face(at(i, j), at(i + 1, j), at(i, j + 1));
        p.mesh.add_face(at(i + 1, j), at(i + 1, j + 1), at(i, j + 1));
      }
    }
  return p;
}

/// Cylinder of radius R around the y axis: pattern x is arc length, normal outward.
inline Map3 cylinder(double R) {
  return [R](const Vec2d& q) {
    const double phi = q[0] / R;
    return Vec3d(R * std::sin(phi), q[1], R * std::cos(phi));
  };
}

/// Sphere cap of radius R centred on +z (azimuthal equidistant: pattern distance from the
/// point `centre` is geodesic distance), normal outward. Not an isometry: the input has
/// its own 3D/2D stretch.
inline Map3 sphereCap(double R, Vec2d centre) {
  return [R, centre](const Vec2d& q) {
    const Vec2d d = q - centre;
    const double r = d.norm();
    if (r == 0) return Vec3d(0, 0, R);
    const double t = r / R;
    return Vec3d(R * std::sin(t) * d[0] / r, R * std::sin(t) * d[1] / r, R * std::cos(t));
  };
}

/// A sheet folded by 90 degrees along the line x = xc: flat (normal +z) for x <= xc, a
/// wall at x = 0 facing -x beyond. Positive heights go into the concave side.
inline Map3 crease(double xc) {
  return [xc](const Vec2d& q) {
    if (q[0] <= xc) return Vec3d(q[0] - xc, q[1], 0);
    return Vec3d(0, q[1], q[0] - xc);
  };
}

/// One-piece garment on a map.
inline Garment singlePiece(int cols, int rows, double cell, const Map3& map) {
  Garment g;
  g.pieces.push_back(gridPiece("p", cols, rows, cell, Vec2d(0, 0), map, Vec2d(0, 0), 0, cols + 1));
  detectSeams(g);
  return g;
}

/// Two panels sewn along one edge: A covers world columns [0, colsA], B [colsA, colsA +
/// colsB]; in pattern space B is laid out apart from A (at x = 1000 mm).
inline Garment twoPanels(int colsA, int colsB, int rows, double cell, const Map3& map) {
  Garment g;
  const int width = colsA + colsB + 1;
  g.pieces.push_back(gridPiece("A", colsA, rows, cell, Vec2d(0, 0), map, Vec2d(0, 0), 0, width));
  g.pieces.push_back(gridPiece("B", colsB, rows, cell, Vec2d(1000, 0), map,
                               Vec2d(colsA * cell, 0), colsA, width));
  detectSeams(g);
  return g;
}

inline Garment scaled(const Garment& in, double s) {
  Garment g = in;
  for (auto& p : g.pieces)
    for (auto v : p.mesh.vertices()) {
      p.mesh.point(v) *= s;
      p.pattern(v) *= s;
    }
  return g;
}

/// A fabric layer over the whole surface: every triangle sampled on a lattice of n
/// subdivisions, nodes on shared edges and vertices shared (so the layer is one
/// watertight-where-the-surface-is mesh), all at height h.
struct Layer {
  std::vector<lift::FabricNodeSupport> nodes;
  std::vector<std::array<int, 3>> triangles;
};

inline Layer sampleLayer(const lift::SeamedSurface& s, int n, double h) {
  Layer L;
  std::map<std::tuple<int, int, int, int>, int> index;
  for (size_t t = 0; t < s.triangles.size(); ++t) {
    const auto& tri = s.triangles[t];
    auto node = [&](int a, int b) {
      const int c = n - a - b;
      const int w[3] = {a, b, c};
      std::tuple<int, int, int, int> key;
      int nz = (a > 0) + (b > 0) + (c > 0);
      if (nz == 1) {
        const int k = a > 0 ? 0 : (b > 0 ? 1 : 2);
        key = {0, tri[k], 0, 0};
      } else if (nz == 2) {
        int k0 = -1, k1 = -1;
        for (int k = 0; k < 3; ++k)
          if (w[k] > 0) (k0 < 0 ? k0 : k1) = k;
        int v0 = tri[k0], v1 = tri[k1], pos = w[k1];
        if (v0 > v1) { std::swap(v0, v1); pos = w[k0]; }
        key = {1, v0, v1, pos};
      } else {
        key = {2, int(t), a, b};
      }
      auto it = index.find(key);
      if (it != index.end()) return it->second;
      lift::FabricNodeSupport fn;
      fn.piece = s.trianglePiece[t];
      fn.face = s.triangleFace[t];
      fn.bary = {double(a) / n, double(b) / n, double(c) / n};
      fn.h = h;
      L.nodes.push_back(fn);
      const int id = int(L.nodes.size()) - 1;
      index.emplace(key, id);
      return id;
    };
    // Lattice (a, b) with a + b <= n; corner 0 is a = n, corner 1 is b = n.
    for (int a = 0; a < n; ++a)
      for (int b = 0; a + b < n; ++b) {
        L.triangles.push_back({node(a + 1, b), node(a, b + 1), node(a, b)});
        if (a + b + 2 <= n) L.triangles.push_back({node(a + 1, b), node(a + 1, b + 1), node(a, b + 1)});
      }
  }
  return L;
}

/// True when the union of the given lifted layers has any intersection (exact predicates):
/// two layers touching or crossing, or one layer folding through itself.
inline bool layersIntersect(const std::vector<std::vector<Vec3d>>& positions,
                            const std::vector<std::array<int, 3>>& triangles) {
  using K = CGAL::Exact_predicates_inexact_constructions_kernel;
  using Mesh = CGAL::Surface_mesh<K::Point_3>;
  Mesh m;
  for (const auto& pos : positions) {
    std::vector<Mesh::Vertex_index> vi;
    vi.reserve(pos.size());
    for (const auto& p : pos) vi.push_back(m.add_vertex(K::Point_3(p[0], p[1], p[2])));
    for (const auto& t : triangles) {
      auto f = m.add_face(vi[t[0]], vi[t[1]], vi[t[2]]);
      if (f == Mesh::null_face()) return true;  // a layer that is not even a manifold mesh
    }
  }
  return CGAL::Polygon_mesh_processing::does_self_intersect(m);
}

/// Lifts layers at every height in `heights` with `normals` and reports whether they
/// intersect.
inline bool liftedLayersIntersect(const lift::SeamedSurface& s, const std::vector<Vec3d>& normals,
                                  const std::vector<double>& heights, int n) {
  std::vector<std::vector<Vec3d>> pos;
  std::vector<std::array<int, 3>> tris;
  for (double h : heights) {
    Layer L = sampleLayer(s, n, h);
    auto r = lift::liftNodes(s, normals, L.nodes);
    if (!r.status.ok()) return true;
    pos.push_back(r.positions);
    tris = L.triangles;
  }
  return layersIntersect(pos, tris);
}

}  // namespace lifttest
