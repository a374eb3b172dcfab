#include "trueseams/util/parallel.h"

#ifdef TRUESEAMS_HAVE_TBB
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>
#endif

namespace trueseams {

void parallelFor(std::size_t n, int threads, const std::function<void(std::size_t)>& f) {
#ifdef TRUESEAMS_HAVE_TBB
  if (threads != 1 && n > 1) {
    tbb::task_arena arena(threads > 0 ? threads : tbb::task_arena::automatic);
    // Grain 1: the items are pieces, few and uneven.
    arena.execute([&] { tbb::parallel_for(std::size_t(0), n, std::size_t(1), [&](std::size_t i) { f(i); }); });
    return;
  }
#endif
  for (std::size_t i = 0; i < n; ++i) f(i);
}

void parallelInvoke(int threads, const std::vector<std::function<void()>>& tasks) {
  parallelFor(tasks.size(), threads, [&](std::size_t i) { tasks[i](); });
}

}  // namespace trueseams
