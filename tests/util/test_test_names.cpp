// ctest runs each test case by its name (catch_discover_tests), and CMake splits a name at
// every ';' into two tests whose filters match nothing: such a test case passed in ctest
// without running (20 of them did, until 2026-12-24). Names must not hold one; this file
// is compiled into both test executables.
#include <catch2/catch.hpp>

#include <string>

TEST_CASE("no test case name holds a semicolon, which would make ctest run none of it", "[util]") {
  const auto& tests = Catch::getRegistryHub().getTestCaseRegistry().getAllTests();
  REQUIRE(tests.size() > 10);
  for (const auto& t : tests) {
    INFO(t.name);
    CHECK(t.name.find(';') == std::string::npos);
  }
}
