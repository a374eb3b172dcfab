#include <catch2/catch.hpp>

#include <atomic>
#include <chrono>
#include <thread>
#include <vector>

#include "trueseams/util/parallel.h"

using namespace trueseams;

TEST_CASE("parallelFor reports finished items on the calling thread only, never decreasing, ending at n", "[util]") {
  for (int threads : {1, 2, 0}) {
    for (std::size_t n : {std::size_t(0), std::size_t(1), std::size_t(7), std::size_t(40)}) {
      INFO("threads " << threads << ", n " << n);
      const std::thread::id caller = std::this_thread::get_id();
      std::vector<std::atomic<int>> ran(n);
      for (auto& r : ran) r = 0;
      std::vector<std::size_t> reported;
      bool offThread = false;
      parallelFor(
          n, threads,
          [&](std::size_t i) {
            // Uneven items, so workers and the caller finish out of order.
            std::this_thread::sleep_for(std::chrono::microseconds(100 * ((i * 7) % 5)));
            ++ran[i];
          },
          [&](std::size_t done) {
            if (std::this_thread::get_id() != caller) offThread = true;
            reported.push_back(done);
          });
      CHECK_FALSE(offThread);
      for (std::size_t i = 0; i < n; ++i) CHECK(ran[i] == 1);
      if (n == 0) {
        // Nothing to do: the only report says so.
        REQUIRE(reported.size() <= 1);
        continue;
      }
      REQUIRE_FALSE(reported.empty());
      CHECK(reported.back() == n);
      for (std::size_t k = 1; k < reported.size(); ++k) CHECK(reported[k] > reported[k - 1]);
      // On one thread every item is reported as it ends.
      if (threads == 1) CHECK(reported.size() == n);
    }
  }
}

TEST_CASE("parallelFor without a progress callback runs every item once", "[util]") {
  std::vector<std::atomic<int>> ran(25);
  for (auto& r : ran) r = 0;
  parallelFor(ran.size(), 2, [&](std::size_t i) { ++ran[i]; }, {});
  for (auto& r : ran) CHECK(r == 1);
}
