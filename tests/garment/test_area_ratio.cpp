#include <catch2/catch.hpp>

#include "trueseams/garment/area_ratio.h"

using namespace trueseams;

TEST_CASE("area ratios: plausible, stretch, unit errors both ways, unexplained", "[garment]") {
  CHECK(checkAreaRatio(1.0).verdict == AreaRatioVerdict::Plausible);
  CHECK(checkAreaRatio(1.09).verdict == AreaRatioVerdict::Plausible);
  CHECK(checkAreaRatio(0.91).verdict == AreaRatioVerdict::Plausible);
  CHECK(checkAreaRatio(1.24).verdict == AreaRatioVerdict::Stretch);
  CHECK(checkAreaRatio(0.8).verdict == AreaRatioVerdict::Stretch);
  CHECK(checkAreaRatio(1.24).message.find("not a unit error") != std::string::npos);
  struct Case { double ratio, factor; };
  for (const Case c : {Case{100, 10}, Case{0.01, 0.1}, Case{6.45, 2.54}, Case{645, 25.4}, Case{1.0 / 645, 1 / 25.4},
                       Case{1e6 * 1.2, 1000}, Case{144, 12}}) {
    INFO("ratio " << c.ratio);
    const AreaRatioCheck r = checkAreaRatio(c.ratio);
    CHECK(r.verdict == AreaRatioVerdict::UnitError);
    CHECK(r.linearFactor == Approx(c.factor).epsilon(1e-6));
  }
  CHECK(checkAreaRatio(100).message.find("3D were in mm and the pattern in cm") != std::string::npos);
  CHECK(checkAreaRatio(0.01).message.find("pattern were in mm and the 3D in cm") != std::string::npos);
  CHECK(checkAreaRatio(3.5).verdict == AreaRatioVerdict::Unexplained);
  CHECK(checkAreaRatio(0).verdict == AreaRatioVerdict::Unexplained);
  CHECK(checkAreaRatio(-1).verdict == AreaRatioVerdict::Unexplained);
}
