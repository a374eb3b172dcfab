#include <catch2/catch.hpp>

#include <algorithm>
#include <random>

#include "trueseams/util/radix_sort.h"

using namespace trueseams;

namespace {

using Entry = std::pair<std::uint64_t, int>;

/// (key, index) entries made in increasing index, sorted both ways.
void sameAsStdSort(std::vector<Entry> v) {
  std::vector<Entry> expected = v;
  std::sort(expected.begin(), expected.end());
  std::vector<Entry> byOverload = v;
  radixSortStable(v, [](const Entry& e) { return e.first; });
  CHECK(v == expected);
  radixSortStable(byOverload);  // the (key, index) overload
  CHECK(byOverload == expected);
}

}  // namespace

TEST_CASE("radixSortStable gives std::sort's order of (key, index) entries made in index order", "[util]") {
  std::mt19937_64 rng(7);
  for (const std::uint64_t mask : {~std::uint64_t(0), std::uint64_t(0xFFF), std::uint64_t(0x7) << 42 | 0x3,
                                    std::uint64_t(1) << 63, (std::uint64_t(1) << 21) - 1})
    for (const size_t n : {size_t(0), size_t(1), size_t(2), size_t(100), size_t(5000)}) {
      std::vector<Entry> v;
      for (size_t i = 0; i < n; ++i) v.push_back({rng() & mask, static_cast<int>(i)});  // many repeats under narrow masks
      sameAsStdSort(v);
    }
  // Every key the same: nothing moves.
  std::vector<Entry> same;
  for (int i = 0; i < 50; ++i) same.push_back({42, i});
  sameAsStdSort(same);
  // Already sorted and reversed.
  std::vector<Entry> up, down;
  for (int i = 0; i < 3000; ++i) up.push_back({std::uint64_t(i) * 977, i}), down.push_back({std::uint64_t(3000 - i) << 30, i});
  sameAsStdSort(up);
  sameAsStdSort(down);
}

TEST_CASE("radixSortStable sorts plain keys and keeps equal ones in order", "[util]") {
  std::mt19937_64 rng(11);
  std::vector<std::uint64_t> keys(20000);
  for (auto& k : keys) k = rng() >> (rng() % 64);
  std::vector<std::uint64_t> expected = keys;
  std::sort(expected.begin(), expected.end());
  std::vector<std::uint64_t> byOverload = keys;
  radixSortStable(keys, [](std::uint64_t k) { return k; });
  CHECK(keys == expected);
  radixSortStable(byOverload);  // the plain-key overload
  CHECK(byOverload == expected);
  // Stability by a key that ignores part of the element.
  std::vector<Entry> v;
  for (int i = 0; i < 10000; ++i) v.push_back({rng() % 97, i});
  std::vector<Entry> expectedStable = v;
  std::stable_sort(expectedStable.begin(), expectedStable.end(), [](const Entry& a, const Entry& b) { return a.first < b.first; });
  radixSortStable(v, [](const Entry& e) { return e.first; });
  CHECK(v == expectedStable);
}
