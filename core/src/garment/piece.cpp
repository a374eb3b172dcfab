#include "trueseams/garment/piece.h"

#include <cmath>

#include "trueseams/util/error.h"

namespace trueseams {

Piece::Piece() {
  mesh.add_property(patternHandle_, "ts:pattern");
  mesh.add_property(worldHandle_, "ts:world_id");
  mesh.add_property(sourceHandle_, "ts:source_index");
}

VertexHandle Piece::addVertex(const Vec3d& world, const Vec2d& p) {
  VertexHandle v = mesh.add_vertex(world);
  pattern(v) = p;
  setWorldId(v, -1);
  setSourceIndex(v, -1);
  return v;
}

double Piece::patternArea() const {
  double a = 0;
  for (auto f : mesh.faces()) {
    auto it = mesh.cfv_iter(f);
    const Vec2d& p0 = pattern(*it); ++it;
    const Vec2d& p1 = pattern(*it); ++it;
    const Vec2d& p2 = pattern(*it);
    a += 0.5 * orient2d(p0, p1, p2);
  }
  return a;
}

double Piece::worldArea() const {
  double a = 0;
  for (auto f : mesh.faces()) {
    auto it = mesh.cfv_iter(f);
    const Vec3d& p0 = mesh.point(*it); ++it;
    const Vec3d& p1 = mesh.point(*it); ++it;
    const Vec3d& p2 = mesh.point(*it);
    a += 0.5 * OpenMesh::cross(p1 - p0, p2 - p0).norm();
  }
  return a;
}

double meanPatternEdgeLength(const Piece& piece) {
  double sum = 0;
  size_t n = 0;
  for (auto e : piece.mesh.edges()) {
    const auto h = piece.mesh.halfedge_handle(e, 0);
    sum += (piece.pattern(piece.mesh.to_vertex_handle(h)) - piece.pattern(piece.mesh.from_vertex_handle(h))).norm();
    ++n;
  }
  return n ? sum / static_cast<double>(n) : 0.0;
}

void computeBoundaryLoops(Piece& piece) {
  const TriMesh& m = piece.mesh;
  piece.boundary.clear();
  std::vector<char> seen(m.n_halfedges(), 0);
  for (auto h0 : m.halfedges()) {
    if (!m.is_boundary(h0) || seen[h0.idx()]) continue;
    // Boundary halfedges run with the hole on their left; the face-side order (piece on
    // the left) is the reverse, so collect and reverse.
    BoundaryLoop loop;
    HalfedgeHandle h = h0;
    size_t guard = 0;
    do {
      TRUESEAMS_ASSERT(!seen[h.idx()], "boundary of piece '" + piece.name + "' is not manifold");
      seen[h.idx()] = 1;
      loop.vertices.push_back(m.from_vertex_handle(h).idx());
      h = m.next_halfedge_handle(h);
      TRUESEAMS_ASSERT(++guard <= m.n_halfedges(), "boundary walk did not close");
    } while (h != h0);
    std::vector<int> rev(loop.vertices.rbegin(), loop.vertices.rend());
    loop.vertices.swap(rev);
    piece.boundary.push_back(std::move(loop));
  }
  // The outer loop is the one enclosing the largest area (|shoelace| in pattern space).
  double best = -1;
  size_t bestIdx = 0;
  for (size_t i = 0; i < piece.boundary.size(); ++i) {
    const auto& vs = piece.boundary[i].vertices;
    double a = 0;
    for (size_t k = 0; k < vs.size(); ++k) {
      const Vec2d& p = piece.pattern(vs[k]);
      const Vec2d& q = piece.pattern(vs[(k + 1) % vs.size()]);
      a += p[0] * q[1] - p[1] * q[0];
    }
    if (std::abs(a) > best) { best = std::abs(a); bestIdx = i; }
    piece.boundary[i].outer = false;
  }
  if (!piece.boundary.empty()) piece.boundary[bestIdx].outer = true;
}

}  // namespace trueseams
