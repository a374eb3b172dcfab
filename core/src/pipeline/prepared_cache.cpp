#include "trueseams/pipeline/prepared_cache.h"

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <sys/stat.h>
#include <type_traits>

#include "trueseams/util/atomic_file.h"
#include "trueseams/util/content_hash.h"

namespace trueseams {
namespace {

constexpr char kMagic[8] = {'T', 'S', 'P', 'R', 'E', 'P', '\r', '\n'};
constexpr uint32_t kByteOrderMark = 0x01020304u;

// One description of each struct's layout, `serialize(archive, value)`, serves both directions,
// so the writer and the reader cannot drift apart. The overloads live in this unnamed
// namespace and are found through the archive's type (argument-dependent lookup), so
// their order below does not matter.

class Writer {
 public:
  static constexpr bool kReading = false;
  std::string bytes;

  template <class T>
  void scalar(const T& v) {
    bytes.append(reinterpret_cast<const char*>(&v), sizeof v);
  }
  void length(size_t& n) { scalar(static_cast<uint64_t>(n)); }
  void chars(std::string& s, size_t) { bytes.append(s); }
  bool ok() const { return true; }
};

class Reader {
 public:
  static constexpr bool kReading = true;

  Reader(const char* begin, size_t size) : begin_(begin), p_(begin), end_(begin + size) {}

  template <class T>
  void scalar(T& v) {
    if (!ok_ || remaining() < sizeof v) {
      fail("truncated");
      v = T();
      return;
    }
    std::memcpy(&v, p_, sizeof v);
    p_ += sizeof v;
  }
  /// A count of things of at least one byte each: never more than the bytes left, so a
  /// corrupt count fails here instead of allocating.
  void length(size_t& n) {
    uint64_t v = 0;
    scalar(v);
    if (ok_ && v > remaining()) fail("a length of " + std::to_string(v) + " runs past the end");
    n = ok_ ? static_cast<size_t>(v) : 0;
  }
  void chars(std::string& s, size_t n) {
    if (!ok_ || remaining() < n) return fail("truncated");
    s.assign(p_, n);
    p_ += n;
  }
  void fail(const std::string& why) {
    if (ok_) error_ = why + " at byte " + std::to_string(p_ - begin_);
    ok_ = false;
  }
  bool ok() const { return ok_; }
  size_t remaining() const { return static_cast<size_t>(end_ - p_); }
  size_t offset() const { return static_cast<size_t>(p_ - begin_); }
  const std::string& error() const { return error_; }

