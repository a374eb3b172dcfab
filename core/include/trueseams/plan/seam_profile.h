#pragma once
// The declarative profile of a seam type (§5.1, DESIGN.md §5), as read from the `profile`
// object of a seam-types table (core/seam_types/*.json; format in docs/seam-types.md).
//
// A seam type is data, not code. For each variation it names, per side, a centreline path
// in profile space: straight runs and circular arcs whose lengths, radii and angles are
// expressions of the plate extents of both sides (from the heightmap, §5.2), the allowance
// widths and a clearance. fold/profile.h turns one variation and one set of plate extents
// into the folding map (μ', h') = ρ(μ) + h·η(μ) of Eq. 6.
//
// Conventions, stated once:
//  - Each side has its own coordinate u = arc length across its seamline, u < 0 inside its
//    piece, u > 0 in its allowance; the raw edge is at u = w (its allowance width). In the
//    seam's common frame μ = u for side A and μ = −u for side B (so μ < 0 is A's interior).
//  - h > 0 points to the garment's outside (the fabric's right side); h = 0 is the garment
//    surface. A side's plate spans h in [−down, up] before folding.
//  - Paths are written from the point of view of the side that uses them: the variables
//    upA, downA, TA, wA, spanA, depthA are "this side" and the B ones "the other side".
//    Side B's path is evaluated with the two sets exchanged, and its result is mirrored
//    into the common frame (μ = −u). Rows are written in the common frame, A as A.
//  - A path is the identity (ρ = (u, 0), η = (0, 1)) for u <= start; after `start` it runs
//    through its primitives by arc length, starting at (start, 0) heading +u, and goes on
//    straight after the last one. Arc angles are in degrees, > 0 turning towards +h
//    (counter-clockwise in the (u, h) plane), < 0 towards −h.
#include <array>
#include <string>
#include <vector>

#include "trueseams/util/expression.h"

namespace trueseams {

/// Variables an expression of a profile table may read, in this order (the index is the
/// slot passed to Expression::evaluate); a type's own `vars` follow them.
///  upA, downA: this side's plate extent above / below h = 0, mm (>= 0);
///  TA = upA + downA; wA: this side's allowance width, mm;
///  the same four for the other side (upB, downB, TB, wB);
///  c: clearance between layers, mm (> 0); t: the thinnest fabric thickness of the
///  operation, mm;
///  spanA, spanB: how far each side's captured fabric reaches beyond its seamline, mm
///  (a folded half's width); depthA, depthB: the same into the piece (a binding strip's
///  width). Measured from the captured nodes; 0 before capture.
///  thread: the diameter of the operation's stitching thread, mm (0 for an operation sewn
///  without a stitch type).
enum ProfileVariable : int {
  kUpA, kDownA, kTA, kWA, kUpB, kDownB, kTB, kWB, kClearance, kThickness,
  kSpanA, kSpanB, kDepthA, kDepthB, kThread, kBuiltinVariables
};

/// Names of the built-in variables, in ProfileVariable order.
const std::vector<std::string>& profileVariableNames();

/// One primitive of a centreline path.
struct ProfilePrimitive {
  enum class Kind { Line, Arc };
  Kind kind = Kind::Line;
  Expression length;    ///< Line: length, mm (>= 0)
  Expression radius;    ///< Arc: centreline radius, mm (> 0)
  Expression angleDeg;  ///< Arc: signed turning angle, degrees (> 0 towards +h)
};

/// A condition a profile needs (e.g. an allowance long enough for its folds).
struct ProfileRequirement {
  Expression value;     ///< must evaluate to >= 0
  std::string message;  ///< what it means, for the error naming the seam and place
};

/// How far a side's capture region (§4.3) reaches on one side of its seamline.
struct CaptureWidth {
  enum class Kind {
    Automatic,  ///< inside: the path's reach into the piece (−start) plus a margin;
                ///< outside: the allowance width plus a margin (fold/profile.h)
    Given,      ///< `width`, mm
    All         ///< everything of the side's pieces on that side (piece folds, bindings)
  };
  Kind kind = Kind::Automatic;
  Expression width;
};

/// A named centreline path (§5.1 ρ), written from the point of view of the side using it.
struct ProfilePath {
  std::string name;
  Expression start;  ///< u where the path leaves the identity, mm (usually <= 0)
  /// Where the path's first primitive begins, (u, h) in mm, and its heading in degrees
  /// (0 = +u). Default (start, 0) heading 0, continuous with the identity. A side whose
  /// whole fabric moves (a binding strip, captured to its far edge) may start elsewhere:
  /// no fabric lies at u <= start.
  bool hasOrigin = false;
  Expression originU, originH, headingDeg;
  std::vector<ProfilePrimitive> primitives;
  CaptureWidth inside;   ///< μ_int of the side using this path
  CaptureWidth outside;  ///< μ_ext of the side using this path
  std::vector<ProfileRequirement> requires;  ///< checked for every side using this path
};

/// One variation of a seam type (e.g. SSa 1.01 "side-a/inside").
struct ProfileVariation {
  std::string name;
  /// Index into SeamProfile::paths of each side's path; -1 = the identity (a side that
  /// stays flat). Side B is unused for one-sided types (edge finishes, folds).
  std::array<int, 2> path{{-1, -1}};
  /// Mirror the whole profile in h (an "outside" variation of an "inside" one): the
  /// paths are evaluated with up and down exchanged, then h -> −h.
  bool flip = false;
  /// Exchange the roles of the sides (the "b-over-a" of an "a-over-b"): side A takes the
  /// path written for B and B the one for A; rows are evaluated with A and B exchanged
  /// and negated (μ -> −μ); `top` is exchanged too.
  bool mirror = false;
  /// Common-frame μ of each needle row (§8), mm.
  std::vector<Expression> rows;
  /// Which side ends on top of the stack: "A", "B" or "none" (as written, before mirror).
  std::string top = "none";
};

/// The profile geometry of one seam type.
struct SeamProfile {
  std::vector<std::string> variables;   ///< built-ins, then the type's `vars`, in order
  std::vector<Expression> definitions;  ///< one per type variable (after the built-ins)
  std::vector<ProfilePath> paths;
  std::vector<ProfileVariation> variations;

  /// The variation called `name`, or null.
  const ProfileVariation* findVariation(const std::string& name) const;
};

}  // namespace trueseams
