#pragma once
// Seam profiles (§5.1): a variation of a seam type (plan/seam_profile.h) evaluated for one
// set of plate extents becomes, per side, a concrete centreline path and with it the
// folding map of Eq. 6,
//     (u', h') = ρ(u) + h·η(u),
// in the side's own profile frame (u across the seamline, u < 0 inside the piece; h along
// the surface normal, > 0 outside). ρ is parametrised by arc length, so fabric does not
// stretch when folded; η is ρ's unit left normal, so a layer at height h inside the plate
// follows the centreline offset by h (a turn of radius >= the plate's extent on its inner
// side never inverts a layer).
#include <array>
#include <limits>
#include <string>
#include <vector>

#include "trueseams/garment/mesh.h"
#include "trueseams/plan/seam_profile.h"

namespace trueseams {
namespace fold {

/// A side's plate before folding (§5.1, §5.2): its layers span h in [−down, up], mm.
struct Plate {
  double up = 0;    ///< mm, >= 0
  double down = 0;  ///< mm, >= 0
};

/// What a profile's expressions read (plan/seam_profile.h variables), per side: index 0 is
/// side A, 1 side B (zeros for one-sided operations).
struct ProfileInputs {
  std::array<Plate, 2> plate{};
  std::array<double, 2> width{{0, 0}};  ///< allowance widths, mm
  std::array<double, 2> span{{0, 0}};   ///< reach of captured fabric beyond the seamline, mm
  std::array<double, 2> depth{{0, 0}};  ///< reach of captured fabric into the piece, mm
  double clearance = 0.05;              ///< mm, > 0: gap left between layers
  double thickness = 0.5;               ///< mm: the thinnest fabric of the operation
  double thread = 0;                    ///< mm: its stitching thread's diameter, 0 without a stitch
};

/// One side's centreline path for one set of inputs: the identity up to `start()`, then
/// straight runs and arcs by arc length, then straight on.
class SidePath {
 public:
  /// The identity path (a side that stays flat).
  SidePath() = default;

  /// u where the path leaves the identity, mm (+infinity for a flat side). A path with
  /// its own origin (plan/seam_profile.h) has no identity part: before `start` it runs
  /// backwards from the origin, straight along its first heading.
  double start() const { return start_; }

  /// The path has its own origin: every u is moved.
  bool detached() const { return detached_; }

  /// ρ(u) (mm) and η(u) (unit) in the side's frame.
  void evaluate(double u, Vec2d& rho, Vec2d& eta) const;

  /// Eq. 6: where the fabric point at (u, h) goes, mm.
  Vec2d map(double u, double h) const {
    Vec2d rho, eta;
    evaluate(u, rho, eta);
    return rho + h * eta;
  }

  /// Heading of the path at u, radians (0 = +u, the identity; ±π after a 180° fold).
  double heading(double u) const;

  /// Total turning ∫|κ| ds of the path from its start to u, radians (0 before the start);
  /// non-decreasing in u: the turning between two points is the difference.
  double turning(double u) const;

  /// Where the primitives end (arc length past start), mm.
  double length() const { return length_; }

  /// The u where primitives begin and end, and inside arcs every `maxTurn` radians (> 0)
  /// of turning, in increasing order: sampled there, the path is its primitives up to the
  /// chord error of the arcs.
  std::vector<double> breakpoints(double maxTurn) const;

