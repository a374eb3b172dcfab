#pragma once
// The last word on a stitch, on the lifted garment. Every repeat was checked where it was
// sewn, in its operation's folded frame (§8), and the later folds and the lift (§7) carry
// its threads with the fabric. Where they carry the two layers a repeat joins apart (the
// GarmentCode shirt's side seam sewn into the armhole allowance, whose front and back
// corners the armhole folds differently) or press two threads together that
// separateThreads (stitch/thread_output.h) cannot slide apart, the garment as written would
// have a thread through fabric or through another thread. Such a repeat is left out of the
// output, as a seamster would unpick it, and counted: a garment a simulator can take
// rather than one whose every stitch is kept.
#include <string>
#include <vector>

#include "trueseams/fabric/fabric_mesh.h"
#include "trueseams/stitch/stitch.h"

namespace trueseams {
namespace stitch {

struct ThreadClearanceOptions {
  /// Find-and-remove passes (>= 1). A repeat taken out takes its stitch nodes with it, and a
  /// neighbour's crossing that lay within a needle hole of one of them no longer does.
  int rounds = 8;
  /// Warnings kept per operation, and in all (the counts are whole, and a last line says
  /// how many repeats left out went unsaid): a sweatshirt's 28 operations would otherwise
  /// say some 80 lines.
  int warningsPerOperation = 3;
  int warningsInAll = 10;
  /// Pieces tested on up to this many threads (0 = every core); the result is the same.
  int threads = 0;
  /// mm (negative counts as 0): two segments closer than their mean thickness plus this touch. threads.obj
  /// keeps five decimals, which move a distance by up to 1.7e-5 mm, so a pair just apart
  /// here could touch as trueseams-validate reads it back (the 20 mm shirt had one, 0.199996
  /// mm apart at 0.2 mm threads).
  double writtenSlack = 2e-5;
};

/// What clearThreads found and left out.
struct ThreadClearance {
  /// Per thread of the StitchResult, per point: 1 = written. Empty when every point is.
  std::vector<std::vector<char>> kept;
  /// Per StitchResult::operations entry: repeats left out (each repeat counts once, over
  /// all its threads).
  std::vector<int> removed;
  int removedTotal = 0;
  /// Offences found on the last pass (0 unless `rounds` ran out).
  int left = 0;
  /// One line each, without "warning: ": where a repeat was left out and why, world mm.
  std::vector<std::string> warnings;
};

/// The kept runs of thread `t` under `kept` (ThreadClearance::kept; empty: the whole
/// thread): [first, last) point ranges of at least two points, in order. These are the
/// polylines written.
std::vector<std::pair<int, int>> keptRuns(const std::vector<std::vector<char>>& kept, size_t t, size_t points);

/// Finds, on the lifted garment, the thread segments (of the runs `kept` so far) that meet
/// a fabric triangle farther than a needle hole (Thread::layerThickness, or its thickness
/// where it has none) from every stitch node of their run, and the segment pairs closer
/// than the mean of their two thicknesses plus options.writtenSlack (two segments of one run exempt when less than
/// two thicknesses of thread apart along it), as trueseams-validate --threads measures
/// them; and leaves out the repeat (ThreadPoint::repeat; every thread of its operation and
/// row) each such segment ends in: of a pair, the one sewn later. Then again, up to
/// options.rounds times. `world`: every thread's lifted points (stitch/thread_lift.h);
/// `positions`: the lifted fabric nodes, mesh m's from `nodeOffset[m]`;
/// `operationNames[i]` names SewResult operation i (for the warnings). Deterministic;
/// inputs untouched.
ThreadClearance clearThreads(const StitchResult& result, const std::vector<std::vector<Vec3d>>& world,
                             const std::vector<FabricMesh>& fabric, const std::vector<int>& nodeOffset,
                             const std::vector<Vec3d>& positions, const std::vector<std::string>& operationNames,
                             const ThreadClearanceOptions& options = {});

}  // namespace stitch
}  // namespace trueseams
