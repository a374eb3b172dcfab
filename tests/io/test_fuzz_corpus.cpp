// Replays every saved fuzzing input (tests/data/fuzz-corpus/<reader>/) through the
// in-memory readers: each must succeed or fail cleanly with BadInput, never throw.
#include <catch2/catch.hpp>

#include <filesystem>

#include "trueseams/io/garment_reader.h"
#include "trueseams/io/garmentcode.h"
#include "trueseams/util/atomic_file.h"

using namespace trueseams;
using namespace trueseams::io;
namespace fs = std::filesystem;

namespace {
std::vector<fs::path> corpus(const std::string& reader) {
  std::vector<fs::path> files;
  const fs::path dir = fs::path(TRUESEAMS_TEST_DATA_DIR) / "fuzz-corpus" / reader;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.is_regular_file()) files.push_back(e.path());
  std::sort(files.begin(), files.end());
  return files;
}
void requireClean(const Status& s) {
  INFO(s.message);
  CHECK((s.ok() || s.code == ExitCode::BadInput));
}
}  // namespace

TEST_CASE("fuzz corpus replays cleanly through the OBJ and PLY readers", "[io]") {
  for (const char* reader : {"obj", "ply"}) {
    const auto files = corpus(reader);
    CHECK(files.size() >= 5);
    for (const fs::path& f : files) {
      INFO(f.string());
      std::string bytes;
      REQUIRE(readFileToString(f.string(), bytes).ok());
      for (auto layout : {GarmentLayout::Auto, GarmentLayout::Welded, GarmentLayout::Pieces}) {
        GarmentReadOptions o;
        o.layout = layout;
        GarmentReadResult r;
        REQUIRE_NOTHROW(r = readGarmentFromMemory(bytes, std::string("corpus.") + reader, o));
        requireClean(r.status);
      }
    }
  }
}

TEST_CASE("fuzz corpus replays cleanly through the GarmentCode reader and matcher", "[io]") {
  const auto files = corpus("garmentcode");
  CHECK(files.size() >= 3);
  auto small = readGarmentFromMemory(
      "v 0 0 0\nv 100 0 0\nv 100 100 0\nv 0 100 0\nv 100 0 -100\nv 100 100 -100\n"
      "vt 0 0\nvt 100 0\nvt 100 100\nvt 0 100\nvt 0 0\nvt 100 0\nvt 100 100\nvt 0 100\n"
      "g a\nf 1/1 2/2 3/3 4/4\ng b\nf 2/5 5/6 6/7 3/8\n",
      "small.obj");
  REQUIRE(small.status.ok());
  for (const fs::path& f : files) {
    INFO(f.string());
    std::string bytes;
    REQUIRE(readFileToString(f.string(), bytes).ok());
    GarmentCodePattern p;
    Status s;
    REQUIRE_NOTHROW(s = parseGarmentCode(bytes, "corpus.json", p));
    requireClean(s);
    if (s.ok()) REQUIRE_NOTHROW(matchGarmentCode(small.garment, p));
  }
}