 private:
  friend bool buildSidePath(const SeamProfile&, const ProfilePath&, const double*, bool, SidePath&, std::string&,
                            double*);
  struct Primitive {
    double s0 = 0;          ///< arc length at its start (from start_)
    double length = 0;      ///< mm
    double curvature = 0;   ///< 1 / radius, signed (> 0 turning to +h); 0 for a line
    Vec2d p0{0, 0};         ///< start point
    double heading0 = 0;    ///< start heading, radians
  };
  static constexpr int kMaxPrimitives = 24;
  double start_ = std::numeric_limits<double>::infinity();
  Vec2d origin_{0, 0};
  double heading0_ = 0;
  double length_ = 0;
  bool flip_ = false;  ///< mirrored in h (an "outside" variation)
  bool detached_ = false;
  int count_ = 0;
  std::array<Primitive, kMaxPrimitives> prims_{};
  Vec2d endPoint_{0, 0};
  double endHeading_ = 0;
};

/// A side of an evaluated profile: its path and the capture widths its path asks for.
struct SideProfile {
  SidePath path;
  /// μ_int, mm: as the table gives it, infinite for "all", NaN for automatic (see
  /// captureWidths).
  double captureInside = 0;
  double captureOutside = 0;  ///< μ_ext, mm: the same for the exterior
};

/// Capture widths of both sides of a seam (§4.3), mm; infinite = everything on that side.
struct CaptureRegion {
  std::array<double, 2> inside{{0, 0}};
  std::array<double, 2> outside{{0, 0}};
};

/// Evaluates side `side` (0 = A, 1 = B) of `variation` for `inputs`. The side's path is
/// evaluated with "this side" = `side` (plan/seam_profile.h); the result is in the side's
/// own frame. Returns false with a one-line `error` when a requirement of the path fails
/// (its message and the values), or an expression is not finite, or an arc radius is
/// <= 0, or a line is negative. Where a requirement fails and some allowance would meet it,
/// `leastAllowance` (if given) gets that allowance, mm, rounded up as the message says it;
/// otherwise NaN. Precondition: `side` < 2; side 1 only for two-sided types.
bool buildSide(const SeamProfile& profile, const ProfileVariation& variation, int side,
               const ProfileInputs& inputs, SideProfile& out, std::string& error, double* leastAllowance = nullptr);

/// The capture widths of every side for `inputs`. Given widths are used as they are.
/// Automatic ones: inside, as deep into the piece as anything folded lands there or the
/// path leaves the identity (−start), whichever is further: the plate of §5.1 must hold
/// every layer the fold lays fabric on (a pressed allowance lands up to w inside, a piece
/// fold's half across the whole other half); outside, the allowance width. Both plus
/// automaticCaptureMargin. Returns false with `error` when a side cannot be built.
bool captureWidths(const SeamProfile& profile, const ProfileVariation& variation, const ProfileInputs& inputs,
                   int sides, CaptureRegion& out, std::string& error);

/// True when side `side` (0 = A) of `variation` captures everything of its pieces inside
/// (`inside`) or beyond its seamline (a piece fold's other half, a binding strip).
bool capturesAll(const SeamProfile& profile, const ProfileVariation& variation, int side, bool inside);

/// Common-frame μ of the variation's needle rows for `inputs`, mm.
std::vector<double> evaluateRows(const SeamProfile& profile, const ProfileVariation& variation,
                                 const ProfileInputs& inputs);

/// The side of the variation that ends on top (0, 1) or -1 for none, after `mirror`.
int topSide(const ProfileVariation& variation);

/// The outline of a side's folded plate in the seam's common (μ, h) frame, mm: the layer at
/// h = plate.up from u = uFrom to uTo, then the layer at h = −plate.down back, as a closed
/// polygon (`side` 1 is mirrored, μ = −u). Sampled at the path's breakpoints (arcs every
/// `maxTurn` radians) and the ends; the polygon is simple exactly when the fold inverts no
/// layer and the plate does not run into itself (up to the arcs' chord error).
/// Precondition: uTo > uFrom, maxTurn > 0.
std::vector<Vec2d> foldedPlateOutline(const SidePath& path, const Plate& plate, int side, double uFrom, double uTo,
                                      double maxTurn = M_PI / 36);

/// Margin added to automatic capture widths, mm: fabric that a fold shifts by less than
/// this is still captured, and meshing bands include it.
double automaticCaptureMargin(const Plate& plate, double thickness);

}  // namespace fold
}  // namespace trueseams
