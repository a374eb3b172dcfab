// [plugin] The MeshLab adapter without meshlabserver: MeshLab layer -> arrays
// (meshlab_conversion), arrays -> core report (core_bridge), and the filter object's
// applyFilter on an in-memory MeshDocument, as MeshLab calls it.
#define CATCH_CONFIG_RUNNER
#include <catch2/catch.hpp>

#include <common/GLLogStream.h>
#include <common/interfaces.h>
#include <common/meshmodel.h>
#include <vcg/complex/allocate.h>

#include <QApplication>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <set>
#include <string>
#include <vector>

#include "core_bridge.h"
#include "trueseams/fixtures/fixture_plan.h"
#include "trueseams/pipeline/apply.h"
#include "trueseams/io/garment_writer.h"
#include "trueseams/plan/plan_writer.h"
#include "trueseams/util/atomic_file.h"
#include "filter_trueseams.h"
#include "meshlab_conversion.h"

using trueseams::ExitCode;
using trueseams::Unit;
using trueseams::plugin::MeshArrays;

namespace {

// Two 100 x 100 squares sewn along the edge v1-v2: welded in 3D, the pattern has square A
// at [0,100]^2 and square B at [200,300]x[0,100] (two texcoord islands).
const double kPos[6][3] = {{0, 0, 0}, {100, 0, 0}, {100, 100, 0}, {0, 100, 0}, {200, 0, 0}, {200, 100, 0}};
const int kTri[4][3] = {{0, 1, 2}, {0, 2, 3}, {1, 4, 5}, {1, 5, 2}};
const double kUv[4][3][2] = {{{0, 0}, {100, 0}, {100, 100}},
                             {{0, 0}, {100, 100}, {0, 100}},
                             {{200, 0}, {300, 0}, {300, 100}},
                             {{200, 0}, {300, 100}, {200, 100}}};

MeshArrays twoSquares(double scale) {
  MeshArrays m;
  m.name = "two_squares";
  for (const auto& p : kPos) m.positions.push_back({p[0] * scale, p[1] * scale, p[2] * scale});
  for (int f = 0; f < 4; ++f) {
    m.triangles.push_back({kTri[f][0], kTri[f][1], kTri[f][2]});
    std::array<std::array<double, 2>, 3> uv{};
    for (int k = 0; k < 3; ++k) uv[k] = {kUv[f][k][0] * scale, kUv[f][k][1] * scale};
    m.wedgeTexcoords.push_back(uv);
    m.faceIndex.push_back(f);
  }
  return m;
}

bool hasLine(const std::vector<std::string>& lines, const std::string& part) {
  for (const auto& l : lines)
    if (l.find(part) != std::string::npos) return true;
  return false;
}

// The same garment as a MeshLab layer, optionally with wedge texcoords, plus one deleted
// vertex and one deleted face placed first so that live indices differ from raw ones.
MeshModel* addTwoSquares(MeshDocument& md, bool withTexcoords) {
  MeshModel* mm = md.addNewMesh("", "two_squares.ply", true);
  if (withTexcoords) mm->updateDataMask(MeshModel::MM_WEDGTEXCOORD);
  CMeshO& cm = mm->cm;
  auto vi = vcg::tri::Allocator<CMeshO>::AddVertices(cm, 7);
  cm.vert[0].P() = Point3m(-5, -5, -5);  // the deleted one
  for (int i = 0; i < 6; ++i) cm.vert[i + 1].P() = Point3m(kPos[i][0], kPos[i][1], kPos[i][2]);
  (void)vi;
  vcg::tri::Allocator<CMeshO>::AddFaces(cm, 5);
  cm.face[0].V(0) = &cm.vert[1];
  cm.face[0].V(1) = &cm.vert[2];
  cm.face[0].V(2) = &cm.vert[3];
  for (int f = 0; f < 4; ++f) {
    CFaceO& face = cm.face[f + 1];
    for (int k = 0; k < 3; ++k) {
      face.V(k) = &cm.vert[kTri[f][k] + 1];
      if (withTexcoords) {
        face.WT(k).U() = Scalarm(kUv[f][k][0]);
        face.WT(k).V() = Scalarm(kUv[f][k][1]);
      }
    }
  }
  vcg::tri::Allocator<CMeshO>::DeleteFace(cm, cm.face[0]);
  vcg::tri::Allocator<CMeshO>::DeleteVertex(cm, cm.vert[0]);
  return mm;
}

}  // namespace

