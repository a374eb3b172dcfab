// The folded output is free of self-intersections (exact CGAL predicates, the validator's
// own check on the written fabric.ply): every shipped seam type on the two-panel fixture
// flat, on a cylinder and on a sphere cap, at 0.3, 1 and 2 mm fabric; the fixtures of the
// paper's figures; the GarmentCode skirt.
#include <catch2/catch.hpp>

#include <filesystem>
#include <map>
#include <fstream>

#include <nlohmann/json.hpp>

#include "fold/fold_test_support.h"
#include "trueseams/fixtures/shirt.h"
#include "trueseams/lift/lift.h"
#include "trueseams/lift/surface.h"
#include "trueseams/validate/thread_set.h"
#include "trueseams/validate/triangle_soup.h"
#include "trueseams/validate/validation.h"

using namespace trueseams;
using namespace trueseams::test;

namespace {

struct TypeCase {
  std::string seam, variation, hem, hemVariation, fold;
};

/// Every shipped type once; on the flat fixture every variation.
std::vector<TypeCase> typeCases(bool allVariations) {
  std::vector<TypeCase> v;
  const Catalog& cat = defaultCatalog();
  for (const auto& t : cat.seamTypes) {
    if (!t.profile) continue;
    const size_t n = allVariations ? t.variations.size() : 1;
    for (size_t k = 0; k < n; ++k) {
      TypeCase c;
      if (t.isoClass == 6) {
        c.hem = t.code;
        c.hemVariation = t.variations[k];
      } else if (t.code == "fold") {
        c.fold = t.variations[k];
      } else {
        c.seam = t.code;
        c.variation = t.variations[k];
      }
      v.push_back(c);
    }
  }
  return v;
}

/// The GarmentCode shirt fixture (fixtures/shirt.h) written to `dir` and its three-line
/// plan loaded, as a user's files would be.
Job shirtJob(const std::string& dir, const ShirtOptions& options = {}) {
  REQUIRE(writeExportedGarment(makeShirt(options), dir).ok());
  JobLoadResult jr = loadJob(dir + "/shirt.json");
  INFO(jr.status.message);
  REQUIRE(jr.status.ok());
  return jr.job;
}

/// `withThreads`: threads.obj read back and checked too, as `trueseams-validate --threads`.
validate::ValidationResult validateOutput(const FoldedCase& f, double thickness, std::size_t maxOffenders = 20,
                                          bool withThreads = false) {
  const std::string dir = tempFolder("folded_validate");
  REQUIRE(writeApplyOutputs(dir, f.job, f.prepared, f.lifted).ok());
  validate::TriangleSoup soup;
  REQUIRE(validate::readTriangleSoup(dir + "/fabric.ply", soup).ok());
  validate::ThreadSet threads;
  if (withThreads) REQUIRE(validate::readThreadSet(dir + "/threads.obj", threads).ok());
  validate::ValidationOptions vo;
  vo.thickness = thickness;
  vo.maxOffenders = maxOffenders;
  std::filesystem::remove_all(dir);
  return validate::validateMesh(soup, vo, withThreads ? &threads : nullptr);
}

void checkTypes(FixtureShape shape, bool allVariations) {
  for (const auto& tc : typeCases(allVariations))
    for (double t : {0.3, 1.0, 2.0}) {
      FoldCase c;
      c.shape = shape;
      c.thickness = t;
      if (!tc.seam.empty()) {
        c.seamType = tc.seam;
        c.variation = tc.variation;
      }
      c.hemType = tc.hem;
      c.hemVariation = tc.hemVariation;
      c.foldVariation = tc.fold;
      // A 2 mm fabric cannot be felled, bound or double-hemmed within 10 mm allowances
      // (the profiles refuse it: see the next test); a seamster would cut them wider.
      c.allowance = t >= 2 ? 25.0 : 10.0;
      const std::string what = tc.seam + tc.variation + tc.hem + tc.hemVariation + tc.fold + " at " + std::to_string(t) + " mm";
      INFO(what);
      const FoldedCase f = sewCase(c);
      const validate::ValidationResult r = validateOutput(f, t);
      REQUIRE(r.status.ok());
      CHECK(r.intersectingPairs == 0);
      CHECK(r.degenerateFaces == 0);
    }
}

}  // namespace

TEST_CASE("every seam type, flat, at 0.3, 1 and 2 mm: no self-intersection", "[fold][validate][slow]") {
  checkTypes(FixtureShape::Flat, true);
}

TEST_CASE("every seam type on a cylinder at 0.3, 1 and 2 mm: no self-intersection", "[fold][validate][slow]") {
  checkTypes(FixtureShape::Cylinder, false);
}

TEST_CASE("every seam type on a sphere cap at 0.3, 1 and 2 mm: no self-intersection", "[fold][validate][slow]") {
  checkTypes(FixtureShape::SphereCap, false);
}

TEST_CASE("a fabric too thick for its allowance is refused naming the seam and the rule", "[fold][validate]") {
  FoldCase c;
  c.seamType = "LSc 2.04.01";
  c.variation = "a-over-b";
  c.thickness = 2.0;
  const Job job = foldCaseJob(c);
  const PreparedFabric pf = prepareFabric(job);
  REQUIRE_FALSE(pf.status.ok());
  CHECK(pf.status.code == ExitCode::BadInput);
  CHECK_THAT(pf.status.message, Catch::Contains("/operations/0"));
  CHECK_THAT(pf.status.message, Catch::Contains("too short to hook"));
}

