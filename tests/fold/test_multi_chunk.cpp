// Multi-chunk and cyclic seams (§6.1): where a side hands over from one chunk to the next,
// and where a cyclic side closes, the two normals are one normal seen from two pieces.
// On the GarmentCode-layout shirt the armholes are cyclic two-chunk seams (body front +
// back against sleeve back + front): at the underarms, where the armhole runs on from the
// side seam at a shallow angle, the two normals have one world direction; at the shoulder
// points, where the shoulder and sleeve-top seams meet the armhole closer to square, each
// normal runs along the earlier seam.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>

#include "apps/cli_runner.h"
#include "trueseams/fixtures/shirt.h"
#include "trueseams/pipeline/apply.h"
#include "trueseams/plan/load_job.h"
#include "trueseams/seamline/seamline_normals.h"

using namespace trueseams;

namespace {

// Pattern direction, at boundary vertex `v` of `piece`, towards its boundary neighbour that
// is not `notThis`: along the earlier seam that meets the chunk there.
Vec2d awayAlongBoundary(const Piece& p, int v, int notThis) {
  for (const auto& loop : p.boundary) {
    const int n = static_cast<int>(loop.vertices.size());
    for (int k = 0; k < n; ++k) {
      if (loop.vertices[k] != v) continue;
      const int prev = loop.vertices[(k - 1 + n) % n], next = loop.vertices[(k + 1) % n];
      const int other = prev == notThis ? next : prev;
      const Vec2d d = p.pattern(VertexHandle(other)) - p.pattern(VertexHandle(v));
      return d / d.norm();
    }
  }
  return Vec2d(0, 0);
}

// World image of pattern direction `d` at mesh vertex `v` of `piece`, unit. A seamline
// normal points out of the piece, so the step of 1e-3 mm is taken against it, into the
// piece, located in the incident face that contains it, mapped through that face's
// barycentric coordinates, and turned round.
Vec3d worldDirection(const Piece& p, int v, const Vec2d& d) {
  const Vec2d q = p.pattern(VertexHandle(v)) - 1e-3 * d;
  for (auto f : p.mesh.vf_range(VertexHandle(v))) {
    std::vector<VertexHandle> t;
    for (auto w : p.mesh.fv_range(f)) t.push_back(w);
    const Vec2d x0 = p.pattern(t[0]), x1 = p.pattern(t[1]), x2 = p.pattern(t[2]);
    const double area = (x1 - x0)[0] * (x2 - x0)[1] - (x1 - x0)[1] * (x2 - x0)[0];
    auto cross = [](const Vec2d& a, const Vec2d& b, const Vec2d& c) {
      return (b - a)[0] * (c - a)[1] - (b - a)[1] * (c - a)[0];
    };
    const double l0 = cross(q, x1, x2) / area, l1 = cross(x0, q, x2) / area, l2 = 1 - l0 - l1;
    if (std::min({l0, l1, l2}) < -1e-9) continue;
    const Vec3d w = l0 * p.mesh.point(t[0]) + l1 * p.mesh.point(t[1]) + l2 * p.mesh.point(t[2]);
    const Vec3d step = p.mesh.point(VertexHandle(v)) - w;
    return step / step.norm();
  }
  FAIL("no face of the vertex holds the step into the piece");
  return Vec3d(0, 0, 0);
}

double degrees(const Vec3d& a, const Vec3d& b) { return std::acos(std::clamp(a | b, -1.0, 1.0)) * 180 / M_PI; }

// Signed angle from a to b, degrees.
double signedAngle(const Vec2d& a, const Vec2d& b) {
  return std::atan2(a[0] * b[1] - a[1] * b[0], a | b) * 180 / M_PI;
}

}  // namespace

