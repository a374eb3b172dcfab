#pragma once
// Test output folders, removed when the test process exits. A suite run makes thousands of
// them (some 200 MB: an apply of the skirt with its threads), and left behind they filled a
// developer's /tmp with 43 GB in a week. TRUESEAMS_KEEP_TEST_OUTPUT=1 keeps them, to look at
// a failing test's files; a test that aborts leaves its own behind.
#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <string>
#include <vector>

#include <unistd.h>

namespace trueseams::test {

namespace detail {

struct TempFolders {
  std::mutex lock;
  std::vector<std::filesystem::path> made;
  ~TempFolders() {
    const char* keep = std::getenv("TRUESEAMS_KEEP_TEST_OUTPUT");
    if (keep && *keep && std::string(keep) != "0") return;
    for (const auto& p : made) {
      std::error_code ec;  // a folder a test removed itself, or cannot be removed: nothing to do
      std::filesystem::remove_all(p, ec);
    }
  }
};

inline TempFolders& tempFolders() {
  static TempFolders folders;
  return folders;
}

}  // namespace detail

/// A fresh empty folder `trueseams_test_<tag>_XXXXXX` under the system temp folder (TMPDIR,
/// else /tmp), removed with everything in it when the process exits; "" if none could be
/// made.
inline std::string tempFolder(const std::string& tag) {
  std::error_code ec;
  std::filesystem::path root = std::filesystem::temp_directory_path(ec);
  if (ec) root = "/tmp";
  std::string tmpl = (root / ("trueseams_test_" + tag + "_XXXXXX")).string();
  if (!::mkdtemp(&tmpl[0])) return std::string();
  auto& folders = detail::tempFolders();
  std::lock_guard<std::mutex> guard(folders.lock);
  folders.made.push_back(tmpl);
  return tmpl;
}

}  // namespace trueseams::test
