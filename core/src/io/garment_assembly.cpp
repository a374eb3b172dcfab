#include "trueseams/io/garment_assembly.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <unordered_map>
#include <unordered_set>

#include <OpenMesh/Core/System/omstream.hh>

#include "trueseams/garment/area_ratio.h"
#include "trueseams/garment/orientation.h"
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

std::string piecesFoundBy(PieceSource source, int pieces, const std::string& groupsFrom, int numbered) {
  std::string out = std::to_string(pieces) + " piece(s), ";
  switch (source) {
    case PieceSource::Groups: out += "one per run of faces after " + groupsFrom; break;
    case PieceSource::Islands: out += "the texture-coordinate islands of one welded mesh"; break;
    case PieceSource::Components: out += "the unconnected 3D components (the file has no grouping)"; break;
  }
  if (numbered == pieces) out += ", numbered piece_<k> (no names in the file)";
  else if (numbered > 0) out += ", " + std::to_string(numbered) + " without a name numbered piece_<k>";
  return out;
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
  if (obj.groupStatements + obj.objectStatements + obj.materialStatements == 0) return s;
  // Runs of faces between statements, merged where they share a corner.
  std::unordered_map<int, int> runOf;
  std::vector<int> faceRun(obj.faces.size()), runFace;
  for (size_t f = 0; f < obj.faces.size(); ++f) {
    auto it = runOf.emplace(obj.faces[f].statement, static_cast<int>(runFace.size())).first;
    if (it->second == static_cast<int>(runFace.size())) runFace.push_back(static_cast<int>(f));
    faceRun[f] = it->second;
  }
  UnionFind merged(runFace.size());
  {
    PairTable corners(obj.v.size());
    std::vector<int> cornerRun;
    for (size_t f = 0; f < obj.faces.size(); ++f)
      for (int k = 0; k < 3; ++k) {
        const int c = corners.get(obj.faces[f].v[k], obj.faces[f].vt[k]);
        if (c == static_cast<int>(cornerRun.size())) cornerRun.push_back(faceRun[f]);
        else merged.unite(cornerRun[c], faceRun[f]);
      }
  }
  std::vector<int> groupOfRun(runFace.size(), -1), groupFace;
  for (size_t r = 0; r < runFace.size(); ++r) {
    const int root = merged.find(static_cast<int>(r));  // roots are the first run of each set
    if (groupOfRun[root] < 0) { groupOfRun[root] = static_cast<int>(groupFace.size()); groupFace.push_back(runFace[root]); }
    groupOfRun[r] = groupOfRun[root];
  }
  s.faceGroup.reserve(obj.faces.size());
  for (size_t f = 0; f < obj.faces.size(); ++f) s.faceGroup.push_back(groupOfRun[faceRun[f]]);
  // Names from each group's first face: the first of g, o, usemtl that is not empty and
  // not shared with another group, else the first that is not empty.
  const std::vector<std::string>* lists[3] = {&obj.groups, &obj.objects, &obj.materials};
  int ObjFace::*fields[3] = {&ObjFace::group, &ObjFace::object, &ObjFace::material};
  auto nameOf = [&](int group, int kind) -> std::string {
    const int i = obj.faces[groupFace[group]].*fields[kind];
    return i >= 0 ? (*lists[kind])[i] : std::string();
  };
  std::unordered_map<std::string, int> uses[3];
  for (size_t gi = 0; gi < groupFace.size(); ++gi)
    for (int k = 0; k < 3; ++k) ++uses[k][nameOf(static_cast<int>(gi), k)];
  for (size_t gi = 0; gi < groupFace.size(); ++gi) {
    std::string name, fallback;
    for (int k = 0; k < 3 && name.empty(); ++k) {
      const std::string n = nameOf(static_cast<int>(gi), k);
      if (n.empty()) continue;
      if (uses[k][n] == 1) name = n;
      else if (fallback.empty()) fallback = n;
    }
    s.groupNames.push_back(name.empty() ? fallback : name);
  }
  std::string kinds;
  const std::pair<int, const char*> counts[3] = {
      {obj.groupStatements, "g"}, {obj.objectStatements, "o"}, {obj.materialStatements, "usemtl"}};
  for (const auto& [n, k] : counts)
    if (n > 0) kinds += (kinds.empty() ? "" : "/") + std::string(k);
  s.groupsFrom = kinds + " statements";
  return s;
}

