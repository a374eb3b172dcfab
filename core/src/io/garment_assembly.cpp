#include "trueseams/io/garment_assembly.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <unordered_map>

#include <OpenMesh/Core/System/omstream.hh>

#include "trueseams/garment/seam_detection.h"
#include "trueseams/util/error.h"

namespace trueseams::io {
namespace {

struct UnionFind {
  std::vector<int> parent;
  explicit UnionFind(size_t n) : parent(n) {
    for (size_t i = 0; i < n; ++i) parent[i] = static_cast<int>(i);
  }
  int find(int x) {
    while (parent[x] != x) {
      parent[x] = parent[parent[x]];
      x = parent[x];
    }
    return x;
  }
  // Keeps the smaller index as root, so roots are the first element of each set.
  void unite(int a, int b) {
    a = find(a);
    b = find(b);
    if (a == b) return;
    if (a < b) parent[b] = a; else parent[a] = b;
  }
};

// Dense ids for (v, key) pairs, with a short chain per v (a vertex rarely has more than
// a few texture coordinates), which is much faster than hashing pairs.
class PairTable {
 public:
  explicit PairTable(size_t nv) : head_(nv, -1) {}
  int get(int v, int key) {
    for (int n = head_[v]; n >= 0; n = nodes_[n].next)
      if (nodes_[n].key == key) return nodes_[n].id;
    const int id = static_cast<int>(nodes_.size());
    nodes_.push_back({key, id, head_[v]});
    head_[v] = id;
    return id;
  }
  size_t size() const { return nodes_.size(); }

 private:
  struct Node { int key, id, next; };
  std::vector<int> head_;
  std::vector<Node> nodes_;
};

// Silences OpenMesh's complaints ("complex edge") while we add faces we check ourselves.
class OmerrMute {
 public:
  OmerrMute() : was_(omerr().is_enabled()) { omerr().disable(); }
  ~OmerrMute() { if (was_) omerr().enable(); }
 private:
  bool was_;
};

struct CellKey {
  int64_t x, y, z;
  bool operator==(const CellKey& o) const { return x == o.x && y == o.y && z == o.z; }
};
struct CellHash {
  size_t operator()(const CellKey& k) const {
    // Unsigned arithmetic: wrapping is intended here, not undefined.
    return static_cast<size_t>(static_cast<uint64_t>(k.x) * 73856093u ^ static_cast<uint64_t>(k.y) * 19349663u ^
                               static_cast<uint64_t>(k.z) * 83492791u);
  }
};

bool finite3(const Vec3d& p) { return std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]); }
bool finite2(const Vec2d& p) { return std::isfinite(p[0]) && std::isfinite(p[1]); }

// Grid cell of a coordinate, clamped so that far-out points share the edge cells rather
// than overflow (the distance test, not the cell, decides what is sewn).
int64_t cellOf(double x, double cell) {
  const double q = std::floor(x / cell);
  constexpr double kLimit = 4.0e18;
  if (!(q > -kLimit)) return static_cast<int64_t>(-kLimit);
  if (!(q < kLimit)) return static_cast<int64_t>(kLimit);
  return static_cast<int64_t>(q);
}

}  // namespace

const char* layoutName(GarmentLayout layout) {
  switch (layout) {
    case GarmentLayout::Auto: return "auto";
    case GarmentLayout::Welded: return "welded";
    case GarmentLayout::Pieces: return "pieces";
  }
  return "auto";
}

GarmentSoup soupFromObj(const ObjData& obj, const std::string& source) {
  GarmentSoup s;
  s.source = source;
  s.positions = obj.v;
  s.texcoords = obj.vt;
  s.faceV.reserve(obj.faces.size());
  s.faceVt.reserve(obj.faces.size());
  s.faceSource.reserve(obj.faces.size());
  for (const ObjFace& f : obj.faces) {
    s.faceV.push_back(f.v);
    s.faceVt.push_back(f.vt);
    s.faceSource.push_back(f.line);
  }
  // The first of g, o, usemtl that splits the faces into several sets names the pieces;
  // failing that, the first one present names the single set.
  auto distinct = [&](int ObjFace::*field) {
    int first = -2;
    for (const ObjFace& f : obj.faces) {
      if (first == -2) first = f.*field;
      else if (f.*field != first) return 2;
    }
    return (first >= 0) ? 1 : 0;
  };
  int ObjFace::*fields[3] = {&ObjFace::group, &ObjFace::object, &ObjFace::material};
  const std::vector<std::string>* names[3] = {&obj.groups, &obj.objects, &obj.materials};
  int chosen = -1;
  for (int k = 0; k < 3 && chosen < 0; ++k) if (distinct(fields[k]) == 2) chosen = k;
  for (int k = 0; k < 3 && chosen < 0; ++k) if (distinct(fields[k]) == 1) chosen = k;
  if (chosen >= 0) {
    s.groupNames = *names[chosen];
    s.faceGroup.reserve(obj.faces.size());
    for (const ObjFace& f : obj.faces) s.faceGroup.push_back(f.*fields[chosen]);
  }
  return s;
}

