#pragma once
// The seams a seamster sews (§6, issue 9): a sleeve is set into its armhole in one pass
// round the armhole, though the input shows that round as two shared boundaries (sleeve
// front / body front, sleeve back / body back) meeting end to end at the shoulder and the
// underarm. A closed chain of detected seams whose pieces are joined to each other at
// every junction is one cyclic seam whose sides have several chunks: a bag's base, an
// armhole, a waistband.
#include <array>
#include <vector>

#include "trueseams/garment/garment.h"

namespace trueseams {

/// A closed chain of detected seams, sewn as one cyclic multi-chunk seam.
struct CyclicSeam {
  /// Detected seams (indices into Garment::seams), in the order side A visits them.
  std::vector<int> seams;
  /// Per detected seam of `seams`, true when its side `b` is on this seam's side A.
  std::vector<bool> swapped;
  /// The two sides as chunks in order: side A's chunks follow each other round the loop
  /// (each with its piece on the left), side B's run the other way, so that side A's
  /// start meets side B's end (plan/resolve.h conventions).
  std::array<std::vector<BoundaryRange>, 2> sides;
};

struct CyclicSeamOptions {
  /// Two chunk ends are one junction when they are this close in 3D, mm; 0 = 1e-4 of the
  /// garment's 3D bounding-box diagonal (welded inputs share the vertex exactly).
  double tolerance = 0;
};

/// The closed chains among `candidates` (indices into garment.seams, each used at most
/// once). Detected seam t follows seam s when s's side A ends where t's side A (or, with t
/// swapped, its side B) starts, at a junction where the two side-A pieces are joined and
/// the two side-B pieces are joined: the same piece with the two chunks adjacent on its
/// boundary, or two pieces joined by a third detected seam that ends there (the side
/// seam and the underarm seam at an armhole's underarm point). A chain is kept only if it
/// closes on its first seam in the same orientation and has at least two seams; open
/// chains (a side seam running on into a sleeve's underarm seam) are a construction
/// choice, not a cycle, and stay single seams. Chains are found in the order of their
/// lowest seam index, each the shortest closed chain through that seam.
/// Precondition: detectSeams(garment) ran.
std::vector<CyclicSeam> findCyclicSeams(const Garment& garment, const std::vector<int>& candidates,
                                        const CyclicSeamOptions& options = {});

}  // namespace trueseams
