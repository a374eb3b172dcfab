#include <catch2/catch.hpp>

#include <filesystem>
#include <random>
#include <string>

#include "trueseams/util/atomic_file.h"

using namespace trueseams;
namespace fs = std::filesystem;

namespace {

fs::path freshFolder(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("trueseams_atomic_" + name + "_" + std::to_string(std::random_device{}()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

size_t entries(const fs::path& d) {
  size_t n = 0;
  for (const auto& e : fs::directory_iterator(d)) { (void)e; ++n; }
  return n;
}

std::string readAll(const fs::path& p) {
  std::string s;
  REQUIRE(readFileToString(p.string(), s).ok());
  return s;
}

}  // namespace

TEST_CASE("AtomicFileWriter: pieces of any size make exactly the file, renamed in at commit", "[util]") {
  const fs::path d = freshFolder("pieces");
  const fs::path p = d / "out.bin";
  std::string expected;
  {
    AtomicFileWriter w(p.string());
    std::mt19937 rng(7);
    // Small appends through the buffer, records formatted in it, and one piece larger than
    // the buffer: 3 MB in all, crossing the flush size several times.
    for (int k = 0; k < 200000; ++k) {
      const std::string piece = std::to_string(rng()) + (k % 3 ? " " : "\n");
      if (k % 2) {
        w.append(piece.data(), piece.size());
      } else {
        w.buffer() += piece;
        w.flushIfFull();
      }
      expected += piece;
    }
    const std::string big(AtomicFileWriter::kFlushBytes + 12345, 'x');
    w.append(big.data(), big.size());
    expected += big;
    CHECK(!fs::exists(p));  // nothing in place before commit
    REQUIRE(w.commit().ok());
  }
  CHECK(readAll(p) == expected);
  CHECK(entries(d) == 1);  // no temporary file left
  fs::remove_all(d);
}

TEST_CASE("AtomicFileWriter: abandoned or failing, it leaves the old file and no temporary", "[util]") {
  const fs::path d = freshFolder("fail");
  const fs::path p = d / "out.txt";
  REQUIRE(writeFileAtomic(p.string(), "old contents\n").ok());
  {
    AtomicFileWriter w(p.string());
    const std::string big(3 * AtomicFileWriter::kFlushBytes, 'y');
    w.append(big.data(), big.size());  // written to the temporary file already
  }  // destroyed without commit
  CHECK(readAll(p) == "old contents\n");
  CHECK(entries(d) == 1);

  // A folder that does not exist: the failure names the file, nothing is written.
  const fs::path missing = d / "no such folder" / "out.txt";
  AtomicFileWriter w(missing.string());
  w.buffer() += "text";
  w.flushIfFull();
  const Status st = w.commit();
  CHECK(st.code == ExitCode::WriteFailed);
  CHECK(st.message.find("out.txt") != std::string::npos);
  CHECK(!fs::exists(missing));
  CHECK(entries(d) == 1);
  fs::remove_all(d);
}