TEST_CASE("bridge: two sewn squares inspect as 2 pieces and 1 seam", "[plugin]") {
  const auto r = trueseams::plugin::inspectMeshArrays(twoSquares(1.0), Unit::Millimetre);
  REQUIRE(r.status.ok());
  CHECK(hasLine(r.lines, "2 piece(s), 1 operation(s), 1 detected seam(s)"));
  CHECK(hasLine(r.lines, "area 2D 10000.0 mm2, 3D 10000.0 mm2, ratio 1.0000"));
  CHECK(hasLine(r.lines, "side A: piece_0, 1 segments, 2D 100.00 mm, 3D 100.00 mm"));
  CHECK(hasLine(r.lines, "side B: piece_1, 1 segments, 2D 100.00 mm, 3D 100.00 mm"));
  CHECK(hasLine(r.lines, "0 warning(s)"));
}

TEST_CASE("bridge: the units parameter scales to mm (same report at x1e-3 in m, x0.1 in cm)", "[plugin]") {
  const auto mm = trueseams::plugin::inspectMeshArrays(twoSquares(1.0), Unit::Millimetre);
  const auto m = trueseams::plugin::inspectMeshArrays(twoSquares(1e-3), Unit::Metre);
  const auto cm = trueseams::plugin::inspectMeshArrays(twoSquares(0.1), Unit::Centimetre);
  REQUIRE(mm.status.ok());
  REQUIRE(m.status.ok());
  REQUIRE(cm.status.ok());
  REQUIRE(mm.lines.size() == m.lines.size());
  REQUIRE(mm.lines.size() == cm.lines.size());
  // Line 0 names the unit the layer was read in; everything after it is in mm.
  for (size_t i = 1; i < mm.lines.size(); ++i) {
    CHECK(m.lines[i] == mm.lines[i]);
    CHECK(cm.lines[i] == mm.lines[i]);
  }
  // Read in the wrong unit the areas are visibly off.
  const auto wrong = trueseams::plugin::inspectMeshArrays(twoSquares(1e-3), Unit::Millimetre);
  REQUIRE(wrong.status.ok());
  CHECK(hasLine(wrong.lines, "area 2D 0.0 mm2"));
}

TEST_CASE("bridge: x1e3 keeps pieces, seam and ratios", "[plugin]") {
  const auto r = trueseams::plugin::inspectMeshArrays(twoSquares(1e3), Unit::Millimetre);
  REQUIRE(r.status.ok());
  CHECK(hasLine(r.lines, "2 piece(s), 1 operation(s), 1 detected seam(s)"));
  CHECK(hasLine(r.lines, "ratio 1.0000"));
  CHECK(hasLine(r.lines, "2D 100000.00 mm, 3D 100000.00 mm"));
}

TEST_CASE("bridge: bad input comes back as a Status, never an exception", "[plugin]") {
  MeshArrays none = twoSquares(1.0);
  none.wedgeTexcoords.clear();
  trueseams::plugin::BridgeResult r;
  REQUIRE_NOTHROW(r = trueseams::plugin::inspectMeshArrays(none, Unit::Millimetre));
  CHECK(r.status.code == ExitCode::BadInput);
  CHECK_FALSE(r.status.message.empty());
  CHECK(r.lines.empty());

  MeshArrays empty;
  empty.name = "empty";
  REQUIRE_NOTHROW(r = trueseams::plugin::inspectMeshArrays(empty, Unit::Millimetre));
  CHECK(r.status.code == ExitCode::BadInput);

  MeshArrays nan = twoSquares(1.0);
  nan.positions[3][1] = std::nan("");
  REQUIRE_NOTHROW(r = trueseams::plugin::inspectMeshArrays(nan, Unit::Millimetre));
  CHECK_FALSE(r.status.ok());
}

