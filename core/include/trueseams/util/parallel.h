#pragma once
// Independent work (pieces, output files) on the cores a caller allows. Each item writes its
// own result slot, so results do not depend on the number of threads: `trueseams apply`
// gives the same bytes on 1 thread and on 2 (tests/pipeline/test_apply.cpp).
#include <cstddef>
#include <functional>
#include <vector>

namespace trueseams {

/// Calls f(i) for every i in [0, n), on up to `threads` threads: 0 = every core, 1 = on
/// this thread in order of i. Without TBB it always runs in order. An exception thrown by
/// f is rethrown here (the first one, when several are thrown).
void parallelFor(std::size_t n, int threads, const std::function<void(std::size_t)>& f);

/// parallelFor that also calls onDone(k) on the calling thread as items finish: k items are
/// done, k never decreases, and the last call has k = n. Items finished on worker threads are
/// counted when the calling thread next finishes one, or at the end; onDone never runs on a
/// worker thread (a GUI's progress callback may touch its widgets). onDone may be empty.
void parallelFor(std::size_t n, int threads, const std::function<void(std::size_t)>& f,
                 const std::function<void(std::size_t)>& onDone);

/// Runs every task, on up to `threads` threads as parallelFor does.
void parallelInvoke(int threads, const std::vector<std::function<void()>>& tasks);

}  // namespace trueseams