TEST_CASE("the paper's fixtures fold without self-intersections on every shape at 0.3, 1 and 2 mm", "[fold][validate][slow]") {
  for (const std::string fixture : {"t_shape", "tube", "asymmetric_curved", "collar"})
    for (FixtureShape shape : {FixtureShape::Flat, FixtureShape::Cylinder, FixtureShape::SphereCap})
      for (double t : {0.3, 1.0, 2.0}) {
        FoldCase c;
        c.fixture = fixture;
        c.shape = shape;
        c.thickness = t;
        // At 2 mm the neck seam's allowance turns under the collar's four layers: 10 mm is
        // refused (it needs 16.89 mm), and with 17 mm the 400 mm neckline turns its normals
        // at 0.75 d/μ for its 40 mm capture (seamline_normals.h).
        if (fixture == "collar" && t >= 2) c.allowance = 17;
        INFO(fixture << " shape " << static_cast<int>(shape) << " at " << t << " mm");
        const FoldedCase f = sewCase(c);
        CHECK(nodesLostOrDuplicated(f.prepared) == 0);
        const validate::ValidationResult r = validateOutput(f, t);
        REQUIRE(r.status.ok());
        CHECK(r.intersectingPairs == 0);
      }
}

TEST_CASE("the T shape's six SSa 1.01 assemblies of Fig. 13, chainstitched (401) and lockstitched (301), fold and stitch "
          "clean on every shape at 0.3, 1 and 2 mm",
          "[fold][validate][stitch][slow]") {
  // Fig. 13 chainstitches seam 1 with 101 and zig-zags seam 2 with 304; of those our tables
  // sew 101 on the pressed variations only (its loops reach across wider than an open
  // seam's ditch) and 304 on no SSa variation (docs/stitch-types.md): two-thread
  // chainstitch and lockstitch stand in for them.
  const std::vector<std::string> variations = {"open/inside",   "open/outside",   "side-a/inside",
                                               "side-a/outside", "side-b/inside", "side-b/outside"};
  std::map<std::string, Vec3d> signature;  // variation at 1 mm, flat -> mean output position
  for (FixtureShape shape : {FixtureShape::Flat, FixtureShape::Cylinder, FixtureShape::SphereCap})
    for (double t : {0.3, 1.0, 2.0})
      for (const std::string& variation : variations) {
        FoldCase c;
        c.fixture = "t_shape";
        c.shape = shape;
        c.thickness = t;
        c.variation = variation;
        c.stitchTypes = {401, 301};
        // Pressed to one side at 2 mm, seam 1's stack takes 10.14 mm of seam 2's allowance.
        if (t >= 2) c.allowance = 14;
        INFO(variation << ", shape " << static_cast<int>(shape) << " at " << t << " mm");
        const FoldedCase f = sewCase(c);
        CHECK(nodesLostOrDuplicated(f.prepared) == 0);
        REQUIRE(f.prepared.stitching.operations.size() == 2);
        const validate::ValidationResult r = validateOutput(f, t, 20, true);
        REQUIRE(r.status.ok());
        CHECK(r.intersectingPairs == 0);
        CHECK(r.degenerateFaces == 0);
        CHECK(r.threadPolylines > 0);
        CHECK(r.threadFabricCrossings == 0);
        CHECK(r.threadThreadCrossings == 0);
        if (shape == FixtureShape::Flat && t == 1.0) {
          Vec3d mean(0, 0, 0);
          for (const auto& p : f.lifted.positions) mean += p;
          signature[variation] = mean / static_cast<double>(f.lifted.positions.size());
        }
      }
  // Six different constructions (Fig. 13: "strikingly different"): the allowances lie
  // towards A, B or both (x) and inside or outside (z).
  REQUIRE(signature.size() == 6);
  for (auto a = signature.begin(); a != signature.end(); ++a)
    for (auto b = std::next(a); b != signature.end(); ++b) {
      INFO(a->first << " against " << b->first << ": mean positions " << (a->second - b->second).norm() << " mm apart");
      CHECK((a->second - b->second).norm() > 0.05);
    }
}

TEST_CASE("the asymmetric curved seam crossed by a later band folds clean on every shape at 0.3, 1 and 2 mm, its "
          "pattern matched (§6.2) or not",
          "[fold][validate][pattern][slow]") {
  for (FixtureShape shape : {FixtureShape::Flat, FixtureShape::Cylinder, FixtureShape::SphereCap})
    for (double t : {0.3, 1.0, 2.0})
      for (bool optimize : {true, false}) {
        FoldCase c;
        c.fixture = "asymmetric_curved";
        c.laterSeam = true;
        c.optimizePattern = optimize;
        c.shape = shape;
        c.thickness = t;
        c.allowance = t >= 2 ? 25.0 : 10.0;
        INFO("shape " << static_cast<int>(shape) << " at " << t << " mm, pattern optimisation " << optimize);
        const FoldedCase f = sewCase(c);
        const auto& po = f.prepared.patternOptimization;
        REQUIRE(po.status.ok());
        CHECK(po.changed == optimize);
        if (optimize) CHECK(po.lengthMismatchAfter <= 1e-4);
        const validate::ValidationResult r = validateOutput(f, t);
        REQUIRE(r.status.ok());
        CHECK(r.intersectingPairs == 0);
        CHECK(r.degenerateFaces == 0);
      }
}

TEST_CASE("the round bag (base on a cyclic two-chunk seam, eased 3%, top hemmed all round) folds clean at 0.3, 1 and 2 mm, "
          "its walls straight or bulged",
          "[fold][validate][slow]") {
  // The bag is round in 3D as built (a prism); its sphere-cap shape bulges the walls by 4 %.
  for (FixtureShape shape : {FixtureShape::Flat, FixtureShape::SphereCap})
    for (double t : {0.3, 1.0, 2.0}) {
      FoldCase c;
      c.fixture = "bag";
      c.shape = shape;
      c.thickness = t;
      INFO("bag, shape " << static_cast<int>(shape) << ", at " << t << " mm");
      const FoldedCase f = sewCase(c);
      CHECK(nodesLostOrDuplicated(f.prepared) == 0);
      REQUIRE(f.prepared.sewing.operations.size() == 4);
      CHECK(f.prepared.sewing.operations[2].seamline.sides[0].chunkStart.size() == 3);  // two chunks a side
      CHECK(f.prepared.sewing.operations[3].seamline.sides[0].chunkStart.size() == 3);
      const validate::ValidationResult r = validateOutput(f, t);
      REQUIRE(r.status.ok());
      CHECK(r.intersectingPairs == 0);
    }
}

