#include <catch2/catch.hpp>

#include "apps/cli_runner.h"
#include "trueseams/util/content_hash.h"

using namespace trueseams;

TEST_CASE("FNV-1a 64 matches its published test vectors; hashFile reads the bytes", "[batch]") {
  CHECK(fnv1a64("") == 0xcbf29ce484222325ull);
  CHECK(fnv1a64("a") == 0xaf63dc4c8601ec8cull);
  CHECK(fnv1a64("foobar") == 0x85944171f73967e8ull);
  CHECK(hex64(0x00ab) == "00000000000000ab");
  const std::string dir = test::tempFolder("hash");
  test::writeText(dir + "/f", "foobar");
  std::string h;
  REQUIRE(hashFile(dir + "/f", h).ok());
  CHECK(h == "fnv1a64:85944171f73967e8");
  std::string untouched = "x";
  const Status st = hashFile(dir + "/none", untouched);
  CHECK(st.code == ExitCode::BadInput);
  CHECK(st.message.find(dir + "/none") != std::string::npos);
  CHECK(untouched == "x");
}
