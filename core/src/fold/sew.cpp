#include "trueseams/fold/sew.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <initializer_list>
#include <limits>
#include <map>
#include <optional>
#include <unordered_map>
#include <unordered_set>

#include "trueseams/fabric/support.h"
#include "trueseams/garment/boundary_range.h"
#include "trueseams/garment/piece.h"
#include "trueseams/seamline/build_seamline.h"
#include "trueseams/util/error.h"
#include "trueseams/util/parallel.h"

namespace trueseams {
namespace fold {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

std::string mm(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", x);
  return buf;
}

/// How much of a normal's skew (its cosine against the seamline's own normal, in (0, 1])
/// Eq. 6 takes out: none below 15° (the normal optimisation's own bends, §4.2, follow the
/// smooth seamline's normals, and a profile read at u overruns the cut by under 3.5 %),
/// all of it past 40°, continuous between; at most to cos 60°. Taken out in full from 10°,
/// the fold's shear along the seam where the skew grows within one segment (the skirt's
/// back hem ends, 22°) put a kink in a side seam's bobbin thread.
double skewFactor(double cosine) {
  const double c0 = std::cos(15 * M_PI / 180), c1 = std::cos(40 * M_PI / 180);
  if (cosine >= c0) return 1.0;
  if (cosine <= c1) return std::max(cosine, 0.5);
  return 1.0 + (cosine - c0) * (c1 - 1.0) / (c1 - c0);
}

/// A located node: which side of the operation and where.
struct Hit {
  int side = -1;
  seamline::SeamlineCoordinates at;
};

class Sewing {
 public:
  /// `meshes` are read by the operations and changed only by the refinement and commit,
  /// which come after every operation has succeeded: a failed sewing leaves them as they
  /// were, with no copy of a garment's meshes held (~85 bytes a node).
  Sewing(const Garment& g, const ResolvedPlan& plan, const std::vector<Fabric>& fabrics, double resolution,
         std::vector<FabricMesh>& meshes, const SewOptions& options)
      : g_(g), plan_(plan), fabrics_(fabrics), res_(resolution), opt_(options), meshes_(meshes),
        cat_(options.catalog ? *options.catalog : defaultCatalog()) {
    if (opt_.heightmap.spacing <= 0) opt_.heightmap.spacing = resolution;
    pieceLocators_.resize(g.pieces.size());
    localToGlobal_.resize(meshes_.size());
    size_t nodes = 0;
    for (const FabricMesh& m : meshes_) nodes += m.positions.size();
    reserveNodes(nodes);
    for (size_t m = 0; m < meshes_.size(); ++m) {
      localToGlobal_[m].reserve(meshes_[m].positions.size());
      for (size_t n = 0; n < meshes_[m].positions.size(); ++n) addNode(static_cast<int>(m), static_cast<int>(n));
    }
    originalNodes_ = state_.size();
    double widest = 0;
    for (const auto& ro : plan_.operations) widest = std::max({widest, ro.op.allowance[0], ro.op.allowance[1]});
    // An acute corner puts the neighbouring allowance further along the seam than its width.
    extension_ = opt_.extension >= 0 ? opt_.extension : 2 * widest + 2 * res_;
    widest_ = widest;
  }

  Status run(SewResult& out) {
    out.nodesBefore = static_cast<int>(state_.size());
    const size_t units = plan_.operations.size() + 1;
    for (size_t k = 0; k < plan_.operations.size(); ++k) {
      Status st = sewOperation(static_cast<int>(k));
      if (!st.ok()) return st;
      reportProgress(opt_.onProgress, "folding", k + 1, units);
    }
    refine(out);
    reportProgress(opt_.onProgress, "folding", units, units);
    for (auto& op : ops_) measureLayers(op);
    out.nodesAfter = static_cast<int>(state_.size());
    return Status::success();
  }

  /// Writes supports and heights into the meshes; `replaced` gets the meshing's supports
  /// it overwrites (SewResult::replacedSupports).
  void commit(std::vector<std::pair<int, NodeSupport>>& replaced) {
    std::vector<std::unique_ptr<SupportLocator>> locators(g_.pieces.size());
    for (size_t gid = 0; gid < state_.size(); ++gid) {
      FabricMesh& m = meshes_[nodeMesh_[gid]];
      const int local = nodeLocal_[gid];
      const NodeState& s = state_[gid];
      m.height[local] = s.h;
      if (!changed_[gid] && gid < originalNodes_) continue;  // meshing's support holds
      auto& loc = locators[s.piece];
      if (!loc) loc = std::make_unique<SupportLocator>(g_.pieces[s.piece], s.piece);
      if (gid < originalNodes_) replaced.emplace_back(static_cast<int>(gid), m.support[local]);
      m.support[local] = loc->locate(s.position);
    }
  }

  std::vector<SewnOperation>& operations() { return ops_; }
  const std::vector<int>& nodeMesh() const { return nodeMesh_; }
  const std::vector<int>& nodeLocal() const { return nodeLocal_; }

 private:
  const Garment& g_;
  const ResolvedPlan& plan_;
  const std::vector<Fabric>& fabrics_;
  double res_;
  SewOptions opt_;
  std::vector<FabricMesh>& meshes_;
  const Catalog& cat_;
  double extension_ = 0;
  double widest_ = 0;  // the plan's widest allowance, mm
  size_t originalNodes_ = 0;  // nodes from meshing: global ids below this

  std::vector<std::vector<int>> localToGlobal_;
  std::vector<int> nodeMesh_, nodeLocal_;
  std::vector<NodeState> state_;
  // Per node: an operation put it at another place or on another piece (a flag, not a copy
  // of the rest state: 1 byte a node instead of 32).
  std::vector<char> changed_;
  std::vector<double> half_;
  // Per node: how much further than its fabric's half thickness the stack reaches from it
  // for a later operation's heightmap: the threads an earlier seam's stitches lay on it.
  std::vector<double> threadRoom_;
  std::vector<std::vector<int>> nodesOnPiece_;  // rebuilt per operation
  std::vector<SewnOperation> ops_;
  // Per op, per side, per segment: bit 0 when the side goes on before its start (a chunk
  // before it, or the side closes there), bit 1 after its end.
  std::vector<std::array<std::vector<char>, 2>> continues_;
  mutable std::vector<std::unique_ptr<SupportLocator>> pieceLocators_;  // lazily, per piece

  int addNode(int mesh, int local) {
    const int gid = static_cast<int>(state_.size());
    const FabricMesh& m = meshes_[mesh];
    localToGlobal_[mesh].push_back(gid);
    nodeMesh_.push_back(mesh);
    nodeLocal_.push_back(local);
    NodeState s;
    s.piece = m.piece >= 0 ? m.piece : mesh;
    s.position = m.positions[local];
    s.h = 0;
    state_.push_back(s);
    changed_.push_back(0);
    const Piece& p = g_.pieces[s.piece];
    const int fi = std::clamp(p.fabric, 0, static_cast<int>(fabrics_.size()) - 1);
    half_.push_back(0.5 * fabrics_[fi].thickness);
    threadRoom_.push_back(0);
    return gid;
  }

  /// Room for `total` nodes in the per-node arrays, exactly: they are most of the sewing's
  /// memory, and grown by doubling they would hold up to twice that at its peak.
  void reserveNodes(size_t total) {
    state_.reserve(total);
    changed_.reserve(total);
    half_.reserve(total);
    threadRoom_.reserve(total);
    nodeMesh_.reserve(total);
    nodeLocal_.reserve(total);
  }

  double pieceThickness(int piece) const {
    const int fi = std::clamp(g_.pieces[piece].fabric, 0, static_cast<int>(fabrics_.size()) - 1);
    return fabrics_[fi].thickness;
  }