GarmentSoup soupFromPly(const PlyData& ply, const std::string& source) {
  GarmentSoup s;
  s.source = source;
  s.faceSourceKind = "element 'face'";  // 0-based, as the PLY parser's messages count
  s.positions = ply.positions;
  s.faceV = ply.triangles;
  s.faceSource = ply.faceIndex;
  // Piece labels → groups.
  std::vector<int> label;
  if (!ply.facePiece.empty()) {
    label = ply.facePiece;
  } else if (!ply.vertexPiece.empty()) {
    label.reserve(ply.triangles.size());
    for (const auto& t : ply.triangles) label.push_back(ply.vertexPiece[t[0]]);
  }
  if (!label.empty()) {
    std::unordered_map<int, int> groupOf;
    s.faceGroup.reserve(label.size());
    for (int l : label) {
      auto it = groupOf.find(l);
      if (it == groupOf.end()) {
        it = groupOf.emplace(l, static_cast<int>(s.groupNames.size())).first;
        auto n = ply.pieceNames.find(l);
        s.groupNames.push_back(n != ply.pieceNames.end() ? n->second : "piece_" + std::to_string(l));
      }
      s.faceGroup.push_back(it->second);
    }
  }
  if (!ply.wedgeTexcoords.empty()) {
    // One vt per distinct (vertex, group, exact uv): corners that agree share it, so the
    // islands and seams come out as in an OBJ with shared vt indices.
    struct Node { int g; double u, w; int id, next; };
    std::vector<int> head(ply.positions.size(), -1);
    std::vector<Node> nodes;
    nodes.reserve(ply.positions.size() + ply.positions.size() / 8);
    s.faceVt.resize(ply.triangles.size());
    for (size_t f = 0; f < ply.triangles.size(); ++f) {
      const int g = s.faceGroup.empty() ? -1 : s.faceGroup[f];
      for (int k = 0; k < 3; ++k) {
        const int v = ply.triangles[f][k];
        const Vec2d& uv = ply.wedgeTexcoords[f][k];
        int id = -1;
        for (int n = head[v]; n >= 0; n = nodes[n].next)
          if (nodes[n].g == g && nodes[n].u == uv[0] && nodes[n].w == uv[1]) { id = nodes[n].id; break; }
        if (id < 0) {
          id = static_cast<int>(s.texcoords.size());
          s.texcoords.push_back(uv);
          nodes.push_back({g, uv[0], uv[1], id, head[v]});
          head[v] = static_cast<int>(nodes.size()) - 1;
        }
        s.faceVt[f][k] = id;
      }
    }
  } else if (!ply.vertexTexcoords.empty()) {
    s.texcoords = ply.vertexTexcoords;
    s.faceVt = ply.triangles;
  } else {
    s.faceVt.assign(ply.triangles.size(), {-1, -1, -1});
  }
  return s;
}