TEST_CASE("the GarmentCode skirt with its hems folds without self-intersections at 0.3, 1 and 2 mm",
          "[fold][validate][slow]") {
  const std::string planPath = std::string(TRUESEAMS_SOURCE_DIR) + "/tests/data/plans/garmentcode-skirt.json";
  if (!std::filesystem::exists(std::string(TRUESEAMS_SOURCE_DIR) + "/../shared/data/garmentcode-skirt")) {
    WARN("../shared/data/garmentcode-skirt is not beside the checkout: skipped");
    return;
  }
  for (double t : {0.3, 1.0, 2.0}) {
    JobLoadResult jr = loadJob(planPath);
    INFO(jr.status.message);
    REQUIRE(jr.status.ok());
    // The plan's one fabric at another thickness (the plan file says 0.5 mm).
    jr.job.plan.fabrics.at(0).thickness = t;
    FoldedCase f{jr.job, prepareFabric(jr.job), {}};
    INFO("thickness " << t << ": " << f.prepared.status.message);
    REQUIRE(f.prepared.status.ok());
    f.lifted = liftFabric(f.prepared);
    REQUIRE(f.lifted.status.ok());
    CHECK(f.prepared.sewing.operations.size() == 4);
    const validate::ValidationResult r = validateOutput(f, t);
    REQUIRE(r.status.ok());
    CHECK(r.intersectingPairs == 0);
  }
}

namespace {

/// The GarmentCode skirt's folder (real data beside the checkout), or "" with a warning.
std::string skirtData() {
  const std::string data = std::string(TRUESEAMS_SOURCE_DIR) + "/../shared/data/garmentcode-skirt";
  if (std::filesystem::exists(data)) return data;
  WARN("../shared/data/garmentcode-skirt is not beside the checkout: skipped");
  return "";
}

/// A new user's three-line plan in `dir`: the GarmentCode skirt in `data` (its OBJ and
/// `pattern` JSON, in cm) and one default seam, `seam` being that JSON object's members;
/// `operations`, when given, is the contents of the plan's operations array.
/// Returns the plan's path.
std::string writeSkirtPlan(const std::string& dir, const std::string& data, const std::string& seam,
                           const std::string& operations = "", const std::string& pattern = "skirt_maya_coords.json") {
  const std::string plan = dir + "/plan.json";
  std::ofstream out(plan);
  out << "{\"format\": \"trueseams/1\",\n \"garment\": {\"mesh\": \"" << data
      << "/skirt_maya_coords_sim.obj\", \"mesh_units\": \"cm\", \"pattern\": \"" << data << "/" << pattern
      << "\"},\n \"defaults\": {\"seam\": {" << seam << "}}";
  if (!operations.empty()) out << ",\n \"operations\": [" << operations << "]";
  out << "}\n";
  return plan;
}

}  // namespace

TEST_CASE("every seam type but the binding sews the GarmentCode skirt's side seams clean, as a three-line plan names it",
          "[fold][validate][slow]") {
  // The new user's plan: the skirt as exported (its OBJ and pattern JSON), one default seam.
  // Real data, not a fixture: its drape turns at the side seams, and its waist corners are
  // 23° off square. A lapped seam's under-ply ran straight on through the partner's raised
  // layers there (22 k intersecting pairs; fold/sew.cpp foldNode, §5.3), and the over-ply
  // stopped short of the waist edge (28; locate's sliver). Bindings need a binding strip:
  // see the next test.
  const std::string data = skirtData();
  if (data.empty()) return;
  const std::string dir = tempFolder("skirt_seam_types");
  int cases = 0;
  for (const auto& t : defaultCatalog().seamTypes) {
    if (!t.profile || t.sides != 2 || t.isoClass == 3) continue;
    const size_t variations = t.isoClass == 1 ? 1 : t.variations.size();
    for (size_t k = 0; k < variations; ++k) {
      const std::string plan =
          writeSkirtPlan(dir, data, "\"type\": \"" + t.names.front() + "\", \"variation\": \"" + t.variations[k] + "\"");
      INFO(t.names.front() << " " << t.variations[k]);
      JobLoadResult jr = loadJob(plan);
      INFO(jr.status.message);
      REQUIRE(jr.status.ok());
      ApplyOptions ao;
      ao.stitch = false;
      FoldedCase f{jr.job, prepareFabric(jr.job, ao), {}};
      INFO(f.prepared.status.message);
      REQUIRE(f.prepared.status.ok());
      f.lifted = liftFabric(f.prepared, ao);
      REQUIRE(f.lifted.status.ok());
      const validate::ValidationResult r = validateOutput(f, jr.job.plan.fabrics.at(0).thickness);
      REQUIRE(r.status.ok());
      for (const auto& p : r.intersections)
        UNSCOPED_INFO("pair between pieces " << p.pieceA << " and " << p.pieceB << " at (" << p.position[0] << ", "
                                             << p.position[1] << ", " << p.position[2] << ")");
      CHECK(r.intersectingPairs == 0);
      ++cases;
    }
  }
  CHECK(cases == 9);  // SSa 1.01; LSb, LSq, LSc 2.04.01 and 2.04.06 both ways
  std::filesystem::remove_all(dir);
}