  /// The largest distance from a node of `piece` to `side`'s seamline polyline, mm: the
  /// reach of a capture that takes everything.
  double reachOf(const seamline::SeamlineSide& side, int piece) const {
    double reach = 0;
    for (size_t gid = 0; gid < state_.size(); ++gid) {
      if (state_[gid].piece != piece) continue;
      const Vec2d& p = state_[gid].position;
      double best = kInf;
      for (int k = 0; k < side.segments(); ++k) {
        const Vec2d a = side.points[side.segmentStart[k]], b = side.points[side.segmentStart[k] + 1];
        const Vec2d d = b - a;
        const double l2 = d.sqrnorm();
        const double t = l2 > 0 ? std::clamp(((p - a) | d) / l2, 0.0, 1.0) : 0.0;
        best = std::min(best, (p - (a + t * d)).norm());
      }
      reach = std::max(reach, best);
    }
    return reach;
  }

  /// `goesOn`: the op's handovers (per side, per segment, as continues_ holds them).
  std::optional<Hit> locate(const SewnOperation& op, const std::array<std::vector<char>, 2>& goesOn, int gid) const {
    std::optional<Hit> best;
    for (int s = 0; s < op.seamline.sideCount; ++s) {
      auto c = op.locators[s]->locate(state_[gid].piece, state_[gid].position);
      if (!c) continue;
      // Beyond a seamline lies allowance, and past a side's end the crease runs on through
      // allowances only: never into the piece itself, which a dart has across its other leg
      // and beyond its tip. (A piece fold's other half is the piece: it takes everything.)
      // Nodes on the seamline or its end lines (cut there by meshing) are the side's own.
      const double tol = 1e-3 * res_;
      const auto& side = op.seamline.sides[s];
      const double past = c->alpha < 0 ? -c->alpha * side.segmentLength(c->segment)
                                       : c->alpha > 1 ? (c->alpha - 1) * side.segmentLength(c->segment) : 0.0;
      const bool beyond = c->u > tol && !op.capturesAllOutside[s];
      // Except within 45° of the end line, past any end. Where a chunk hands over to the
      // next (or a cyclic side closes) there lies the wedge between its normal and the
      // earlier seam that joins the next chunk's piece, which the next chunk's region does
      // not reach (taken with a resolution's slack). At an open end, a piece's corner off
      // square leaves a sliver of the piece there: fabric the profile moves (a lapped seam
      // raises its over-ply to the cut edge) would stop a node or two short of the edge, a
      // wall of two layers beside flat fabric (the GarmentCode skirt's LSb side seams at its
      // waist, 23° off square: 28 intersecting pairs; 8 with 5° of sliver taken, 4 with 15°,
      // none with 45°).
      const bool handsOver = (c->alpha > 1 && goesOn[s][c->segment] & 2) || (c->alpha < 0 && goesOn[s][c->segment] & 1);
      const bool wedge = past > tol && !beyond && past <= std::abs(c->u) + (handsOver ? res_ : tol);
      if ((beyond || past > tol) && !wedge && insidePiece(state_[gid].piece, state_[gid].position)) continue;
      // Past a chunk's inner end (SeamlineSide::extendAtHandovers) only that wedge is this
      // chunk's: what lies further on belongs to the earlier seam's allowance.
      const bool innerEnd = (c->alpha > 1 && side.handsOverAfter(c->segment)) || (c->alpha < 0 && side.handsOverBefore(c->segment));
      if (past > tol && innerEnd && !wedge) continue;
      if (!best || std::abs(c->u) < std::abs(best->at.u)) best = Hit{s, *c};
    }
    return best;
  }

  /// Made on first use. Not thread-safe then: made before work on several threads asks it.
  const SupportLocator& pieceLocator(int piece) const {
    auto& loc = pieceLocators_[piece];
    if (!loc) loc = std::make_unique<SupportLocator>(g_.pieces[piece], piece);
    return *loc;
  }

  bool insidePiece(int piece, const Vec2d& p) const { return !pieceLocator(piece).locate(p).outside; }

  /// The profile inputs at one point of the seam: plates from the heightmaps there.
  ProfileInputs inputsAt(const SewnOperation& op, int side, const seamline::SeamlineCoordinates& at) const {
    ProfileInputs in = op.base;
    const auto& own = op.seamline.sides[side];
    in.plate[side] = op.heightmaps[side].at(own.arcLength(at.segment, at.alpha));
    if (op.seamline.sideCount == 2) {
      const auto p = op.seamline.partner(side, at);
      in.plate[1 - side] = op.heightmaps[1 - side].at(op.seamline.sides[1 - side].arcLength(p.segment, p.alpha));
    }
    return in;
  }

  /// The profile of `hit`'s side at its place, or the refusal naming the operation, the side
  /// and the place; `leastAllowance` as buildSide's.
  Status profileAt(const SewnOperation& op, const Hit& hit, SideProfile& sp, double* leastAllowance = nullptr) const {
    std::string error;
    if (buildSide(*op.profile, *op.variation, hit.side, inputsAt(op, hit.side, hit.at), sp, error, leastAllowance))
      return Status::success();
    const auto& own = op.seamline.sides[hit.side];
    return Status::failure(ExitCode::BadInput,
                           plan_.operations[op.operation].op.jsonPath + ": side " + "AB"[hit.side] + " at " +
                               mm(own.arcLength(hit.at.segment, hit.at.alpha)) + " mm along the seamline: " + error);
  }

  /// A fold refused at one node for want of allowance: where another node of the operation
  /// needs more still, that node's refusal instead, so that the allowance the message names
  /// folds the whole operation (the first one's figure was refused again further along the
  /// GarmentCode skirt's hem, where its side seams stack more layers).
  Status worstRefusal(const SewnOperation& op, const std::vector<std::pair<int, Hit>>& hits, Status refusal,
                      double least) const {
    if (!std::isfinite(least)) return refusal;
    for (const auto& [gid, h] : hits) {
      SideProfile sp;
      double need = std::numeric_limits<double>::quiet_NaN();
      Status st = profileAt(op, h, sp, &need);
      if (!st.ok() && std::isfinite(need) && need > least) {
        least = need;
        refusal = std::move(st);
      }
    }
    return refusal;
  }

  /// Eq. 6 and §5.3 for one captured node: folds it and moves it to its new support.
  Status foldNode(SewnOperation& op, int gid, const Hit& hit, double* leastAllowance = nullptr) {
    SideProfile sp;
    if (Status st = profileAt(op, hit, sp, leastAllowance); !st.ok()) return st;
    NodeState& s = state_[gid];
    CapturedNode c;
    c.node = gid;
    c.side = hit.side;
    c.at = hit.at;
    c.h = s.h;
    // Eq. 6 reads u as the distance from the seamline; where N(α) runs askew along an
    // earlier seam (a pinned or shared normal, §6.1) the fabric at distance d lies at
    // u = d / cos: the profile is read at d and stretched back along N, so that its creases
    // stay parallel to the seamline and the cut edge ends where the profile does (a
    // double-turned hem's last turn ran on into its own crease at a shirt's back neck).
    const double k = opt_.skewedFold ? skewFactor(op.seamline.sides[hit.side].normalCosine(hit.at.segment, hit.at.alpha)) : 1.0;
    c.heading = sp.path.heading(hit.at.u * k);
    c.turning = sp.path.turning(hit.at.u * k);
    Vec2d folded = sp.path.map(hit.at.u * k, s.h);
    if (k != 1.0) folded[0] /= k;
    c.folded = folded;
    c.moved = std::abs(folded[0] - hit.at.u) > 1e-12 || std::abs(folded[1] - s.h) > 1e-12;
    // §5.3 holds for fabric the profile leaves where it is, too: a lapped seam's under-ply
    // runs on flat beyond its seamline, under the partner, and lies on the partner's piece
    // (held on its own, its boundary triangles extrapolated would run straight on where the
    // drape turns: the GarmentCode skirt's LSb side seams, 22 k intersecting pairs).
    const double onLine = 1e-3 * res_;  // a node on the seamline is its own piece's (locate)
    const bool across = !c.moved && op.seamline.sideCount == 2 && hit.at.u > onLine && !op.capturesAllOutside[hit.side];
    if (c.moved || across) {
      seamline::SeamlineCoordinates to{hit.at.segment, hit.at.alpha, folded[0]};
      int side = hit.side;
      // §5.3: beyond the seamline lies the partner's piece.
      if (op.seamline.sideCount == 2 && to.u > 0) {
        to = op.seamline.partner(hit.side, to);
        side = 1 - hit.side;
        ++op.figures.changedPiece[hit.side];
      }
      const auto& target = op.seamline.sides[side];
      const int piece = target.pieceOf(to.segment);
      const Vec2d position = target.position(to.segment, to.alpha, to.u);
      if (piece != s.piece || position != s.position) changed_[gid] = 1;
      s.piece = piece;
      s.position = position;
      s.h = folded[1];
      if (c.moved) ++op.figures.moved[hit.side];
    }
    op.captured.push_back(c);
    return Status::success();
  }

