#include <catch2/catch.hpp>

#include "trueseams/util/units.h"

using namespace trueseams;

TEST_CASE("units parse and convert to millimetres", "[util]") {
  CHECK(parseUnit("cm") == Unit::Centimetre);
  CHECK(parseUnit("Millimetres") == Unit::Millimetre);
  CHECK(parseUnit("meters") == Unit::Metre);
  CHECK_FALSE(parseUnit("inch").has_value());
  CHECK(millimetresPer(Unit::Centimetre) == 10.0);
  CHECK(millimetresPer(Unit::Metre) == 1000.0);
  for (Unit u : {Unit::Millimetre, Unit::Centimetre, Unit::Metre}) CHECK(parseUnit(unitName(u)) == u);
}