GarmentSoup soupFromPly(const PlyData& ply, const std::string& source) {
  GarmentSoup s;
  s.source = source;
  s.faceSourceKind = "element 'face'";  // 0-based, as the PLY parser's messages count
  s.positions = ply.positions;
  s.faceV = ply.triangles;
  s.faceSource = ply.faceIndex;
  if (!ply.facePiece.empty() || !ply.vertexPiece.empty()) s.groupsFrom = "PLY piece labels";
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

    // Corner ids: distinct (v, vt).
    PairTable corners(nv);
    std::vector<std::array<int, 3>> faceCorner(nf);
    for (size_t f = 0; f < nf; ++f)
      if (keep[f])
        for (int k = 0; k < 3; ++k) faceCorner[f][k] = corners.get(s.faceV[f][k], s.faceVt[f][k]);

    // Islands (faces sharing a corner) and 3D components (faces sharing a v).
    UnionFind islands(nf), components(nf);
    {
      std::vector<int> byCorner(corners.size(), -1), byV(nv, -1);
      for (size_t f = 0; f < nf; ++f) {
        if (!keep[f]) continue;
        const int fi = static_cast<int>(f);
        for (int k = 0; k < 3; ++k) {
          int& c = byCorner[faceCorner[f][k]];
          if (c < 0) c = fi; else islands.unite(c, fi);
          int& v = byV[s.faceV[f][k]];
          if (v < 0) v = fi; else components.unite(v, fi);
        }
      }
    }
    auto countRoots = [&](UnionFind& uf) {
      int n = 0;
      for (size_t f = 0; f < nf; ++f) if (keep[f] && uf.find(static_cast<int>(f)) == static_cast<int>(f)) ++n;
      return n;
    };
    const int nIslands = countRoots(islands), nComponents = countRoots(components);

    // Grouping: the soup's groups when there are several; else 3D components when the
    // file is an unwelded export without groups (each component one island).
    auto groupOf = [&](size_t f) { return s.faceGroup.empty() ? -1 : s.faceGroup[f]; };
    bool grouped = false;
    {
      int first = -2;
      for (size_t f = 0; f < nf && !grouped; ++f) {
        if (!keep[f]) continue;
        if (first == -2) first = groupOf(f);
        else grouped = groupOf(f) != first;
      }
    }
    const bool unweldedComponents = !grouped && nComponents >= 2 && nComponents == nIslands;
    GarmentLayout layout = opt.layout;
    if (layout == GarmentLayout::Auto) {
      if (grouped) {
        std::vector<int> vGroup(nv, -2);
        bool shared = false;
        for (size_t f = 0; f < nf && !shared; ++f) {
          if (!keep[f]) continue;
          for (int v : s.faceV[f]) {
            if (vGroup[v] == -2) vGroup[v] = groupOf(f);
            else if (vGroup[v] != groupOf(f)) shared = true;
          }
        }
        layout = shared ? GarmentLayout::Welded : GarmentLayout::Pieces;
      } else {
        layout = unweldedComponents ? GarmentLayout::Pieces : GarmentLayout::Welded;
      }
    }
    if (layout == GarmentLayout::Welded && unused > 0)
      warnings.push_back(file + ": " + std::to_string(unused) + " vertex position(s) used by no face; ignored");
    const PieceSource source =
        layout == GarmentLayout::Welded ? PieceSource::Islands : grouped ? PieceSource::Groups : PieceSource::Components;

    // Partition faces into pieces, numbered in order of their first face.
    std::vector<int> pieceOfFace(nf, -1);
    std::vector<int> pieceGroup;  // the group of every face of the piece, or -1 if mixed
    {
      std::unordered_map<int, int> rank;
      for (size_t f = 0; f < nf; ++f) {
        if (!keep[f]) continue;
        const int key = source == PieceSource::Islands ? islands.find(static_cast<int>(f))
                        : source == PieceSource::Components ? components.find(static_cast<int>(f))
                                                            : groupOf(f);
        auto it = rank.emplace(key, static_cast<int>(pieceGroup.size())).first;
        if (it->second == static_cast<int>(pieceGroup.size())) pieceGroup.push_back(groupOf(f));
        pieceOfFace[f] = it->second;
        if (pieceGroup[it->second] != groupOf(f)) pieceGroup[it->second] = -1;
      }
    }
    const int nPieces = static_cast<int>(pieceGroup.size());
    // A piece takes its group's name when it is that group's only piece; names are unique.
    std::vector<std::string> names(nPieces);
    int numbered = 0;
    {
      std::unordered_map<int, int> piecesPerGroup;
      for (int gi : pieceGroup) if (gi >= 0) ++piecesPerGroup[gi];
      for (int p = 0; p < nPieces; ++p) {
        const int gi = pieceGroup[p];
        if (gi >= 0 && piecesPerGroup[gi] == 1 && gi < static_cast<int>(s.groupNames.size())) names[p] = s.groupNames[gi];
        if (names[p].empty()) { names[p] = "piece_" + std::to_string(p); ++numbered; }
      }
      // Repeats become "<name>_<k>", skipping names already taken.
      std::unordered_set<std::string> taken(names.begin(), names.end());
      std::unordered_map<std::string, int> seen;
      for (auto& n : names) {
        const std::string base = n;
        if (seen[base]++ == 0) continue;
        std::string candidate;
        for (int k = seen[base] - 1;; ++k) {
          candidate = base + "_" + std::to_string(k);
          if (!taken.count(candidate)) break;
        }
        taken.insert(candidate);
        n = candidate;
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
    for (int p = 0; p < nPieces; ++p) {
      const auto& fl = facesOf[p];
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
          VertexHandle vh = piece.addVertex(s.positions[v] * sc, s.texcoords[t] * sc);
          piece.setSourceIndex(vh, v + 1);
          piece.setWorldId(vh, v);
          local[c] = vh.idx();
          touched.push_back(c);
        }
        return VertexHandle(local[c]);
      };
      int nonManifold = 0;
      for (int f : fl) {
        FaceHandle fh = piece.mesh.add_face(vertexFor(f, 0), vertexFor(f, 1), vertexFor(f, 2));
        if (!fh.is_valid()) ++nonManifold;
      }
      for (int c : touched) local[c] = -1;
      const std::string pref = file + ": piece '" + piece.name + "': ";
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
      // Patterns run counter-clockwise against their faces (mirror-exported UVs do not).
      if (piece.patternArea() < 0) mirrorPattern(piece);
      int flipped = 0, zeroArea = 0;
      for (auto f : piece.mesh.faces()) {
        auto it = piece.mesh.cfv_iter(f);
        const Vec2d& a = piece.pattern(*it++);
        const Vec2d& b = piece.pattern(*it++);
        const double o = orient2d(a, b, piece.pattern(*it));
        if (o < 0) ++flipped;
        else if (o == 0) ++zeroArea;
      }
      if (flipped > 0) warnings.push_back(pref + std::to_string(flipped) + " pattern triangle(s) flipped against the piece");
      if (zeroArea > 0) warnings.push_back(pref + std::to_string(zeroArea) + " pattern triangle(s) of zero area");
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
    const OrientationResult orient = orientPieces(g, {}, file);
    int mirrored = 0, reversed = 0;
    for (size_t p = 0; p < g.pieces.size(); ++p) {
      mirrored += g.pieces[p].patternMirrored;
      reversed += orient.flipped[p];
    }
    if (reversed == static_cast<int>(g.pieces.size()) && mirrored == 0) {
      g.warnings.push_back(file + ": every piece's pattern runs clockwise (faces wound the other way); faces flipped");
    } else {
      for (size_t p = 0; p < g.pieces.size(); ++p) {
        const Piece& pc = g.pieces[p];
        const std::string pref = file + ": piece '" + pc.name + "': ";
        if (pc.patternMirrored && orient.flipped[p])
          g.warnings.push_back(pref + "pattern mirrored relative to its 3D faces (its normals pointed " +
                               (orient.outwardDecided[p] ? "into the garment" : "against those of the pieces sewn to it") +
                               "); faces reversed and pattern mirrored (u -> -u)");
        else if (pc.patternMirrored)
          g.warnings.push_back(pref + "pattern ran clockwise (mirror-exported texture coordinates); pattern mirrored (u -> -u)");
        else if (orient.flipped[p])
          g.warnings.push_back(pref + "pattern and faces both wound clockwise; faces reversed");
      }
    }
    for (const Piece& pc : g.pieces) {
      const double a2 = pc.patternArea();
      const AreaRatioCheck rc = checkAreaRatio(a2 > 0 ? pc.worldArea() / a2 : 0.0);
      if (rc.verdict != AreaRatioVerdict::Plausible) g.warnings.push_back(file + ": piece '" + pc.name + "': " + rc.message);
    }
    g.piecesFoundBy = piecesFoundBy(source, static_cast<int>(g.pieces.size()), s.groupsFrom, numbered);
    detectSeams(g);
    if (info) {
      info->pieceSource = source;
      info->mirroredPieces = mirrored;
      info->reversedPieces = reversed;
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
