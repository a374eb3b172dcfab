#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <thread>

#include <nlohmann/json.hpp>

#include "apps/cli_runner.h"
#include "trueseams/fixtures/fixture_plan.h"
#include "trueseams/io/garment_reader.h"
#include "trueseams/io/garment_writer.h"
#include "trueseams/pipeline/apply.h"
#include "trueseams/plan/plan_writer.h"
#include "trueseams/util/atomic_file.h"

using namespace trueseams;

namespace {

/// Writes a fixture and its plan, loads the job as a user would.
Job fixtureJob(const std::string& name, FixtureShape shape, const std::string& dir) {
  FixtureOptions fo;
  fo.shape = shape;
  auto fx = buildFixture(name, fo);
  REQUIRE(fx);
  const std::string mesh = dir + "/" + name + ".obj";
  REQUIRE(io::writeGarmentObj(fx->garment, mesh).ok());
  FixturePlanOptions po;
  po.resolution = 1.0;
  const Plan plan = fixturePlan(*fx, mesh, po);
  REQUIRE(writeFileAtomic(dir + "/" + name + ".json", planToJson(plan, dir)).ok());
  JobLoadResult jr = loadJob(dir + "/" + name + ".json");
  INFO(jr.status.message);
  REQUIRE(jr.status.ok());
  return jr.job;
}

}  // namespace

TEST_CASE("apply cuts, meshes and lifts a curved garment: bands fine, lengths kept, nothing lost", "[pipeline]") {
  const std::string dir = test::tempFolder("apply");
  const Job job = fixtureJob("t_shape", FixtureShape::Cylinder, dir);
  ApplyOptions keepSupport;
  keepSupport.keepFabricSupport = true;  // the length check below reads NodeSupport::outside
  const PreparedFabric pf = prepareFabric(job, keepSupport);
  INFO(pf.status.message);
  REQUIRE(pf.status.ok());
  REQUIRE(pf.fabric.size() == job.garment.pieces.size());
  CHECK(pf.refinement.verticesAfter > pf.refinement.verticesBefore);

  double cutArea = 0;
  for (size_t pi = 0; pi < pf.fabric.size(); ++pi) {
    const FabricMeshStats st = fabricMeshStats(pf.fabric[pi]);
    CHECK(st.maxBandEdge <= job.plan.resolution * (1 + 1e-9));
    CHECK(st.area == Approx(pf.outlines[pi].area).epsilon(1e-6));
    // The cut piece is the pattern plus its allowance.
    CHECK(pf.outlines[pi].area > pf.garment.pieces[pi].patternArea());
    cutArea += st.area;
  }

  const LiftedFabric lf = liftFabric(pf);
  INFO(lf.status.message);
  REQUIRE(lf.status.ok());
  REQUIRE(lf.positions.size() == pf.nodes.size());
  // The cylinder fixture is isometric: lifted fabric edges inside the pieces keep their
  // pattern length up to the refined support's curvature (chords of a 10 mm faceting).
  double worst = 0;
  int checked = 0;
  for (size_t pi = 0; pi < pf.fabric.size(); ++pi) {
    const FabricMesh& m = pf.fabric[pi];
    for (const auto& t : m.triangles)
      for (int k = 0; k < 3; ++k) {
        const int a = t[k], b = t[(k + 1) % 3];
        // Lengths the lift keeps: fabric lying flat on its own piece (folds bend the rest,
        // tests/fold checks those).
        if (m.support[a].outside || m.support[b].outside) continue;
        if (m.height[a] != 0 || m.height[b] != 0) continue;
        if (m.support[a].piece != static_cast<int>(pi) || m.support[b].piece != static_cast<int>(pi)) continue;
        const double l2 = (m.positions[a] - m.positions[b]).norm();
        const double l3 = (lf.positions[pf.nodeOffset[pi] + a] - lf.positions[pf.nodeOffset[pi] + b]).norm();
        worst = std::max(worst, std::abs(l3 / l2 - 1));
        ++checked;
      }
  }
  CHECK(checked > 1000);
  CHECK(worst < 0.03);

  // The written fabric reads back as a garment: same pieces, same cut area.
  REQUIRE(writeApplyOutputs(dir + "/out", job, pf, lf).ok());
  for (const char* f : {"fabric.ply", "fabric.obj", "report.json"})
    CHECK(std::filesystem::file_size(dir + "/out/" + f) > 100);
  io::GarmentReadResult back = io::readGarment(dir + "/out/fabric.ply");
  INFO(back.status.message);
  REQUIRE(back.status.ok());
  CHECK(back.garment.pieces.size() == pf.fabric.size());
  double backArea = 0;
  for (const auto& p : back.garment.pieces) backArea += p.patternArea();
  CHECK(backArea == Approx(cutArea).epsilon(1e-5));
}

