#pragma once
// report.json (machine-readable, stable keys; documented in viz/README.md) and
// report.html (a summary table, offender tables and the rendered PNGs).
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "trueseams/util/status.h"
#include "trueseams/validate/validation.h"

namespace trueseams::validate {

/// One picture of the report, relative to the report folder.
struct ReportImage {
  std::string file;     ///< e.g. "view_front.png"
  std::string caption;  ///< one line shown under the picture
  std::string kind;     ///< "view", "closeup" or "section"
};

/// What the rendering step did.
struct RenderOutcome {
  std::string status = "skipped";  ///< "ok", "no_display", "skipped" (--no-render or no report dir) or "failed"
  std::string message;             ///< one line for people, empty when status is "ok"
  std::vector<ReportImage> images;
  double seconds = 0;              ///< wall time of rendering
};

/// Everything the report shows.
struct ReportInputs {
  std::string meshPath;
  std::string threadsPath;             ///< empty without --threads
  const TriangleSoup* mesh = nullptr;  ///< required
  const ValidationOptions* options = nullptr;  ///< required
  const ValidationResult* result = nullptr;    ///< required
  double readSeconds = 0;              ///< time to read the mesh (and threads), s
  RenderOutcome render;
};

/// The exit code a CLI uses for `result`: Findings (1) with intersections or thread
/// crossings, Ok (0) otherwise (warnings do not change it).
ExitCode exitCodeFor(const ValidationResult& result);

/// report.json's content (schema "trueseams-validate/1"; keys listed in viz/README.md).
nlohmann::json reportJson(const ReportInputs& in);

/// report.html's content; images are referenced by relative path.
std::string reportHtml(const ReportInputs& in);

/// Writes DIR/report.json and DIR/report.html atomically, creating DIR if needed.
/// On failure returns WriteFailed naming the file.
Status writeReport(const std::string& dir, const ReportInputs& in);

}  // namespace trueseams::validate
