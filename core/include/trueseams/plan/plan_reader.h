#pragma once
#include <string>
#include <string_view>

#include "trueseams/plan/catalog.h"
#include "trueseams/plan/plan.h"
#include "trueseams/util/status.h"

namespace trueseams {

/// Thickest fabric layer a plan may name, mm: felts, battings and foam laminates stay below
/// ~30 mm, so more is a unit slip (a thickness of 10 in a plan in metres).
constexpr double kMaxFabricThickness = 50.0;

struct PlanReadResult {
  Plan plan;      ///< valid only when status.ok()
  Status status;  ///< BadInput with "file: /json/path: what was expected" on failure
};

/// Reads and validates a plan file: format tag, types, units, every seam/stitch type and
/// variation against `catalog`, side counts per type, allowance and thickness ranges
/// (thickness in (0, kMaxFabricThickness]),
/// duplicate or self-overlapping chunks. Garment-dependent checks (missing pieces,
/// boundary ranges) happen in resolvePlan().
PlanReadResult readPlan(const std::string& path, const Catalog& catalog = defaultCatalog());

/// Same, from text already in memory; `path` is used for messages and to resolve the
/// garment's relative paths.
PlanReadResult parsePlan(std::string_view text, const std::string& path,
                         const Catalog& catalog = defaultCatalog());

}  // namespace trueseams
