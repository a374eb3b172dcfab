#include "trueseams/allowance/allowance_plan.h"

#include <cmath>
#include <limits>

#include "trueseams/garment/boundary_range.h"
#include "trueseams/garment/piece.h"

namespace trueseams {
namespace {

bool foldsBackFor(const Operation& op, const Catalog& catalog) {
  if (op.kind == OperationKind::EdgeFinish) return true;
  const SeamTypeInfo* t = catalog.findSeamType(op.seamType);
  if (!t) return false;
  return t->isoClass == 1 || t->isoClass == 6;
}

/// The boundary run of the outer loop of `piece` from the vertex nearest `a` to the one
/// nearest `b` that is straight (either direction), or segments == 0.
BoundaryRange straightRun(const Piece& piece, const Vec2d& a, const Vec2d& b) {
  BoundaryRange none;
  int outer = -1;
  for (size_t l = 0; l < piece.boundary.size(); ++l)
    if (piece.boundary[l].outer) outer = static_cast<int>(l);
  if (outer < 0) return none;
  const auto& vs = piece.boundary[outer].vertices;
  const int n = static_cast<int>(vs.size());
  auto nearest = [&](const Vec2d& p) {
    int best = 0;
    double bd = std::numeric_limits<double>::max();
    for (int k = 0; k < n; ++k) {
      const double d = (piece.pattern(vs[k]) - p).norm();
      if (d < bd) {
        bd = d;
        best = k;
      }
    }
    return best;
  };
  const int ia = nearest(a), ib = nearest(b);
  if (ia == ib) return none;
  const Vec2d pa = piece.pattern(vs[ia]), pb = piece.pattern(vs[ib]);
  const double len = (pb - pa).norm();
  auto straight = [&](int from, int segs) {
    for (int k = 0; k <= segs; ++k) {
      const Vec2d q = piece.pattern(vs[(from + k) % n]) - pa;
      const Vec2d d = pb - pa;
      if (std::abs(d[0] * q[1] - d[1] * q[0]) / len > 1e-4 * len + 1e-9) return false;
    }
    return true;
  };
  const int fwd = (ib - ia + n) % n;
  if (straight(ia, fwd)) return {0, outer, ia, fwd};
  const int bwd = (ia - ib + n) % n;
  if (straight(ib, bwd)) return {0, outer, ib, bwd};
  return none;
}

}  // namespace

AllowancePlan allowanceSpecsFromPlan(const Garment& garment, const ResolvedPlan& plan,
                                     const AllowancePlanOptions& options, const Catalog& catalog) {
  AllowancePlan out;
  out.pieces.resize(garment.pieces.size());
  if (!(options.freeEdgeWidth >= 0) || !std::isfinite(options.freeEdgeWidth)) {
    out.status = Status::failure(ExitCode::BadInput, "free-edge allowance must be >= 0 mm");
    return out;
  }
  for (auto& p : out.pieces) p.allowance.defaultWidth = options.freeEdgeWidth;
  if (!options.capture.empty() && options.capture.size() != plan.operations.size()) {
    out.status = Status::failure(ExitCode::BadInput, "capture widths given for " + std::to_string(options.capture.size()) +
                                                         " operations, the plan has " + std::to_string(plan.operations.size()));
    return out;
  }
  auto given = [&](size_t oi, bool inside, size_t s) {
    if (options.capture.empty()) return -1.0;
    const auto& c = options.capture[oi];
    return inside ? c.inside[s] : c.outside[s];
  };
  auto capture = [&](size_t oi, size_t s, double w) {
    const double g = given(oi, true, s);
    if (g >= 0) return std::max(g, options.minCapture);
    return options.captureInside >= 0 ? options.captureInside : std::max(w, options.minCapture);
  };
  for (size_t oi = 0; oi < plan.operations.size(); ++oi) {
    const ResolvedOperation& ro = plan.operations[oi];
    const Operation& op = ro.op;
    if (op.kind == OperationKind::PieceFold) {
      const int pi = ro.foldPiece;
      if (pi < 0 || pi >= static_cast<int>(garment.pieces.size())) {
        out.status = Status::failure(ExitCode::BadInput, op.jsonPath + ": fold names no piece");
        return out;
      }
      const Piece& piece = garment.pieces[pi];
      if (op.cutOnFold) {
        BoundaryRange r = straightRun(piece, op.foldFrom, op.foldTo);
        if (r.segments == 0) {
          out.status = Status::failure(ExitCode::BadInput,
                                       op.jsonPath + ": cut-on-fold line of piece '" + piece.name +
                                           "' is not a straight run of its outer boundary");
          return out;
        }
        r.piece = pi;
        if (!out.pieces[pi].allowance.folds.empty()) {
          out.status = Status::failure(ExitCode::BadInput, op.jsonPath + ": piece '" + piece.name +
                                                               "' has more than one cut-on-fold line");
          return out;
        }
        out.pieces[pi].allowance.folds.push_back(r);
      }
      SeamBand b;
      b.operation = static_cast<int>(oi);
      b.seamLine = {op.foldFrom, op.foldTo};
      b.captureInside = given(oi, true, 0) >= 0 ? std::max(given(oi, true, 0), options.minCapture) : options.foldCapture;
      b.captureOutside = given(oi, false, 0) >= 0 ? given(oi, false, 0) : options.foldCapture;
      out.pieces[pi].bands.push_back(b);
      continue;
    }
    const bool back = foldsBackFor(op, catalog);
    for (size_t s = 0; s < ro.sides.size(); ++s) {
      const double w = op.allowance[std::min<size_t>(s, 1)];
      for (const auto& r : ro.sides[s]) {
        if (r.piece < 0 || r.piece >= static_cast<int>(garment.pieces.size())) {
          out.status = Status::failure(ExitCode::BadInput, op.jsonPath + ": side names no piece");
          return out;
        }
        AllowanceSpec sp;
        sp.range = r;
        sp.width = w;
        sp.foldsBack = back;
        sp.order = static_cast<int>(oi);
        out.pieces[r.piece].allowance.specs.push_back(sp);
        SeamBand b;
        b.operation = static_cast<int>(oi);
        for (int v : rangeVertices(garment.pieces[r.piece], r)) b.seamLine.push_back(garment.pieces[r.piece].pattern(v));
        b.captureInside = capture(oi, s, w);
        b.captureOutside = given(oi, false, s) >= 0 ? given(oi, false, s) : w;
        out.pieces[r.piece].bands.push_back(std::move(b));
      }
    }
  }
  return out;
}

}  // namespace trueseams