TEST_CASE("progress within the long stages comes on the calling thread and changes nothing", "[pipeline]") {
  const std::string dir = test::tempFolder("apply_progress");
  const Job job = fixtureJob("collar", FixtureShape::Cylinder, dir);
  for (int threads : {1, 2}) {
    INFO("threads " << threads);
    ApplyOptions quiet;
    quiet.threads = threads;
    const PreparedFabric pq = prepareFabric(job, quiet);
    REQUIRE(pq.status.ok());
    const LiftedFabric lq = liftFabric(pq, quiet);
    REQUIRE(lq.status.ok());

    const std::thread::id caller = std::this_thread::get_id();
    std::map<std::string, std::vector<Progress>> seen;
    std::vector<std::string> order;  // stages in the order their progress came
    bool offThread = false;
    ApplyOptions loud = quiet;
    loud.onProgress = [&](const Progress& p) {
      if (std::this_thread::get_id() != caller) offThread = true;
      if (order.empty() || order.back() != p.stage) order.push_back(p.stage);
      seen[p.stage].push_back(p);
    };
    const PreparedFabric pl = prepareFabric(job, loud);
    REQUIRE(pl.status.ok());
    const LiftedFabric ll = liftFabric(pl, loud);
    REQUIRE(ll.status.ok());
    CHECK_FALSE(offThread);

    // Each stage's units count up to its total: pieces, operations (+ the refinement).
    const size_t pieces = job.garment.pieces.size(), ops = pl.sewing.operations.size();
    const std::map<std::string, size_t> totals{{"allowance outlines", pieces}, {"fabric meshing", pieces},
                                               {"folding", ops + 1}, {"stitching", ops}};
    for (const auto& [stage, total] : totals) {
      INFO(stage);
      REQUIRE(seen.count(stage));
      const auto& ps = seen[stage];
      for (size_t k = 0; k < ps.size(); ++k) {
        CHECK(ps[k].total == total);
        if (k) CHECK(ps[k].done >= ps[k - 1].done);
      }
      CHECK(ps.back().done == total);
    }
    if (threads == 1) CHECK(seen["fabric meshing"].size() == pieces);
    CHECK(seen["folding"].size() == ops + 1);
    // The normal field counts the region's parts as they are solved, with no total (the
    // collar's crease needs some); on one thread each part is reported.
    const auto& nfp = seen["normal field"];
    CHECK(ll.normals.parts > 0);
    REQUIRE(!nfp.empty());
    for (size_t k = 0; k < nfp.size(); ++k) {
      CHECK(nfp[k].total == 0);
      if (threads == 1) CHECK(nfp[k].done == k + 1);
      if (k) CHECK(nfp[k].done > nfp[k - 1].done);
    }
    CHECK(nfp.back().done == static_cast<size_t>(ll.normals.parts));
    // The stages come in pipeline order, each once.
    const std::vector<std::string> expected{"allowance outlines", "fabric meshing", "folding", "stitching", "normal field"};
    CHECK(order == expected);

    // Observing changes nothing.
    REQUIRE(ll.positions.size() == lq.positions.size());
    bool same = true;
    for (size_t i = 0; i < ll.positions.size(); ++i) same = same && ll.positions[i] == lq.positions[i];
    CHECK(same);
  }
}

