// `trueseams fixture NAME -o DIR`: writes one of the built-in garments (paper Figs. 11-15)
// as DIR/NAME.obj plus the plan DIR/NAME.json that sews it, or one of the exported
// garments (a CAD export, a GarmentCode shirt) as its exporter writes it, with the
// smallest plan for it.
#include <algorithm>
#include <filesystem>
#include <iostream>

#include "command.h"
#include "trueseams/fixtures/exported_garment.h"
#include "trueseams/fixtures/fixture_plan.h"
#include "trueseams/io/garment_writer.h"
#include "trueseams/plan/plan_writer.h"
#include "trueseams/util/atomic_file.h"

namespace trueseams::cli {
namespace {

struct FixtureArgs {
  std::string name;
  std::string outDir = ".";
  std::string shape = "flat";
  double edgeLength = 0.0;  // 0: the fixture's own default
  double scale = 1.0;
  double radius = 0.0;
  std::string layout = "welded";
  std::string stitch = "301";
  double allowance = 10.0;
  double thickness = 0.5;
  bool namedGroups = false;
  bool noMirror = false;
  bool hems = false;
  bool laterSeam = false;
};

std::string joined(const std::vector<std::string>& names) {
  std::string s;
  for (const auto& n : names) s += (s.empty() ? "" : ", ") + n;
  return s;
}

int runExported(const FixtureArgs& a, const std::string& dir) {
  ExportOptions eo;
  eo.edgeLength = a.edgeLength;
  eo.namedGroups = a.namedGroups;
  eo.mirror = !a.noMirror;
  eo.hems = a.hems;
  const ExportedGarment g = *makeExportedGarment(a.name, eo);
  Status st = writeExportedGarment(g, dir);
  if (!st.ok()) return fail(static_cast<int>(st.code), st.message);
  std::cout << "wrote " << dir << "/" << g.name << ".obj (" << g.pieceNames.size() << " pieces, " << g.seams.size()
            << " seams" << (g.mirroredPieces.empty() ? "" : ", " + std::to_string(g.mirroredPieces.size()) + " mirrored")
            << ")" << (g.pattern.empty() ? "" : ", " + g.name + "_pattern.json") << " and the plan " << g.name << ".json\n";
  return 0;
}

int run(const FixtureArgs& a) {
  FixtureOptions fo;
  if (a.shape == "flat") fo.shape = FixtureShape::Flat;
  else if (a.shape == "cylinder") fo.shape = FixtureShape::Cylinder;
  else if (a.shape == "sphere-cap") fo.shape = FixtureShape::SphereCap;
  else return fail(2, "--shape: unknown shape \"" + a.shape + "\" (expected flat, cylinder or sphere-cap)");
  fo.edgeLength = a.edgeLength > 0 ? a.edgeLength : 10.0;
  fo.scale = a.scale;
  fo.radius = a.radius;
  fo.laterSeam = a.laterSeam;
  if (!(a.edgeLength >= 0) || !(a.edgeLength < 1e6) || !(fo.scale > 0) || !(fo.radius >= 0))
    return fail(2, "--edge-length must be >= 0 (0: the fixture's default), --scale > 0, --radius >= 0");
  const auto exported = exportedGarmentNames();
  const bool isExported = std::find(exported.begin(), exported.end(), a.name) != exported.end();
  auto fx = isExported ? std::nullopt : buildFixture(a.name, fo);
  if (!fx && !isExported)
    return fail(2, "unknown fixture \"" + a.name + "\" (expected one of: " + joined(fixtureNames()) + ", " +
                       joined(exported) + ")");
  if (a.hems && a.name != "shirt") return fail(2, "--hems is for the shirt (the sweatshirt comes hemmed)");
  if (a.laterSeam && a.name != "asymmetric_curved") return fail(2, "--later-seam is for asymmetric_curved");
  if (!isExported && (a.namedGroups || a.noMirror))
    return fail(2, "--named-groups and --no-mirror are for the exported garments (" + joined(exported) + ")");
  if (isExported) {  // refused before anything is written
    if (a.shape != "flat" || a.layout != "welded" || a.scale != 1.0 || a.radius != 0.0)
      return fail(2, a.name + ": --shape, --layout, --scale and --radius are for the built-in garments (" +
                         joined(fixtureNames()) + ")");
    // These garments come with the plan their users write, three lines: a thickness, an
    // allowance or a stitch goes into that plan, not silently nowhere.
    if (a.thickness != 0.5 || a.allowance != 10.0 || a.stitch != "301")
      return fail(2, a.name + ": --thickness, --allowance and --stitch are for the built-in garments (" +
                         joined(fixtureNames()) + "); this one's plan takes them (\"fabrics\": [{\"thickness\": ...}], "
                         "the seam's \"allowance\" and \"stitch\", docs/plan-format.md)");
  }
  io::GarmentLayout layout;
  if (a.layout == "welded") layout = io::GarmentLayout::Welded;
  else if (a.layout == "pieces") layout = io::GarmentLayout::Pieces;
  else return fail(2, "--layout: expected welded or pieces");

  std::error_code ec;
  std::filesystem::create_directories(a.outDir, ec);
  if (ec) return fail(3, a.outDir + ": cannot create folder: " + ec.message());
  if (isExported) return runExported(a, a.outDir);
  const std::string mesh = (std::filesystem::path(a.outDir) / (a.name + ".obj")).string();
  const std::string planFile = (std::filesystem::path(a.outDir) / (a.name + ".json")).string();

  FixturePlanOptions po;
  po.allowance = a.allowance;
  po.thickness = a.thickness;
  try {
    po.stitchType = std::stoi(a.stitch);
  } catch (...) {
    return fail(2, "--stitch: expected an ISO 4915 number such as 301");
  }
  Plan plan = fixturePlan(*fx, std::filesystem::absolute(mesh).string(), po);
  plan.layout = layout;

  Status st = io::writeGarmentObj(fx->garment, mesh, layout, Unit::Millimetre);
  if (!st.ok()) return fail(static_cast<int>(st.code), st.message);
  st = writeFileAtomic(planFile, planToJson(plan, std::filesystem::absolute(a.outDir).string()));
  if (!st.ok()) return fail(static_cast<int>(st.code), st.message);
  std::cout << "wrote " << mesh << " (" << fx->garment.pieces.size() << " pieces, " << fx->garment.seams.size()
            << " detected seams) and " << planFile << " (" << plan.operations.size() << " operations)\n";
  return 0;
}

CommandRegistration reg("fixture", [](CLI::App& app, int& exitCode) {
  auto args = std::make_shared<FixtureArgs>();
  CLI::App* sub = app.add_subcommand("fixture", "Write a built-in test garment (OBJ, mm) and the plan that sews it");
  sub->add_option("name", args->name,
                  "Fixture: " + joined(fixtureNames()) + " (built in), or " + joined(exportedGarmentNames()) +
                      " (written as their exporters write them: a CLO3D-style pieces export, a GarmentCode shirt, a sweatshirt-scale GarmentCode-like garment with cuffs and a collar)")
      ->required();
  sub->add_option("-o,--output", args->outDir, "Output folder (created if missing)");
  sub->add_option("--shape", args->shape, "flat, cylinder or sphere-cap (the 3D drape)")->capture_default_str();
  sub->add_option("--edge-length", args->edgeLength,
                  "Target triangle edge length, mm; 0 = the fixture's default (10, cad_skirt 12, shirt and sweatshirt 15)")
      ->capture_default_str();
  sub->add_option("--scale", args->scale, "Scale factor on every length")->capture_default_str();
  sub->add_option("--radius", args->radius, "Bend radius for cylinder / sphere-cap, mm (0 = automatic)")->capture_default_str();
  sub->add_option("--layout", args->layout, "OBJ layout: welded (GarmentCode-like) or pieces (CLO3D-like)")->capture_default_str();
  sub->add_option("--stitch", args->stitch, "ISO 4915 stitch type for every seam (built-in garments; the exported ones' plans take their own)")->capture_default_str();
  sub->add_option("--allowance", args->allowance, "Seam allowance, mm (built-in garments)")->capture_default_str();
  sub->add_option("--thickness", args->thickness, "Fabric thickness, mm (built-in garments)")->capture_default_str();
  sub->add_flag("--named-groups", args->namedGroups, "cad_skirt: name its groups (default: empty names, as CLO3D writes them)");
  sub->add_flag("--no-mirror", args->noMirror, "cad_skirt, shirt, sweatshirt: write no mirrored pieces / vt islands");
  sub->add_flag("--hems", args->hems, "shirt: the plan also hems the body, the cuffs and the neckline (by GarmentCode panel edge)");
  sub->add_flag("--later-seam", args->laterSeam,
                "asymmetric_curved: also a band sewn after the curved seam across its end (seam 2 of Fig. 12)");
  sub->callback([args, &exitCode] { exitCode = run(*args); });
});

}  // namespace
}  // namespace trueseams::cli
