#pragma once
// Sorting by 64-bit keys in linear time. The spatial grids of the lift's per-frame work
// (thread separation and clearance, facing sheets) sort 10^5-10^6 (cell key, index)
// entries every frame; std::sort of them was a tenth of a skirt frame. Their entries are
// made in increasing index, so a stable sort by key alone gives exactly std::sort's
// order of (key, index) pairs.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

namespace trueseams {

/// Sorts `v` by key(element) (std::uint64_t) ascending, stably: elements with equal keys
/// keep their order. LSD radix sort in 11-bit digits, only over the bits that differ
/// between keys (often a few digits: the keys of one garment's cells share their high
/// bits). Linear in v.size() per digit, plus one buffer the size of `v`. `key` must give
/// the same key for an element wherever it lies.
template <class T, class Key>
void radixSortStable(std::vector<T>& v, Key&& key) {
  const size_t n = v.size();
  if (n < 2) return;
  std::uint64_t any = 0, all = ~std::uint64_t(0);
  for (const T& e : v) {
    const std::uint64_t k = key(e);
    any |= k;
    all &= k;
  }
  const std::uint64_t differ = any ^ all;  // bits not shared by every key
  if (differ == 0) return;
  constexpr int kBits = 11;
  constexpr size_t kBuckets = size_t(1) << kBits;
  int low = 0, high = 63;
  while (!(differ >> low & 1)) ++low;
  while (!(differ >> high & 1)) --high;
  std::vector<T> buffer(n);
  std::vector<size_t> start(kBuckets);
  for (int shift = low; shift <= high; shift += kBits) {
    std::fill(start.begin(), start.end(), 0);
    for (const T& e : v) ++start[(key(e) >> shift) & (kBuckets - 1)];
    size_t at = 0;
    for (size_t& s : start) {
      const size_t c = s;
      s = at;
      at += c;
    }
    for (T& e : v) buffer[start[(key(e) >> shift) & (kBuckets - 1)]++] = std::move(e);
    v.swap(buffer);
  }
}

/// Sorts 64-bit keys ascending.
inline void radixSortStable(std::vector<std::uint64_t>& keys) {
  radixSortStable(keys, [](std::uint64_t k) { return k; });
}

/// Sorts (key, index) entries by key, stably: for entries made in increasing index (a
/// grid's cell entries), the order std::sort gives the pairs.
inline void radixSortStable(std::vector<std::pair<std::uint64_t, int>>& entries) {
  radixSortStable(entries, [](const std::pair<std::uint64_t, int>& e) { return e.first; });
}

}  // namespace trueseams
