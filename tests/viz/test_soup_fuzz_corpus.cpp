// Replays every saved fuzzing input of the validator's mesh reader
// (tests/data/fuzz-corpus/soup/, first byte 'p' PLY, 'o' OBJ, else STL, as fuzz_soup reads
// them): each must be read or refused with BadInput, and a mesh read must be consistent.
#include <catch2/catch.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "fuzz/corpus_files.h"
#include "trueseams/validate/triangle_soup.h"

using namespace trueseams;
using namespace trueseams::validate;
namespace fs = std::filesystem;

TEST_CASE("fuzz corpus replays cleanly through the validator's mesh reader", "[viz]") {
  const auto files = fuzz::corpusFiles(fs::path(TRUESEAMS_SOURCE_DIR) / "tests" / "data" / "fuzz-corpus" / "soup");
  CHECK(files.size() >= 5);
  size_t read = 0;
  for (const fs::path& f : files) {
    INFO(f.string());
    std::ifstream in(f, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    const std::string all = ss.str();
    if (all.empty()) continue;
    const std::string ext = all[0] == 'p' ? "ply" : all[0] == 'o' ? "obj" : "stl";
    TriangleSoup soup;
    Status s;
    REQUIRE_NOTHROW(s = parseTriangleSoup("corpus." + ext, ext, all.substr(1), soup));
    INFO(s.message);
    CHECK((s.ok() || s.code == ExitCode::BadInput));
    if (!s.ok()) continue;
    ++read;
    bool inRange = true;
    for (const auto& t : soup.faces)
      for (auto v : t) inRange = inRange && v < soup.points.size();
    CHECK(inRange);
    auto sized = [](const auto& v, size_t n) { return v.empty() || v.size() == n; };
    CHECK(sized(soup.facePiece, soup.faces.size()));
    CHECK(sized(soup.faceSide, soup.faces.size()));
    CHECK(sized(soup.faceColor, soup.faces.size()));
    CHECK(sized(soup.vertexColor, soup.points.size()));
    CHECK(sized(soup.vertexHeight, soup.points.size()));
    CHECK(sized(soup.vertexPiece, soup.points.size()));
    CHECK(sized(soup.vertexSide, soup.points.size()));
  }
  CHECK(read >= 3);
}