TEST_CASE("cyclic armholes share one normal across each underarm, slide along the shoulder seams, and tear nothing",
          "[fold][slow]") {
  const std::string dir = test::tempFolder("multi_chunk_shirt");
  REQUIRE(writeExportedGarment(makeShirt(), dir).ok());
  JobLoadResult jr = loadJob(dir + "/shirt.json");
  INFO(jr.status.message);
  REQUIRE(jr.status.ok());
  ApplyOptions keepSupport;
  keepSupport.keepFabricSupport = true;  // the tear check below reads the meshes' supports
  const PreparedFabric pf = prepareFabric(jr.job, keepSupport);
  INFO(pf.status.message);
  REQUIRE(pf.status.ok());
  const Garment& g = pf.garment;  // refined near seams: the seamlines index its vertices
  int armholes = 0, shared = 0, along = 0;
  for (const auto& op : pf.sewing.operations) {
    for (int s = 0; s < op.seamline.sideCount; ++s) {
      const auto& side = op.seamline.sides[s];
      const int chunks = static_cast<int>(side.chunkStart.size()) - 1;
      if (chunks < 2) continue;
      ++armholes;
      for (int c = 0; c < chunks; ++c) {
        // Chunk c's last vertex and the next chunk's first (cyclically): one point in 3D.
        const int i = side.segmentStart[side.chunkStart[c + 1] - 1] + 1;
        const int j = side.segmentStart[side.chunkStart[(c + 1) % chunks]];
        const Piece& pi = g.pieces[side.vertexPiece[i]];
        const Piece& pj = g.pieces[side.vertexPiece[j]];
        const Vec3d wi = pi.mesh.point(VertexHandle(side.vertexMesh[i]));
        REQUIRE((wi - pj.mesh.point(VertexHandle(side.vertexMesh[j]))).norm() < 1e-6);
        const Vec2d di = awayAlongBoundary(pi, side.vertexMesh[i], side.vertexMesh[i - 1]);
        const Vec2d dj = awayAlongBoundary(pj, side.vertexMesh[j], side.vertexMesh[j + 1]);
        const double ai = signedAngle(di, side.normals[i]), aj = signedAngle(dj, side.normals[j]);
        INFO(op.name << " side " << s << " transition " << c << " at (" << wi[0] << ", " << wi[1] << ", " << wi[2]
                     << "): normals at " << ai << " and " << aj << " degrees from the earlier seam");
        const bool pinnedBoth = (side.pinned[i] - side.normals[i]).norm() < 1e-9 && (side.pinned[j] - side.normals[j]).norm() < 1e-9;
        if (wi[1] < 500) {
          // Both normals fixed for the optimisation: the shared normal is kept.
          CHECK(pinnedBoth);
          // Underarm (~430 mm up; shoulders ~610 mm): a shallow junction. One world
          // direction: the two normals' world images are the two tangent planes'
          // projections of one vector, closer together than the chunks' own normals are.
          const std::vector<Vec2d> own = seamline::averagedNormals(side);
          const Vec2d natI = own[i], natJ = own[j];
          const double sharedAngle = degrees(worldDirection(pi, side.vertexMesh[i], side.normals[i]),
                                             worldDirection(pj, side.vertexMesh[j], side.normals[j]));
          const double ownAngle = degrees(worldDirection(pi, side.vertexMesh[i], natI), worldDirection(pj, side.vertexMesh[j], natJ));
          INFO("world angle between the normals " << sharedAngle << " deg, between the chunks' own " << ownAngle);
          // Measured 32 against 43 and 35 against 46 degrees at the two armpits.
          CHECK(sharedAngle < 0.8 * ownAngle);
          // Not turned onto the side seam's line.
          CHECK(std::min(std::abs(ai), 180 - std::abs(ai)) > 20.0);
          ++shared;
        } else if (pinnedBoth) {
          // Shoulder point, closer to square: along the earlier seam on both pieces, the
          // same signed angle from it on each (R takes one to the other, Fig. 10). (Where
          // the two chunks' own normals point to opposite sides of the earlier seam's line
          // there is no normal to share, and each end keeps its pin along the seam, if any.)
          CHECK(std::min(std::abs(ai), 180 - std::abs(ai)) < 1e-6);
          CHECK(std::abs(std::remainder(ai - aj, 360.0)) < 1e-6);
          ++along;
        }
      }
    }
  }
  CHECK(armholes == 4);  // two armholes, two sides each
  CHECK(shared == 4);     // both underarms, body and sleeve
  WARN("shoulder transitions sharing a normal along the earlier seam: " << along << " of 4");

  // No tears at the junctions: the folds map neighbouring fabric nodes to neighbouring
  // places. A fabric edge whose two nodes end on one piece lies there at most a few times
  // its cut length (a fold turns it, never stretches it). Where a capture stopped inside
  // an allowance (an end extension cut short at the sleeve's underarm, the armhole's
  // capture short of the corner the sleeve-top seam turned under at the shoulder point),
  // neighbours 0.1 mm apart were sent 6-40 mm and a layer apart: 174 such triangles.
  int torn = 0;
  double worst = 0;
  for (const FabricMesh& fm : pf.fabric) {
    auto where = [&](int n) {
      const NodeSupport& s = fm.support[n];
      const Piece& p = g.pieces[s.piece];
      Vec2d q(0, 0);
      int k = 0;
      for (auto v : p.mesh.fv_range(FaceHandle(s.triangle))) q += s.bary[k++] * p.pattern(v);
      return q;
    };
    for (const auto& t : fm.triangles)
      for (int e = 0; e < 3; ++e) {
        const int a = t[e], b = t[(e + 1) % 3];
        if (fm.support[a].piece != fm.support[b].piece) continue;
        const double cut = (fm.positions[a] - fm.positions[b]).norm(), folded = (where(a) - where(b)).norm();
        worst = std::max(worst, folded - 5 * cut);
        if (folded > 5 * cut + 3.0) ++torn;
      }
  }
  INFO("fabric edges stretched by the folds: " << torn << ", worst " << worst << " mm beyond 5 x their cut length");
  CHECK(torn == 0);
  std::filesystem::remove_all(dir);
}