TEST_CASE("report.json's piece figures, measured once by prepareFabric, are what the meshes give", "[pipeline]") {
  const std::string dir = test::tempFolder("apply_measured");
  const Job job = fixtureJob("t_shape", FixtureShape::Cylinder, dir);
  PreparedFabric pf = prepareFabric(job);
  REQUIRE(pf.status.ok());
  REQUIRE(pf.fabricStats.size() == pf.fabric.size());
  REQUIRE(pf.patternAreas.size() == pf.garment.pieces.size());
  for (size_t pi = 0; pi < pf.fabric.size(); ++pi) {
    const FabricMeshStats st = fabricMeshStats(pf.fabric[pi]);  // the meshes after sewing
    CHECK(pf.fabricStats[pi].nodes == st.nodes);
    CHECK(pf.fabricStats[pi].triangles == st.triangles);
    CHECK(pf.fabricStats[pi].minAngleDeg == st.minAngleDeg);
    CHECK(pf.patternAreas[pi] == pf.garment.pieces[pi].patternArea());
  }
  const LiftedFabric lf = liftFabric(pf);
  REQUIRE(lf.status.ok());
  REQUIRE(writeApplyOutputs(dir + "/a", job, pf, lf).ok());
  // Without them (a caller's own PreparedFabric), the writer measures: the same report.
  pf.fabricStats.clear();
  pf.patternAreas.clear();
  REQUIRE(writeApplyOutputs(dir + "/b", job, pf, lf).ok());
  auto pieces = [](const std::string& path) { return nlohmann::json::parse(test::slurp(path))["pieces"]; };
  CHECK(pieces(dir + "/a/report.json") == pieces(dir + "/b/report.json"));
  CHECK(pieces(dir + "/a/report.json").size() == pf.fabric.size());
}

TEST_CASE("trueseams apply on a fixture writes its outputs, a bad plan writes nothing", "[pipeline][cli]") {
  const std::string dir = test::tempFolder("apply_cli");
  REQUIRE(test::runCli("fixture two_panels --shape sphere-cap -o " + dir).exitCode == 0);
  const auto ok = test::runCli("apply " + dir + "/two_panels.json -o " + dir + "/out");
  INFO(ok.err);
  REQUIRE(ok.exitCode == 0);
  const std::string report = test::slurp(dir + "/out/report.json");
  CHECK(report.find("\"fabric_nodes\"") != std::string::npos);
  test::writeText(dir + "/bad.json", R"({"format": "trueseams/1", "garment": {"mesh": "two_panels.obj"},
    "operations": [{"op": "seam", "type": "SSa 1.01", "between": ["A", "Z"]}]})");
  const auto bad = test::runCli("apply " + dir + "/bad.json -o " + dir + "/bad_out");
  CHECK(bad.exitCode == 2);
  CHECK_FALSE(std::filesystem::exists(dir + "/bad_out"));
}

TEST_CASE("a resolution beyond the node budget is refused before any work", "[pipeline][cli]") {
  const std::string dir = test::tempFolder("apply_budget");
  Job job = fixtureJob("two_panels", FixtureShape::Flat, dir);
  // The estimate is of the right size: actual band nodes within a factor 2 of it.
  const PreparedFabric pf = prepareFabric(job);
  REQUIRE(pf.status.ok());
  size_t bandNodes = 0;
  for (const auto& m : pf.fabric) bandNodes += fabricMeshStats(m).bandNodes;
  const AllowancePlan cut = allowanceSpecsFromPlan(job.garment, job.resolved, ApplyOptions{}.allowance);
  REQUIRE(cut.status.ok());
  const double estimate = estimateBandNodes(cut, job.plan.resolution);
  CHECK(estimate > 0.5 * bandNodes);
  CHECK(estimate < 2.0 * bandNodes);

  ApplyOptions tight;
  tight.maxFabricNodes = 0.5 * estimate;
  const PreparedFabric refused = prepareFabric(job, tight);
  CHECK(refused.status.code == ExitCode::BadInput);
  CHECK(refused.status.message.find("/resolution") != std::string::npos);
  CHECK(refused.fabric.empty());

  const auto cli = test::runCli("apply " + dir + "/two_panels.json -o " + dir + "/out --max-nodes " +
                                std::to_string(static_cast<long long>(0.5 * estimate)));
  CHECK(cli.exitCode == 2);
  CHECK(cli.err.find("fabric nodes") != std::string::npos);
  CHECK_FALSE(std::filesystem::exists(dir + "/out"));
}