  Status sewOperation(int k) {
    const auto t0 = std::chrono::steady_clock::now();
    const ResolvedOperation& ro = plan_.operations[k];
    const std::string& where = ro.op.jsonPath;
    auto fail = [&](const std::string& what) { return Status::failure(ExitCode::BadInput, where + ": " + what); };
    const SeamTypeInfo* type = cat_.findSeamType(ro.op.seamType);
    if (!type) return fail("unknown seam type \"" + ro.op.seamType + "\"");
    if (!type->profile) return fail("seam type " + type->names.front() + " has no profile geometry in its table: it cannot be folded");
    SewnOperation op;
    op.operation = k;
    op.name = ro.op.name;
    op.profile = type->profile;
    std::string variation = ro.op.variation.empty() ? type->variations.front() : ro.op.variation;
    // A dart (a seam of a piece with itself whose sides meet at the tip) cannot be pressed
    // open: its wedge is one piece of fabric, folded in half along the middle. Pressed
    // open it would tear along that middle, unless slashed. A seamster presses it to one
    // side.
    if (isDart(ro) && variation.rfind("open/", 0) == 0) {
      const std::string pressed = "side-a/" + variation.substr(5);
      if (op.profile->findVariation(pressed)) {
        op.warnings.push_back(ro.op.jsonPath + " (" + ro.op.name + "): a dart cannot be pressed open without slashing it; pressed to side A (" +
                              pressed + ")");
        variation = pressed;
      }
    }
    op.variation = op.profile->findVariation(variation);
    if (!op.variation) return fail("seam type " + type->names.front() + " has no profile for variation \"" + ro.op.variation + "\"");

    // Fold lines cross the whole cut piece.
    double foldReach = 0;
    if (ro.op.kind == OperationKind::PieceFold && ro.foldPiece >= 0) {
      Vec2d lo(kInf), hi(-kInf);
      for (size_t gid = 0; gid < state_.size(); ++gid)
        if (state_[gid].piece == ro.foldPiece) {
          lo.minimize(state_[gid].position);
          hi.maximize(state_[gid].position);
        }
      foldReach = hi[0] >= lo[0] ? (hi - lo).norm() + res_ : 0.0;
    }
    seamline::SeamlineBuildResult built = seamline::buildSeamline(g_, ro, foldReach, {extension_, extension_});
    if (!built.status.ok()) return built.status;
    op.seamline = std::move(built.seamline);
    const int sides = op.seamline.sideCount;

    // Base inputs and the nominal (single layer) plates.
    double thinnest = kInf;
    std::array<double, 2> sideThickness{{kInf, kInf}};
    for (int s = 0; s < sides; ++s) {
      for (int piece : op.seamline.sides[s].vertexPiece) sideThickness[s] = std::min(sideThickness[s], pieceThickness(piece));
      thinnest = std::min(thinnest, sideThickness[s]);
    }
    op.base.thickness = thinnest;
    op.base.clearance = opt_.clearanceFraction * thinnest;
    op.base.thread = stitchThreadDiameter(ro.op, cat_);  // for turns that hold the stitches (§8)
    if (ro.op.kind == OperationKind::Seam) op.base.width = {ro.op.allowance[0], ro.op.allowance[1]};
    else if (ro.op.kind == OperationKind::EdgeFinish) op.base.width = {ro.op.allowance[0], 0.0};
    ProfileInputs nominal = op.base;
    for (int s = 0; s < sides; ++s) nominal.plate[s] = {0.5 * sideThickness[s], 0.5 * sideThickness[s]};

    // Capture widths: from the profile at nominal plates, widened below if the real plates
    // reach further; "all" = as far as the side's pieces go.
    std::array<double, 2> inside{{0, 0}}, outside{{0, 0}};
    std::array<bool, 2> allIn{{false, false}}, allOut{{false, false}};
    for (int s = 0; s < sides; ++s) {
      allIn[s] = capturesAll(*op.profile, *op.variation, s, true);
      allOut[s] = capturesAll(*op.profile, *op.variation, s, false);
      if (!allIn[s] && !allOut[s]) continue;
      const auto& side = op.seamline.sides[s];
      double reach = 0;
      for (int piece : piecesOf({&side})) reach = std::max(reach, reachOf(side, piece));
      reach += res_;
      if (allIn[s]) inside[s] = nominal.depth[s] = reach;
      if (allOut[s]) outside[s] = nominal.span[s] = reach;
    }
    {
      CaptureRegion region;
      std::string error;
      if (!captureWidths(*op.profile, *op.variation, nominal, sides, region, error))
        return fail("for a single layer of fabric: " + error);
      for (int s = 0; s < sides; ++s) {
        if (!allIn[s]) inside[s] = region.inside[s];
        // Beyond the seamline lies the side's allowance, and what earlier folds put there: a
        // neighbouring edge's allowance turned under at an acute corner lands up to its own
        // width further out.
        if (!allOut[s]) outside[s] = region.outside[s] + widest_;
      }
    }
    // Nodes stay where the earlier operations left them until this one folds (below).
    rebuildNodesOnPieces();
    extendToCutEdges(op.seamline, inside, outside);
    pinEndsOnEarlierSeams(op.seamline);
    shareTransitionNormals(ro, op.seamline);
    for (int s = 0; s < sides; ++s) {
      auto& side = op.seamline.sides[s];
      // §4.2: normals whose capture lines do not cross within μ_max.
      const double muMax = std::max(inside[s], outside[s]);
      op.figures.normals[s] = seamline::optimizeSeamlineNormals(side, muMax, opt_.normals);
      if (!op.figures.normals[s].status.ok()) {
        const int v = std::max(0, op.figures.normals[s].worstVertex);
        double sigma = 0;
        for (int q = 0; q < side.segments(); ++q)
          if (side.segmentStart[q] <= v) sigma = side.arcStart[q] + (v - side.segmentStart[q]) * side.segmentLength(q);
        return Status::failure(op.figures.normals[s].status.code,
                               where + ": side " + "AB"[s] + " near " + mm(sigma) + " mm along the seamline: " +
                                   op.figures.normals[s].status.message);
      }
    }

    // Beyond the seamline the capture reaches the allowance's own cut edge, wherever earlier
    // folds put it (then the normals again, for the wider μ_max).
    for (int s = 0; s < sides; ++s) {
      if (allOut[s]) continue;
      const double reach = allowanceReach(op.seamline.sides[s], inside[s], outside[s]);
      if (!(reach > outside[s])) continue;
      outside[s] = reach;
      auto& side = op.seamline.sides[s];
      op.figures.normals[s] = seamline::optimizeSeamlineNormals(side, std::max(inside[s], outside[s]), opt_.normals);
      if (!op.figures.normals[s].status.ok()) return fail("side " + std::string(1, "AB"[s]) + ": " + op.figures.normals[s].status.message);
    }
    for (int s = 0; s < sides; ++s) {
      const seamline::NormalResult& n = op.figures.normals[s];
      if (n.angleFactor > opt_.normals.angleFactor)
        op.warnings.push_back(where + " (" + ro.op.name + "): side " + "AB"[s] + ", a closed seamline of " +
                              mm(op.seamline.sides[s].length()) + " mm, turns its normals at up to " + mm(n.angleFactor) +
                              " d/μ (Eq. 10 asks " + mm(opt_.normals.angleFactor) + " d/μ, which would need a loop of " +
                              mm(2 * M_PI * std::max(inside[s], outside[s]) / opt_.normals.angleFactor) +
                              " mm for its capture of " + mm(std::max(inside[s], outside[s])) + " mm): its capture lines come closer to crossing than the paper's margin");
    }
    op.capturesAllOutside = allOut;
    const std::array<std::vector<char>, 2> goesOn = handovers(op.seamline);
    for (int attempt = 0;; ++attempt) {
      for (int s = 0; s < sides; ++s) {
        // The handover wedge (locate) lies within 45° of the end normal, u in [−inside, 0].
        op.seamline.sides[s].extendAtHandovers = inside[s] + res_;
        op.locators[s] = std::make_shared<seamline::SeamlineLocator>(op.seamline.sides[s], inside[s], outside[s]);
      }
      // §4.3: capture, from the nodes as the earlier operations left them.
      // Each node is located on its own: in blocks side by side, gathered in node order.
      std::vector<int> candidates;
      for (int piece : piecesOf({&op.seamline.sides[0], sides == 2 ? &op.seamline.sides[1] : nullptr})) {
        if (piece < 0 || piece >= static_cast<int>(nodesOnPiece_.size())) continue;
        candidates.insert(candidates.end(), nodesOnPiece_[piece].begin(), nodesOnPiece_[piece].end());
        pieceLocator(piece);  // made here, not on the workers
      }
      constexpr size_t kBlock = 4096;
      std::vector<std::vector<std::pair<int, Hit>>> blockHits((candidates.size() + kBlock - 1) / kBlock);
      parallelFor(blockHits.size(), opt_.threads, [&](size_t b) {
        for (size_t i = b * kBlock; i < std::min(candidates.size(), (b + 1) * kBlock); ++i)
          if (auto h = locate(op, goesOn, candidates[i])) blockHits[b].push_back({candidates[i], *h});
      });
      std::vector<std::pair<int, Hit>> hits;
      for (const auto& bh : blockHits) hits.insert(hits.end(), bh.begin(), bh.end());
      // Reach of everything-capturing sides (piece folds, bindings).
      for (int s = 0; s < sides; ++s) {
        op.base.span[s] = allOut[s] ? 0.0 : outside[s];
        op.base.depth[s] = allIn[s] ? 0.0 : inside[s];
      }
      for (const auto& [gid, h] : hits) {
        if (allOut[h.side]) op.base.span[h.side] = std::max(op.base.span[h.side], h.at.u);
        if (allIn[h.side]) op.base.depth[h.side] = std::max(op.base.depth[h.side], -h.at.u);
      }
      // §5.2: heightmaps from the captured nodes before folding, earlier seams' threads
      // included (markThreadRoom).
      for (int s = 0; s < sides; ++s) {
        std::vector<HeightSample> samples;
        const auto& side = op.seamline.sides[s];
        for (const auto& [gid, h] : hits)
          if (h.side == s) samples.push_back({side.arcLength(h.at.segment, h.at.alpha), state_[gid].h, half_[gid] + threadRoom_[gid]});
        op.heightmaps[s] = Heightmap(side.length(), samples, 0.5 * sideThickness[s], opt_.heightmap);
        op.figures.maxPlate[s] = op.heightmaps[s].maxThickness();
      }
      // Thicker plates than a single layer reach further into the piece: widen the capture
      // until it holds every node the profile moves (identity below −inside).
      bool widened = false;
      for (int s = 0; s < sides && attempt < 4; ++s) {
        if (allIn[s]) continue;
        const auto& side = op.seamline.sides[s];
        const Heightmap& hm = op.heightmaps[s];
        for (int q = 0; q < hm.sampleCount(); ++q) {
          const double sigma = q * hm.spacing();
          int seg = 0;
          while (seg + 1 < side.segments() && side.arcStart[seg + 1] <= sigma) ++seg;
          const double len = side.segmentLength(seg);
          const seamline::SeamlineCoordinates at{seg, len > 0 ? (sigma - side.arcStart[seg]) / len : 0.0, 0.0};
          CaptureRegion region;
          std::string error;
          // A profile that cannot be built here is reported when its nodes are folded.
          if (!captureWidths(*op.profile, *op.variation, inputsAt(op, s, at), sides, region, error)) break;
          if (region.inside[s] > inside[s]) {
            inside[s] = 1.25 * region.inside[s];
            widened = true;
          }
        }
      }
      if (widened) continue;
      // Eq. 6 and §5.3.
      continues_.push_back(goesOn);
      ops_.push_back(std::move(op));
      SewnOperation& live = ops_.back();
      live.captured.reserve(hits.size());
      for (int s = 0; s < sides; ++s) {
        live.figures.captureInside[s] = inside[s];
        live.figures.captureOutside[s] = outside[s];
      }
      for (const auto& [gid, h] : hits) {
        ++live.figures.captured[h.side];
        double least = std::numeric_limits<double>::quiet_NaN();
        Status st = foldNode(live, gid, h, &least);
        if (!st.ok()) return worstRefusal(live, hits, std::move(st), least);
      }
      // Rows at the thickest plates, for the report and for stitching.
      ProfileInputs thick = live.base;
      for (int s = 0; s < sides; ++s) thick.plate[s] = {live.heightmaps[s].maxUp(), live.heightmaps[s].maxDown()};
      live.figures.rows = evaluateRows(*live.profile, *live.variation, thick);
      if (opt_.threadsTakeRoom) markThreadRoom(live);
      break;
    }
    ops_.back().figures.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return Status::success();
  }

