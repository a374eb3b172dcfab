#pragma once
#include <string>
#include <string_view>

#include "trueseams/plan/catalog.h"
#include "trueseams/plan/plan.h"
#include "trueseams/util/status.h"

namespace trueseams {

struct PlanReadResult {
  Plan plan;      ///< valid only when status.ok()
  Status status;  ///< BadInput with "file: /json/path: what was expected" on failure
};

/// Reads and validates a plan file: format tag, types, units, every seam/stitch type and
/// variation against `catalog`, side counts per type, allowance and thickness ranges,
/// duplicate or self-overlapping chunks. Garment-dependent checks (missing pieces,
/// boundary ranges) happen in resolvePlan().
PlanReadResult readPlan(const std::string& path, const Catalog& catalog = defaultCatalog());

/// Same, from text already in memory; `path` is used for messages and to resolve the
/// garment's relative paths.
PlanReadResult parsePlan(std::string_view text, const std::string& path,
                         const Catalog& catalog = defaultCatalog());

}  // namespace trueseams