TEST_CASE("conversion: live elements only, renumbered, wedge texcoords per face", "[plugin]") {
  MeshDocument md;
  MeshModel* mm = addTwoSquares(md, true);
  MeshArrays a;
  REQUIRE(trueseams::plugin::meshArraysFromModel(*mm, a).empty());
  CHECK(a.name == "two_squares.ply");
  REQUIRE(a.positions.size() == 6);
  REQUIRE(a.triangles.size() == 4);
  REQUIRE(a.wedgeTexcoords.size() == 4);
  CHECK(a.vertexTexcoords.empty());
  for (int f = 0; f < 4; ++f) {
    CHECK(a.faceIndex[f] == f + 1);  // raw MeshLab index: the deleted face 0 still counts
    for (int k = 0; k < 3; ++k) {
      CHECK(a.triangles[f][k] == kTri[f][k]);
      CHECK(a.wedgeTexcoords[f][k][0] == kUv[f][k][0]);
      CHECK(a.wedgeTexcoords[f][k][1] == kUv[f][k][1]);
    }
  }
  for (int i = 0; i < 6; ++i)
    for (int c = 0; c < 3; ++c) CHECK(a.positions[i][c] == kPos[i][c]);

  const auto r = trueseams::plugin::inspectMeshArrays(a, Unit::Millimetre);
  REQUIRE(r.status.ok());
  CHECK(hasLine(r.lines, "2 piece(s), 1 operation(s), 1 detected seam(s)"));
}

TEST_CASE("conversion: the layer matrix is applied to positions, not to the pattern", "[plugin]") {
  MeshDocument md;
  MeshModel* mm = addTwoSquares(md, true);
  mm->cm.Tr.SetTranslate(10, 20, 30);
  MeshArrays a;
  REQUIRE(trueseams::plugin::meshArraysFromModel(*mm, a).empty());
  CHECK(a.positions[1][0] == Approx(110));
  CHECK(a.positions[1][1] == Approx(20));
  CHECK(a.positions[1][2] == Approx(30));
  CHECK(a.wedgeTexcoords[0][1][0] == 100);
}

TEST_CASE("conversion: no texture coordinates or no faces is a message, output untouched", "[plugin]") {
  MeshDocument md;
  MeshModel* mm = addTwoSquares(md, false);
  MeshArrays a = twoSquares(2.0);
  const std::string err = trueseams::plugin::meshArraysFromModel(*mm, a);
  CHECK(err.find("'two_squares.ply' has no texture coordinates") != std::string::npos);
  CHECK(a.positions.size() == 6);
  CHECK(a.positions[1][0] == 200);  // untouched

  MeshModel* empty = md.addNewMesh("", "empty.ply", true);
  const std::string err2 = trueseams::plugin::meshArraysFromModel(*empty, a);
  CHECK(err2.find("has no faces") != std::string::npos);
}