Status assembleGarment(const GarmentSoup& s, const AssemblyOptions& opt, Garment& out, AssemblyInfo* info) {
  try {
    const std::string& file = s.source;
    auto where = [&](size_t f) {
      return s.faceSourceKind + " " + std::to_string(f < s.faceSource.size() ? s.faceSource[f] : static_cast<int>(f) + 1);
    };
    TRUESEAMS_ASSERT(s.faceVt.size() == s.faceV.size(), "soup faceVt and faceV differ in size");
    TRUESEAMS_ASSERT(s.faceGroup.empty() || s.faceGroup.size() == s.faceV.size(), "soup faceGroup has the wrong size");
    TRUESEAMS_ASSERT(opt.unitScale > 0 && std::isfinite(opt.unitScale), "unitScale must be positive");
    if (!(opt.weldTolerance >= 0) || !std::isfinite(opt.weldTolerance))
      throw InputError(file, "", "weld tolerance must be a finite length >= 0 mm");
    const size_t nf = s.faceV.size();
    if (nf == 0) throw InputError(file, "", "empty mesh: no faces");
    const int nv = static_cast<int>(s.positions.size());
    const int nt = static_cast<int>(s.texcoords.size());
    std::vector<std::string> warnings;

    // Validate every face; drop those that repeat a vertex.
    std::vector<char> keep(nf, 1);
    std::vector<char> vUsed(nv, 0);
    int repeated = 0;
    for (size_t f = 0; f < nf; ++f) {
      for (int k = 0; k < 3; ++k) {
        const int v = s.faceV[f][k], t = s.faceVt[f][k];
        if (v < 0 || v >= nv)
          throw InputError(file, where(f), "vertex index " + std::to_string(v + 1) + " out of range (" + std::to_string(nv) + " vertices)");
        if (t < 0) throw InputError(file, where(f), "face has no texture coordinates; a garment needs its 2D pattern as texture coordinates");
        if (t >= nt)
          throw InputError(file, where(f), "texture coordinate index " + std::to_string(t + 1) + " out of range (" + std::to_string(nt) + ")");
        if (!finite3(s.positions[v] * opt.unitScale)) throw InputError(file, where(f), "vertex " + std::to_string(v + 1) + " has a non-finite coordinate");
        if (!finite2(s.texcoords[t] * opt.unitScale)) throw InputError(file, where(f), "texture coordinate " + std::to_string(t + 1) + " is not finite");
      }
      const auto& fv = s.faceV[f];
      if (fv[0] == fv[1] || fv[1] == fv[2] || fv[0] == fv[2]) { keep[f] = 0; ++repeated; continue; }
      for (int k = 0; k < 3; ++k) vUsed[fv[k]] = 1;
    }
    if (repeated > 0)
      warnings.push_back(file + ": " + std::to_string(repeated) + " degenerate face(s) repeating a vertex; skipped");
    const int unused = static_cast<int>(std::count(vUsed.begin(), vUsed.end(), 0));

    // Layout.
    auto groupOf = [&](size_t f) { return s.faceGroup.empty() ? -1 : s.faceGroup[f]; };
    GarmentLayout layout = opt.layout;
    if (layout == GarmentLayout::Auto) {
      std::vector<int> vGroup(nv, -2);
      bool shared = false, several = false;
      int firstGroup = -2;
      for (size_t f = 0; f < nf; ++f) {
        if (!keep[f]) continue;
        const int g = groupOf(f);
        if (firstGroup == -2) firstGroup = g;
        else if (g != firstGroup) several = true;
        for (int v : s.faceV[f]) {
          if (vGroup[v] == -2) vGroup[v] = g;
          else if (vGroup[v] != g) shared = true;
        }
      }
      layout = (several && !shared) ? GarmentLayout::Pieces : GarmentLayout::Welded;
    }
    if (layout == GarmentLayout::Welded && unused > 0)
      warnings.push_back(file + ": " + std::to_string(unused) + " vertex position(s) used by no face; ignored");

    // Corner ids: distinct (v, vt).
    PairTable corners(nv);
    std::vector<std::array<int, 3>> faceCorner(nf);
    for (size_t f = 0; f < nf; ++f)
      if (keep[f])
        for (int k = 0; k < 3; ++k) faceCorner[f][k] = corners.get(s.faceV[f][k], s.faceVt[f][k]);

    // Partition faces into pieces.
    std::vector<int> pieceOfFace(nf, -1);
    std::vector<std::string> names;
    int nPieces = 0;
    if (layout == GarmentLayout::Welded) {
      // Islands: faces connected through shared (v, vt) corners.
      UnionFind uf(nf);
      std::vector<int> firstFace(corners.size(), -1);
      for (size_t f = 0; f < nf; ++f) {
        if (!keep[f]) continue;
        for (int c : faceCorner[f]) {
          if (firstFace[c] < 0) firstFace[c] = static_cast<int>(f);
          else uf.unite(firstFace[c], static_cast<int>(f));
        }
      }
      std::vector<int> rank(nf, -1);
      std::vector<int> islandGroup;
      for (size_t f = 0; f < nf; ++f) {
        if (!keep[f]) continue;
        const int r = uf.find(static_cast<int>(f));
        if (rank[r] < 0) { rank[r] = nPieces++; islandGroup.push_back(groupOf(f)); }
        const int p = rank[r];
        pieceOfFace[f] = p;
        if (islandGroup[p] != groupOf(f)) islandGroup[p] = -1;  // mixed groups: no name
      }
      // An island takes its group's name when it is the only island of that group.
      std::unordered_map<int, int> islandsPerGroup;
      for (int g : islandGroup) if (g >= 0) ++islandsPerGroup[g];
      for (int p = 0; p < nPieces; ++p) {
        const int g = islandGroup[p];
        names.push_back(g >= 0 && islandsPerGroup[g] == 1 && g < static_cast<int>(s.groupNames.size())
                            ? s.groupNames[g] : "piece_" + std::to_string(p));
      }
    } else {
      std::unordered_map<int, int> rank;
      for (size_t f = 0; f < nf; ++f) {
        if (!keep[f]) continue;
        const int g = groupOf(f);
        auto it = rank.find(g);
        if (it == rank.end()) {
          it = rank.emplace(g, nPieces).first;
          names.push_back(g >= 0 && g < static_cast<int>(s.groupNames.size()) ? s.groupNames[g]
                                                                            : "piece_" + std::to_string(nPieces));
          ++nPieces;
        }
        pieceOfFace[f] = it->second;
      }
    }
    // Names must be unique within the garment.
    {
      std::unordered_map<std::string, int> count;
      for (auto& n : names) {
        if (n.empty()) n = "piece";
        if (count[n]++ > 0) n += "_" + std::to_string(count[n] - 1);
      }
    }

    std::vector<std::vector<int>> facesOf(nPieces);
    for (size_t f = 0; f < nf; ++f) if (pieceOfFace[f] >= 0) facesOf[pieceOfFace[f]].push_back(static_cast<int>(f));

    const double sc = opt.unitScale;
    Garment g;
    g.source = file;
    g.pieces.reserve(nPieces);  // no reallocation: Piece copies are expensive
    OmerrMute mute;
    std::vector<int> local(corners.size(), -1);
    int skippedTotal = 0;
    // Orientation from the signed pattern area. When every piece runs clockwise the file
    // simply winds its faces the other way: flip the faces. When only some do, their UVs
    // were exported mirrored: mirror the pattern instead, which keeps the file's 3D
    // winding consistent with the other pieces (seam sides must run opposite ways, and
    // the right side must face outward in 3D and +z in the pattern, DESIGN.md §3).
    std::vector<double> area2(nPieces, 0.0);
    for (int p = 0; p < nPieces; ++p)
      for (int f : facesOf[p]) {
        const auto& t = s.faceVt[f];
        area2[p] += orient2d(s.texcoords[t[0]], s.texcoords[t[1]], s.texcoords[t[2]]);
      }
    const bool allClockwise = std::all_of(area2.begin(), area2.end(), [](double a) { return a < 0; });
    if (allClockwise)
      warnings.push_back(file + ": every piece's pattern runs clockwise (faces wound the other way); faces flipped");
    for (int p = 0; p < nPieces; ++p) {
      const auto& fl = facesOf[p];
      const bool flip = allClockwise;
      const bool mirror = !allClockwise && area2[p] < 0;
      // Built in place: a Piece's mesh is expensive to copy.
      g.pieces.emplace_back();
      Piece& piece = g.pieces.back();
      piece.name = names[p];
      std::vector<int> touched;
      {
        // Exact vertex count first, so the mesh is allocated once (large garments).
        int nVerts = 0;
        for (int f : fl)
          for (int c : faceCorner[f])
            if (local[c] < 0) { local[c] = 0; ++nVerts; touched.push_back(c); }
        for (int c : touched) local[c] = -1;
        touched.clear();
        piece.mesh.reserve(nVerts, nVerts + fl.size() + 8, fl.size());
      }
      auto vertexFor = [&](int f, int k) {
        const int c = faceCorner[f][k];
        if (local[c] < 0) {
          const int v = s.faceV[f][k], t = s.faceVt[f][k];
          Vec2d uv = s.texcoords[t] * sc;
          if (mirror) uv[0] = -uv[0];
          VertexHandle vh = piece.addVertex(s.positions[v] * sc, uv);
          piece.setSourceIndex(vh, v + 1);
          piece.setWorldId(vh, v);
          local[c] = vh.idx();
          touched.push_back(c);
        }
        return VertexHandle(local[c]);
      };
      int nonManifold = 0, flipped = 0, zeroArea = 0;
      for (int f : fl) {
        VertexHandle a = vertexFor(f, 0), b = vertexFor(f, 1), c = vertexFor(f, 2);
        if (flip) std::swap(b, c);
        const double o = orient2d(piece.pattern(a), piece.pattern(b), piece.pattern(c));
        FaceHandle fh = piece.mesh.add_face(a, b, c);
        if (!fh.is_valid()) { ++nonManifold; continue; }
        if (o < 0) ++flipped;
        else if (o == 0) ++zeroArea;
      }
      for (int c : touched) local[c] = -1;
      const std::string pref = file + ": piece '" + piece.name + "': ";
      if (mirror)
        warnings.push_back(pref + "pattern ran clockwise (mirror-exported texture coordinates); pattern mirrored (u -> -u)");
      if (flipped > 0) warnings.push_back(pref + std::to_string(flipped) + " pattern triangle(s) flipped against the piece");
      if (zeroArea > 0) warnings.push_back(pref + std::to_string(zeroArea) + " pattern triangle(s) of zero area");
      if (nonManifold > 0) warnings.push_back(pref + std::to_string(nonManifold) + " non-manifold face(s) skipped");
      skippedTotal += nonManifold;
      if (piece.mesh.n_faces() == 0) {
        warnings.push_back(pref + "no usable face left; piece dropped");
        g.pieces.pop_back();
        continue;
      }
      // Vertices whose every face was skipped would float free of the mesh.
      bool isolated = false;
      for (auto v : piece.mesh.vertices())
        if (piece.mesh.is_isolated(v)) { piece.mesh.delete_vertex(v, false); isolated = true; }
      if (isolated) piece.mesh.garbage_collection();
    }
    if (g.pieces.empty()) throw InputError(file, "", "no usable face: every face is degenerate or non-manifold");

    double tol = 0;
    if (layout == GarmentLayout::Pieces) {
      // World ids: boundary vertices within `tol` in 3D are sewn; the same source v too.
      std::vector<std::pair<int, int>> verts;  // (piece, vertex)
      std::vector<int> offset(g.pieces.size() + 1, 0);
      Vec3d lo(1e300, 1e300, 1e300), hi(-1e300, -1e300, -1e300);
      for (size_t p = 0; p < g.pieces.size(); ++p) {
        offset[p + 1] = offset[p] + static_cast<int>(g.pieces[p].mesh.n_vertices());
        for (auto v : g.pieces[p].mesh.vertices()) {
          lo.minimize(g.pieces[p].mesh.point(v));
          hi.maximize(g.pieces[p].mesh.point(v));
        }
      }
      const double diag = (hi - lo).norm();
      if (!std::isfinite(diag))
        throw InputError(file, "", "coordinates too large: the bounding box diagonal overflows");
      tol = opt.weldTolerance > 0 ? opt.weldTolerance : 1e-3 * diag;
      UnionFind uf(offset.back());
      std::vector<int> bySource(nv, -1);
      std::unordered_map<CellKey, std::vector<int>, CellHash> grid;
      const double cell = tol > 0 ? tol : 1.0;
      std::vector<Vec3d> pos(offset.back());
      for (size_t p = 0; p < g.pieces.size(); ++p) {
        const Piece& pc = g.pieces[p];
        for (auto v : pc.mesh.vertices()) {
          const int id = offset[p] + v.idx();
          pos[id] = pc.mesh.point(v);
          const int src = pc.sourceIndex(v) - 1;
          if (bySource[src] < 0) bySource[src] = id; else uf.unite(bySource[src], id);
          if (!pc.mesh.is_boundary(v) || tol <= 0) continue;
          const Vec3d& x = pos[id];
          const CellKey k{cellOf(x[0], cell), cellOf(x[1], cell), cellOf(x[2], cell)};
          for (int dx = -1; dx <= 1; ++dx)
            for (int dy = -1; dy <= 1; ++dy)
              for (int dz = -1; dz <= 1; ++dz) {
                auto it = grid.find(CellKey{k.x + dx, k.y + dy, k.z + dz});
                if (it == grid.end()) continue;
                for (int o : it->second)
                  if ((pos[o] - x).sqrnorm() <= tol * tol) uf.unite(o, id);
              }
          grid[k].push_back(id);
        }
      }
      int merged = 0;
      for (size_t p = 0; p < g.pieces.size(); ++p) {
        Piece& pc = g.pieces[p];
        for (auto v : pc.mesh.vertices()) pc.setWorldId(v, uf.find(offset[p] + v.idx()));
        for (auto e : pc.mesh.edges()) {
          auto h = pc.mesh.halfedge_handle(e, 0);
          if (pc.worldId(pc.mesh.from_vertex_handle(h)) == pc.worldId(pc.mesh.to_vertex_handle(h))) ++merged;
        }
      }
      if (merged > 0)
        warnings.push_back(file + ": " + std::to_string(merged) + " edge(s) shorter than the weld tolerance (" +
                           std::to_string(tol) + " mm) were collapsed in 3D; lower the tolerance if this is wrong");
    }

    g.warnings = std::move(warnings);
    detectSeams(g);
    if (info) {
      info->layout = layout;
      info->weldTolerance = tol;
      info->unusedVertices = unused;
      info->skippedFaces = skippedTotal + repeated;
    }
    out = std::move(g);
    return Status::success();
  } catch (const InputError& e) {
    return Status::fromInputError(e);
  }
}

}  // namespace trueseams::io
