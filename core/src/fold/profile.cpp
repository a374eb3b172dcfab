#include "trueseams/fold/profile.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

#include "trueseams/util/error.h"

namespace trueseams {
namespace fold {

namespace {

Vec2d direction(double a) { return Vec2d(std::cos(a), std::sin(a)); }
Vec2d leftNormal(double a) { return Vec2d(-std::sin(a), std::cos(a)); }

/// The variable values of one side's evaluation: "A" = this side, "B" = the other.
std::vector<double> sideValues(const SeamProfile& profile, const ProfileInputs& in, int self, bool swapUpDown) {
  std::vector<double> v(profile.variables.size(), 0.0);
  const int other = 1 - self;
  auto plate = [&](int s, int up, int down, int thick) {
    double u = in.plate[s].up, d = in.plate[s].down;
    if (swapUpDown) std::swap(u, d);
    v[up] = u;
    v[down] = d;
    v[thick] = u + d;
  };
  plate(self, kUpA, kDownA, kTA);
  plate(other, kUpB, kDownB, kTB);
  v[kWA] = in.width[self];
  v[kWB] = in.width[other];
  v[kSpanA] = in.span[self];
  v[kSpanB] = in.span[other];
  v[kDepthA] = in.depth[self];
  v[kDepthB] = in.depth[other];
  v[kClearance] = in.clearance;
  v[kThickness] = in.thickness;
  v[kThread] = in.thread;
  for (size_t k = 0; k < profile.definitions.size(); ++k)
    v[kBuiltinVariables + k] = profile.definitions[k].evaluate(v.data());
  return v;
}

std::string number(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", x);
  return buf;
}

/// x > 0 rounded up to the 4 significant digits `number` prints.
double roundedUp(double x) {
  const double unit = std::pow(10.0, std::floor(std::log10(x)) - 3);
  return std::ceil(x / unit * (1 - 1e-12)) * unit;
}

/// The least allowance wA (mm) at which `r` holds, everything else as in `v`: what the error
/// of a failed requirement tells the user to give instead. Requirements grow with the
/// allowance (a longer allowance has room for its turns); NaN where this one does not reach
/// 0 by 4096 times the allowance (it does not depend on it).
double leastWidth(const SeamProfile& profile, const ProfileRequirement& r, const double* v) {
  std::vector<double> w(v, v + profile.variables.size());
  auto holds = [&](double width) {
    w[kWA] = width;
    for (size_t k = 0; k < profile.definitions.size(); ++k)
      w[kBuiltinVariables + k] = profile.definitions[k].evaluate(w.data());
    return r.value.evaluate(w.data()) >= 0;
  };
  double lo = std::max(v[kWA], 0.0), hi = std::max(2 * lo, 1.0);
  for (int k = 0; !holds(hi); ++k) {
    if (k == 12) return std::numeric_limits<double>::quiet_NaN();
    lo = hi;
    hi *= 2;
  }
  for (int k = 0; k < 60 && hi - lo > 1e-9 * hi; ++k) {
    const double mid = 0.5 * (lo + hi);
    (holds(mid) ? hi : lo) = mid;
  }
  return hi;
}

}  // namespace

bool buildSidePath(const SeamProfile& profile, const ProfilePath& path, const double* v, bool flip, SidePath& out,
                   std::string& error, double* leastAllowance) {
  if (leastAllowance) *leastAllowance = std::numeric_limits<double>::quiet_NaN();
  SidePath p;
  p.flip_ = flip;
  auto value = [&](const Expression& e, const char* what, double& x) {
    x = e.evaluate(v);
    if (!std::isfinite(x)) {
      error = "path " + path.name + ": " + what + " \"" + e.text() + "\" is not finite";
      return false;
    }
    return true;
  };
  for (const auto& r : path.requires) {
    const double x = r.value.evaluate(v);
    if (!(x >= 0)) {
      error = "path " + path.name + ": " + r.message + " (" + r.value.text() + " = " + number(x) + " mm";
      const double least = leastWidth(profile, r, v);
      if (std::isfinite(least)) {
        error += "; with the layers here it needs an allowance of at least " + number(roundedUp(least)) + " mm";
        if (leastAllowance) *leastAllowance = roundedUp(least);
      }
      error += ")";
      return false;
    }
  }
  if (!value(path.start, "start", p.start_)) return false;
  p.origin_ = Vec2d(p.start_, 0);
  if (path.hasOrigin) {
    double u, h, hd;
    if (!value(path.originU, "origin", u) || !value(path.originH, "origin", h) || !value(path.headingDeg, "heading", hd))
      return false;
    p.origin_ = Vec2d(u, h);
    p.heading0_ = hd * M_PI / 180.0;
    p.detached_ = true;
  }
  if (static_cast<int>(path.primitives.size()) > SidePath::kMaxPrimitives) {
    error = "path " + path.name + ": more than " + std::to_string(SidePath::kMaxPrimitives) + " primitives";
    return false;
  }
  Vec2d at = p.origin_;
  double heading = p.heading0_, s = 0;
  for (const auto& pr : path.primitives) {
    SidePath::Primitive q;
    q.s0 = s;
    q.p0 = at;
    q.heading0 = heading;
    if (pr.kind == ProfilePrimitive::Kind::Line) {
      if (!value(pr.length, "line length", q.length)) return false;
      if (q.length < 0) {
        error = "path " + path.name + ": line length \"" + pr.length.text() + "\" = " + number(q.length) + " mm < 0";
        return false;
      }
      at += q.length * direction(heading);
    } else {
      double r, a;
      if (!value(pr.radius, "arc radius", r) || !value(pr.angleDeg, "arc angle", a)) return false;
      if (!(r > 0)) {
        error = "path " + path.name + ": arc radius \"" + pr.radius.text() + "\" = " + number(r) + " mm <= 0";
        return false;
      }
      const double turn = a * M_PI / 180.0;
      q.length = r * std::abs(turn);
      q.curvature = turn >= 0 ? 1.0 / r : -1.0 / r;
      // Chord form of the arc: exact for any angle.
      at += Vec2d(std::sin(heading + turn) - std::sin(heading), -std::cos(heading + turn) + std::cos(heading)) /
            q.curvature;
      heading += turn;
    }
    s += q.length;
    p.prims_[p.count_++] = q;
  }
  p.length_ = s;
  p.endPoint_ = at;
  p.endHeading_ = heading;
  out = p;
  return true;
}

void SidePath::evaluate(double u, Vec2d& rho, Vec2d& eta) const {
  if (!(u > start_) && !detached_) {
    rho = Vec2d(u, 0);
    eta = Vec2d(0, 1);
    return;
  }
  const double s = u - start_;
  double heading;
  if (s <= 0) {
    heading = heading0_;
    rho = origin_ + s * direction(heading);
  } else if (s >= length_) {
    heading = endHeading_;
    rho = endPoint_ + (s - length_) * direction(heading);
  } else {
    // Few primitives: a linear scan is as fast as a search.
    int k = 0;
    while (k + 1 < count_ && prims_[k + 1].s0 <= s) ++k;
    const Primitive& q = prims_[k];
    const double ds = s - q.s0;
    if (q.curvature == 0) {
      heading = q.heading0;
      rho = q.p0 + ds * direction(heading);
    } else {
      heading = q.heading0 + q.curvature * ds;
      rho = q.p0 + Vec2d(std::sin(heading) - std::sin(q.heading0), -std::cos(heading) + std::cos(q.heading0)) / q.curvature;
    }
  }
  eta = leftNormal(heading);
  if (flip_) {
    rho[1] = -rho[1];
    eta[0] = -eta[0];
  }
}

double SidePath::heading(double u) const {
  if (!(u > start_) && !detached_) return 0;
  const double s = u - start_;
  double a;
  if (s <= 0) {
    a = heading0_;
  } else if (s >= length_) {
    a = endHeading_;
  } else {
    int k = 0;
    while (k + 1 < count_ && prims_[k + 1].s0 <= s) ++k;
    a = prims_[k].heading0 + prims_[k].curvature * (s - prims_[k].s0);
  }
  return flip_ ? -a : a;
}

std::vector<double> SidePath::breakpoints(double maxTurn) const {
  TRUESEAMS_ASSERT(maxTurn > 0, "breakpoints need maxTurn > 0");
  std::vector<double> u;
  if (!std::isfinite(start_)) return u;
  for (int k = 0; k < count_; ++k) {
    const Primitive& q = prims_[k];
    const int pieces = q.curvature == 0 ? 1 : std::max(1, static_cast<int>(std::ceil(std::abs(q.curvature) * q.length / maxTurn)));
    for (int i = 0; i < pieces; ++i) u.push_back(start_ + q.s0 + q.length * i / pieces);
  }
  u.push_back(start_ + length_);
  return u;
}

std::vector<Vec2d> foldedPlateOutline(const SidePath& path, const Plate& plate, int side, double uFrom, double uTo,
                                      double maxTurn) {
  TRUESEAMS_ASSERT(uTo > uFrom, "plate outline needs uTo > uFrom");
  std::vector<double> us{uFrom};
  for (double u : path.breakpoints(maxTurn))
    if (u > uFrom && u < uTo) us.push_back(u);
  us.push_back(uTo);
  std::vector<Vec2d> out;
  out.reserve(2 * us.size());
  auto push = [&](double u, double h) {
    Vec2d p = path.map(u, h);
    if (side == 1) p[0] = -p[0];
    out.push_back(p);
  };
  for (double u : us) push(u, plate.up);
  for (auto it = us.rbegin(); it != us.rend(); ++it) push(*it, -plate.down);
  return out;
}

double SidePath::turning(double u) const {
  const double s = u - start_;
  if (!(s > 0)) return 0;
  double t = 0;
  for (int k = 0; k < count_; ++k) {
    const Primitive& q = prims_[k];
    if (s <= q.s0) break;
    t += std::abs(q.curvature) * std::min(s - q.s0, q.length);
  }
  return t;
}

bool capturesAll(const SeamProfile& profile, const ProfileVariation& variation, int side, bool inside) {
  const int path = variation.path[variation.mirror ? 1 - side : side];
  if (path < 0) return false;
  const CaptureWidth& w = inside ? profile.paths[path].inside : profile.paths[path].outside;
  return w.kind == CaptureWidth::Kind::All;
}

double automaticCaptureMargin(const Plate& plate, double thickness) {
  return 2 * (plate.up + plate.down) + thickness;
}

bool buildSide(const SeamProfile& profile, const ProfileVariation& variation, int side, const ProfileInputs& inputs,
               SideProfile& out, std::string& error, double* leastAllowance) {
  if (leastAllowance) *leastAllowance = std::numeric_limits<double>::quiet_NaN();
  TRUESEAMS_ASSERT(side == 0 || side == 1, "profile side must be 0 or 1");
  const int tableSide = variation.mirror ? 1 - side : side;
  const int pathIndex = variation.path[tableSide];
  SideProfile r;
  const double automatic = std::numeric_limits<double>::quiet_NaN();
  if (pathIndex < 0) {
    r.captureInside = automatic;
    r.captureOutside = automatic;
    out = r;
    return true;
  }
  const ProfilePath& path = profile.paths[pathIndex];
  const std::vector<double> v = sideValues(profile, inputs, side, variation.flip);
  if (!buildSidePath(profile, path, v.data(), variation.flip, r.path, error, leastAllowance)) return false;
  auto width = [&](const CaptureWidth& w, double& x) {
    switch (w.kind) {
      case CaptureWidth::Kind::All: x = std::numeric_limits<double>::infinity(); return true;
      case CaptureWidth::Kind::Automatic: x = automatic; return true;
      case CaptureWidth::Kind::Given:
        x = w.width.evaluate(v.data());
        if (!(x >= 0) || !std::isfinite(x)) {
          error = "path " + path.name + ": capture width \"" + w.width.text() + "\" = " + number(x) + " mm";
          return false;
        }
        return true;
    }
    return false;
  };
  if (!width(path.inside, r.captureInside)) return false;
  if (!width(path.outside, r.captureOutside)) return false;
  out = r;
  return true;
}

bool captureWidths(const SeamProfile& profile, const ProfileVariation& variation, const ProfileInputs& inputs,
                   int sides, CaptureRegion& out, std::string& error) {
  std::array<SideProfile, 2> sp;
  for (int s = 0; s < sides; ++s)
    if (!buildSide(profile, variation, s, inputs, sp[s], error)) return false;
  // Where each side's fabric lands, in the side's own u: sample its centreline from where it
  // leaves the identity to its raw edge (or reach, for sides that move whole).
  std::array<double, 2> deepest{{0, 0}};  // furthest u < 0 reached inside each side's piece
  for (int s = 0; s < sides; ++s) {
    const SidePath& p = sp[s].path;
    if (!std::isfinite(p.start()) && !p.detached()) continue;
    std::vector<double> us = p.breakpoints(M_PI / 18);
    // Automatic (NaN) or given exteriors end at the raw edge; a side that takes everything
    // beyond its seamline reaches its measured span.
    const double far = std::isinf(sp[s].captureOutside) ? std::max(inputs.span[s], inputs.width[s]) : inputs.width[s];
    us.push_back(far);
    if (p.detached()) us.push_back(-std::max(inputs.depth[s], 0.0));
    for (double u : us) {
      const double landed = p.map(u, 0)[0];
      deepest[s] = std::max(deepest[s], -landed);                                   // on its own piece
      if (sides == 2) deepest[1 - s] = std::max(deepest[1 - s], landed);           // beyond: the partner's
    }
    if (std::isfinite(p.start())) deepest[s] = std::max(deepest[s], -p.start());
  }
  for (int s = 0; s < sides; ++s) {
    const double margin = automaticCaptureMargin(inputs.plate[s], inputs.thickness);
    out.inside[s] = std::isnan(sp[s].captureInside) ? deepest[s] + margin : sp[s].captureInside;
    out.outside[s] = std::isnan(sp[s].captureOutside) ? inputs.width[s] + margin : sp[s].captureOutside;
  }
  return true;
}

std::vector<double> evaluateRows(const SeamProfile& profile, const ProfileVariation& variation,
                                 const ProfileInputs& inputs) {
  // Rows are written with A as the table's side A: after mirror that is the seam's B.
  const int a = variation.mirror ? 1 : 0;
  const std::vector<double> v = sideValues(profile, inputs, a, variation.flip);
  std::vector<double> rows;
  for (const auto& e : variation.rows) {
    const double mu = e.evaluate(v.data());
    rows.push_back(variation.mirror ? -mu : mu);
  }
  return rows;
}

int topSide(const ProfileVariation& variation) {
  if (variation.top == "none") return -1;
  const int s = variation.top == "A" ? 0 : 1;
  return variation.mirror ? 1 - s : s;
}

}  // namespace fold
}  // namespace trueseams
