#include "trueseams/lift/support_refinement.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "trueseams/garment/seam_detection.h"
#include "trueseams/util/error.h"
#include "trueseams/util/segment_grid.h"

namespace trueseams {
namespace lift {

namespace {

struct BandSegment {
  Vec2d a, b;
  Vec2d lo, hi;  // bounding box
  double distance;
};

double pointSegmentDistance(const Vec2d& p, const Vec2d& a, const Vec2d& b) {
  const Vec2d ab = b - a;
  const double l2 = ab.sqrnorm();
  double t = l2 > 0 ? OpenMesh::dot(p - a, ab) / l2 : 0.0;
  t = std::max(0.0, std::min(1.0, t));
  return (p - (a + t * ab)).norm();
}

double segmentSegmentDistance(const Vec2d& p, const Vec2d& q, const Vec2d& a, const Vec2d& b) {
  const double d1 = orient2d(p, q, a), d2 = orient2d(p, q, b);
  const double d3 = orient2d(a, b, p), d4 = orient2d(a, b, q);
  if (((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0)))
    return 0.0;
  return std::min({pointSegmentDistance(p, a, b), pointSegmentDistance(q, a, b),
                   pointSegmentDistance(a, p, q), pointSegmentDistance(b, p, q)});
}

double boxDistance(const Vec2d& lo1, const Vec2d& hi1, const Vec2d& lo2, const Vec2d& hi2) {
  const double dx = std::max({0.0, lo2[0] - hi1[0], lo1[0] - hi2[0]});
  const double dy = std::max({0.0, lo2[1] - hi1[1], lo1[1] - hi2[1]});
  return std::sqrt(dx * dx + dy * dy);
}

/// One piece's band segments in a grid (owner: index into `segs`), and the largest band
/// distance among them: an edge asks only the segments near it (a piece with many seams
/// has thousands, most of them far away).
struct BandGrid {
  const std::vector<BandSegment>* segs = nullptr;
  SegmentGrid grid;
  double maxDistance = 0;
};

BandGrid bandGrid(const std::vector<BandSegment>& segs) {
  BandGrid g;
  g.segs = &segs;
  std::vector<SegmentGrid::Seg> filed;
  double meanLength = 0;
  for (size_t k = 0; k < segs.size(); ++k) {
    filed.push_back({segs[k].a, segs[k].b, static_cast<int>(k)});
    g.maxDistance = std::max(g.maxDistance, segs[k].distance);
    meanLength += (segs[k].b - segs[k].a).norm();
  }
  if (!segs.empty()) g.grid.build(std::move(filed), std::max(2 * meanLength / segs.size(), 1e-9));
  return g;
}

/// True when some band makes an edge of length `len` (pattern p–q) too long.
bool tooLongForBands(const BandGrid& bands, const Vec2d& p, const Vec2d& q, double len,
                     const SupportRefinementOptions& o) {
  if (len <= o.targetEdgeLength) return false;
  const Vec2d lo(std::min(p[0], q[0]), std::min(p[1], q[1]));
  const Vec2d hi(std::max(p[0], q[0]), std::max(p[1], q[1]));
  // Allowed length grows with distance beyond the band: a segment farther than its
  // distance + (len − target) / grading allows this edge, so only those nearer are asked
  // (within that reach of the edge, so within reach + |pq| / 2 of its midpoint).
  const double reach = bands.maxDistance + (o.grading > 0 ? (len - o.targetEdgeLength) / o.grading : 0.0);
  bool tooLong = false;
  const double half = 0.5 * (q - p).norm();
  bands.grid.visit(0.5 * (p + q), reach + half, [&](const SegmentGrid::Seg& sg, double fromMid, double) {
    if (tooLong) return;
    const BandSegment& s = (*bands.segs)[sg.owner];
    auto allowed = [&](double dist) {
      if (dist <= s.distance) return o.targetEdgeLength;
      if (o.grading <= 0) return std::numeric_limits<double>::infinity();
      return o.targetEdgeLength + o.grading * (dist - s.distance);
    };
    // A lower bound on the distance gives a lower bound on the allowed length, enough to
    // skip most segments: first the one the grid gives for free (the segment's distance
    // from the midpoint less half the edge, a little less for rounding), then the boxes'.
    if (allowed(fromMid - half - 1e-9 * (fromMid + half)) >= len) return;
    if (allowed(boxDistance(lo, hi, s.lo, s.hi)) >= len) return;
    tooLong = allowed(segmentSegmentDistance(p, q, s.a, s.b)) < len;
  });
  return tooLong;
}

/// True when segment p–q comes within some band's distance of its polyline. Only the band
/// segments within the largest distance of the edge are asked (the 5 mm sweatshirt's
/// report statistic asked each of a piece's thousands for each of its edges: a third of its
/// support refinement).
bool inAnyBand(const BandGrid& bands, const Vec2d& p, const Vec2d& q) {
  const Vec2d lo(std::min(p[0], q[0]), std::min(p[1], q[1]));
  const Vec2d hi(std::max(p[0], q[0]), std::max(p[1], q[1]));
  // A segment within its distance of p–q has a point within that and |pq| / 2 of its
  // midpoint (with room for rounding: more are asked, none is missed).
  const double radius = (bands.maxDistance + 0.5 * (q - p).norm()) * (1 + 1e-9) + 1e-300;
  bool in = false;
  bands.grid.visit(0.5 * (p + q), radius, [&](const SegmentGrid::Seg& sg, double, double) {
    const BandSegment& s = (*bands.segs)[sg.owner];
    in = in || (boxDistance(lo, hi, s.lo, s.hi) <= s.distance && segmentSegmentDistance(p, q, s.a, s.b) <= s.distance);
  });
  return in;
}

long long edgeKey(int a, int b) {
  if (a > b) std::swap(a, b);
  return (static_cast<long long>(a) << 32) | static_cast<unsigned>(b);
}

struct Instance {
  int piece;
  EdgeHandle edge;
};

struct KeyedInstance {
  long long key;  ///< edgeKey of the edge's world ids
  Instance inst;
};

bool byKey(const KeyedInstance& x, const KeyedInstance& y) { return x.key < y.key; }



/// Vertex normals of an unrefined garment, per piece and vertex: the incident faces'
/// cross products summed, over every piece sharing a world id (so that a seam edge bends
/// the same way from both sides), normalised ((0, 0, 0) where they cancel). Plain arrays,
/// so that refinement and its replay on another drape sum in the same order, to the bit.
std::vector<std::vector<Vec3d>> vertexNormals(const std::vector<std::vector<Vec3d>>& positions,
                                              const std::vector<std::vector<std::array<int, 3>>>& faces,
                                              const std::vector<std::vector<int>>& worldIds) {
  const size_t np = positions.size();
  std::vector<std::vector<Vec3d>> local(np);
  int ids = 0;  // world ids are dense from 0 (a garment's welded vertices): an array, not a hash
  for (const auto& w : worldIds)
    for (int id : w) ids = std::max(ids, id + 1);
  std::vector<Vec3d> world(static_cast<size_t>(ids), Vec3d(0, 0, 0));
  for (size_t p = 0; p < np; ++p) {
    auto& ln = local[p];
    ln.assign(positions[p].size(), Vec3d(0, 0, 0));
    for (const auto& t : faces[p]) {
      const Vec3d n = OpenMesh::cross(positions[p][t[1]] - positions[p][t[0]], positions[p][t[2]] - positions[p][t[0]]);
      for (int i = 0; i < 3; ++i) ln[t[i]] += n;
    }
    for (size_t v = 0; v < ln.size(); ++v)
      if (worldIds[p][v] >= 0) world[static_cast<size_t>(worldIds[p][v])] += ln[v];
  }
  for (size_t p = 0; p < np; ++p)
    for (size_t v = 0; v < local[p].size(); ++v) {
      const int id = worldIds[p][v];
      Vec3d n = id >= 0 ? world[id] : local[p][v];
      const double l = n.norm();
      local[p][v] = l > 0 ? Vec3d(n / l) : Vec3d(0, 0, 0);
    }
  return local;
}

/// A garment's faces (per piece, in mesh order, face-vertex order) and world ids (per
/// piece, per vertex): what vertexNormals reads besides the positions.
void meshArrays(const Garment& g, std::vector<std::vector<std::array<int, 3>>>& faces, std::vector<std::vector<int>>& ids) {
  const size_t np = g.pieces.size();
  faces.assign(np, {});
  ids.assign(np, {});
  for (size_t p = 0; p < np; ++p) {
    const TriMesh& m = g.pieces[p].mesh;
    faces[p].reserve(m.n_faces());
    for (auto f : m.faces()) {
      std::array<int, 3> t{};
      int k = 0;
      for (auto v : m.fv_range(f)) t[k++] = v.idx();
      faces[p].push_back(t);
    }
    ids[p].reserve(m.n_vertices());
    for (auto v : m.vertices()) ids[p].push_back(g.pieces[p].worldId(v));
  }
}

/// vertexNormals of a garment as it is.
std::vector<std::vector<Vec3d>> vertexNormals(const Garment& g) {
  std::vector<std::vector<Vec3d>> positions(g.pieces.size());
  for (size_t p = 0; p < g.pieces.size(); ++p)
    for (auto v : g.pieces[p].mesh.vertices()) positions[p].push_back(g.pieces[p].mesh.point(v));
  std::vector<std::vector<std::array<int, 3>>> faces;
  std::vector<std::vector<int>> ids;
  meshArrays(g, faces, ids);
  return vertexNormals(positions, faces, ids);
}

/// A new vertex on edge a-b whose ends have unit normals na, nb.
struct SplitPoint {
  Vec3d position;  ///< the midpoint of the PN triangles' cubic edge curve, normal part only
  Vec3d normal;    ///< PN's quadratic normal there, unit; (0, 0, 0) where na = -nb
};

/// Where a split puts its vertex, and the normal later rounds take there. The normal is the
/// edge curve's own, not one summed over the refined faces: those follow the facets the
/// earlier rounds made, and at a cone of the drape (a flat-packed shirt's armpit, where the
/// faces around one vertex turn through more than a half sphere) each round's bulges
/// bent the next round's normals further, until refined triangles faced 160° away from
/// the field (the shirt meshed at 33-48 mm: 130-455 crossing pairs at an armpit).
SplitPoint splitPoint(const Vec3d& a, const Vec3d& b, const Vec3d& na, const Vec3d& nb, bool smooth) {
  const Vec3d mid = 0.5 * (a + b);
  SplitPoint s{mid, Vec3d(0, 0, 0)};
  Vec3d n = na + nb;
  const double nl = n.norm();
  if (!(nl > 1e-6)) return s;  // opposite normals: a fold back onto itself, keep linear
  n /= nl;
  s.normal = n;
  if (!smooth) return s;
  // Cubic Bezier with control points (2a + b - ((b-a).n_a) n_a)/3 and its mirror: its
  // midpoint is mid - ((b-a).n_a n_a + (a-b).n_b n_b)/8.
  const Vec3d pn = mid - (OpenMesh::dot(b - a, na) * na + OpenMesh::dot(a - b, nb) * nb) / 8.0;
  s.position = mid + OpenMesh::dot(pn - mid, n) * n;
  // PN's quadratic normal at the edge's middle: (n_a + n_110 + n_b)/4, n_110 the ends' sum
  // mirrored in the plane normal to the edge, unit (Vlachos et al. 2001).
  const Vec3d e = b - a;
  const double ee = OpenMesh::dot(e, e);
  if (ee > 0) {
    Vec3d n110 = na + nb - (2 * OpenMesh::dot(e, na + nb) / ee) * e;
    const double l = n110.norm();
    if (l > 0) {
      const Vec3d q = 0.25 * (na + n110 / l + nb);
      if (q.norm() > 1e-12) s.normal = q / q.norm();
    }
  }
  return s;
}

}  // namespace

SupportRefinementResult refineSupports(Garment& garmentInOut, const std::vector<RefinementBand>& bands,
                                       const SupportRefinementOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  SupportRefinementResult r;
  if (!(o.targetEdgeLength > 0) || !(o.grading >= 0) || o.maxRounds < 1) {
    r.status = Status::failure(ExitCode::BadInput,
                               "support refinement: targetEdgeLength must be > 0, grading >= 0, "
                               "maxRounds >= 1");
    return r;
  }
  const int np = static_cast<int>(garmentInOut.pieces.size());
  std::vector<std::vector<BandSegment>> segs(np);
  std::vector<std::pair<int, int>> bandEnds;  // original start / end vertex per band
  for (size_t b = 0; b < bands.size(); ++b) {
    const auto& band = bands[b];
    const auto& rg = band.range;
    const std::string where = "support refinement: band " + std::to_string(b) + ": ";
    if (rg.piece < 0 || rg.piece >= np) {
      r.status = Status::failure(ExitCode::BadInput, where + "piece " + std::to_string(rg.piece) +
                                                         " does not exist");
      return r;
    }
    const Piece& piece = garmentInOut.pieces[rg.piece];
    if (rg.loop < 0 || rg.loop >= int(piece.boundary.size()) || rg.start < 0 ||
        rg.start >= int(piece.boundary[rg.loop].vertices.size()) || rg.segments < 1 ||
        rg.segments > int(piece.boundary[rg.loop].vertices.size())) {
      r.status = Status::failure(ExitCode::BadInput,
                                 where + "range does not index a boundary loop of piece '" +
                                     piece.name + "'");
      return r;
    }
    if (!(band.distance >= 0) || !std::isfinite(band.distance)) {
      r.status = Status::failure(ExitCode::BadInput, where + "distance must be finite and >= 0");
      return r;
    }
    const auto vs = rangeVertices(piece, rg);
    bandEnds.push_back({vs.front(), vs.back()});
    for (size_t k = 0; k + 1 < vs.size(); ++k) {
      BandSegment s;
      s.a = piece.pattern(vs[k]);
      s.b = piece.pattern(vs[k + 1]);
      s.lo = Vec2d(std::min(s.a[0], s.b[0]), std::min(s.a[1], s.b[1]));
      s.hi = Vec2d(std::max(s.a[0], s.b[0]), std::max(s.a[1], s.b[1]));
      s.distance = band.distance;
      segs[rg.piece].push_back(s);
    }
  }

  Garment g = garmentInOut;  // work on a copy: a failure leaves the input untouched
  int nextId = 0;
  for (const auto& piece : g.pieces) {
    r.verticesBefore += int(piece.mesh.n_vertices());
    r.trianglesBefore += int(piece.mesh.n_faces());
    for (auto v : piece.mesh.vertices()) nextId = std::max(nextId, piece.worldId(v) + 1);
  }
  std::vector<int> originalVertices(np);
  for (int p = 0; p < np; ++p) originalVertices[p] = int(g.pieces[p].mesh.n_vertices());

  auto edgeLengths = [&](const Piece& piece, EdgeHandle e, double* l2, double* l3) {
    const auto h = piece.mesh.halfedge_handle(e, 0);
    const auto a = piece.mesh.from_vertex_handle(h), b = piece.mesh.to_vertex_handle(h);
    *l2 = (piece.pattern(a) - piece.pattern(b)).norm();
    *l3 = (piece.mesh.point(a) - piece.mesh.point(b)).norm();
  };

  // Old vertices never move and a split only replaces the edges around its new vertex, so
  // an edge that was short enough stays so: after the first round only edges touching a
  // vertex of the previous round need a look (vertices are appended, so "new" is an index).
  std::vector<int> freshFrom(np, 0);
  auto isFresh = [&](int p, EdgeHandle e) {
    const auto& m = g.pieces[p].mesh;
    const auto h = m.halfedge_handle(e, 0);
    return m.from_vertex_handle(h).idx() >= freshFrom[p] || m.to_vertex_handle(h).idx() >= freshFrom[p];
  };
  std::vector<BandGrid> grids;
  for (int p = 0; p < np; ++p) grids.push_back(bandGrid(segs[p]));
  // Per piece and vertex, the normal the edge curves start from (new vertices append theirs).
  std::vector<std::vector<Vec3d>> normal = vertexNormals(g);
  bool converged = false;
  for (int round = 0; round < o.maxRounds; ++round) {
    // Surface edges by world id pair: the copies of one seam edge on every piece, sorted by
    // the pair (stable: pieces, then edges, ascending within one), a run per surface edge.
    // (A hash map of vectors here took 4 % of a whole skirt's apply.)
    std::vector<KeyedInstance> byWorld;
    for (int p = 0; p < np; ++p) {
      const Piece& piece = g.pieces[p];
      for (auto e : piece.mesh.edges()) {
        if (!isFresh(p, e)) continue;
        const auto h = piece.mesh.halfedge_handle(e, 0);
        const int a = piece.worldId(piece.mesh.from_vertex_handle(h));
        const int b = piece.worldId(piece.mesh.to_vertex_handle(h));
        if (a >= 0 && b >= 0) byWorld.push_back({edgeKey(a, b), {p, e}});
      }
    }
    std::stable_sort(byWorld.begin(), byWorld.end(), byKey);
    std::vector<char> taken(byWorld.size(), 0);  // per run, at its first entry
    struct Group {
      std::vector<Instance> inst;
      double length;
      Vec3d world, normal;
    };
    std::vector<Group> groups;
    for (int p = 0; p < np; ++p) {
      if (segs[p].empty()) continue;
      const Piece& piece = g.pieces[p];
      for (auto e : piece.mesh.edges()) {
        if (!isFresh(p, e)) continue;
        double l2, l3;
        edgeLengths(piece, e, &l2, &l3);
        const auto h = piece.mesh.halfedge_handle(e, 0);
        const auto va = piece.mesh.from_vertex_handle(h), vb = piece.mesh.to_vertex_handle(h);
        if (!tooLongForBands(grids[p], piece.pattern(va), piece.pattern(vb), std::max(l2, l3), o))
          continue;
        const int a = piece.worldId(va), b = piece.worldId(vb);
        Group grp;
        if (a >= 0 && b >= 0) {
          const long long key = edgeKey(a, b);
          const auto run = std::equal_range(byWorld.begin(), byWorld.end(), KeyedInstance{key, {}}, byKey);
          char& done = taken[static_cast<size_t>(run.first - byWorld.begin())];
          if (done) continue;
          done = 1;
          for (auto it = run.first; it != run.second; ++it) grp.inst.push_back(it->inst);
        } else {
          grp.inst = {{p, e}};
        }
        grp.length = 0;
        for (const auto& in : grp.inst) {
          double m2, m3;
          edgeLengths(g.pieces[in.piece], in.edge, &m2, &m3);
          grp.length = std::max({grp.length, m2, m3});
        }
        groups.push_back(std::move(grp));
      }
    }
    if (groups.empty()) {
      converged = true;
      break;
    }
    r.rounds = round + 1;
    for (auto& grp : groups) {  // from the round's starting state
      const int p = grp.inst[0].piece;
      const TriMesh& m = g.pieces[p].mesh;
      const auto h0 = m.halfedge_handle(grp.inst[0].edge, 0);
      const VertexHandle a = m.from_vertex_handle(h0), b = m.to_vertex_handle(h0);
      const SplitPoint sp = splitPoint(m.point(a), m.point(b), normal[p][a.idx()], normal[p][b.idx()], o.smooth);
      grp.world = sp.position;
      grp.normal = sp.normal;
    }
    std::stable_sort(groups.begin(), groups.end(),
                     [](const Group& x, const Group& y) { return x.length > y.length; });
    for (int p = 0; p < np; ++p) freshFrom[p] = int(g.pieces[p].mesh.n_vertices());
    auto& recorded = r.record.rounds.emplace_back();
    recorded.reserve(groups.size());
    for (const auto& grp : groups) {
      const int id = nextId++;
      auto& rg = recorded.emplace_back();
      for (const auto& in : grp.inst) {
        Piece& piece = g.pieces[in.piece];
        const auto h = piece.mesh.halfedge_handle(in.edge, 0);
        rg.push_back({in.piece, piece.mesh.from_vertex_handle(h).idx(), piece.mesh.to_vertex_handle(h).idx()});
        const Vec2d uv = 0.5 * (piece.pattern(piece.mesh.from_vertex_handle(h)) +
                                piece.pattern(piece.mesh.to_vertex_handle(h)));
        const VertexHandle v = piece.addVertex(grp.world, uv);
        TRUESEAMS_ASSERT(normal[in.piece].size() == static_cast<size_t>(v.idx()), "one normal per refined vertex");
        normal[in.piece].push_back(grp.normal);
        piece.setWorldId(v, id);
        piece.mesh.split_edge(in.edge, v);
        ++r.splits;
      }
    }
  }
  if (!converged) {
    r.status = Status::failure(ExitCode::NotConverged,
                               "support refinement: edges still longer than the target after " +
                                   std::to_string(o.maxRounds) + " rounds");
    r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return r;
  }

  {
    // detectSeams appends its warnings; the input's were already reported once, and
    // splitting only repeats them with larger counts.
    const auto warnings = g.warnings;
    detectSeams(g);
    g.warnings = warnings;
  }
  r.minAngleDegrees = 180;
  for (int p = 0; p < np; ++p) {
    const Piece& piece = g.pieces[p];
    r.verticesAfter += int(piece.mesh.n_vertices());
    r.trianglesAfter += int(piece.mesh.n_faces());
    for (auto e : piece.mesh.edges()) {
      if (segs[p].empty()) break;
      const auto h = piece.mesh.halfedge_handle(e, 0);
      const auto va = piece.mesh.from_vertex_handle(h), vb = piece.mesh.to_vertex_handle(h);
      if (!inAnyBand(grids[p], piece.pattern(va), piece.pattern(vb))) continue;
      double l2, l3;
      edgeLengths(piece, e, &l2, &l3);
      r.maxBandEdgeLength = std::max({r.maxBandEdgeLength, l2, l3});
    }
    for (auto f : piece.mesh.faces()) {
      Vec2d c[3];
      int k = 0;
      bool refined = false;
      for (auto v : piece.mesh.fv_range(f)) {
        c[k++] = piece.pattern(v);
        refined |= v.idx() >= originalVertices[p];
      }
      if (!refined) continue;
      for (int i = 0; i < 3; ++i) {
        const Vec2d u = c[(i + 1) % 3] - c[i], w = c[(i + 2) % 3] - c[i];
        const double ang = std::atan2(std::abs(orient2d(Vec2d(0, 0), u, w)), OpenMesh::dot(u, w));
        r.minAngleDegrees = std::min(r.minAngleDegrees, ang * 180 / M_PI);
      }
    }
  }
  // The bands' ranges in the refined loops: old vertices keep their indices, so find the
  // start vertex again and walk the loop to the end vertex.
  for (size_t b = 0; b < bands.size(); ++b) {
    const auto& rg = bands[b].range;
    const Piece& piece = g.pieces[rg.piece];
    const int wasLoopSize = int(garmentInOut.pieces[rg.piece].boundary[rg.loop].vertices.size());
    BoundaryRange out = rg;
    for (size_t l = 0; l < piece.boundary.size(); ++l) {
      const auto& vs = piece.boundary[l].vertices;
      auto it = std::find(vs.begin(), vs.end(), bandEnds[b].first);
      if (it == vs.end()) continue;
      out.loop = int(l);
      out.start = int(it - vs.begin());
      if (rg.segments == wasLoopSize) {
        out.segments = int(vs.size());
      } else {
        int k = 0;
        const int n = int(vs.size());
        while (k < n && vs[(out.start + k) % n] != bandEnds[b].second) ++k;
        out.segments = k;
      }
      break;
    }
    r.refinedBands.push_back(out);
  }
  garmentInOut = std::move(g);
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

ReplayedRefinement replayRefinement(const Garment& unrefined, const RefinementRecord& record,
                                     const SupportRefinementOptions& options) {
  const RefinementReplay replay = prepareReplay(unrefined, record);
  if (!replay.status.ok()) {
    ReplayedRefinement r;
    r.status = replay.status;
    return r;
  }
  return replayOn(replay, unrefined, options);
}

RefinementReplay prepareReplay(const Garment& unrefined, const RefinementRecord& record) {
  RefinementReplay r;
  Garment g = unrefined;
  const int np = static_cast<int>(g.pieces.size());
  for (const auto& piece : g.pieces) r.unrefinedVertices.push_back(static_cast<int>(piece.mesh.n_vertices()));
  // New world ids as refineSupports numbers them: the normals of later rounds merge by id.
  int nextId = 0;
  for (const auto& piece : g.pieces)
    for (auto v : piece.mesh.vertices()) nextId = std::max(nextId, piece.worldId(v) + 1);
  meshArrays(g, r.faces, r.worldIds);
  for (size_t round = 0; round < record.rounds.size(); ++round) {
    const auto& groups = record.rounds[round];
    RefinementReplay::Round& out = r.rounds.emplace_back();
    std::vector<std::vector<HalfedgeHandle>> halfedges(groups.size());
    for (size_t k = 0; k < groups.size(); ++k)
      for (const auto& sp : groups[k]) {
        const TriMesh* m = sp.piece >= 0 && sp.piece < np ? &g.pieces[sp.piece].mesh : nullptr;
        const int nv = m ? int(m->n_vertices()) : 0;
        const HalfedgeHandle h = m && sp.from >= 0 && sp.from < nv && sp.to >= 0 && sp.to < nv
                                     ? m->find_halfedge(VertexHandle(sp.from), VertexHandle(sp.to))
                                     : HalfedgeHandle();
        if (!h.is_valid()) {
          r.status = Status::failure(ExitCode::BadInput, "support refinement replay: round " + std::to_string(round + 1) +
                                                             ": no edge " + std::to_string(sp.from) + "-" +
                                                             std::to_string(sp.to) + " on piece " + std::to_string(sp.piece) +
                                                             " (not the garment that was refined)");
          return r;
        }
        halfedges[k].push_back(h);
      }
    for (size_t k = 0; k < groups.size(); ++k) {
      if (groups[k].empty()) continue;
      RefinementReplay::Round::Group& grp = out.groups.emplace_back();
      grp.piece = groups[k][0].piece;
      grp.a = groups[k][0].from;
      grp.b = groups[k][0].to;
      const int id = nextId++;
      for (size_t i = 0; i < groups[k].size(); ++i) {
        Piece& piece = g.pieces[groups[k][i].piece];
        const Vec2d uv = 0.5 * (piece.pattern(VertexHandle(groups[k][i].from)) + piece.pattern(VertexHandle(groups[k][i].to)));
        const VertexHandle v = piece.addVertex(Vec3d(0, 0, 0), uv);
        piece.setWorldId(v, id);
        piece.mesh.split_edge(piece.mesh.edge_handle(halfedges[k][i]), v);
        grp.pieces.push_back(groups[k][i].piece);
      }
    }
  }
  return r;
}

ReplayedRefinement replayOn(const RefinementReplay& replay, const Garment& drape, const SupportRefinementOptions& options) {
  ReplayedRefinement r;
  const int np = static_cast<int>(drape.pieces.size());
  if (np != static_cast<int>(replay.unrefinedVertices.size())) {
    r.status = Status::failure(ExitCode::BadInput, "support refinement replay: the drape has " + std::to_string(np) +
                                                       " pieces, the refined garment " +
                                                       std::to_string(replay.unrefinedVertices.size()));
    return r;
  }
  std::vector<std::vector<Vec3d>>& pos = r.positions;
  pos.resize(np);
  for (int p = 0; p < np; ++p) {
    const TriMesh& m = drape.pieces[p].mesh;
    if (static_cast<int>(m.n_vertices()) != replay.unrefinedVertices[p]) {
      r.status = Status::failure(ExitCode::BadInput, "support refinement replay: piece " + std::to_string(p) + " has " +
                                                         std::to_string(m.n_vertices()) + " vertices, the refined garment's " +
                                                         std::to_string(replay.unrefinedVertices[p]));
      pos.clear();
      return r;
    }
    for (auto v : m.vertices()) pos[p].push_back(m.point(v));
  }
  // The normals refineSupports starts from, by the same function, and each round's new
  // vertices from the round's starting state by the same one: the same bits.
  std::vector<std::vector<Vec3d>> normal = vertexNormals(pos, replay.faces, replay.worldIds);
  std::vector<SplitPoint> fresh;
  for (const auto& round : replay.rounds) {
    fresh.clear();
    for (const auto& grp : round.groups)
      fresh.push_back(splitPoint(pos[grp.piece][grp.a], pos[grp.piece][grp.b], normal[grp.piece][grp.a],
                                 normal[grp.piece][grp.b], options.smooth));
    for (size_t k = 0; k < round.groups.size(); ++k)
      for (int piece : round.groups[k].pieces) {
        pos[piece].push_back(fresh[k].position);
        normal[piece].push_back(fresh[k].normal);
      }
  }
  return r;
}

}  // namespace lift
}  // namespace trueseams
