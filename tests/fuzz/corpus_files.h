#pragma once
// The saved inputs of one fuzz target (tests/data/fuzz-corpus/<target>/), sorted, for the
// tests that replay them.
#include <algorithm>
#include <filesystem>
#include <vector>

namespace trueseams::fuzz {

inline std::vector<std::filesystem::path> corpusFiles(const std::filesystem::path& dir) {
  std::vector<std::filesystem::path> files;
  for (const auto& e : std::filesystem::directory_iterator(dir))
    if (e.is_regular_file()) files.push_back(e.path());
  std::sort(files.begin(), files.end());
  return files;
}

}  // namespace trueseams::fuzz