  /// §8 after §5.2: the stitches of `op` lay threads on both faces of its stack along its
  /// needle rows (needle above, bobbin or looper below), so a later seam that turns this one
  /// must fold around them too. Otherwise an early seam's bobbin, turned into a later hem's
  /// crease with its allowance, lies where the bobbin before the turn lies (the GarmentCode
  /// skirt's side seams pressed to one side under raw-edge hems: 212 thread-thread
  /// crossings; 12 with). The nodes the thread lies on, folded to within a thread diameter
  /// of a row, reach a thread diameter further on both sides (none in a seam pressed open:
  /// its row runs in the ditch between the two turns, clear of them). (Taken by the nodes within
  /// half a resolution more, the flat-packed fixtures' junctions, where the lift is weak,
  /// got worse: the shirt's underarm 19 -> 48 intersecting pairs, the 5 mm sweatshirt's
  /// 290 -> 892.)
  void markThreadRoom(const SewnOperation& op) {
    const double d = op.base.thread;
    if (!(d > 0) || op.figures.rows.empty()) return;
    for (const CapturedNode& c : op.captured) {
      const double mu = c.side == 0 ? c.folded[0] : -c.folded[0];  // side A's frame, as the rows
      for (double row : op.figures.rows)
        if (std::abs(mu - row) <= d) {
          threadRoom_[c.node] = std::max(threadRoom_[c.node], d);
          break;
        }
    }
  }