TEST_CASE("the GarmentCode skirt hemmed by its panels' bottom edges: the hems are sewn across the side seams",
          "[fold][stitch][validate][slow]") {
  // The hem is one cyclic side of two chunks (front edge 2, back edge 2) whose closing
  // point lies on a side seam. That seam's threads, folded by the hem, have points either
  // side of the closing point (σ ≈ 0 and σ ≈ 5.3 m): joined, one segment spanned the whole
  // hem and every repeat "touched an earlier seam's thread" (EFb sewed none of its 2,138).
  const std::string data = skirtData();
  if (data.empty()) return;
  const std::string dir = tempFolder("skirt_hems");
  for (const std::string hem : {"EFa 6.02.01", "EFb 6.03.01"}) {
    INFO(hem);
    // Panel edges need the pattern the OBJ was simulated from.
    const std::string plan = writeSkirtPlan(dir, data, "\"type\": \"SSa 1.01\"",
                                            "{\"op\": \"hem\", \"type\": \"" + hem +
                                                "\", \"side\": [{\"panel\": \"front\", \"edge\": 2}, "
                                                "{\"panel\": \"back\", \"edge\": 2}]}",
                                            "skirt_maya_coords_43c729a.json");
    JobLoadResult jr = loadJob(plan);
    INFO(jr.status.message);
    REQUIRE(jr.status.ok());
    ApplyOptions ao;
    FoldedCase f{jr.job, prepareFabric(jr.job, ao), {}};
    INFO(f.prepared.status.message);
    REQUIRE(f.prepared.status.ok());
    const stitch::OperationStitching* sewn = nullptr;
    for (const auto& o : f.prepared.stitching.operations)
      if (f.prepared.resolved.operations.at(f.prepared.sewing.operations.at(o.operation).operation).op.kind ==
          OperationKind::EdgeFinish)
        sewn = &o;
    REQUIRE(sewn);
    for (const auto& w : sewn->warnings) UNSCOPED_INFO(w);
    CHECK(sewn->repeats > 2100);  // of 2,138 along the 5.35 m hem at 2.5 mm
    // Both validate clean, threads included. EFb's double turn did not (44 intersecting
    // pairs at the back hem's ends, where its normals run 22° askew along the side seams)
    // until Eq. 6 was read at the distance from the seamline there (fold/sew.cpp).
    f.lifted = liftFabric(f.prepared, ao);
    REQUIRE(f.lifted.status.ok());
    const validate::ValidationResult r = validateOutput(f, jr.job.plan.fabrics.at(0).thickness, 20, true);
    REQUIRE(r.status.ok());
    CHECK(r.intersectingPairs == 0);
    CHECK(r.threadFabricCrossings == 0);
    CHECK(r.threadThreadCrossings == 0);
  }
  std::filesystem::remove_all(dir);
}

TEST_CASE("a double-turned hem too short for the side seams it crosses is refused naming the allowance that does, "
          "at that allowance the GarmentCode skirt folds clean",
          "[fold][validate][slow]") {
  // Side seams pressed to one side put three layers under the hem where it crosses them: a
  // 10 mm EFb allowance cannot turn them under twice. The refusal names the least allowance
  // with those layers (fold/profile.cpp leastWidth), and that allowance folds.
  const std::string data = skirtData();
  if (data.empty()) return;
  const std::string dir = tempFolder("skirt_efb_allowance");
  auto plan = [&](const std::string& allowance) {
    return writeSkirtPlan(dir, data, "\"type\": \"SSa 1.01\", \"variation\": \"side-a/inside\"",
                          "{\"op\": \"hem\", \"type\": \"EFb 6.03.01\", \"allowance\": " + allowance +
                              ", \"side\": [{\"panel\": \"front\", \"edge\": 2}, {\"panel\": \"back\", \"edge\": 2}]}",
                          "skirt_maya_coords_43c729a.json");
  };
  ApplyOptions ao;
  ao.stitch = false;
  JobLoadResult jr = loadJob(plan("10"));
  REQUIRE(jr.status.ok());
  const PreparedFabric refused = prepareFabric(jr.job, ao);
  INFO(refused.status.message);
  REQUIRE_FALSE(refused.status.ok());
  CHECK(refused.status.code == ExitCode::BadInput);
  const std::string key = "it needs an allowance of at least ";
  const auto at = refused.status.message.find(key);
  REQUIRE(at != std::string::npos);
  const std::string least = refused.status.message.substr(at + key.size(), refused.status.message.find(" mm", at + key.size()) - at - key.size());
  CHECK(std::stod(least) > 10);
  CHECK(std::stod(least) < 20);
  JobLoadResult again = loadJob(plan(least));
  REQUIRE(again.status.ok());
  const PreparedFabric pf = prepareFabric(again.job, ao);
  INFO(pf.status.message);
  REQUIRE(pf.status.ok());
  const LiftedFabric lf = liftFabric(pf, ao);
  REQUIRE(lf.status.ok());
  const std::string out = dir + "/out";
  REQUIRE(writeApplyOutputs(out, again.job, pf, lf).ok());
  validate::TriangleSoup soup;
  REQUIRE(validate::readTriangleSoup(out + "/fabric.ply", soup).ok());
  validate::ValidationOptions vo;
  vo.thickness = again.job.plan.fabrics.at(0).thickness;
  const validate::ValidationResult r = validate::validateMesh(soup, vo);
  REQUIRE(r.status.ok());
  WARN("EFb across side-a seams: refused at 10 mm, folded at " << least << " mm with " << r.intersectingPairs
                                                              << " intersecting pairs");
  CHECK(r.intersectingPairs == 0);
  std::filesystem::remove_all(dir);
}

TEST_CASE("a bound seam whose binding side is a whole piece is refused at once, naming the rule", "[fold]") {
  // BSa wraps a strip round the bound ply's raw edge, the strip taken whole: on the skirt's
  // side seams the "strip" is the 2.4 m back panel (585 s, 1.8 GB, 27 k intersecting pairs
  // before this rule).
  const std::string data = skirtData();
  if (data.empty()) return;
  const std::string dir = tempFolder("skirt_binding");
  JobLoadResult jr = loadJob(writeSkirtPlan(dir, data, "\"type\": \"BSa 3.01.01\""));
  INFO(jr.status.message);
  REQUIRE(jr.status.ok());
  const PreparedFabric pf = prepareFabric(jr.job);
  INFO(pf.status.message);
  CHECK(pf.status.code == ExitCode::BadInput);
  CHECK(pf.status.message.find("not a binding strip") != std::string::npos);
  CHECK(pf.status.message.find("/defaults/seam") != std::string::npos);
  std::filesystem::remove_all(dir);
}