TEST_CASE("filter: applyFilter logs the report, or fails with errorMessage and a log line", "[plugin]") {
  FilterTrueSeamsPlugin plugin;
  REQUIRE(plugin.actions().size() == 4);
  QAction* inspect = plugin.actions().front();
  QAction* apply = plugin.actions().at(1);
  CHECK(apply->text() == "TrueSeams: Apply construction plan");
  CHECK(plugin.actions().at(2)->text() == "TrueSeams: Select self-intersecting faces");
  CHECK(plugin.actions().at(3)->text() == "TrueSeams: Seam cross-section");
  for (QAction* a : plugin.actions()) CHECK(plugin.getClass(a) != MeshFilterInterface::Generic);
  CHECK(inspect->text() == "TrueSeams: Inspect garment");
  CHECK(plugin.getClass(inspect) != MeshFilterInterface::Generic);  // MeshLab rejects Generic

  MeshDocument md;
  addTwoSquares(md, true);
  RichParameterList params;
  plugin.initParameterSet(inspect, md, params);
  REQUIRE(params.hasParameter("units"));
  GLLogStream log;
  plugin.setLog(&log);
  int lastPercent = -1;
  static int* progress = nullptr;
  progress = &lastPercent;
  auto cb = [](const int pos, const char*) {
    *progress = pos;
    return true;
  };
  REQUIRE(plugin.applyFilter(inspect, md, params, cb));
  CHECK(lastPercent == 100);
  QStringList lines;
  log.print(lines);
  CHECK(lines.join("\n").contains("2 piece(s), 1 operation(s), 1 detected seam(s)"));

  // No texcoords: false, our message in errorMsg and in the log, nothing else logged.
  MeshDocument plain;
  addTwoSquares(plain, false);
  GLLogStream log2;
  plugin.setLog(&log2);
  CHECK_FALSE(plugin.applyFilter(inspect, plain, params, cb));
  CHECK(plugin.errorMsg().startsWith("TrueSeams: layer 'two_squares.ply' has no texture coordinates"));
  QStringList lines2;
  log2.print(lines2);
  CHECK(lines2.join("\n").contains("has no texture coordinates"));
  CHECK_FALSE(lines2.join("\n").contains("piece(s)"));

  // A units index out of range (a hand-edited .mlx) is a message too.
  RichParameterList bad;
  bad.addParam(RichEnum("units", 7, QStringList() << "mm" << "cm" << "m"));
  CHECK_FALSE(plugin.applyFilter(inspect, md, bad, cb));
  CHECK(plugin.errorMsg().contains("parameter 'units'"));

  // Apply without a plan, or with one that does not exist: false and a message, no layer.
  RichParameterList ap;
  plugin.initParameterSet(apply, md, ap);
  const int layers = md.size();
  CHECK_FALSE(plugin.applyFilter(apply, md, ap, cb));
  CHECK(plugin.errorMsg().contains("parameter 'plan'"));
  ap.setValue("plan", FileValue("/nonexistent/plan.json"));
  CHECK_FALSE(plugin.applyFilter(apply, md, ap, cb));
  CHECK(plugin.errorMsg().contains("/nonexistent/plan.json"));
  CHECK(md.size() == layers);
}

namespace {

// A unit square in z = 0 (faces 0, 1), a vertical square through it at x = 0.5 + offset
// (faces 2, 3) and a far triangle (face 4).
MeshArrays crossing(double offset) {
  MeshArrays m;
  m.name = "crossing";
  const double x = 0.5 + offset;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {x, -0.5, -1}, {x, 1.5, -1},
                 {x, 1.5, 1}, {x, -0.5, 1}, {10, 0, 0}, {11, 0, 0}, {10, 1, 0}};
  m.triangles = {{0, 1, 2}, {0, 2, 3}, {4, 5, 6}, {4, 6, 7}, {8, 9, 10}};
  for (int f = 0; f < 5; ++f) m.faceIndex.push_back(f);
  return m;
}

}  // namespace

TEST_CASE("bridge: self-intersections select exactly the crossing faces", "[plugin]") {
  trueseams::plugin::SelectionOutcome out;
  const auto r = trueseams::plugin::selectSelfIntersections(crossing(0), {}, out);
  REQUIRE(r.status.ok());
  CHECK(out.selected == std::vector<char>{1, 1, 1, 1, 0});
  CHECK(out.selectedFaces == 4);
  CHECK(out.intersectingPairsBetweenComponents == out.intersectingPairs);
  REQUIRE(r.lines.size() == 1);
  CHECK(r.lines[0].rfind("selected 4 of 5 faces", 0) == 0);
  trueseams::plugin::SelectionOutcome clean;
  REQUIRE(trueseams::plugin::selectSelfIntersections(crossing(3), {}, clean).status.ok());
  CHECK(clean.selectedFaces == 0);
  trueseams::plugin::SelectionOutcome untouched;
  const auto bad = trueseams::plugin::selectSelfIntersections(crossing(0), {-1.0}, untouched);
  CHECK(bad.status.code == ExitCode::BadInput);
  CHECK(bad.status.message.find("parameter 'clearance'") != std::string::npos);
  CHECK(untouched.selected.empty());
  MeshArrays broken = crossing(0);
  broken.triangles[4][2] = 99;
  CHECK(trueseams::plugin::selectSelfIntersections(broken, {}, untouched).status.message ==
        "layer 'crossing': face 4 uses vertex 99, the layer has 11");
}

