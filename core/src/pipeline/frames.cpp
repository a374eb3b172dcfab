#include "trueseams/pipeline/frames.h"

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>

#include "trueseams/io/obj_reader.h"
#include "trueseams/io/ply_reader.h"
#include "trueseams/util/error.h"

namespace trueseams {
namespace {

bool endsWithNoCase(const std::string& s, const std::string& suffix) {
  if (s.size() < suffix.size()) return false;
  return std::equal(suffix.rbegin(), suffix.rend(), s.rbegin(),
                    [](char a, char b) { return std::tolower(static_cast<unsigned char>(a)) == std::tolower(static_cast<unsigned char>(b)); });
}

/// Positions and triangles of an OBJ or PLY file, nothing else.
Status readMeshArrays(const std::string& path, std::vector<Vec3d>& positions, std::vector<std::array<int, 3>>& triangles) {
  if (endsWithNoCase(path, ".obj")) {
    io::ObjData obj;
    Status st = io::readObj(path, obj);
    if (!st.ok()) return st;
    positions = std::move(obj.v);
    triangles.clear();
    triangles.reserve(obj.faces.size());
    for (const auto& f : obj.faces) triangles.push_back(f.v);
    return {};
  }
  if (endsWithNoCase(path, ".ply")) {
    io::PlyData ply;
    Status st = io::readPly(path, ply);
    if (!st.ok()) return st;
    positions = std::move(ply.positions);
    triangles = std::move(ply.triangles);
    return {};
  }
  return Status::failure(ExitCode::BadInput, formatLocated(path, "", "unknown mesh file extension, expected .obj or .ply"));
}

/// The diagonal of the box of the vertices `triangles` use (0 with none or out of range).
double usedExtent(const std::vector<Vec3d>& positions, const std::vector<std::array<int, 3>>& triangles) {
  const double inf = std::numeric_limits<double>::infinity();
  Vec3d lo(inf, inf, inf), hi(-inf, -inf, -inf);
  for (const auto& t : triangles)
    for (int v : t) {
      if (v < 0 || static_cast<size_t>(v) >= positions.size()) return 0;
      lo.minimize(positions[v]);
      hi.maximize(positions[v]);
    }
  return hi[0] >= lo[0] ? (hi - lo).norm() : 0;
}

}  // namespace

Status readFrameReference(const std::string& garmentPath, FrameReference& out) {
  std::vector<Vec3d> positions;
  FrameReference r;
  r.garmentPath = garmentPath;
  Status st = readMeshArrays(garmentPath, positions, r.triangles);
  if (!st.ok()) return st;
  r.vertices = positions.size();
  r.extent = usedExtent(positions, r.triangles);
  out = std::move(r);
  return {};
}

Status readFrameReference(const Job& job, FrameReference& out) {
  FrameReference r;
  Status st = readFrameReference(job.plan.meshPath, r);
  if (!st.ok()) return st;
  r.unit = job.garment.sourceUnit;
  out = std::move(r);
  return {};
}

Status readFrame(const std::string& path, const FrameReference& reference, FrameDrape& out) {
  FrameDrape f;
  f.path = path;
  std::vector<std::array<int, 3>> triangles;
  Status st = readMeshArrays(path, f.positions, triangles);
  if (!st.ok()) return st;
  if (!(st = checkFrame(f, triangles, reference)).ok()) return st;
  out = std::move(f);
  return {};
}

Status checkFrame(const FrameDrape& f, const std::vector<std::array<int, 3>>& triangles, const FrameReference& reference) {
  const std::string& path = f.path;
  if (f.positions.size() != reference.vertices)
    return Status::failure(ExitCode::BadInput,
                           formatLocated(path, "", "the frame has " + std::to_string(f.positions.size()) + " vertices, the garment " +
                                                       reference.garmentPath + " has " + std::to_string(reference.vertices) +
                                                       "; a frame must be the same mesh with its vertices moved"));
  for (size_t v = 0; v < f.positions.size(); ++v) {
    const Vec3d mm = f.positions[v] * (reference.unit ? millimetresPer(*reference.unit) : 1.0);
    if (std::isfinite(mm[0]) && std::isfinite(mm[1]) && std::isfinite(mm[2])) continue;
    char at[160];
    std::snprintf(at, sizeof at, "(%g, %g, %g)", f.positions[v][0], f.positions[v][1], f.positions[v][2]);
    return Status::failure(ExitCode::BadInput, formatLocated(path, "vertex " + std::to_string(v + 1),
                                                             std::string(at) + " is not a finite position in millimetres"));
  }
  if (!triangles.empty()) {
    // Fan triangulation of the same polygons gives the same triangles, so any difference
    // is a different mesh (or the same one renumbered, which would sew the wrong places).
    if (triangles.size() != reference.triangles.size())
      return Status::failure(ExitCode::BadInput,
                             formatLocated(path, "", "the frame has " + std::to_string(triangles.size()) + " triangles, the garment " +
                                                         reference.garmentPath + " has " + std::to_string(reference.triangles.size())));
    for (size_t t = 0; t < triangles.size(); ++t)
      if (triangles[t] != reference.triangles[t])
        return Status::failure(ExitCode::BadInput,
                               formatLocated(path, "triangle " + std::to_string(t + 1),
                                             "its vertices differ from the garment " + reference.garmentPath +
                                                 "'s: a frame must keep the garment's vertex order"));
  }
  // After the triangles: a renumbered frame is told as such, not by a size its
  // mismatched vertices give.
  if (reference.extent > 0) {
    const double e = usedExtent(f.positions, reference.triangles), ratio = e / reference.extent;
    if (!(ratio <= kFrameSizeFactor && ratio >= 1 / kFrameSizeFactor)) {
      const std::string unit = reference.unit ? unitName(*reference.unit) : "units";
      char what[400];
      std::snprintf(what, sizeof what,
                    "the garment is %.4g %s across in this frame and %.4g in %s: %.3g times its size; a frame must be the "
                    "garment moved, in its file's unit (one written in another unit, or a simulation that blew up, is refused)",
                    e, unit.c_str(), reference.extent, reference.garmentPath.c_str(), ratio);
      return Status::failure(ExitCode::BadInput, formatLocated(path, "", what));
    }
  }
  return {};
}

FrameSetup prepareFrames(const Job& job, const PreparedFabric& prepared, const ApplyOptions& options) {
  FrameSetup setup;
  setup.lift = prepareLift(prepared);
  if (options.refineSupports) {
    setup.replay = lift::prepareReplay(job.garment, prepared.refinement.record);
    setup.status = setup.replay.status;
  }
  return setup;
}

LiftedFrame liftFrame(const Job& job, const PreparedFabric& prepared, const FrameDrape& frame, const ApplyOptions& options) {
  const FrameSetup setup = prepareFrames(job, prepared, options);
  if (!setup.status.ok()) {
    LiftedFrame out;
    out.status = Status::failure(setup.status.code, formatLocated(frame.path, "", setup.status.message));
    return out;
  }
  return liftFrame(job, prepared, setup, frame, options);
}

LiftedFrame liftFrame(const Job& job, const PreparedFabric& prepared, const FrameSetup& setup, const FrameDrape& frame,
                      const ApplyOptions& options) {
  LiftedFrame out;
  const auto t0 = std::chrono::steady_clock::now();
  JobLoadOptions lo;
  lo.drapedPositions = frame.positions;
  JobLoadResult fj = loadJob(job.plan.path, lo);
  if (!fj.status.ok()) {
    out.status = Status::failure(fj.status.code, formatLocated(frame.path, "", fj.status.message));
    return out;
  }
  // The frame's seams must resample into the plan's vertices: same pieces, pattern and
  // world ids, or the prepared fabric's supports would point at other triangles.
  const Garment& a = job.garment;
  const Garment& b = fj.job.garment;
  auto differs = [&](const std::string& what) {
    out.status = Status::failure(ExitCode::BadInput, formatLocated(frame.path, "", what + " (resampling its seams gave another mesh than the plan's drape; run `trueseams apply` on it alone)"));
    return out;
  };
  if (a.pieces.size() != b.pieces.size())
    return differs(std::to_string(b.pieces.size()) + " pieces, the plan's drape has " + std::to_string(a.pieces.size()));
  for (size_t p = 0; p < a.pieces.size(); ++p) {
    const Piece& pa = a.pieces[p];
    const Piece& pb = b.pieces[p];
    bool same = pa.mesh.n_vertices() == pb.mesh.n_vertices() && pa.mesh.n_faces() == pb.mesh.n_faces();
    for (size_t v = 0; same && v < pa.mesh.n_vertices(); ++v) {
      const VertexHandle h(static_cast<int>(v));
      same = pa.pattern(h) == pb.pattern(h) && pa.worldId(h) == pb.worldId(h);
    }
    for (size_t f = 0; same && f < pa.mesh.n_faces(); ++f) {
      const FaceHandle h(static_cast<int>(f));
      auto ia = pa.mesh.cfv_begin(h), ib = pb.mesh.cfv_begin(h);
      for (int k = 0; k < 3; ++k, ++ia, ++ib) same = same && ia->idx() == ib->idx();
    }
    if (!same) return differs("piece \"" + pa.name + "\" differs");
  }
  out.loadSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  const auto t1 = std::chrono::steady_clock::now();
  out.drape = prepared.garment;
  if (options.refineSupports) {
    lift::SupportRefinementOptions ro;  // only `smooth` matters to a replay
    const lift::ReplayedRefinement rr = lift::replayOn(setup.replay, b, ro);
    if (!rr.status.ok()) {
      out.status = Status::failure(rr.status.code, formatLocated(frame.path, "", rr.status.message));
      return out;
    }
    for (size_t p = 0; p < out.drape.pieces.size(); ++p) {
      TriMesh& m = out.drape.pieces[p].mesh;
      TRUESEAMS_ASSERT(rr.positions[p].size() == m.n_vertices(), "replayed refinement has another vertex count");
      for (auto v : m.vertices()) m.set_point(v, rr.positions[p][v.idx()]);
    }
  } else {
    for (size_t p = 0; p < out.drape.pieces.size(); ++p) {
      TriMesh& m = out.drape.pieces[p].mesh;
      TRUESEAMS_ASSERT(b.pieces[p].mesh.n_vertices() == m.n_vertices(), "frame garment has another vertex count");
      for (auto v : m.vertices()) m.set_point(v, b.pieces[p].mesh.point(v));
    }
  }
  out.refineSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
  out.lifted = liftFabric(prepared, out.drape, setup.lift, options);
  if (!out.lifted.status.ok()) out.status = Status::failure(out.lifted.status.code, formatLocated(frame.path, "", out.lifted.status.message));
  return out;
}

}  // namespace trueseams