TEST_CASE("the collar's three construction orders of Fig. 15 give three different collars, all clean on every shape at "
          "0.3, 1 and 2 mm",
          "[fold][validate][slow]") {
  // Fig. 15, left to right: sewing to itself, folding, sewing to the body (the fixture's
  // order); folding first; folding last. Folding before the self seam sews the folded
  // collar's two layers together, so the self seam's allowances are two layers each and
  // stand open at the top edge: bulky there. Folding after it wraps the allowances round
  // the top edge with the collar.
  const std::vector<std::array<int, 3>> orders = {{0, 1, 2}, {1, 0, 2}, {0, 2, 1}};
  // Each order on every shape at 0.3, 1 and 2 mm (2 mm with the 17 mm allowance its neck
  // seam needs): clean, no node lost.
  for (FixtureShape shape : {FixtureShape::Flat, FixtureShape::Cylinder, FixtureShape::SphereCap})
    for (double t : {0.3, 1.0, 2.0}) {
      FoldCase c;
      c.fixture = "collar";
      c.shape = shape;
      c.thickness = t;
      if (t >= 2) c.allowance = 17;
      const Job base = foldCaseJob(c);
      for (const auto& order : orders) {
        FoldedCase f{base, {}, {}};
        f.job.resolved.operations.clear();
        for (int k : order) f.job.resolved.operations.push_back(base.resolved.operations[k]);
        INFO("order " << order[0] << order[1] << order[2] << ", shape " << static_cast<int>(shape) << " at " << t << " mm");
        f.prepared = prepareFabric(f.job);
        INFO(f.prepared.status.message);
        REQUIRE(f.prepared.status.ok());
        CHECK(nodesLostOrDuplicated(f.prepared) == 0);
        f.lifted = liftFabric(f.prepared);
        REQUIRE(f.lifted.status.ok());
        const validate::ValidationResult r = validateOutput(f, t);
        REQUIRE(r.status.ok());
        CHECK(r.intersectingPairs == 0);
      }
    }
  FoldCase c;
  c.fixture = "collar";
  c.thickness = 0.5;
  const Job base = foldCaseJob(c);
  REQUIRE(base.resolved.operations.size() == 3);
  std::vector<std::vector<int>> layers;
  std::vector<int> topNodes;
  for (const auto& order : orders) {
    FoldedCase f{base, {}, {}};
    f.job.resolved.operations.clear();
    for (int k : order) f.job.resolved.operations.push_back(base.resolved.operations[k]);
    INFO("order " << order[0] << order[1] << order[2]);
    f.prepared = prepareFabric(f.job);
    INFO(f.prepared.status.message);
    REQUIRE(f.prepared.status.ok());
    f.lifted = liftFabric(f.prepared);
    REQUIRE(f.lifted.status.ok());
    const validate::ValidationResult r = validateOutput(f, c.thickness);
    REQUIRE(r.status.ok());
    CHECK(r.intersectingPairs == 0);
    std::vector<int> perOp;
    for (const auto& op : f.prepared.sewing.operations) perOp.push_back(op.figures.maxLayers);
    layers.push_back(perOp);
    // Fabric at the collar's top edge (the top 3 mm in 3D) within 22 mm of the self seam
    // (its 10 mm allowances included), counted in nodes of the one fabric mesh.
    const int collar = f.job.garment.findPiece("collar");
    REQUIRE(collar >= 0);
    const FabricMesh& m = f.prepared.fabric[collar];
    double sLo = 1e30, sHi = -1e30, zTop = -1e30;
    for (size_t n = 0; n < m.positions.size(); ++n) {
      sLo = std::min(sLo, m.positions[n][0]);
      sHi = std::max(sHi, m.positions[n][0]);
      zTop = std::max(zTop, f.lifted.positions[f.prepared.nodeOffset[collar] + n][2]);
    }
    int top = 0;
    for (size_t n = 0; n < m.positions.size(); ++n) {
      const bool nearSeam = m.positions[n][0] < sLo + 22 || m.positions[n][0] > sHi - 22;
      if (nearSeam && f.lifted.positions[f.prepared.nodeOffset[collar] + n][2] > zTop - 3) ++top;
    }
    topNodes.push_back(top);
  }
  // Most layers stacked by each operation, as sewn: different in each order.
  CHECK(layers[0] != layers[1]);
  CHECK(layers[0] != layers[2]);
  CHECK(layers[1] != layers[2]);
  // Folding first leaves the most fabric at the top edge next to the self seam.
  CHECK(topNodes[1] > 1.5 * topNodes[0]);
  CHECK(topNodes[1] > 1.5 * topNodes[2]);
  WARN("collar orders: layers per operation " << layers[0][0] << "," << layers[0][1] << "," << layers[0][2] << " / "
       << layers[1][0] << "," << layers[1][1] << "," << layers[1][2] << " / " << layers[2][0] << "," << layers[2][1] << ","
       << layers[2][2] << "; nodes at the top edge by the self seam " << topNodes[0] << " / " << topNodes[1] << " / "
       << topNodes[2]);
}