TEST_CASE("bridge: length overrides are empty (the plan's) or a number > 0", "[plugin]") {
  double v = -1;
  CHECK(trueseams::plugin::parseLengthOverride("resolution", "", v).ok());
  CHECK(v == 0);
  CHECK(trueseams::plugin::parseLengthOverride("resolution", " 0.5 ", v).ok());
  CHECK(v == 0.5);
  for (const char* bad : {"fine", "0", "-1", "1e999", "nan", "2mm"}) {
    INFO(bad);
    const auto st = trueseams::plugin::parseLengthOverride("thickness", bad, v);
    CHECK(st.code == ExitCode::BadInput);
    CHECK(st.message.rfind("parameter 'thickness': '", 0) == 0);
  }
}

namespace {

/// The two-panel fixture on a cylinder at 2 mm, written into a fresh `dir` (two_panels.obj
/// and two_panels.json) as a user would have it.
void writeTwoPanelsPlan(const std::string& dir) {
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  trueseams::FixtureOptions fo;
  fo.shape = trueseams::FixtureShape::Cylinder;
  auto fx = trueseams::buildFixture("two_panels", fo);
  REQUIRE(fx);
  REQUIRE(trueseams::io::writeGarmentObj(fx->garment, dir + "/two_panels.obj").ok());
  trueseams::FixturePlanOptions po;
  po.resolution = 2.0;
  const trueseams::Plan plan = trueseams::fixturePlan(*fx, dir + "/two_panels.obj", po);
  REQUIRE(trueseams::writeFileAtomic(dir + "/two_panels.json", trueseams::planToJson(plan, dir)).ok());
}

/// What the core itself makes of a plan, to compare the filter's work with.
struct CoreRun {
  trueseams::PreparedFabric pf;
  trueseams::LiftedFabric lf;
};

CoreRun runCore(const std::string& plan) {
  CoreRun r;
  const trueseams::JobLoadResult jr = trueseams::loadJob(plan);
  REQUIRE(jr.status.ok());
  r.pf = trueseams::prepareFabric(jr.job);
  REQUIRE(r.pf.status.ok());
  r.lf = trueseams::liftFabric(r.pf);
  REQUIRE(r.lf.status.ok());
  return r;
}

}  // namespace

TEST_CASE("filter: Apply moves the progress bar within and as each core stage ends and adds the fabric layer", "[plugin]") {
  const std::string dir = "/tmp/trueseams_plugin_apply_progress";
  writeTwoPanelsPlan(dir);

  FilterTrueSeamsPlugin plugin;
  QAction* apply = plugin.actions().at(1);
  MeshDocument md;
  RichParameterList params;
  plugin.initParameterSet(apply, md, params);
  params.setValue("plan", FileValue(QString::fromStdString(dir + "/two_panels.json")));
  params.setValue("outdir", StringValue(QString::fromStdString(dir + "/out")));
  GLLogStream log;
  plugin.setLog(&log);
  static std::vector<std::pair<int, std::string>>* steps = nullptr;
  std::vector<std::pair<int, std::string>> seen;
  steps = &seen;
  auto cb = [](const int pos, const char* what) {
    steps->push_back({pos, what});
    return true;
  };
  REQUIRE(plugin.applyFilter(apply, md, params, cb));
  int stagesDone = 0;
  for (size_t i = 0; i < seen.size(); ++i) {
    if (i) CHECK(seen[i].first >= seen[i - 1].first);
    if (seen[i].second.size() > 5 && seen[i].second.compare(seen[i].second.size() - 5, 5, " done") == 0 &&
        seen[i].second != "TrueSeams: apply done")
      ++stagesDone;
  }
  // One progress step per stage the core itself reports on this job (pipeline/apply.h).
  const CoreRun core = runCore(dir + "/two_panels.json");
  const trueseams::PreparedFabric& pf = core.pf;
  const trueseams::LiftedFabric& lf = core.lf;
  CHECK(pf.timings.size() >= 5);
  CHECK(stagesDone == static_cast<int>(pf.timings.size() + lf.timings.size()));
  REQUIRE_FALSE(seen.empty());
  CHECK(seen.back().first == 100);
  // Within the long stages too, before each stage's own "done": folding per operation.
  int within = 0;
  bool foldingBeforeDone = false;
  for (size_t i = 0; i < seen.size(); ++i)
    if (seen[i].second.rfind("TrueSeams: folding (", 0) == 0) {
      ++within;
      for (size_t j = i + 1; j < seen.size(); ++j)
        if (seen[j].second == "TrueSeams: folding done") foldingBeforeDone = true;
    } else if (seen[i].second.find(" of ") != std::string::npos || seen[i].second.find("(iteration ") != std::string::npos) {
      ++within;
    }
  CHECK(foldingBeforeDone);
  CHECK(within >= static_cast<int>(pf.sewing.operations.size()) + 1 + 2 * static_cast<int>(pf.fabric.size()));

  MeshModel* layer = md.mm();
  REQUIRE(layer);
  CHECK(layer->label() == "two_panels fabric");
  CHECK(layer->hasDataMask(MeshModel::MM_VERTQUALITY));
  CHECK(layer->hasDataMask(MeshModel::MM_FACEQUALITY));
  CHECK(layer->hasDataMask(MeshModel::MM_FACECOLOR));
  std::set<int> pieces, layers;
  std::set<std::array<int, 3>> colours;
  for (const auto& v : layer->cm.vert) pieces.insert(int(v.cQ()));
  for (const auto& f : layer->cm.face) {
    layers.insert(int(f.cQ()));
    colours.insert({f.cC()[0], f.cC()[1], f.cC()[2]});
  }
  CHECK(pieces == std::set<int>{0, 1});
  CHECK(layers.count(0) == 1);
  CHECK(layers.count(-1) == 1);  // SSa 1.01 open/inside: each allowance one thickness inside
  CHECK(colours.size() == 2);    // right side, and the wrong side where the fold turned it over
}