TEST_CASE("trueseams apply gives the same bytes on 1 thread and on 2", "[pipeline][cli]") {
  // The shirt: its flat-packed armpit is lifted again (lift/layer_separation.h), the
  // trial blends two at a time on 2 threads.
  for (const std::string fixture : {"t_shape --shape sphere-cap", "cad_skirt", "shirt"}) {
    CAPTURE(fixture);
    const std::string dir = test::tempFolder("apply_threads");
    const auto made = test::runCli("fixture " + fixture + " -o " + dir);
    REQUIRE(made.exitCode == 0);
    const std::string name = fixture.substr(0, fixture.find(' '));
    for (const char* n : {"1", "2"}) {
      const auto run = test::runCli("apply " + dir + "/" + name + ".json --threads " + n + " -o " + dir + "/out" + n);
      INFO(run.err);
      REQUIRE(run.exitCode == 0);
    }
    for (const char* file : {"fabric.ply", "fabric.obj", "rest_angles.txt", "threads.obj"}) {
      CAPTURE(file);
      const std::string one = test::slurp(dir + "/out1/" + file);
      CHECK_FALSE(one.empty());
      CHECK(one == test::slurp(dir + "/out2/" + file));
    }
    if (name == "shirt")
      CHECK(nlohmann::json::parse(test::slurp(dir + "/out2/report.json"))["layer_separation"]["nodes_relifted"].get<int>() > 0);
  }
}

TEST_CASE("the folded nodes and the meshes' supports are let go unless kept, the lift does not need them", "[pipeline]") {
  const std::string dir = test::tempFolder("apply_captures");
  const Job job = fixtureJob("t_shape", FixtureShape::Flat, dir);
  const PreparedFabric lean = prepareFabric(job);
  ApplyOptions keep;
  keep.keepCaptures = true;
  keep.keepFabricSupport = true;
  const PreparedFabric full = prepareFabric(job, keep);
  REQUIRE(lean.status.ok());
  REQUIRE(full.status.ok());
  REQUIRE(lean.sewing.operations.size() == full.sewing.operations.size());
  size_t kept = 0;
  for (size_t k = 0; k < lean.sewing.operations.size(); ++k) {
    CHECK(lean.sewing.operations[k].captured.empty());
    kept += full.sewing.operations[k].captured.size();
    // The figures the report gives stay.
    CHECK(lean.sewing.operations[k].figures.captured == full.sewing.operations[k].figures.captured);
  }
  CHECK(kept > 0);
  REQUIRE(lean.fabric.size() == full.fabric.size());
  REQUIRE(lean.nodes.size() == full.nodes.size());
  size_t differ = 0;  // what the lift reads of the supports is in the nodes, the same either way
  for (size_t m = 0; m < lean.fabric.size(); ++m) {
    CHECK(lean.fabric[m].support.empty());
    REQUIRE(full.fabric[m].support.size() == full.fabric[m].positions.size());
    for (size_t n = 0; n < full.fabric[m].support.size(); ++n) {
      const NodeSupport& s = full.fabric[m].support[n];
      const lift::FabricNodeSupport& g = lean.nodes[lean.nodeOffset[m] + n];
      differ += s.piece == g.piece && s.triangle == g.face && s.bary == g.bary ? 0 : 1;
    }
  }
  CHECK(differ == 0);
  const LiftedFabric a = liftFabric(lean), b = liftFabric(full);
  REQUIRE(a.status.ok());
  REQUIRE(b.status.ok());
  CHECK(a.positions == b.positions);
  CHECK(a.threads == b.threads);
  REQUIRE(a.restAngles.size() == b.restAngles.size());
  CHECK(!a.restAngles.empty());
  size_t angles = 0;
  for (size_t k = 0; k < a.restAngles.size(); ++k)
    angles += a.restAngles[k].a == b.restAngles[k].a && a.restAngles[k].b == b.restAngles[k].b &&
                      a.restAngles[k].angle == b.restAngles[k].angle
                  ? 0
                  : 1;
  CHECK(angles == 0);
}