TEST_CASE("the shirt's cyclic armholes: a shared normal at the underarms folds them with fewer intersections, "
          "the facing-sheet bounds of the lift fewer still, and the re-lift at the junctions none",
          "[fold][validate][slow]") {
  // §6.1 at a shallow chunk transition (fold/sew.cpp, shareTransitionNormals): measured
  // against the same garment with every chunk end only pinned along the earlier seam.
  // The shirt (fixtures/shirt.h) is flat-packed: its side seams and the sleeves' underarm
  // seams are 180° folds of the drape. Its shoulder points are clean since the captures
  // reach the allowances' cut edges (fold/sew.cpp extendToCutEdges, allowanceReach);
  // what intersects is at the underarms, the four-piece junctions on those folds, where
  // the allowances lie between the drape's two sheets (lift/sheet_gaps.h).
  const std::string dir = tempFolder("shirt_underarms");
  REQUIRE(writeExportedGarment(makeShirt(), dir).ok());
  std::array<std::size_t, 4> underarm{{0, 0, 0, 0}}, total{{0, 0, 0, 0}};
  auto count = [&](const FoldedCase& f, double thickness, int k) {
    const validate::ValidationResult r = validateOutput(f, thickness, 1u << 20);
    REQUIRE(r.status.ok());
    REQUIRE(r.intersections.size() == r.intersectingPairs);
    for (const auto& p : r.intersections)
      if (p.position[1] < 500) ++underarm[k];  // underarms ~430 mm up, shoulders ~610 mm
    total[k] = r.intersectingPairs;
  };
  for (int share = 0; share < 2; ++share) {
    JobLoadResult jr = loadJob(dir + "/shirt.json");
    INFO(jr.status.message);
    REQUIRE(jr.status.ok());
    ApplyOptions ao;
    ao.sew.shareTransitionNormals = share == 1;
    ao.separateLayers = false;  // the lift's own figures: the re-lift below comes after
    FoldedCase f{jr.job, prepareFabric(jr.job, ao), {}};
    INFO(f.prepared.status.message);
    REQUIRE(f.prepared.status.ok());
    const double thickness = jr.job.plan.fabrics.at(0).thickness;
    f.lifted = liftFabric(f.prepared, ao);
    REQUIRE(f.lifted.status.ok());
    CHECK(f.lifted.normals.sheetGaps > 0);
    count(f, thickness, share);
    if (share == 1) {
      // The same 2D work lifted with Eq. 9's edge bounds only.
      ao.normals.sheetGaps = false;
      f.lifted = liftFabric(f.prepared, ao);
      REQUIRE(f.lifted.status.ok());
      CHECK(f.lifted.normals.sheetGaps == 0);
      count(f, thickness, 2);
      // And as `trueseams apply` lifts it: what crosses at the four-piece junctions is
      // lifted again along one direction there (lift/layer_separation.h).
      ao.normals.sheetGaps = true;
      ao.separateLayers = true;
      f.lifted = liftFabric(f.prepared, ao);
      REQUIRE(f.lifted.status.ok());
      CHECK(f.lifted.layers.found == static_cast<int>(total[1]));
      CHECK(f.lifted.layers.left == 0);
      CHECK_FALSE(f.lifted.layers.moved.empty());
      count(f, thickness, 3);
    }
  }
  WARN("shirt intersecting pairs at the underarms / in all: pinned along the side seams " << underarm[0] << " / "
       << total[0] << ", shared normals " << underarm[1] << " / " << total[1]
       << ", shared normals without facing-sheet bounds " << underarm[2] << " / " << total[2]
       << ", shared normals and the layers re-lifted " << underarm[3] << " / " << total[3]);
  // Measured 2026-12-24: pinned 481 at the underarms of 485; shared 0 of 4, the 4 at the
  // shoulder points (at f73c27e, which wrote this test, 6 of 6 at the underarms; the test
  // did not run in ctest from then until now, so which commit moved them is not known);
  // without the facing-sheet bounds 118 of 119; re-lifted 0.
  CHECK(underarm[1] * 3 < underarm[0]);
  CHECK(total[1] - underarm[1] <= 8);  // little at the shoulders
  CHECK(total[1] * 3 < total[2]);
  CHECK(total[1] > 0);   // the lift alone leaves some
  CHECK(total[3] == 0);  // the re-lift none
  std::filesystem::remove_all(dir);
}

TEST_CASE("the shirt's threads lifted as the fabric nodes they are cross its fabric far less than by their "
          "triangles' facets",
          "[stitch][validate][slow]") {
  // §8: stitch nodes are fabric nodes. Lifted by its anchor, a thread point's offset from
  // its layer ran along the lifted facet's normal, which at the side seams' pressed-open
  // turns of this flat-packed shirt points across the turn: the bobbins crossed the back
  // ply there. Lifted by Eq. 8 as a node of its height (stitch/thread_lift.h), they follow
  // the normal field with the fabric. Measured: 58 thread-fabric crossings by the anchors,
  // 9 as nodes (the 5 mm shirt: 1,470 and 16).
  const std::string dir = tempFolder("shirt_thread_lift");
  const Job job = shirtJob(dir);
  ApplyOptions ao;
  FoldedCase f{job, prepareFabric(job, ao), {}};
  INFO(f.prepared.status.message);
  REQUIRE(f.prepared.status.ok());
  std::size_t supported = 0, points = 0;
  for (const auto& t : f.prepared.threadSupports)
    for (const auto& s : t) supported += s.piece >= 0, ++points;
  CHECK(supported > 0.9 * points);
  auto crossings = [&]() {
    f.lifted = liftFabric(f.prepared, ao);
    REQUIRE(f.lifted.status.ok());
    f.lifted.threadClearance = {};  // the lift's own crossings, every repeat in
    const validate::ValidationResult r = validateOutput(f, job.plan.fabrics.at(0).thickness, 20, true);
    REQUIRE(r.status.ok());
    return r.threadFabricCrossings;
  };
  const std::size_t asNodes = crossings();
  f.prepared.threadSupports.clear();  // every point by its anchor
  const std::size_t byAnchors = crossings();
  WARN("shirt thread-fabric crossings: lifted as nodes " << asNodes << ", by their anchors " << byAnchors);
  CHECK(asNodes * 4 < byAnchors);
  CHECK(asNodes <= 20);
  std::filesystem::remove_all(dir);
}

