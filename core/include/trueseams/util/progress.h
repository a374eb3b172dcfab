#pragma once
// Progress within a long stage (fabric meshing, folding, stitching, the normal field), for
// callers that show a bar: MeshLab's filter callback, a CLI line.
#include <cstddef>
#include <functional>
#include <string>

namespace trueseams {

/// `done` of `total` units of `stage` finished. Units are the stage's own: pieces for
/// meshing, operations for folding and stitching, outer iterations for the normal field.
struct Progress {
  std::string stage;      ///< the stage's name, as in report.json's timings ("folding")
  std::size_t done = 0;   ///< units finished so far, never decreasing within a stage
  std::size_t total = 0;  ///< units in the stage; 0 = not known in advance (iterations)
};

/// Called between units of work, always on the thread that called the stage's function
/// (never from a worker thread), so a GUI callback may touch its widgets. May be empty.
/// It observes only: nothing it does changes the result.
using ProgressCallback = std::function<void(const Progress&)>;

/// Calls `callback` (when set) with {stage, done, total}.
inline void reportProgress(const ProgressCallback& callback, const char* stage, std::size_t done, std::size_t total) {
  if (callback) callback(Progress{stage, done, total});
}

}  // namespace trueseams
