#include <catch2/catch.hpp>

#include <cmath>

#include "trueseams/allowance/band_budget.h"
#include "trueseams/fabric/fabric_mesh.h"

using namespace trueseams;

namespace {

ResolvedOperation op(const std::string& path, double allowance, OperationKind kind = OperationKind::Seam) {
  ResolvedOperation ro;
  ro.op.kind = kind;
  ro.op.jsonPath = path;
  ro.op.allowance = {allowance, allowance};
  return ro;
}

SeamBand band(int operation, double length, double inside, double outside) {
  SeamBand b;
  b.operation = operation;
  b.seamLine = {{0, 0}, {length * 0.5, 0}, {length * 0.5, length * 0.5}};
  b.captureInside = inside;
  b.captureOutside = outside;
  return b;
}

}  // namespace

TEST_CASE("band budget: the estimate, and the operation whose allowance makes the bands large", "[allowance]") {
  ResolvedPlan plan;
  plan.operations = {op("/defaults/seam", 1e5), op("/defaults/seam", 1e5), op("/operations/0", 10)};
  AllowancePlan cut;
  cut.pieces.resize(2);
  for (int p = 0; p < 2; ++p) {
    cut.pieces[p].bands.push_back(band(0, 350, 1e5, 1e5));
    cut.pieces[p].bands.push_back(band(1, 350, 1e5, 1e5));
    cut.pieces[p].bands.push_back(band(2, 500, 10, 10));
  }
  const double area = 4 * 350 * 2e5 + 2 * 500 * 20;
  const auto b = estimateBandBudget(cut, plan, 1.0, 8e6);
  CHECK(b.bandArea == Approx(area));
  CHECK(b.nodes == Approx(referenceNodeCount(area, area, 1.0, 1.0)));
  CHECK(b.overBudget);
  CHECK(b.where == "/defaults/seam/allowance");
  INFO(b.message);
  CHECK(b.message.find("allowance of 100000 mm") != std::string::npos);
  CHECK(b.message.find("2 seams") != std::string::npos);
  CHECK(b.message.find("budget of 8 M") != std::string::npos);
  CHECK(b.message.find('\n') == std::string::npos);
}

TEST_CASE("band budget: usual bands at a very fine resolution blame the resolution", "[allowance]") {
  ResolvedPlan plan;
  plan.operations = {op("/defaults/seam", 10), op("/operations/0", 15)};
  AllowancePlan cut;
  cut.pieces.resize(1);
  cut.pieces[0].bands = {band(0, 4000, 10, 10), band(1, 4000, 15, 15)};
  const auto b = estimateBandBudget(cut, plan, 0.05, 8e6);
  CHECK(b.overBudget);
  CHECK(b.where == "/resolution");
  INFO(b.message);
  CHECK(b.message.find("resolution 0.05 mm") != std::string::npos);
  // A wide capture, not the allowance, is named as the operation itself.
  plan.operations[1] = op("/operations/0", 10);
  cut.pieces[0].bands[1] = band(1, 4000, 3000, 10);
  const auto c = estimateBandBudget(cut, plan, 1.0, 8e6);
  CHECK(c.overBudget);
  CHECK(c.where == "/operations/0");
  CHECK(c.message.find("3000 mm into the piece") != std::string::npos);
  // Within budget: no refusal, the largest share named.
  const auto d = estimateBandBudget(cut, plan, 1.0, 0);
  CHECK_FALSE(d.overBudget);
  CHECK(d.where.find("/operations/0") == 0);
  // Bands of operations the plan does not have are skipped.
  cut.pieces[0].bands.push_back(band(7, 1e6, 1e6, 1e6));
  CHECK(estimateBandBudget(cut, plan, 1.0, 0).bandArea == Approx(c.bandArea));
}
