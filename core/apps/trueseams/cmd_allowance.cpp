// `trueseams allowance PLAN.json -o cut.svg|cut.dxf`: the cut pattern (cut line with seam
// allowances, seam line, notches at seam ends, piece names, grain lines, a scale bar) at
// true scale, in mm, each piece laid as its GarmentCode panel is drawn, or upright along its
// longest axis.
#include <algorithm>
#include <cctype>
#include <iostream>

#include "command.h"
#include "trueseams/allowance/cut_pattern.h"
#include "trueseams/plan/load_job.h"
#include "trueseams/util/atomic_file.h"

namespace trueseams::cli {
namespace {

struct AllowanceArgs {
  std::string plan;
  std::string output;
  double freeAllowance = 0.0;
  double mitreLimit = 4.0;
};

std::string lowerExtension(const std::string& path) {
  const auto dot = path.find_last_of('.');
  const auto slash = path.find_last_of('/');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
  std::string e = path.substr(dot + 1);
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return std::tolower(c); });
  return e;
}

int run(const AllowanceArgs& a) {
  const std::string ext = lowerExtension(a.output);
  if (ext != "svg" && ext != "dxf") return fail(2, a.output + ": output must end in .svg or .dxf");
  if (!(a.freeAllowance >= 0)) return fail(2, "--free-allowance: expected a length >= 0 (mm)");
  if (!(a.mitreLimit >= 1)) return fail(2, "--mitre-limit: expected a number >= 1");
  JobLoadResult jr = loadJob(a.plan);
  if (!jr.status.ok()) return fail(static_cast<int>(jr.status.code), jr.status.message);
  const Job& job = jr.job;
  AllowancePlanOptions po;
  po.freeEdgeWidth = a.freeAllowance;
  AllowanceOptions ao;
  ao.mitreLimit = a.mitreLimit;
  const CutPiecesResult cut = cutPiecesOfJob(job, po, ao);
  if (!cut.status.ok()) return fail(static_cast<int>(cut.status.code), cut.status.message);
  const auto& pieces = cut.pieces;
  const std::string content = ext == "svg" ? cutPatternSvg(pieces) : cutPatternDxf(pieces);
  const Status ws = writeFileAtomic(a.output, content);
  if (!ws.ok()) return fail(static_cast<int>(ExitCode::WriteFailed), ws.message);
  for (const auto& w : job.warnings) std::cerr << "trueseams: warning: " << w << "\n";
  std::cout << "wrote " << a.output << ": " << pieces.size() << " pieces\n";
  return 0;
}

CommandRegistration reg("allowance", [](CLI::App& app, int& exitCode) {
  auto args = std::make_shared<AllowanceArgs>();
  CLI::App* sub = app.add_subcommand("allowance", "Write the cut pattern (seam allowances, notches) as SVG or DXF, in mm");
  sub->add_option("plan", args->plan, "A trueseams/1 construction plan (.json)")->required();
  sub->add_option("-o,--output", args->output, "Output file: .svg or .dxf")->required();
  sub->add_option("--free-allowance", args->freeAllowance, "Allowance of edges no operation names, mm (0 = cut on the line)")
      ->capture_default_str();
  sub->add_option("--mitre-limit", args->mitreLimit, "Mitres longer than this many allowance widths are cut square")
      ->capture_default_str();
  sub->callback([args, &exitCode] { exitCode = run(*args); });
});

}  // namespace
}  // namespace trueseams::cli