TEST_CASE("filter: Apply adds the threads as a layer of edges before the fabric, which stays current", "[plugin]") {
  const std::string dir = "/tmp/trueseams_plugin_apply_threads";
  writeTwoPanelsPlan(dir);
  // What the core lays on this job: the layer must hold every thread point, in order.
  const CoreRun core = runCore(dir + "/two_panels.json");
  const trueseams::PreparedFabric& pf = core.pf;
  const trueseams::LiftedFabric& lf = core.lf;
  REQUIRE_FALSE(lf.threads.empty());
  size_t points = 0, segments = 0;
  for (const auto& t : lf.threads) {
    points += t.size();
    segments += t.size() - 1;
  }

  FilterTrueSeamsPlugin plugin;
  QAction* apply = plugin.actions().at(1);
  for (const bool load : {false, true}) {
    CAPTURE(load);
    MeshDocument md;
    RichParameterList params;
    plugin.initParameterSet(apply, md, params);
    params.setValue("plan", FileValue(QString::fromStdString(dir + "/two_panels.json")));
    params.setValue("outdir", StringValue(QString::fromStdString(dir + "/out")));
    params.setValue("load_fabric", BoolValue(load));
    GLLogStream log;
    plugin.setLog(&log);
    REQUIRE(plugin.applyFilter(apply, md, params, nullptr));
    REQUIRE(md.size() == (load ? 2 : 0));
    if (!load) continue;
    REQUIRE(md.mm());
    CHECK(md.mm()->label() == "two_panels fabric");
    MeshModel* layer = nullptr;
    for (MeshModel* m : md.meshList)
      if (m->label() == "two_panels threads") layer = m;
    REQUIRE(layer);
    CHECK(size_t(layer->cm.vn) == points);
    CHECK(size_t(layer->cm.en) == segments);
    CHECK(layer->cm.fn == 0);
    CHECK(layer->hasDataMask(MeshModel::MM_VERTCOLOR));
    // The first thread's points, where the CLI's threads.obj has them (float layer).
    for (size_t k = 0; k < lf.threads[0].size(); ++k) {
      const auto& p = layer->cm.vert[k].cP();
      CHECK(std::abs(double(p[0]) - lf.threads[0][k][0]) < 1e-3);
      CHECK(std::abs(double(p[2]) - lf.threads[0][k][2]) < 1e-3);
    }
  }
}

int main(int argc, char** argv) {
  // QAction and the plugin's QObjects want an application object; no display is needed.
  if (!std::getenv("QT_QPA_PLATFORM")) setenv("QT_QPA_PLATFORM", "offscreen", 1);
  int qargc = 1;
  char name[] = "trueseams_plugin_tests";
  char* qargv[] = {name, nullptr};
  QApplication app(qargc, qargv);
  return Catch::Session().run(argc, argv);
}