  /// Which segment ends of each side hand over to another chunk (see continues_): the
  /// chunks' inner ends (SeamlineSide::handsOverBefore), and the side's two ends when they
  /// meet in 3D (a cyclic side).
  std::array<std::vector<char>, 2> handovers(const seamline::Seamline& sl) const {
    std::array<std::vector<char>, 2> out;
    for (int s = 0; s < sl.sideCount; ++s) {
      const auto& side = sl.sides[s];
      out[s].assign(side.segments(), 0);
      const int chunks = static_cast<int>(side.chunkStart.size()) - 1;
      if (chunks < 2 || side.closed) continue;
      for (int k = 0; k < side.segments(); ++k) {
        if (side.handsOverBefore(k)) out[s][k] |= 1;
        if (side.handsOverAfter(k)) out[s][k] |= 2;
      }
      auto world = [&](int i) { return g_.pieces[side.vertexPiece[i]].mesh.point(VertexHandle(side.vertexMesh[i])); };
      const int last = static_cast<int>(side.points.size()) - 1;
      if (side.vertexMesh[0] >= 0 && side.vertexMesh[last] >= 0 && (world(0) - world(last)).norm() <= 0.01 * res_) {
        out[s][0] |= 1;
        out[s][side.segments() - 1] |= 2;
      }
    }
    return out;
  }

  /// How far beyond `side`'s seamline its allowance reaches: per stretch of 2 resolutions
  /// along the seamline, the largest u up to which allowance nodes of the side's pieces
  /// follow each other from the seamline without a gap; at least `outside`, at most two
  /// allowance widths more. Past the nominal width lie the corners of neighbouring
  /// allowances that earlier seams turned under at this one's ends (the shirt's shoulder
  /// point: the sleeve top seam folds the armhole allowance's corner under, up to 21 mm
  /// from the armhole seamline): cut short, the capture would fold part of that layer and
  /// leave the rest where it lay, 30 mm and a layer apart.
  double allowanceReach(const seamline::SeamlineSide& side, double inside, double outside) {
    const double cap = outside + 2 * widest_, gap = 3 * res_, bin = 2 * res_;
    const seamline::SeamlineLocator wide(side, inside, cap);
    std::vector<std::pair<long long, double>> hits;  // (stretch, u)
    for (int piece : piecesOf({&side})) {
      if (piece < 0 || piece >= static_cast<int>(nodesOnPiece_.size())) continue;
      for (int gid : nodesOnPiece_[piece]) {
        const auto c = wide.locate(piece, state_[gid].position);
        if (!c || !(c->u > 0) || insidePiece(piece, state_[gid].position)) continue;
        hits.push_back({static_cast<long long>(std::floor(side.arcLength(c->segment, c->alpha) / bin)), c->u});
      }
    }
    std::sort(hits.begin(), hits.end());
    double reach = outside;
    for (size_t i = 0; i < hits.size();) {
      double r = 0;
      size_t j = i;
      for (; j < hits.size() && hits[j].first == hits[i].first; ++j)
        if (hits[j].second - r <= gap) r = std::max(r, hits[j].second);
      reach = std::max(reach, std::min(cap, r + res_));
      i = j;
    }
    return reach;
  }

  /// Past an open end the crease runs on through the neighbouring allowance to the cut edge
  /// (a seam is pressed along its whole cut length). Where the next edge leaves the seam at
  /// a shallow angle θ that allowance runs on for about w / sin θ, beyond the default
  /// extension: cut short there, the capture would fold a node and leave its neighbour flat
  /// (the shirt's sleeve underarm: one node folded under by the underarm seam, the next one
  /// only by the armhole, 6 mm and two layers apart). So each open end's extension reaches
  /// the last allowance node of its piece in the capture strip past it that fabric joins
  /// to the end without a gap, up to ten allowance widths.
  void extendToCutEdges(seamline::Seamline& sl, const std::array<double, 2>& inside, const std::array<double, 2>& outside) {
    const double gap = 3 * res_, cap = 10 * widest_ + 2 * res_;
    for (int s = 0; s < sl.sideCount; ++s) {
      auto& side = sl.sides[s];
      if (side.closed || side.points.size() < 2) continue;
      const double half = std::max(inside[s], outside[s]);
      for (int end = 0; end < 2; ++end) {
        double& extend = end == 0 ? side.extendBefore : side.extendAfter;
        if (!(extend > 0)) continue;
        const size_t last = side.points.size() - 1;
        const Vec2d p0 = end == 0 ? side.points[0] : side.points[last];
        Vec2d d = end == 0 ? side.points[0] - side.points[1] : side.points[last] - side.points[last - 1];
        const double len = d.norm();
        if (!(len > 0)) continue;
        d /= len;
        const int piece = end == 0 ? side.vertexPiece[0] : side.vertexPiece[last];
        if (piece < 0 || piece >= static_cast<int>(nodesOnPiece_.size())) continue;
        std::vector<double> along;
        for (int gid : nodesOnPiece_[piece]) {
          const Vec2d q = state_[gid].position - p0;
          const double t = q | d;
          if (!(t > 0) || t > cap) continue;
          if (std::abs(d[0] * q[1] - d[1] * q[0]) > half) continue;
          if (insidePiece(piece, state_[gid].position)) continue;  // never captured past an end
          along.push_back(t);
        }
        std::sort(along.begin(), along.end());
        double reach = 0;
        for (double t : along) {
          if (t - reach > gap) break;
          reach = t;
        }
        extend = std::max(extend, std::min(cap, reach + res_));
      }
    }
  }

  /// Where a side ends on a seam sewn before, its normal there runs along that seam
  /// (§6.1): folding then moves fabric along the earlier seam, never across it, so the two
  /// pieces an earlier seam joined stay on their own sides of it.
  void pinEndsOnEarlierSeams(seamline::Seamline& sl) const {
    std::map<std::pair<int, int>, Vec2d> tangent;  // (piece, mesh vertex) -> unit tangent
    for (const auto& earlier : ops_)
      for (int s = 0; s < earlier.seamline.sideCount; ++s) {
        const auto& side = earlier.seamline.sides[s];
        for (size_t c = 0; c + 1 < side.chunkStart.size(); ++c) {
          const int first = side.segmentStart[side.chunkStart[c]];
          const int last = side.segmentStart[side.chunkStart[c + 1] - 1] + 1;
          for (int i = first; i <= last; ++i) {
            if (side.vertexMesh[i] < 0) continue;
            const Vec2d d = side.points[std::min(i + 1, last)] - side.points[std::max(i - 1, first)];
            const double l = d.norm();
            if (l > 0) tangent[{side.vertexPiece[i], side.vertexMesh[i]}] = d / l;
          }
        }
      }
    if (tangent.empty()) return;
    for (int s = 0; s < sl.sideCount; ++s) {
      auto& side = sl.sides[s];
      if (side.closed) continue;
      const std::vector<Vec2d> ref = seamline::averagedNormals(side);
      for (size_t c = 0; c + 1 < side.chunkStart.size(); ++c)
        for (int i : {side.segmentStart[side.chunkStart[c]], side.segmentStart[side.chunkStart[c + 1] - 1] + 1}) {
          auto it = tangent.find({side.vertexPiece[i], side.vertexMesh[i]});
          if (it == tangent.end()) continue;
          const double along = it->second | ref[i];
          // An earlier seam running on in this side's own direction gives no normal.
          if (std::abs(along) < 0.3) continue;
          side.pinned[i] = along > 0 ? it->second : -it->second;
        }
    }
  }

  /// The earlier seam that joins mesh vertex `va` of piece `pa` to vertex `vb` of `pb` at
  /// one of its ends (Fig. 10's segments s_a, s_b): the directions of its segments incident
  /// there, on each piece, pointing away from the junction (unit); nothing if no earlier
  /// seam ends there joining the two.
  std::optional<std::pair<Vec2d, Vec2d>> earlierSeamAt(int pa, int va, int pb, int vb) const {
    for (const auto& earlier : ops_) {
      if (earlier.seamline.sideCount != 2) continue;
      for (int sa = 0; sa < 2; ++sa) {
        const auto& A = earlier.seamline.sides[sa];
        const auto& B = earlier.seamline.sides[1 - sa];
        const int K = A.segments();
        if (B.segments() != K) continue;
        for (int k = 0; k < K; ++k)
          for (int end = 0; end < 2; ++end) {
            const int v = A.segmentStart[k] + end;
            if (A.vertexPiece[v] != pa || A.vertexMesh[v] != va) continue;
            // Segment k at α = end is segment K-1-k at α = 1 - end on the partner.
            const int w = B.segmentStart[K - 1 - k] + (1 - end);
            if (B.vertexPiece[w] != pb || B.vertexMesh[w] != vb) continue;
            const Vec2d da = end == 0 ? A.points[v + 1] - A.points[v] : A.points[v - 1] - A.points[v];
            const Vec2d db = end == 0 ? B.points[w - 1] - B.points[w] : B.points[w + 1] - B.points[w];
            if (da.sqrnorm() == 0 || db.sqrnorm() == 0) continue;
            return std::make_pair(da / da.norm(), db / db.norm());
          }
      }
    }
    return std::nullopt;
  }