TEST_CASE("the shirt's side seams are not sewn on past the armpit where an armhole pulls their layers apart, "
          "and its threads validate clean",
          "[stitch][validate][slow]") {
  // A seam is sewn to the cut edge: the side seams' last repeats run into the armhole
  // allowance and join the front's and the back's corners there. The GarmentCode-layout
  // armholes leave the side seam at 129° on the front and 160° on the back, so the armhole's
  // fold moves the two corners differently, and a bobbin spanned 6-15 mm between its layers.
  // Stitching (§8) now drops a repeat that a later fold pulls more than twice as far apart as
  // sewn and two resolutions further, in that fold's own seamline space. Measured on this
  // shirt before and after: thread-fabric crossings 12 -> 8, thread-thread 40 -> 29, lifted
  // thread segments longer than 5 mm 16 -> 11 (the right armpit's torn layers stay close in
  // the armhole's folded frame and part only in the lift: its chords remain). On the lifted
  // garment the repeats whose threads still cross fabric or each other are then left out
  // (stitch/thread_clearance.h): 41 of the shirt's 1,049 (13 of 1,047 before the refined
  // supports followed the edge curves' normals), and the threads written validate clean,
  // which they do not with those repeats in.
  const std::string dir = tempFolder("shirt_later_tear");
  const Job job = shirtJob(dir);
  FoldedCase f{job, prepareFabric(job, {}), {}};
  INFO(f.prepared.status.message);
  REQUIRE(f.prepared.status.ok());
  bool said = false;
  for (const auto& op : f.prepared.stitching.operations)
    for (const auto& w : op.warnings) said = said || w.find("sewn later, would pull its layers") != std::string::npos;
  CHECK(said);
  f.lifted = liftFabric(f.prepared);
  REQUIRE(f.lifted.status.ok());
  std::size_t chords = 0;
  for (const auto& w : f.lifted.threads)
    for (std::size_t i = 0; i + 1 < w.size(); ++i) chords += (w[i + 1] - w[i]).norm() > 5.0;
  CHECK(chords <= 11);
  const double thickness = job.plan.fabrics.at(0).thickness;
  const validate::ValidationResult r = validateOutput(f, thickness, 20, true);
  REQUIRE(r.status.ok());
  CHECK(r.intersectingPairs == 0);
  CHECK(r.threadFabricCrossings == 0);
  CHECK(r.threadThreadCrossings == 0);
  const int out = f.lifted.threadClearance.removedTotal;
  CHECK(out > 0);
  CHECK(out <= 50);
  CHECK(f.lifted.threadClearance.left == 0);
  int counted = 0;
  for (int n : f.lifted.threadClearance.removed) counted += n;
  CHECK(counted == out);
  // Every repeat in: the crossings the clearance took out are there.
  f.lifted.threadClearance = {};
  const validate::ValidationResult all = validateOutput(f, thickness, 20, true);
  REQUIRE(all.status.ok());
  CHECK(all.threadFabricCrossings + all.threadThreadCrossings > 0);
  std::filesystem::remove_all(dir);
}

namespace {

/// The folded stack before the lift (§5): every node at its support's pattern place and
/// height, (u, v, h), each support piece moved clear of the others. Triangles whose nodes
/// rest on different pieces (folded across a seam) have no place in one pattern plane and
/// are left out; `skipped` counts them.
validate::TriangleSoup foldedStack(const PreparedFabric& pf, std::size_t& skipped) {
  const lift::SeamedSurface surface = lift::buildSeamedSurface(pf.garment);
  const size_t pieces = pf.garment.pieces.size();
  std::vector<double> lo(pieces, 1e300), hi(pieces, -1e300), shift(pieces, 0.0);
  for (size_t t = 0; t < surface.patternCorners.size(); ++t)
    for (const Vec2d& q : surface.patternCorners[t]) {
      const int p = surface.trianglePiece[t];
      lo[p] = std::min(lo[p], q[0]);
      hi[p] = std::max(hi[p], q[0]);
    }
  double x = 0;
  for (size_t p = 0; p < pieces; ++p) {
    if (hi[p] < lo[p]) continue;
    shift[p] = x - lo[p] + 100;  // 100 mm apart: more than any allowance folds past its piece
    x += hi[p] - lo[p] + 200;
  }
  validate::TriangleSoup soup;
  for (const auto& n : pf.nodes) {
    const Vec2d q = lift::supportPatternPosition(surface, n);
    soup.points.push_back({q[0] + shift[n.piece], q[1], n.h});
  }
  skipped = 0;
  for (size_t m = 0; m < pf.fabric.size(); ++m)
    for (const auto& t : pf.fabric[m].triangles) {
      const int o = pf.nodeOffset[m];
      const int p0 = pf.nodes[o + t[0]].piece;
      if (pf.nodes[o + t[1]].piece != p0 || pf.nodes[o + t[2]].piece != p0) {
        ++skipped;
        continue;
      }
      soup.faces.push_back({static_cast<std::uint32_t>(o + t[0]), static_cast<std::uint32_t>(o + t[1]),
                            static_cast<std::uint32_t>(o + t[2])});
      soup.facePiece.push_back(static_cast<int>(m));
    }
  return soup;
}

/// The job's 2D work, unstitched, and the validator on its folded stack.
validate::ValidationResult validateStack(const Job& job, ApplyOptions ao, std::size_t& skipped, std::size_t& faces) {
  ao.stitch = false;
  const PreparedFabric pf = prepareFabric(job, ao);
  INFO(pf.status.message);
  REQUIRE(pf.status.ok());
  const validate::TriangleSoup soup = foldedStack(pf, skipped);
  faces = soup.faces.size();
  validate::ValidationOptions vo;
  vo.thickness = job.plan.fabrics.at(0).thickness;
  vo.maxOffenders = 20;
  const validate::ValidationResult r = validate::validateMesh(soup, vo);
  REQUIRE(r.status.ok());
  return r;
}

}  // namespace

TEST_CASE("the shirt's folded stack has no self-intersection before the lift, at the four-piece underarms too",
          "[fold][validate][slow]") {
  // Past a chunk's inner end (the left armhole's sleeve side hands over from the back
  // sleeve to the front at the underarm) lies the wedge up to the sleeve's underarm seam.
  // Left uncaptured, its nodes kept the underarm seam's fold while their neighbours took
  // the armhole's as well: 5 intersecting pairs in the stack, before any drape
  // (seamline/seamline.h extendAtHandovers). Flat in (u, v, h), only the folding is tested.
  const std::string dir = tempFolder("shirt_folded_stack");
  const Job job = shirtJob(dir);
  std::size_t skipped = 0, faces = 0;
  const validate::ValidationResult r = validateStack(job, {}, skipped, faces);
  for (const auto& p : r.intersections)
    UNSCOPED_INFO("pair in piece " << p.pieceA << " at (" << p.position[0] << ", " << p.position[1]
                                   << ", " << p.position[2] << ")");
  CHECK(r.intersectingPairs == 0);
  CHECK(skipped * 1000 < faces);  // the stack is tested nearly whole
  std::filesystem::remove_all(dir);
}


