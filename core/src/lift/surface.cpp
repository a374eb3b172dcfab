#include "trueseams/lift/surface.h"

#include <algorithm>
#include <cmath>
#include <unordered_map>

#include "trueseams/util/error.h"

namespace trueseams {
namespace lift {

SeamedSurface buildSeamedSurface(const Garment& garment) {
  SeamedSurface s;
  std::unordered_map<int, int> byWorldId;
  s.pieceVertex.resize(garment.pieces.size());
  s.pieceTriangleOffset.resize(garment.pieces.size());
  std::vector<Vec3d> sum;
  for (size_t p = 0; p < garment.pieces.size(); ++p) {
    const Piece& piece = garment.pieces[p];
    const TriMesh& m = piece.mesh;
    auto& map = s.pieceVertex[p];
    map.assign(m.n_vertices(), -1);
    for (auto v : m.vertices()) {
      const int id = piece.worldId(v);
      int sv = -1;
      if (id >= 0) {
        auto it = byWorldId.find(id);
        if (it != byWorldId.end()) sv = it->second;
      }
      if (sv < 0) {
        sv = static_cast<int>(sum.size());
        sum.push_back(Vec3d(0, 0, 0));
        s.multiplicity.push_back(0);
        if (id >= 0) byWorldId.emplace(id, sv);
      }
      sum[sv] += m.point(v);
      s.multiplicity[sv] += 1;
      map[v.idx()] = sv;
    }
  }
  s.points.resize(sum.size());
  for (size_t i = 0; i < sum.size(); ++i) s.points[i] = sum[i] / double(s.multiplicity[i]);

  for (size_t p = 0; p < garment.pieces.size(); ++p) {
    const Piece& piece = garment.pieces[p];
    const TriMesh& m = piece.mesh;
    s.pieceTriangleOffset[p] = static_cast<int>(s.triangles.size());
    for (auto f : m.faces()) {
      TRUESEAMS_ASSERT(f.idx() + s.pieceTriangleOffset[p] == int(s.triangles.size()),
                       "piece mesh faces must be contiguous (garbage collected)");
      std::array<int, 3> tri{};
      std::array<Vec2d, 3> uv;
      int k = 0;
      for (auto v : m.fv_range(f)) {
        TRUESEAMS_ASSERT(k < 3, "piece mesh face is not a triangle");
        tri[k] = s.pieceVertex[p][v.idx()];
        uv[k] = piece.pattern(v);
        ++k;
      }
      TRUESEAMS_ASSERT(k == 3, "piece mesh face is not a triangle");
      s.triangles.push_back(tri);
      s.patternCorners.push_back(uv);
      s.trianglePiece.push_back(static_cast<int>(p));
      s.triangleFace.push_back(f.idx());
    }
  }
  return s;
}

void updateSurfacePositions(SeamedSurface& s, const Garment& garment) {
  TRUESEAMS_ASSERT(garment.pieces.size() == s.pieceVertex.size(), "garment does not match surface");
  std::vector<Vec3d> sum(s.points.size(), Vec3d(0, 0, 0));
  for (size_t p = 0; p < garment.pieces.size(); ++p) {
    const TriMesh& m = garment.pieces[p].mesh;
    TRUESEAMS_ASSERT(m.n_vertices() == s.pieceVertex[p].size(), "garment does not match surface");
    for (auto v : m.vertices()) sum[s.pieceVertex[p][v.idx()]] += m.point(v);
  }
  for (size_t i = 0; i < sum.size(); ++i) s.points[i] = sum[i] / double(s.multiplicity[i]);
}

std::vector<Vec3d> averagedVertexNormals(const SeamedSurface& s) {
  std::vector<Vec3d> n(s.points.size(), Vec3d(0, 0, 0));
  for (const auto& t : s.triangles) {
    Vec3d c = OpenMesh::cross(s.points[t[1]] - s.points[t[0]], s.points[t[2]] - s.points[t[0]]);
    const double l = c.norm();
    if (!(l > 0)) continue;
    c /= l;
    for (int k = 0; k < 3; ++k) {
      const Vec3d a = s.points[t[(k + 1) % 3]] - s.points[t[k]], b = s.points[t[(k + 2) % 3]] - s.points[t[k]];
      n[t[k]] += std::atan2(OpenMesh::cross(a, b).norm(), OpenMesh::dot(a, b)) * c;
    }
  }
  for (auto& v : n) {
    const double l = v.norm();
    v = l > 0 ? v / l : Vec3d(0, 0, 1);
  }
  return n;
}

double minimumAltitude(const Vec3d& a, const Vec3d& b, const Vec3d& c) {
  const double twiceArea = OpenMesh::cross(b - a, c - a).norm();
  const double longest = std::max({(b - a).norm(), (c - b).norm(), (a - c).norm()});
  return longest > 0 ? twiceArea / longest : 0.0;
}

}  // namespace lift
}  // namespace trueseams