  /// Pattern-to-world map of `piece` around mesh vertex `v`, as the world images of the
  /// pattern's x and y unit vectors, averaged over the vertex's faces.
  bool jacobianAt(int piece, int v, Vec3d& jx, Vec3d& jy) const {
    const Piece& p = g_.pieces[piece];
    jx = Vec3d(0, 0, 0);
    jy = Vec3d(0, 0, 0);
    int used = 0;
    for (auto f : p.mesh.vf_range(VertexHandle(v))) {
      std::array<VertexHandle, 3> t;
      int k = 0;
      for (auto w : p.mesh.fv_range(f)) t[k++] = w;
      const Vec2d a = p.pattern(t[1]) - p.pattern(t[0]), b = p.pattern(t[2]) - p.pattern(t[0]);
      const Vec3d A = p.mesh.point(t[1]) - p.mesh.point(t[0]), B = p.mesh.point(t[2]) - p.mesh.point(t[0]);
      const double det = a[0] * b[1] - a[1] * b[0];
      if (std::abs(det) < 1e-12 * (a.sqrnorm() + b.sqrnorm())) continue;
      // [A B] = J [a b]
      jx += (b[1] * A - a[1] * B) / det;
      jy += (-b[0] * A + a[0] * B) / det;
      ++used;
    }
    if (!used) return false;
    jx /= used;
    jy /= used;
    return true;
  }

  /// The unit pattern direction of `piece` at mesh vertex `v` whose world image is nearest
  /// to `m` (least squares through the local pattern-to-world map).
  bool patternDirection(int piece, int v, const Vec3d& m, Vec2d& out) const {
    Vec3d jx, jy;
    if (!jacobianAt(piece, v, jx, jy)) return false;
    const double a = jx | jx, b = jx | jy, c = jy | jy, det = a * c - b * b;
    if (det <= 0) return false;
    const double rx = jx | m, ry = jy | m;
    const Vec2d d((c * rx - b * ry) / det, (a * ry - b * rx) / det);
    if (d.norm() < 1e-12) return false;
    out = d / d.norm();
    return true;
  }

  static Vec2d rotated(const Vec2d& v, double angle) {
    const double c = std::cos(angle), s = std::sin(angle);
    return Vec2d(c * v[0] - s * v[1], s * v[0] + c * v[1]);
  }

  /// §6.1: where one chunk of a side hands over to the next, and where a cyclic side
  /// closes on its first chunk, the two normals are one normal seen from two pieces
  /// (Fig. 10), fixed for the optimisation.
  ///
  /// Where the earlier seam meets the chunks closer to square (interior angles averaging
  /// under 135°: shoulder points, a T junction), that normal runs along the earlier seam on
  /// both pieces (the rotation R aligning the earlier seam's incident segments takes one to
  /// the other): folds slide along the earlier seam, never across it.
  ///
  /// Where the chunks run on from the earlier seam at a shallow angle (a body's underarm,
  /// 129° and 160° on the shirt's front and back) a normal along the earlier seam would lie
  /// nearly on the seamline and skew the capture lines, and the paper's N_shared =
  /// (N1 + Rᵀ N2)/|N1 + Rᵀ N2| unfolds the pieces flat across the earlier seam, which on a
  /// drape folded 180° there (a flat-packed shirt's side seam) turns each normal 22° off a
  /// smooth armhole. The shared direction is taken where the pieces really meet, in the
  /// drape: the mean of the two natural normals' world images, each chunk keeping its
  /// pattern preimage. Measured on the GarmentCode-layout shirt (intersecting pairs at the
  /// two underarms): pinned along the side seam 667 / 799, N_shared by R 6,040 / 2,807,
  /// world mean 24 / 93.
  void shareTransitionNormals(const ResolvedOperation& ro, seamline::Seamline& sl) const {
    if (!opt_.shareTransitionNormals) return;
    for (int s = 0; s < sl.sideCount; ++s) {
      auto& side = sl.sides[s];
      const int chunks = static_cast<int>(side.chunkStart.size()) - 1;
      if (side.closed || chunks < 2 || s >= static_cast<int>(ro.sides.size())) continue;
      const std::vector<Vec2d> ref = seamline::averagedNormals(side);
      auto firstVertex = [&](int c) { return side.segmentStart[side.chunkStart[c]]; };
      auto lastVertex = [&](int c) { return side.segmentStart[side.chunkStart[c + 1] - 1] + 1; };
      std::vector<std::pair<int, int>> transitions;
      for (int c = 0; c + 1 < chunks; ++c) transitions.push_back({lastVertex(c), firstVertex(c + 1)});
      transitions.push_back({lastVertex(chunks - 1), firstVertex(0)});  // kept only if an earlier seam closes it
      for (size_t t = 0; t < transitions.size(); ++t) {
        const auto [i, j] = transitions[t];
        const int pi = side.vertexPiece[i], pj = side.vertexPiece[j];
        const int vi = side.vertexMesh[i], vj = side.vertexMesh[j];
        if (vi < 0 || vj < 0) continue;
        if (pi == pj && vi == vj) {
          // Two chunks adjacent on one piece's boundary (a bag's base against two panels):
          // one boundary vertex, one normal, as if the side ran on without a break. Where
          // the side closes there, the crease does not run on past its ends either: past
          // them lies its own first chunk.
          const Vec2d n = ref[i] + ref[j];
          if (n.norm() > 1e-9) side.pinned[i] = side.pinned[j] = n / n.norm();
          if (t + 1 == transitions.size()) side.extendBefore = side.extendAfter = 0;
          continue;
        }
        const auto earlier = earlierSeamAt(pi, vi, pj, vj);
        if (!earlier) continue;
        // Interior angle on each piece between the earlier seam and this chunk.
        const Vec2d ci = (side.points[i - 1] - side.points[i]).normalized();
        const Vec2d cj = (side.points[j + 1] - side.points[j]).normalized();
        const double interior = 0.5 * (std::acos(std::clamp(ci | earlier->first, -1.0, 1.0)) +
                                       std::acos(std::clamp(cj | earlier->second, -1.0, 1.0)));
        const Vec2d da = earlier->first, db = earlier->second;
        Vec2d ni, nj;
        if (interior >= 0.75 * M_PI) {
          // Shallow: one world direction, the mean of the two natural normals' images.
          Vec3d ix, iy, jx, jy;
          if (!jacobianAt(pi, vi, ix, iy) || !jacobianAt(pj, vj, jx, jy)) continue;
          const Vec3d mi = ref[i][0] * ix + ref[i][1] * iy, mj = ref[j][0] * jx + ref[j][1] * jy;
          if (mi.norm() < 1e-12 || mj.norm() < 1e-12) continue;
          Vec3d m = mi / mi.norm() + mj / mj.norm();
          if (m.norm() < 1e-6) continue;  // opposite normals: nothing to share
          m /= m.norm();
          if (!patternDirection(pi, vi, m, ni) || !patternDirection(pj, vj, m, nj)) continue;
        } else {
          // Closer to square: along the earlier seam, out of the piece, on both pieces
          // (R takes one to the other: the shared normal of Fig. 10 along the seam).
          ni = (da | ref[i]) > 0 ? da : -da;
          nj = rotated(ni, std::atan2(db[1], db[0]) - std::atan2(da[1], da[0]));
        }
        if ((ni | ref[i]) <= 0 || (nj | ref[j]) <= 0) continue;  // must still point out of the piece
        side.pinned[i] = ni;
        side.pinned[j] = nj;
      }
    }
  }