TEST_CASE("a double-turned neckline hem across the shirt's shoulder seams folds clean: Eq. 6 read at the distance "
          "from the seamline where the normals run askew along the shoulder seams",
          "[fold][validate][slow]") {
  // The neckline's chunk ends share a normal that runs along the shoulder seam, 45° off the
  // back neckline's own normal there: its allowance's cut edge lies at u = 10 mm / cos 45°.
  // Read at u, EFb's last turn (heading back to the crease) ran on into the crease.
  const std::string dir = tempFolder("shirt_neck_efb");
  ShirtOptions so;
  so.hems = true;
  REQUIRE(writeExportedGarment(makeShirt(so), dir).ok());
  {
    std::ifstream in(dir + "/shirt.json");
    nlohmann::json plan = nlohmann::json::parse(in);
    int hems = 0;
    for (auto& op : plan["operations"])
      if (op.value("name", "") == "neckline") {
        op["type"] = "EFb 6.03.01";
        ++hems;
      }
    REQUIRE(hems == 1);
    REQUIRE(writeFileAtomic(dir + "/shirt.json", plan.dump(1)).ok());
  }
  JobLoadResult jr = loadJob(dir + "/shirt.json");
  INFO(jr.status.message);
  REQUIRE(jr.status.ok());
  std::array<std::size_t, 2> pairs{{0, 0}};
  for (int skewed = 0; skewed < 2; ++skewed) {
    ApplyOptions ao;
    ao.sew.skewedFold = skewed == 1;
    std::size_t skipped = 0, faces = 0;
    pairs[skewed] = validateStack(jr.job, ao, skipped, faces).intersectingPairs;
  }
  WARN("back neck, EFb: " << pairs[0] << " intersecting pairs in the folded stack read at u, " << pairs[1]
                          << " read at the distance");
  CHECK(pairs[1] == 0);
  CHECK(pairs[0] > 50);  // the fixture shows the fault: measured 591 (613 at 5 mm triangles)
  std::filesystem::remove_all(dir);
}

TEST_CASE("the 5 mm shirt's shoulder points and armpits lift clean, with the layer separation's squeeze or without",
          "[lift][validate][slow]") {
  // The 5 mm GarmentCode-layout shirt's sleeve seams end at the shoulder points, where the
  // flat pack's drape turns about itself more sharply than the stack there is thick: the
  // turned allowances on the inside of the turn meet whatever one direction they are lifted
  // along. Measured on the refined supports of the facets' normals: 63 crossing pairs after
  // the lift; 21 left by the directions alone, 14 with the means over the whole blend too,
  // 4 with the stack squeezed to half its height (at the left armpit). On supports refined
  // along the edge curves' normals (lift/support_refinement.h), with the separation looking
  // where the field leans 30° from a face: 43 after the lift, none left either way.
  const std::string dir = tempFolder("shirt5_squeeze");
  ShirtOptions so;
  so.edgeLength = 5;
  const Job job = shirtJob(dir, so);
  ApplyOptions ao;
  FoldedCase f{job, prepareFabric(job, ao), {}};
  INFO(f.prepared.status.message);
  REQUIRE(f.prepared.status.ok());
  const double thickness = job.plan.fabrics.at(0).thickness;
  std::array<std::size_t, 2> pairs{};
  for (int squeeze = 0; squeeze < 2; ++squeeze) {
    ao.layers.squeeze = squeeze ? 0.5 : 1.0;
    f.lifted = liftFabric(f.prepared, ao);
    REQUIRE(f.lifted.status.ok());
    const validate::ValidationResult r = validateOutput(f, thickness, 20, true);
    REQUIRE(r.status.ok());
    pairs[squeeze] = r.intersectingPairs;
    CHECK(static_cast<std::size_t>(f.lifted.layers.left) == r.intersectingPairs);
    CHECK(r.threadFabricCrossings == 0);
    CHECK(r.threadThreadCrossings == 0);
  }
  WARN("5 mm shirt, intersecting pairs: without the squeeze " << pairs[0] << ", with it " << pairs[1]);
  CHECK(pairs[1] == 0);
  CHECK(pairs[0] == 0);
  std::filesystem::remove_all(dir);
}

TEST_CASE("the GarmentCode-layout shirt meshed as coarsely as a simulator leaves it lifts clean at its armpits",
          "[lift][validate][slow]") {
  // GarmentCode's own drapes are coarse (its skirt in ../shared/data: 49 mm edges). At 35,
  // 40 and 45 mm this shirt lifted with 167, 177 and 427 crossing pairs at an armpit, where
  // the support refinement bent its own normals round by round (lift/support_refinement.h).
  for (const double edge : {35.0, 45.0}) {
    CAPTURE(edge);
    const std::string dir = tempFolder("shirt_coarse");
    ShirtOptions so;
    so.edgeLength = edge;
    const Job job = shirtJob(dir, so);
    FoldedCase f{job, prepareFabric(job, {}), {}};
    INFO(f.prepared.status.message);
    REQUIRE(f.prepared.status.ok());
    f.lifted = liftFabric(f.prepared);
    REQUIRE(f.lifted.status.ok());
    const validate::ValidationResult r = validateOutput(f, job.plan.fabrics.at(0).thickness, 20, true);
    REQUIRE(r.status.ok());
    CHECK(r.intersectingPairs == 0);
    CHECK(r.threadFabricCrossings == 0);
    CHECK(r.threadThreadCrossings == 0);
    std::filesystem::remove_all(dir);
  }
}
