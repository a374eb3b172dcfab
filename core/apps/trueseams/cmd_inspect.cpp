// `trueseams inspect PLAN.json|MESH [--json]`: what TrueSeams sees in a garment before it
// sews anything — pieces, seams, asymmetry, and everything suspicious.
#include <iostream>

#include "command.h"
#include "trueseams/inspect/inspect.h"
#include "trueseams/inspect/inspect_job.h"
#include "trueseams/io/garment_reader.h"
#include "trueseams/plan/load_job.h"

namespace trueseams::cli {
namespace {

struct InspectArgs {
  std::string input;
  bool json = false;
  std::string units;   // mesh input only
  std::string layout = "auto";
};

bool endsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

int run(const InspectArgs& a) {
  InspectionReport report;
  if (endsWith(a.input, ".json") || endsWith(a.input, ".JSON")) {
    JobLoadResult jr = loadJob(a.input);
    if (!jr.status.ok()) return fail(static_cast<int>(jr.status.code), jr.status.message);
    report = inspectJob(jr.job);
  } else {
    io::GarmentReadOptions ro;
    if (!a.units.empty()) {
      ro.unit = parseUnit(a.units);
      if (!ro.unit) return fail(2, "--units: unknown unit \"" + a.units + "\" (expected mm, cm or m)");
    }
    if (a.layout == "welded") ro.layout = io::GarmentLayout::Welded;
    else if (a.layout == "pieces") ro.layout = io::GarmentLayout::Pieces;
    else if (a.layout != "auto") return fail(2, "--layout: expected auto, welded or pieces");
    io::GarmentReadResult gr = io::readGarment(a.input, ro);
    if (!gr.status.ok()) return fail(static_cast<int>(gr.status.code), gr.status.message);
    report = inspectGarment(gr.garment);
  }
  std::cout << (a.json ? inspectionJson(report) : inspectionText(report));
  return 0;
}

CommandRegistration reg("inspect", [](CLI::App& app, int& exitCode) {
  auto args = std::make_shared<InspectArgs>();
  CLI::App* sub = app.add_subcommand("inspect", "Report a garment's pieces and seams, from a plan or a mesh");
  sub->add_option("input", args->input, "A trueseams/1 plan (.json), or a garment mesh (.obj, .ply)")->required();
  sub->add_flag("--json", args->json, "Print the report as JSON");
  sub->add_option("--units", args->units, "Mesh input: unit of the file (mm, cm, m)");
  sub->add_option("--layout", args->layout, "Mesh input: auto, welded or pieces")->capture_default_str();
  sub->callback([args, &exitCode] { exitCode = run(*args); });
});

}  // namespace
}  // namespace trueseams::cli
