#pragma once
#include <string>

#include "trueseams/plan/plan.h"

namespace trueseams {

/// The plan as "trueseams/1" JSON text, lengths in plan.unit, paths relative to
/// `planFolder` when they lie below it. parsePlan(planToJson(p)) gives p back.
std::string planToJson(const Plan& plan, const std::string& planFolder);

}  // namespace trueseams