 private:
  const char* begin_;
  const char* p_;
  const char* end_;
  bool ok_ = true;
  std::string error_;
};

template <class A, class T>
std::enable_if_t<std::is_arithmetic_v<T> && !std::is_same_v<T, bool>> serialize(A& a, T& v) {
  a.scalar(v);
}

template <class A, class T>
std::enable_if_t<std::is_enum_v<T>> serialize(A& a, T& v) {
  auto u = static_cast<std::underlying_type_t<T>>(v);
  a.scalar(u);
  v = static_cast<T>(u);
}

template <class A>
void serialize(A& a, bool& v) {
  uint8_t b = v ? 1 : 0;
  a.scalar(b);
  if constexpr (A::kReading)
    if (b > 1) a.fail("a flag of value " + std::to_string(b));
  v = b == 1;
}

template <class A>
void serialize(A& a, std::string& s) {
  size_t n = s.size();
  a.length(n);
  a.chars(s, n);
}

template <class A, class T>
void serialize(A& a, std::vector<T>& v) {
  size_t n = v.size();
  a.length(n);
  if constexpr (A::kReading) {
    v.clear();
    // A hint only: elements take at least a byte each, so a length the file cannot hold
    // has already failed, and growth stays within a few times the file's size.
    v.reserve(std::min(n, a.remaining() / sizeof(T) + 1));
    for (size_t i = 0; i < n && a.ok(); ++i) {
      T x{};
      serialize(a, x);
      v.push_back(std::move(x));
    }
  } else {
    for (auto& x : v) serialize(a, x);
  }
}

template <class A, class T, size_t N>
void serialize(A& a, std::array<T, N>& v) {
  for (auto& x : v) serialize(a, x);
}

template <class A, class T, int N>
void serialize(A& a, OpenMesh::VectorT<T, N>& v) {
  for (int i = 0; i < N; ++i) serialize(a, v[i]);
}

template <class A, class T>
void serialize(A& a, std::optional<T>& v) {
  bool has = v.has_value();
  serialize(a, has);
  if constexpr (A::kReading)
    if (has) v.emplace();
  if (has) serialize(a, *v);
}

template <class A, class... T>
void fields(A& a, T&... x) {
  (serialize(a, x), ...);
}

template <class A>
void serialize(A& a, Status& x) { fields(a, x.code, x.message); }
template <class A>
void serialize(A& a, StageTiming& x) { fields(a, x.stage, x.seconds); }

// Garment.
template <class A>
void serialize(A& a, BoundaryLoop& x) { fields(a, x.vertices, x.outer); }
template <class A>
void serialize(A& a, BoundaryRange& x) { fields(a, x.piece, x.loop, x.start, x.segments); }
template <class A>
void serialize(A& a, DetectedSeam& x) { fields(a, x.a, x.b); }

/// The mesh's halfedge structure as it is, handle for handle (not rebuilt from its
/// triangles, which would number edges and halfedges afresh), so everything that walks it
/// walks it in the same order as on the prepared garment.
template <class A>
void serialize(A& a, Piece& x) {
  fields(a, x.name, x.fabric, x.patternMirrored);
  TriMesh& m = x.mesh;
  size_t nv = m.n_vertices(), ne = m.n_edges(), nf = m.n_faces();
  a.length(nv);
  a.length(ne);
  a.length(nf);
  if constexpr (A::kReading) {
    // Bytes each element takes below (a vertex 52, an edge and its halfedges 24, a face
    // 4): the counts must fit in what is left before anything is made. Each count is
    // already below the bytes left, so the sum cannot overflow.
    if (!a.ok() || uint64_t(nv) * 52 + uint64_t(ne) * 24 + uint64_t(nf) * 4 > a.remaining()) {
      a.fail("mesh counts larger than the file");
      return;
    }
    for (size_t i = 0; i < nv; ++i) m.new_vertex();
    for (size_t i = 0; i < nf; ++i) m.new_face();
  }
  const int nh = static_cast<int>(2 * ne);
  auto checked = [&](int& h, int limit, bool allowInvalid) {
    serialize(a, h);
    if constexpr (A::kReading)
      if (a.ok() && !(h >= 0 && h < limit) && !(allowInvalid && h == -1)) a.fail("a mesh handle out of range");
    return a.ok();
  };
  std::vector<int> vertexHalfedge(nv);
  for (size_t i = 0; i < nv && a.ok(); ++i) {
    const VertexHandle v(static_cast<int>(i));
    Vec3d p = m.point(v);
    Vec2d q = x.pattern(v);
    int world = x.worldId(v), source = x.sourceIndex(v);
    fields(a, p, q, world, source);
    vertexHalfedge[i] = m.halfedge_handle(v).idx();
    checked(vertexHalfedge[i], nh, true);
    if constexpr (A::kReading) {
      m.set_point(v, p);
      x.pattern(v) = q;
      x.setWorldId(v, world);
      x.setSourceIndex(v, source);
    }
  }
  for (size_t e = 0; e < ne && a.ok(); ++e) {
    const int nvi = static_cast<int>(nv);
    int to0 = -1, to1 = -1;  // the edges are made as they are read
    if constexpr (!A::kReading) {
      to0 = m.to_vertex_handle(m.halfedge_handle(EdgeHandle(static_cast<int>(e)), 0)).idx();
      to1 = m.to_vertex_handle(m.halfedge_handle(EdgeHandle(static_cast<int>(e)), 1)).idx();
    }
    if (!checked(to0, nvi, false) || !checked(to1, nvi, false)) break;
    if constexpr (A::kReading) m.new_edge(VertexHandle(to1), VertexHandle(to0));
  }
  for (int h = 0; h < nh && a.ok(); ++h) {
    const HalfedgeHandle hh(h);
    int next = m.next_halfedge_handle(hh).idx(), face = m.face_handle(hh).idx();
    if (!checked(next, nh, false) || !checked(face, static_cast<int>(nf), true)) break;
    if constexpr (A::kReading) {
      m.set_next_halfedge_handle(hh, HalfedgeHandle(next));
      m.set_face_handle(hh, FaceHandle(face));
    }
  }
  for (size_t f = 0; f < nf && a.ok(); ++f) {
    int h = m.halfedge_handle(FaceHandle(static_cast<int>(f))).idx();
    if (!checked(h, nh, false)) break;
    if constexpr (A::kReading) m.set_halfedge_handle(FaceHandle(static_cast<int>(f)), HalfedgeHandle(h));
  }
  if constexpr (A::kReading) {
    for (size_t i = 0; i < nv && a.ok(); ++i)
      m.set_halfedge_handle(VertexHandle(static_cast<int>(i)), HalfedgeHandle(vertexHalfedge[i]));
    // Circulators loop until they come back: `next` must be a permutation that chains
    // halfedges end to start, every face a closed triangle, every vertex's halfedge its own.
    std::vector<char> isNext(static_cast<size_t>(nh), 0);
    for (int h = 0; h < nh && a.ok(); ++h) {
      const HalfedgeHandle hh(h), next = m.next_halfedge_handle(hh);
      if (isNext[next.idx()] || m.from_vertex_handle(next) != m.to_vertex_handle(hh)) a.fail("a mesh halfedge chain that does not close");
      isNext[next.idx()] = 1;
    }
    for (size_t i = 0; i < nv && a.ok(); ++i) {
      const VertexHandle v(static_cast<int>(i));
      if (m.halfedge_handle(v).is_valid() && m.from_vertex_handle(m.halfedge_handle(v)) != v) a.fail("a mesh vertex with another's halfedge");
    }
    for (size_t f = 0; f < nf && a.ok(); ++f) {
      const FaceHandle fh(static_cast<int>(f));
      HalfedgeHandle h = m.halfedge_handle(fh);
      for (int k = 0; k < 3; ++k, h = m.next_halfedge_handle(h))
        if (m.face_handle(h) != fh) a.fail("a mesh face that is not a closed triangle");
      if (h != m.halfedge_handle(fh)) a.fail("a mesh face that is not a closed triangle");
    }
  }
  serialize(a, x.boundary);
}

template <class A>
void serialize(A& a, Garment& x) { fields(a, x.pieces, x.seams, x.source, x.piecesFoundBy, x.sourceUnit, x.warnings); }

// Plan.
template <class A>
void serialize(A& a, Fabric& x) { fields(a, x.name, x.thickness, x.right, x.wrong); }
template <class A>
void serialize(A& a, ChunkRef& x) {
  fields(a, x.kind, x.piece, x.from, x.to, x.loop, x.other, x.index, x.stitch, x.side, x.edge, x.jsonPath);
}
template <class A>
void serialize(A& a, Operation& x) {
  fields(a, x.kind, x.name, x.seamType, x.variation, x.stitchType, x.stitchLength, x.threadThickness, x.threadColour,
         x.allowance, x.sides, x.foldPiece, x.foldFrom, x.foldTo, x.cutOnFold, x.jsonPath);
}
template <class A>
void serialize(A& a, ResolvedOperation& x) {
  fields(a, x.op, x.sides, x.detectedSeam, x.detectedSeams, x.fromDefault, x.foldPiece);
}
template <class A>
void serialize(A& a, ResolvedPlan& x) { fields(a, x.operations, x.uncoveredSeams, x.warnings, x.status); }

// Cut and fabric.
template <class A>
void serialize(A& a, Notch& x) { fields(a, x.seamPoint, x.cutPoint, x.inward, x.length); }
template <class A>
void serialize(A& a, AllowanceOutline& x) {
  fields(a, x.piece, x.cut, x.cutHoles, x.seamLine, x.seamHoles, x.notches, x.foldLine, x.area, x.status);
}
template <class A>
void serialize(A& a, NodeSupport& x) { fields(a, x.piece, x.triangle, x.bary, x.outside, x.mirrored); }
template <class A>
void serialize(A& a, FabricMesh& x) {
  fields(a, x.piece, x.positions, x.triangles, x.support, x.height, x.band, x.onSeamLine, x.warnings, x.status);
}
template <class A>
void serialize(A& a, lift::FabricNodeSupport& x) { fields(a, x.piece, x.face, x.bary, x.h); }
template <class A>
void serialize(A& a, lift::RefinementRecord::Split& x) { fields(a, x.piece, x.from, x.to); }
template <class A>
void serialize(A& a, lift::SupportRefinementResult& x) {
  fields(a, x.record.rounds, x.status, x.refinedBands, x.rounds, x.splits, x.verticesBefore, x.verticesAfter,
         x.trianglesBefore, x.trianglesAfter, x.maxBandEdgeLength, x.minAngleDegrees, x.seconds);
}

// Sewing (what the frame path reads; see readPreparedCache).
template <class A>
void serialize(A& a, seamline::SeamlineSide& x) {
  fields(a, x.points, x.normals, x.vertexPiece, x.vertexMesh, x.pinned, x.segmentStart, x.chunkStart, x.closed,
         x.extendBefore, x.extendAfter, x.extendAtHandovers, x.arcStart);
}
template <class A>
void serialize(A& a, seamline::Seamline& x) { fields(a, x.sides, x.sideCount); }
template <class A>
void serialize(A& a, seamline::NormalResult& x) {
  fields(a, x.status, x.constraints, x.violatedByReference, x.worstReferenceViolation, x.worstViolation, x.maxDeviation,
         x.angleFactor, x.iterations, x.evaluations, x.worstVertex);
}
template <class A>
void serialize(A& a, fold::OperationFigures& x) {
  fields(a, x.captured, x.moved, x.changedPiece, x.captureInside, x.captureOutside, x.maxPlate, x.normals, x.maxLayers,
         x.rows, x.seconds);
}
template <class A>
void serialize(A& a, fold::SewnOperation& x) {
  fields(a, x.operation, x.name, x.seamline, x.capturesAllOutside, x.figures, x.warnings);
}
template <class A>
void serialize(A& a, fold::SewResult& x) {
  fields(a, x.operations, x.nodeMesh, x.nodeLocal, x.nodesBefore, x.nodesAfter, x.refinementRounds, x.splitEdges,
         x.seconds, x.status);
}

// Stitching.
template <class A>
void serialize(A& a, stitch::FabricAnchor& x) { fields(a, x.mesh, x.triangle, x.bary, x.offset); }
template <class A>
void serialize(A& a, stitch::ThreadPoint& x) { fields(a, x.anchor, x.kind, x.face, x.seam, x.pierce, x.repeat); }
template <class A>
void serialize(A& a, stitch::Pierce& x) { fields(a, x.thread, x.repeat, x.base, x.axis, x.first, x.layers); }
template <class A>
void serialize(A& a, stitch::Thread& x) { fields(a, x.operation, x.row, x.name, x.colour, x.thickness, x.layerThickness, x.points); }
template <class A>
void serialize(A& a, stitch::OperationStitching& x) {
  fields(a, x.operation, x.stitchType, x.stitchLength, x.threadThickness, x.rows, x.repeats, x.skipped, x.acrossAxis,
         x.stitchNodes, x.threadPoints, x.maxLayers, x.seconds, x.warnings);
}
template <class A>
void serialize(A& a, stitch::StitchResult& x) { fields(a, x.threads, x.pierces, x.operations, x.seconds, x.status); }

template <class A>
void serialize(A& a, pattern::PatternResult& x) {
  fields(a, x.status, x.pattern, x.changed, x.flaggedPairs, x.angleConstraints, x.freeVertices, x.lengthMismatchBefore,
         x.lengthMismatchAfter, x.angleMismatchBefore, x.angleMismatchAfter, x.maxDeformation, x.meanDeformation,
         x.energy, x.iterations);
}

/// The payload. `variations`: per sewing operation the name of its profile variation,
/// which is a pointer into the catalogue and so is stored by name.
template <class A>
void payload(A& a, PreparedFabric& x, std::vector<std::string>& variations) {
  fields(a, x.garment, x.resolved, x.outlines, x.fabric, x.nodes, x.restNodes, x.nodeOffset, x.refinement, x.patternOptimization, x.sewing,
         variations, x.stitching, x.threadSupports, x.timings);
}

template <class A>
void serialize(A& a, PreparedCacheKey& x) { fields(a, x.plan, x.garment, x.pattern, x.options, x.tool); }

/// Indices the frame path follows without checking, checked once here; "" when all hold.
std::string checkIndices(const PreparedFabric& pf) {
  const auto& pieces = pf.garment.pieces;
  const size_t np = pieces.size();
  auto faceOk = [&](int piece, int face) {
    return piece >= 0 && size_t(piece) < np && face >= 0 && size_t(face) < pieces[piece].mesh.n_faces();
  };
  for (const Piece& p : pieces)
    for (const BoundaryLoop& l : p.boundary)
      for (int v : l.vertices)
        if (v < 0 || size_t(v) >= p.mesh.n_vertices()) return "a boundary vertex out of range";
  auto rangeOk = [&](const BoundaryRange& r) {
    return r.piece >= 0 && size_t(r.piece) < np && r.loop >= 0 && size_t(r.loop) < pieces[r.piece].boundary.size();
  };
  for (const DetectedSeam& s : pf.garment.seams)
    if (!rangeOk(s.a) || !rangeOk(s.b)) return "a detected seam out of range";
  for (const auto& ro : pf.resolved.operations)
    for (const auto& side : ro.sides)
      for (const auto& r : side)
        if (!rangeOk(r)) return "an operation's side out of range";
  if (pf.fabric.size() != np || pf.outlines.size() != np || pf.nodeOffset.size() != np)
    return "not one fabric mesh, outline and node offset per piece";
  size_t total = 0;
  for (size_t pi = 0; pi < np; ++pi) {
    const FabricMesh& fm = pf.fabric[pi];
    const size_t n = fm.positions.size();
    if ((!fm.support.empty() && fm.support.size() != n) || fm.height.size() != n || fm.band.size() != n || fm.onSeamLine.size() != n)
      return "fabric mesh " + std::to_string(pi) + ": node arrays of other lengths";
    for (const auto& t : fm.triangles)
      for (int k : t)
        if (k < 0 || size_t(k) >= n) return "fabric mesh " + std::to_string(pi) + ": a triangle out of range";
    if (pf.nodeOffset[pi] != static_cast<int>(total)) return "node offsets out of step";
    total += n;
  }
  if (pf.nodes.size() != total || pf.restNodes.size() != total) return "not one support per fabric node";
  for (const auto* nodes : {&pf.nodes, &pf.restNodes})
    for (const auto& s : *nodes)
      if (!faceOk(s.piece, s.face)) return "a node support out of range";
  const auto& st = pf.stitching;
  const size_t nops = pf.sewing.operations.size();
  for (const auto& op : pf.sewing.operations)
    if (op.operation < 0 || size_t(op.operation) >= pf.resolved.operations.size() || op.seamline.sideCount < 1 ||
        op.seamline.sideCount > 2)
      return "a sewn operation out of range";
  for (const auto& t : st.threads) {
    if (t.operation < 0 || size_t(t.operation) >= nops) return "a thread's operation out of range";
    for (const auto& p : t.points) {
      const auto& an = p.anchor;
      if (an.mesh < 0 || size_t(an.mesh) >= np || an.triangle < 0 || size_t(an.triangle) >= pf.fabric[an.mesh].triangles.size())
        return "a thread point's anchor out of range";
      if (p.pierce < -1 || (p.pierce >= 0 && size_t(p.pierce) >= st.pierces.size())) return "a thread point's puncture out of range";
    }
  }
  for (const auto& p : st.pierces)
    if (p.thread < 0 || size_t(p.thread) >= st.threads.size()) return "a puncture's thread out of range";
  for (const auto& so : st.operations)
    if (so.operation < 0 || size_t(so.operation) >= nops) return "a stitched operation out of range";
  return "";
}

std::string number(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

}  // namespace

std::string preparedOptionsTag(const ApplyOptions& o) {
  std::string s;
  auto put = [&](const char* name, double v) { s += std::string(name) + "=" + number(v) + ";"; };
  put("refine", o.refineSupports);
  put("support_edge", o.supportEdgeLength);
  const AllowancePlanOptions& al = o.allowance;
  put("free_edge", al.freeEdgeWidth);
  put("capture_inside", al.captureInside);
  put("min_capture", al.minCapture);
  put("fold_capture", al.foldCapture);
  for (const auto& c : al.capture) {
    put("capture.inside0", c.inside[0]);
    put("capture.inside1", c.inside[1]);
    put("capture.outside0", c.outside[0]);
    put("capture.outside1", c.outside[1]);
  }
  put("mitre_limit", o.outline.mitreLimit);
  put("simplify", o.outline.simplify);
  put("notch_length", o.outline.notchLength);
  put("round_tolerance", o.outline.roundTolerance);
  put("mesh.coarse", o.mesh.coarseSize);
  put("mesh.grading", o.mesh.grading);
  put("mesh.aspect", o.mesh.aspectBound);
  put("mesh.feature_tolerance", o.mesh.featureTolerance);
  put("mesh.budget", o.mesh.budgetFactor);
  put("fold", o.fold);
  const fold::SewOptions& sw = o.sew;
  put("sew.heightmap_spacing", sw.heightmap.spacing);
  put("sew.heightmap_smoothness", sw.heightmap.smoothness);
  put("sew.clearance", sw.clearanceFraction);
  put("sew.normals.angle_factor", sw.normals.angleFactor);
  put("sew.normals.closed_angle_factor", sw.normals.closedAngleFactor);
  put("sew.normals.tolerance", sw.normals.tolerance);
  put("sew.normals.iterations", sw.normals.maxIterations);
  put("sew.normals.evaluations", sw.normals.maxInnerEvaluations);
  put("sew.max_turn", sw.maxTurn);
  put("sew.refinement_rounds", sw.refinementRounds);
  put("sew.extension", sw.extension);
  put("sew.share_transition_normals", sw.shareTransitionNormals);
  put("sew.skewed_fold", sw.skewedFold);
  put("stitch", o.stitch);
  put("stitch.sample_spacing", o.stitching.sampleSpacing);
  put("stitch.to_cut_edges", o.stitching.toCutEdges);
  put("band_layers", o.bandLayers);
  put("pattern", o.optimizePattern);
  put("pattern.free_radius", o.pattern.freeRadius);
  put("pattern.length_tolerance", o.pattern.lengthTolerance);
  put("pattern.angle_tolerance", o.pattern.angleTolerance);
  put("pattern.iterations", o.pattern.maxIterations);
  return s;
}

namespace {

/// The file this code was loaded from: the executable for the CLI, the plugin's shared
/// object inside MeshLab or PyMeshLab (where /proc/self/exe is MeshLab's own binary, the
/// same for every build of ours). Found as the mapping that holds this function.
std::string buildFile() {
  const auto here = reinterpret_cast<std::uintptr_t>(&buildFile);
  std::ifstream maps("/proc/self/maps");
  for (std::string line; std::getline(maps, line);) {
    std::istringstream in(line);
    std::string range, perms, offset, dev, inode, path;
    in >> range >> perms >> offset >> dev >> inode;
    std::getline(in >> std::ws, path);
    const size_t dash = range.find('-');
    if (dash == std::string::npos || path.empty() || path[0] != '/') continue;
    const std::uintptr_t lo = std::stoull(range.substr(0, dash), nullptr, 16);
    const std::uintptr_t hi = std::stoull(range.substr(dash + 1), nullptr, 16);
    if (here >= lo && here < hi) return path;
  }
  return "/proc/self/exe";
}

/// The job's own figures the 2D work reads, as edited in memory after loading (a caller's
/// overrides of the plan file's resolution or thickness); the plan file's bytes miss those.
std::string jobTag(const Job& job) {
  std::string s = "plan.resolution=" + number(job.plan.resolution) + ";";
  for (const Fabric& f : job.plan.fabrics) s += "fabric.thickness=" + number(f.thickness) + ";";
  return s;
}

}  // namespace

PreparedCacheKeyResult preparedCacheKey(const Job& job, const ApplyOptions& options) {
  PreparedCacheKeyResult r;
  r.status = hashFile(job.plan.path, r.key.plan);
  if (r.status.ok()) r.status = hashFile(job.plan.meshPath, r.key.garment);
  if (r.status.ok() && !job.plan.patternPath.empty()) r.status = hashFile(job.plan.patternPath, r.key.pattern);
  r.key.options = preparedOptionsTag(options) + jobTag(job);
  // The allowance plan always reads the default catalogue; the sewing and the stitching
  // may be given their own.
  const Catalog& shipped = defaultCatalog();
  r.key.tool = toolFingerprint(shipped);
  if (options.sew.catalog && options.sew.catalog != &shipped) r.key.tool += "; sewing tables fnv1a64:" + options.sew.catalog->fingerprint;
  if (options.stitching.catalog && options.stitching.catalog != &shipped)
    r.key.tool += "; stitching tables fnv1a64:" + options.stitching.catalog->fingerprint;
  // The version names a release, not a build: another build of the same version may cut or
  // fold differently. The bytes of the file this library was linked into tell builds apart.
  std::string build;
  r.key.tool += hashFile(buildFile(), build).ok() ? "; build " + build : "; build unknown";
  return r;
}

CachedPreparation prepareCached(const Job& job, const ApplyOptions& options, const std::string& path) {
  using clock = std::chrono::steady_clock;
  auto since = [](clock::time_point t) { return std::chrono::duration<double>(clock::now() - t).count(); };
  CachedPreparation out;
  PreparedCacheKey key;
  if (!path.empty()) {
    const auto t = clock::now();
    const PreparedCacheKeyResult kr = preparedCacheKey(job, options);
    if (!kr.status.ok()) {
      out.prepared.status = kr.status;
      return out;
    }
    key = kr.key;
    out.load = readPreparedCache(path, key, out.prepared, options.sew.catalog ? *options.sew.catalog : defaultCatalog());
    out.readSeconds = since(t);
    out.checked = true;
    if (out.load.ok()) {
      out.used = true;
      return out;
    }
  }
  out.prepared = prepareFabric(job, options);
  if (!out.prepared.status.ok() || path.empty()) return out;
  const auto t = clock::now();
  out.written = writePreparedCache(path, key, out.prepared);
  out.writeSeconds = since(t);
  return out;
}

const char* cacheStateName(CacheState state) {
  switch (state) {
    case CacheState::Ok: return "ok";
    case CacheState::Missing: return "missing";
    case CacheState::WrongVersion: return "wrong version";
    case CacheState::Stale: return "stale";
    case CacheState::Corrupt: return "corrupt";
  }
  return "corrupt";
}

Status writePreparedCache(const std::string& path, const PreparedCacheKey& key, const PreparedFabric& prepared) {
  if (!prepared.status.ok())
    return Status::failure(ExitCode::BadInput, formatLocated(path, "", "not written: the 2D work failed (" + prepared.status.message + ")"));
  for (const Piece& p : prepared.garment.pieces) {
    const TriMesh& m = p.mesh;
    bool deleted = false;
    for (auto v : m.all_vertices()) deleted = deleted || m.status(v).deleted();
    for (auto e : m.all_edges()) deleted = deleted || m.status(e).deleted();
    for (auto f : m.all_faces()) deleted = deleted || m.status(f).deleted();
    if (deleted)
      return Status::failure(ExitCode::BadInput, formatLocated(path, "", "not written: piece \"" + p.name + "\" has deleted mesh elements"));
  }
  std::vector<std::string> variations;
  for (const auto& op : prepared.sewing.operations) variations.push_back(op.variation ? op.variation->name : "");
  // The archive reads through non-const references (one layout for both directions); the
  // writer only copies out of them.
  Writer body;
  payload(body, const_cast<PreparedFabric&>(prepared), variations);
  Writer keyBlock;
  serialize(keyBlock, const_cast<PreparedCacheKey&>(key));

  Writer file;
  file.bytes.append(kMagic, sizeof kMagic);
  file.scalar(static_cast<uint32_t>(kPreparedCacheFormat));
  file.scalar(kByteOrderMark);
  file.scalar(static_cast<uint64_t>(keyBlock.bytes.size()));
  file.bytes += keyBlock.bytes;
  file.scalar(checksum64(keyBlock.bytes));
  file.scalar(static_cast<uint64_t>(body.bytes.size()));
  file.scalar(checksum64(body.bytes));
  file.bytes.reserve(file.bytes.size() + body.bytes.size());
  file.bytes += body.bytes;
  body.bytes = std::string();

  namespace fs = std::filesystem;
  const fs::path parent = fs::path(path).parent_path();
  std::error_code ec;
  if (!parent.empty()) fs::create_directories(parent, ec);
  if (ec) return Status::failure(ExitCode::WriteFailed, formatLocated(parent.string(), "", "cannot create folder: " + ec.message()));
  return writeFileAtomic(path, file.bytes);
}

CacheLoad readPreparedCache(const std::string& path, const PreparedCacheKey& expected, PreparedFabric& out,
                            const Catalog& catalog) {
  CacheLoad r;
  auto result = [&](CacheState state, std::string reason) {
    r.state = state;
    r.reason = std::move(reason);
    return r;
  };
  struct stat sb {};
  if (::stat(path.c_str(), &sb) != 0) return result(CacheState::Missing, "no file");
  std::string bytes;
  Status st = readFileToString(path, bytes);
  if (!st.ok()) return result(CacheState::Corrupt, st.message);
  r.bytes = bytes.size();

  Reader head(bytes.data(), bytes.size());
  std::string magic;
  head.chars(magic, sizeof kMagic);
  if (!head.ok() || magic != std::string(kMagic, sizeof kMagic)) return result(CacheState::Corrupt, "not a TrueSeams prepared-fabric cache");
  uint32_t version = 0, bom = 0;
  head.scalar(version);
  head.scalar(bom);
  if (!head.ok()) return result(CacheState::Corrupt, "truncated header");
  if (bom != kByteOrderMark) return result(CacheState::WrongVersion, "written on a machine of another byte order");
  if (version != kPreparedCacheFormat)
    return result(CacheState::WrongVersion,
                  "format version " + std::to_string(version) + ", this build reads " + std::to_string(kPreparedCacheFormat));
  size_t keyLength = 0;
  head.length(keyLength);
  std::string keyBytes;
  head.chars(keyBytes, keyLength);
  uint64_t keyHash = 0, payloadLength = 0, payloadHash = 0;
  head.scalar(keyHash);
  head.scalar(payloadLength);
  head.scalar(payloadHash);
  if (!head.ok()) return result(CacheState::Corrupt, "truncated header: " + head.error());
  if (checksum64(keyBytes) != keyHash) return result(CacheState::Corrupt, "key checksum mismatch");
  PreparedCacheKey key;
  {
    Reader kr(keyBytes.data(), keyBytes.size());
    serialize(kr, key);
    if (!kr.ok() || kr.remaining() != 0) return result(CacheState::Corrupt, "malformed key");
  }
  if (key.tool != expected.tool) return result(CacheState::Stale, "tool changed (trueseams version or build, or seam/stitch tables)");
  if (key.plan != expected.plan) return result(CacheState::Stale, "plan changed");
  if (key.garment != expected.garment) return result(CacheState::Stale, "garment file changed");
  if (key.pattern != expected.pattern) return result(CacheState::Stale, "pattern changed");
  if (key.options != expected.options) return result(CacheState::Stale, "options changed");

  if (head.remaining() != payloadLength)
    return result(CacheState::Corrupt, head.remaining() < payloadLength
                                           ? "truncated: " + std::to_string(head.remaining()) + " of " +
                                                 std::to_string(payloadLength) + " payload bytes"
                                           : std::to_string(head.remaining() - payloadLength) + " bytes after the payload");
  const std::string_view body(bytes.data() + head.offset(), payloadLength);
  if (checksum64(body) != payloadHash) return result(CacheState::Corrupt, "payload checksum mismatch");

  PreparedFabric pf;
  std::vector<std::string> variations;
  Reader pr(body.data(), body.size());
  payload(pr, pf, variations);
  if (!pr.ok()) return result(CacheState::Corrupt, "payload: " + pr.error());
  if (pr.remaining() != 0) return result(CacheState::Corrupt, "payload: " + std::to_string(pr.remaining()) + " bytes left over");
  const std::string bad = checkIndices(pf);
  if (!bad.empty()) return result(CacheState::Corrupt, "payload: " + bad);
  if (variations.size() != pf.sewing.operations.size()) return result(CacheState::Corrupt, "payload: not one variation per sewn operation");
  for (size_t i = 0; i < variations.size(); ++i) {
    fold::SewnOperation& op = pf.sewing.operations[i];
    const SeamTypeInfo* type = catalog.findSeamType(pf.resolved.operations[op.operation].op.seamType);
    if (!type || !type->profile) return result(CacheState::Corrupt, "payload: operation \"" + op.name + "\" names a seam type the tables lack");
    op.profile = type->profile;
    op.variation = op.profile->findVariation(variations[i]);
    if (!op.variation) return result(CacheState::Corrupt, "payload: operation \"" + op.name + "\" names a variation its seam type lacks");
  }
  pf.status = Status::success();
  measurePrepared(pf);  // derived, not stored: the same figures as the run that made it
  out = std::move(pf);
  return result(CacheState::Ok, "");
}

}  // namespace trueseams