TEST_CASE("a mesh read in the wrong unit is named: a warning at load, and the budget's refusal says it", "[pipeline][cli]") {
  // The CAD skirt is in mm and says nothing of its unit: read in m it is 750 m across and
  // its seam bands need 168 M nodes; read in cm, 7.5 m, a size some clothing has. Read in
  // mm with its resolution in mm, no note.
  const std::string dir = test::tempFolder("apply_units");
  REQUIRE(test::runCli("fixture cad_skirt -o " + dir).exitCode == 0);
  std::ifstream in(dir + "/cad_skirt.json");
  nlohmann::json plan = nlohmann::json::parse(in);
  const auto note = [](const std::vector<std::string>& warnings) {
    for (const auto& w : warnings)
      if (w.find("/garment/mesh_units: the garment is") != std::string::npos) return w;
    return std::string();
  };
  for (const std::string unit : {"mm", "cm", "m"}) {
    plan["garment"]["mesh_units"] = unit;
    REQUIRE(writeFileAtomic(dir + "/" + unit + ".json", plan.dump(1)).ok());
    JobLoadResult jr = loadJob(dir + "/" + unit + ".json");
    INFO(unit << ": " << jr.status.message);
    REQUIRE(jr.status.ok());
    const std::string w = note(jr.job.warnings);
    INFO(w);
    CHECK(w.empty() == (unit != "m"));
    if (unit != "m") continue;
    CHECK(w.find("750.7 m across, its mesh read in m") != std::string::npos);
    const auto cli = test::runCli("apply " + dir + "/m.json -o " + dir + "/out");
    CHECK(cli.exitCode == 2);
    CHECK(cli.err.find("over the budget") != std::string::npos);
    CHECK(cli.err.find("750.7 m across") != std::string::npos);
    CHECK_FALSE(std::filesystem::exists(dir + "/out"));
  }
  std::filesystem::remove_all(dir);
}

TEST_CASE("liftWarnings: a normal field that stalled says where and why, one that converged says nothing", "[pipeline]") {
  using namespace trueseams;
  LiftedFabric lifted;
  CHECK(liftWarnings(lifted).empty());

  lifted.normals.status = Status::failure(ExitCode::NotConverged, "normal field: worst constraint violation 0.07 rad");
  lifted.normals.worstAt = Vec3d(-199.12, 609.31, -1.38);
  std::vector<std::string> w = liftWarnings(lifted);
  REQUIRE(w.size() == 1);
  CHECK(w[0].rfind("normal field: worst constraint violation 0.07 rad", 0) == 0);
  CHECK(w[0].find("normal field: normal field") == std::string::npos);
  CHECK(w[0].find("worst at (-199.1, 609.3, -1.4) world mm") != std::string::npos);
  CHECK(w[0].find("stalled") == std::string::npos);

  lifted.normals.stalled = true;
  w = liftWarnings(lifted);
  REQUIRE(w.size() == 1);
  CHECK(w[0].find("every part solved last stalled") != std::string::npos);
  CHECK(w[0].find("thinner fabric") != std::string::npos);

  // Nowhere to name: no place in the line.
  lifted.normals.worstAt = Vec3d(std::numeric_limits<double>::quiet_NaN());
  w = liftWarnings(lifted);
  REQUIRE(w.size() == 1);
  CHECK(w[0].find("worst at") == std::string::npos);
}