  /// A seam of one piece with itself whose two sides share an end vertex: a dart's legs
  /// meeting at its tip.
  bool isDart(const ResolvedOperation& ro) const {
    if (ro.op.kind != OperationKind::Seam || ro.sides.size() != 2 || ro.sides[0].size() != 1 || ro.sides[1].size() != 1)
      return false;
    const BoundaryRange& a = ro.sides[0][0];
    const BoundaryRange& b = ro.sides[1][0];
    if (a.piece != b.piece) return false;
    const auto va = rangeVertices(g_.pieces[a.piece], a), vb = rangeVertices(g_.pieces[b.piece], b);
    return va.back() == vb.front() || va.front() == vb.back();
  }

  /// The pieces the given sides (null ones skipped) lie on, each once, in order.
  static std::vector<int> piecesOf(std::initializer_list<const seamline::SeamlineSide*> sides) {
    std::vector<int> pieces;
    for (const auto* side : sides)
      if (side) pieces.insert(pieces.end(), side->vertexPiece.begin(), side->vertexPiece.end());
    std::sort(pieces.begin(), pieces.end());
    pieces.erase(std::unique(pieces.begin(), pieces.end()), pieces.end());
    return pieces;
  }

  /// nodesOnPiece_ from the nodes as they are now. Call when an operation starts: it holds
  /// until that operation folds.
  void rebuildNodesOnPieces() {
    nodesOnPiece_.assign(g_.pieces.size(), {});
    for (size_t gid = 0; gid < state_.size(); ++gid)
      if (state_[gid].piece >= 0) nodesOnPiece_[state_[gid].piece].push_back(static_cast<int>(gid));
  }

  /// Replays a new node through every operation, as the main pass would have.
  void replay(int gid) {
    for (auto& op : ops_) {
      auto h = locate(op, continues_[&op - ops_.data()], gid);
      if (!h) continue;
      ++op.figures.captured[h->side];
      // The plates were frozen from the original nodes; a replayed node cannot fail where
      // its neighbours did not (same α range), so the status is ignored here.
      (void)foldNode(op, gid, *h);
    }
  }

  static long long edgeKey(int a, int b) {
    if (a > b) std::swap(a, b);
    return (static_cast<long long>(a) << 32) | static_cast<unsigned>(b);
  }

  /// Per global node, the operations that captured it, with what the refinement asks of
  /// each capture (CSR over nodes, ops ascending): most nodes were captured by none, and
  /// the refinement asks this of every mesh edge. The side and turning are copied here so
  /// that the question reads this index alone, not the captures themselves (80 bytes
  /// each, scattered over the operations).
  struct CaptureRef {
    int op, side;
    double turning;
  };
  std::vector<int> capturedStart_;
  std::vector<CaptureRef> capturedBy_;

  void indexCaptures() {
    const size_t nodes = state_.size();
    capturedStart_.assign(nodes + 1, 0);
    for (const SewnOperation& op : ops_)
      for (const CapturedNode& c : op.captured) ++capturedStart_[c.node + 1];
    for (size_t g = 0; g < nodes; ++g) capturedStart_[g + 1] += capturedStart_[g];
    capturedBy_.resize(capturedStart_[nodes]);
    std::vector<int> fill(capturedStart_.begin(), capturedStart_.end() - 1);
    for (size_t k = 0; k < ops_.size(); ++k)
      for (const CapturedNode& c : ops_[k].captured) capturedBy_[fill[c.node]++] = {static_cast<int>(k), c.side, c.turning};
  }

  /// Operation `op`'s capture of node `gid` in the index, or null. Precondition:
  /// indexCaptures() since `gid` was added.
  const CaptureRef* captureOf(int gid, int op) const {
    for (int c = capturedStart_[gid]; c < capturedStart_[gid + 1]; ++c)
      if (capturedBy_[c].op == op) return &capturedBy_[c];
    return nullptr;
  }

  /// Precondition: indexCaptures() since the last node was added.
  bool turnsTooMuch(int ga, int gb, double restLength) const {
    for (int c = capturedStart_[ga]; c < capturedStart_[ga + 1]; ++c) {
      const CaptureRef& a = capturedBy_[c];
      const CaptureRef* b = captureOf(gb, a.op);
      if (!b || a.side != b->side) continue;
      // A turn of the thinnest layer spans about π t / 2: edges a quarter of t long resolve
      // it at 45° a step. Shorter ones would only chase a place where the fold is not
      // continuous (two captures meeting), where splitting never ends.
      if (restLength < 0.25 * ops_[a.op].base.thickness) continue;
      // Total turning between them, not just their headings: an S-bend between two flat
      // nodes turns twice.
      if (std::abs(a.turning - b->turning) > opt_.maxTurn) return true;
    }
    return false;
  }

  void refine(SewResult& out) {
    // An edge asked about and left unmarked is never marked later: its nodes' folds and its
    // rest length do not change. Every edge a split creates has a new node at one end, so
    // after the first round only edges with a node added in the round before are asked.
    std::vector<int> firstNew(meshes_.size(), 0);  // per mesh: local nodes from here on are new
    for (int round = 0; round < opt_.refinementRounds; ++round) {
      int splits = 0;
      indexCaptures();
      // The edges to split, every mesh asked before any is split (side by side: the
      // question reads the index only). The nodes a split adds, and their captures, are
      // not in the index until the next round; they belong to their own mesh, whose
      // edges were asked already.
      std::vector<std::vector<long long>> marked(meshes_.size());
      parallelFor(meshes_.size(), opt_.threads, [&](size_t m) {
        const FabricMesh& mesh = meshes_[m];
        const auto& l2g = localToGlobal_[m];
        const int oldNodes = firstNew[m];
        auto& keys = marked[m];
        for (const auto& t : mesh.triangles)
          for (int e = 0; e < 3; ++e) {
            const int a = t[e], b = t[(e + 1) % 3];
            if (a < oldNodes && b < oldNodes) continue;  // asked in an earlier round
            const int ga = l2g[a];
            if (capturedStart_[ga] == capturedStart_[ga + 1]) continue;  // no fold moved it
            if (turnsTooMuch(ga, l2g[b], (mesh.positions[a] - mesh.positions[b]).norm())) keys.push_back(edgeKey(a, b));
          }
        std::sort(keys.begin(), keys.end());
        keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
      });
      reserveForSplits(marked);
      for (size_t m = 0; m < meshes_.size(); ++m) {
        FabricMesh& mesh = meshes_[m];
        firstNew[m] = static_cast<int>(mesh.positions.size());
        if (marked[m].empty()) continue;
        // New nodes at the rest midpoints, then the same operations on them.
        const size_t grown = mesh.positions.size() + marked[m].size();
        mesh.positions.reserve(grown);
        mesh.support.reserve(grown);
        mesh.height.reserve(grown);
        mesh.band.reserve(grown);
        mesh.onSeamLine.reserve(grown);
        localToGlobal_[m].reserve(grown);
        std::unordered_map<long long, int> mid;  // marked edge -> new local node
        mid.reserve(marked[m].size());
        std::vector<std::pair<long long, int>> order;
        order.reserve(marked[m].size());
        for (long long key : marked[m]) order.push_back({key, -1});
        for (auto& [key, local] : order) {
          const int a = static_cast<int>(key >> 32), b = static_cast<int>(key & 0xffffffff);
          local = static_cast<int>(mesh.positions.size());
          mesh.positions.push_back(0.5 * (mesh.positions[a] + mesh.positions[b]));
          mesh.support.push_back(mesh.support[a]);
          mesh.height.push_back(0);
          mesh.band.push_back(std::max(mesh.band[a], mesh.band[b]));
          mesh.onSeamLine.push_back(0);
          mid[key] = local;
          const int gid = addNode(static_cast<int>(m), local);
          replay(gid);
        }
        splits += static_cast<int>(order.size());
        std::vector<std::array<int, 3>> tris;
        tris.reserve(mesh.triangles.size() + 2 * order.size());  // a split edge borders at most two
        // A triangle with no corner on a split edge is kept as it is, without the three
        // hash lookups (most of a round's time: a garment has a million triangles, a round
        // splits a few thousand edges).
        std::vector<char> ends(mesh.positions.size(), 0);
        for (const auto& [key, local] : order) ends[static_cast<size_t>(key >> 32)] = ends[static_cast<size_t>(key & 0xffffffff)] = 1;
        for (const auto& t : mesh.triangles)
          if (ends[t[0]] || ends[t[1]] || ends[t[2]]) splitTriangle(mesh, t, mid, tris);
          else tris.push_back(t);
        mesh.triangles = std::move(tris);
      }
      if (splits == 0) break;
      ++out.refinementRounds;
      out.splitEdges += splits;
    }
    // The splits' nodes come last in their meshes, far in memory from their triangles'
    // other nodes (27 % of the GarmentCode skirt's triangles had nodes over 1,000 apart):
    // every mesh numbered for locality again, the nodes' global ids kept.
    for (size_t m = 0; m < meshes_.size(); ++m) {
      const std::vector<int> to = renumberForLocality(meshes_[m]);
      std::vector<int> l2g(to.size());
      for (size_t local = 0; local < to.size(); ++local) {
        const int gid = localToGlobal_[m][local];
        nodeLocal_[gid] = to[local];
        l2g[to[local]] = gid;
      }
      localToGlobal_[m] = std::move(l2g);
    }
  }

