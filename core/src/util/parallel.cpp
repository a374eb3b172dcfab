#include "trueseams/util/parallel.h"

#include <atomic>
#include <thread>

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

void parallelFor(std::size_t n, int threads, const std::function<void(std::size_t)>& f,
                 const std::function<void(std::size_t)>& onDone) {
  if (!onDone) {
    parallelFor(n, threads, f);
    return;
  }
  const std::thread::id caller = std::this_thread::get_id();
  std::atomic<std::size_t> finished{0};
  std::size_t reported = 0;  // touched only on the calling thread
  parallelFor(n, threads, [&](std::size_t i) {
    f(i);
    const std::size_t k = finished.fetch_add(1) + 1;
    if (std::this_thread::get_id() == caller && k > reported) {
      reported = k;
      onDone(k);
    }
  });
  if (reported < n) onDone(n);
}

void parallelInvoke(int threads, const std::vector<std::function<void()>>& tasks) {
  parallelFor(tasks.size(), threads, [&](std::size_t i) { tasks[i](); });
}

}  // namespace trueseams
