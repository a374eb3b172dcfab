// Chunks named by GarmentCode panel edge ({"panel": "front", "edge": 0}): how a GarmentCode
// user names the free edges a hem finishes, in the pattern JSON's own terms, on pieces whose
// vt islands the simulator turned and mirrored.
#include <catch2/catch.hpp>

#include <filesystem>

#include "apps/cli_runner.h"
#include "trueseams/fixtures/shirt.h"
#include "trueseams/plan/load_job.h"

using namespace trueseams;

namespace {

/// The shirt's plan with `operations` (JSON text) added after its default seam.
std::string shirtPlan(const std::string& dir, const std::string& operations) {
  const std::string path = dir + "/hemmed.json";
  test::writeText(path, R"({"format": "trueseams/1",
    "garment": {"mesh": "shirt.obj", "mesh_units": "cm", "pattern": "shirt_pattern.json"},
    "defaults": {"seam": {"type": "SSa 1.01"}},
    "operations": [)" + operations + "]}");
  return path;
}

std::string hem(const std::string& chunks) { return R"({"op": "hem", "type": "EFa 6.02.01", "side": [)" + chunks + "]}"; }

}  // namespace

TEST_CASE("a hem names its chunks by GarmentCode panel edge, in order round the garment", "[plan][garmentcode]") {
  const std::string dir = test::tempFolder("panel_edges");
  REQUIRE(writeExportedGarment(makeShirt(), dir).ok());

  // The body's bottom: the front's two hem edges, then the back's, which GarmentCode lists
  // like the front's although the back is its mirror on the body.
  JobLoadResult jr = loadJob(shirtPlan(dir, hem(R"({"panel": "front", "edge": 0}, {"panel": "front", "edge": 1},
                                                 {"panel": "back", "edge": 1}, {"panel": "back", "edge": 0})")));
  INFO(jr.status.message);
  REQUIRE(jr.status.ok());
  const ResolvedOperation* body = nullptr;
  for (const auto& ro : jr.job.resolved.operations)
    if (ro.op.kind == OperationKind::EdgeFinish) body = &ro;
  REQUIRE(body != nullptr);
  REQUIRE(body->sides.size() == 1);
  REQUIRE(body->sides[0].size() == 4);
  // Each chunk is the range the pattern match gave the panel edge, and consecutive chunks
  // meet in 3D.
  const auto& edges = jr.job.patternEdges;
  REQUIRE(edges.count("front"));
  REQUIRE(edges.count("back"));
  const BoundaryRange expected[4] = {edges.at("front")[0], edges.at("front")[1], edges.at("back")[1], edges.at("back")[0]};
  for (int k = 0; k < 4; ++k) {
    CHECK(body->sides[0][k].piece == expected[k].piece);
    CHECK(body->sides[0][k].start == expected[k].start);
    CHECK(body->sides[0][k].segments == expected[k].segments);
  }
  const Garment& g = jr.job.garment;
  for (int k = 1; k < 4; ++k) {
    const BoundaryRange &a = body->sides[0][k - 1], &b = body->sides[0][k];
    const Vec3d end = g.pieces[a.piece].mesh.point(VertexHandle(rangeVertices(g.pieces[a.piece], a).back()));
    const Vec3d start = g.pieces[b.piece].mesh.point(VertexHandle(rangeVertices(g.pieces[b.piece], b).front()));
    CHECK((end - start).norm() < 1e-6);
  }

  // The back's edges in the front's order: the side would jump across the garment.
  JobLoadResult wrong = loadJob(shirtPlan(dir, hem(R"({"panel": "front", "edge": 0}, {"panel": "front", "edge": 1},
                                                    {"panel": "back", "edge": 0}, {"panel": "back", "edge": 1})")));
  CHECK(wrong.status.code == ExitCode::BadInput);
  CHECK(wrong.status.message.find("/operations/0/side/2: does not begin where /operations/0/side/1 ends") != std::string::npos);

  JobLoadResult unknown = loadJob(shirtPlan(dir, hem(R"({"panel": "collar", "edge": 0})")));
  CHECK(unknown.status.code == ExitCode::BadInput);
  CHECK(unknown.status.message.find("/operations/0/side/0/panel: no matched GarmentCode panel \"collar\"") != std::string::npos);
  JobLoadResult beyond = loadJob(shirtPlan(dir, hem(R"({"panel": "front", "edge": 9})")));
  CHECK(beyond.status.code == ExitCode::BadInput);
  CHECK(beyond.status.message.find("edge 9 out of range (panel \"front\" has 9 edges)") != std::string::npos);
  JobLoadResult noEdge = loadJob(shirtPlan(dir, hem(R"({"panel": "front"})")));
  CHECK(noEdge.status.code == ExitCode::BadInput);
  CHECK(noEdge.status.message.find("a panel chunk needs \"edge\"") != std::string::npos);

  // Without the pattern there are no panels to name.
  test::writeText(dir + "/nopattern.json", R"({"format": "trueseams/1", "garment": {"mesh": "shirt.obj", "mesh_units": "cm"},
    "operations": [)" + hem(R"({"panel": "front", "edge": 0})") + "]}");
  JobLoadResult none = loadJob(dir + "/nopattern.json");
  CHECK(none.status.code == ExitCode::BadInput);
  CHECK(none.status.message.find("refers to a GarmentCode panel, but the plan names no /garment/pattern") != std::string::npos);
  std::filesystem::remove_all(dir);
}

TEST_CASE("the shirt fixture's hemmed plan hems the body, both cuffs and the neckline after its seams", "[plan][garmentcode]") {
  const std::string dir = test::tempFolder("shirt_hems");
  ShirtOptions so;
  so.hems = true;
  REQUIRE(writeExportedGarment(makeShirt(so), dir).ok());
  JobLoadResult jr = loadJob(dir + "/shirt.json");
  INFO(jr.status.message);
  REQUIRE(jr.status.ok());
  const auto& ops = jr.job.resolved.operations;
  REQUIRE(ops.size() == 14);  // 10 default seams (two of them the cyclic armholes), then 4 hems
  for (size_t k = 0; k < ops.size(); ++k) {
    CAPTURE(k);
    CHECK((ops[k].op.kind == OperationKind::EdgeFinish) == (k >= 10));
  }
  CHECK(ops[10].sides[0].size() == 4);  // body: two edges on the front, two on the back
  CHECK(ops[13].sides[0].size() == 2);  // neckline
  std::filesystem::remove_all(dir);
}