  /// Room for a round's splits (`marked`: per mesh, the edges to split) in the per-node
  /// arrays and in the captures of each operation that holds either end of a split edge,
  /// where the new node will most likely be captured too (an estimate: a capture past it
  /// still grows its vector). Precondition: indexCaptures() this round.
  void reserveForSplits(const std::vector<std::vector<long long>>& marked) {
    size_t total = state_.size();
    std::vector<size_t> grow(ops_.size(), 0);
    for (size_t m = 0; m < marked.size(); ++m) {
      total += marked[m].size();
      for (long long key : marked[m]) {
        const int ga = localToGlobal_[m][static_cast<int>(key >> 32)], gb = localToGlobal_[m][static_cast<int>(key & 0xffffffff)];
        for (int c = capturedStart_[ga]; c < capturedStart_[ga + 1]; ++c) ++grow[capturedBy_[c].op];
        for (int c = capturedStart_[gb]; c < capturedStart_[gb + 1]; ++c)
          if (!captureOf(ga, capturedBy_[c].op)) ++grow[capturedBy_[c].op];
      }
    }
    reserveNodes(total);
    for (size_t k = 0; k < ops_.size(); ++k) ops_[k].captured.reserve(ops_[k].captured.size() + grow[k]);
  }

  /// Conforming split of one triangle by the midpoints of its marked edges (1, 2 or 3).
  static void splitTriangle(const FabricMesh& mesh, const std::array<int, 3>& t,
                            const std::unordered_map<long long, int>& mid, std::vector<std::array<int, 3>>& out) {
    std::array<int, 3> m{{-1, -1, -1}};  // m[e]: midpoint of edge (t[e], t[e+1])
    int count = 0;
    for (int e = 0; e < 3; ++e) {
      auto it = mid.find(edgeKey(t[e], t[(e + 1) % 3]));
      if (it != mid.end()) {
        m[e] = it->second;
        ++count;
      }
    }
    if (count == 0) {
      out.push_back(t);
    } else if (count == 3) {
      out.push_back({t[0], m[0], m[2]});
      out.push_back({m[0], t[1], m[1]});
      out.push_back({m[2], m[1], t[2]});
      out.push_back({m[0], m[1], m[2]});
    } else if (count == 1) {
      const int e = m[0] >= 0 ? 0 : m[1] >= 0 ? 1 : 2;
      const int a = t[e], b = t[(e + 1) % 3], c = t[(e + 2) % 3];
      out.push_back({a, m[e], c});
      out.push_back({m[e], b, c});
    } else {
      // Two marked edges: the unmarked one is e; cut off the corner between the marked ones,
      // then split the quad left along its shorter diagonal.
      const int e = m[0] < 0 ? 0 : m[1] < 0 ? 1 : 2;
      const int a = t[e], b = t[(e + 1) % 3], c = t[(e + 2) % 3];
      const int mb = m[(e + 1) % 3];  // on (b, c)
      const int mc = m[(e + 2) % 3];  // on (c, a)
      out.push_back({mc, mb, c});
      if ((mesh.positions[a] - mesh.positions[mb]).sqrnorm() <= (mesh.positions[b] - mesh.positions[mc]).sqrnorm()) {
        out.push_back({a, b, mb});
        out.push_back({a, mb, mc});
      } else {
        out.push_back({a, b, mc});
        out.push_back({b, mb, mc});
      }
    }
  }

  /// Layers stacked at one place, measured on the folded nodes: in cells along the seam
  /// (σ) and across it (μ after folding), the number of distinct heights (more than half
  /// the thinnest fabric apart) among the nodes where the fabric lies flat.
  void measureLayers(SewnOperation& op) {
    const double cellS = 2 * res_, cellM = 0.5 * res_;
    const double gap = 0.5 * op.base.thickness;
    std::map<std::pair<long long, long long>, std::vector<double>> cells;
    for (const auto& c : op.captured) {
      const double a = std::fmod(std::abs(c.heading), M_PI);
      if (std::min(a, M_PI - a) > 0.2) continue;  // on a turn
      const auto& side = op.seamline.sides[c.side];
      const Vec2d& f = c.folded;
      const double mu = c.side == 0 ? f[0] : -f[0];
      const double sigma = side.arcLength(c.at.segment, c.at.alpha);
      const double sigmaA = c.side == 0 ? sigma : op.seamline.sides[0].length() - sigma;
      cells[{static_cast<long long>(std::floor(sigmaA / cellS)), static_cast<long long>(std::floor(mu / cellM))}].push_back(f[1]);
    }
    int best = 0;
    for (auto& [key, hs] : cells) {
      std::sort(hs.begin(), hs.end());
      int layers = hs.empty() ? 0 : 1;
      for (size_t i = 1; i < hs.size(); ++i)
        if (hs[i] - hs[i - 1] > gap) ++layers;
      best = std::max(best, layers);
    }
    op.figures.maxLayers = best;
  }
};

}  // namespace

SewResult sewGarment(const Garment& garment, const ResolvedPlan& plan, const std::vector<Fabric>& fabrics,
                     double resolution, std::vector<FabricMesh>& fabric, const SewOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  SewResult out;
  TRUESEAMS_ASSERT(fabric.size() == garment.pieces.size(), "one fabric mesh per garment piece expected");
  TRUESEAMS_ASSERT(!fabrics.empty() && resolution > 0, "sewing needs fabrics and a resolution > 0");
  for (const auto& m : fabric)
    TRUESEAMS_ASSERT(m.support.size() == m.positions.size() && m.height.size() == m.positions.size() &&
                         m.band.size() == m.positions.size() && m.onSeamLine.size() == m.positions.size(),
                     "fabric meshes need supports, heights, bands and seam-line flags per node");
  Sewing sewing(garment, plan, fabrics, resolution, fabric, options);
  out.status = sewing.run(out);
  if (out.status.ok()) {
    sewing.commit(out.replacedSupports);
    out.operations = std::move(sewing.operations());
    out.nodeMesh = sewing.nodeMesh();
    out.nodeLocal = sewing.nodeLocal();
  }
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace fold
}  // namespace trueseams
