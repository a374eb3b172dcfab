#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <sstream>
#include <tuple>

#include "apps/cli_runner.h"
#include "trueseams/io/ply_reader.h"
#include "trueseams/pipeline/frames.h"

using namespace trueseams;
namespace fs = std::filesystem;

namespace {

/// The OBJ at `from` with every `v` moved by `f`, written to `to` (17 digits: the doubles
/// the reader gets are exactly f's).
void writeMovedObj(const std::string& from, const std::string& to, const std::function<Vec3d(const Vec3d&)>& f) {
  std::istringstream in(test::slurp(from));
  std::string out, line;
  char buf[128];
  while (std::getline(in, line)) {
    if (line.rfind("v ", 0) == 0) {
      Vec3d p;
      REQUIRE(std::sscanf(line.c_str() + 2, "%lf %lf %lf", &p[0], &p[1], &p[2]) == 3);
      const Vec3d q = f(p);
      std::snprintf(buf, sizeof buf, "v %.17g %.17g %.17g", q[0], q[1], q[2]);
      line = buf;
    }
    out += line + "\n";
  }
  test::writeText(to, out);
}

std::vector<Vec3d> plyPositions(const std::string& path) {
  io::PlyData d;
  REQUIRE(io::readPly(path, d).ok());
  return d.positions;
}

const char* kOutputs[] = {"fabric.ply", "fabric.obj", "rest_angles.txt", "threads.obj"};

}  // namespace

TEST_CASE("apply --frames: the 2D work once, each frame as a full run on it would lift it", "[pipeline][cli][frames]") {
  const std::string dir = test::tempFolder("frames");
  REQUIRE(test::runCli("fixture t_shape --shape sphere-cap -o " + dir).exitCode == 0);
  const std::string garment = dir + "/t_shape.obj";
  fs::create_directories(dir + "/frames");
  fs::copy_file(garment, dir + "/frames/f0_same.obj");
  // A quarter turn about z is exact in floating point: every length, and so every
  // decision the 2D work took from the drape, is the plan's.
  writeMovedObj(garment, dir + "/frames/f1_turned.obj", [](const Vec3d& p) { return Vec3d(-p[1], p[0], p[2]); });
  // A bend changes world lengths: the support refinement would split other edges.
  writeMovedObj(garment, dir + "/frames/f2_bent.obj",
                [](const Vec3d& p) { return Vec3d(p[0], p[1], p[2] + 0.002 * p[0] * p[0]); });

  const auto base = test::runCli("apply " + dir + "/t_shape.json -o " + dir + "/base");
  REQUIRE(base.exitCode == 0);
  const auto run = test::runCli("apply " + dir + "/t_shape.json --frames '" + dir + "/frames/*.obj' -o " + dir + "/out");
  INFO(run.err);
  REQUIRE(run.exitCode == 0);
  CHECK(run.out.find("wrote 3 frames") != std::string::npos);
  CHECK(test::slurp(dir + "/out/f1_turned/report.json").find("\"frame\"") != std::string::npos);

  // Full runs on each moved garment, as a user without --frames would do them.
  for (const std::string f : {"f1_turned", "f2_bent"}) {
    fs::create_directories(dir + "/" + f);
    fs::copy_file(dir + "/frames/" + f + ".obj", dir + "/" + f + "/t_shape.obj");
    fs::copy_file(dir + "/t_shape.json", dir + "/" + f + "/t_shape.json");
    REQUIRE(test::runCli("apply " + dir + "/" + f + "/t_shape.json -o " + dir + "/" + f + "/full").exitCode == 0);
  }
  for (const char* file : kOutputs) {
    CAPTURE(file);
    CHECK(test::slurp(dir + "/out/f0_same/" + file) == test::slurp(dir + "/base/" + file));
    CHECK(test::slurp(dir + "/out/f1_turned/" + file) == test::slurp(dir + "/f1_turned/full/" + file));
  }
  // The bent frame keeps the plan's refinement, so it is lifted onto slightly other
  // supports: measured 0.015 mm at most, 0.00002 mm on average.
  const auto a = plyPositions(dir + "/out/f2_bent/fabric.ply");
  const auto b = plyPositions(dir + "/f2_bent/full/fabric.ply");
  REQUIRE(a.size() == b.size());
  double worst = 0;
  for (size_t i = 0; i < a.size(); ++i) worst = std::max(worst, (a[i] - b[i]).norm());
  CHECK(worst > 0);
  CHECK(worst < 0.1);
  const auto turned = plyPositions(dir + "/out/f1_turned/fabric.ply");
  const auto same = plyPositions(dir + "/out/f0_same/fabric.ply");
  REQUIRE(turned.size() == same.size());
  for (size_t i = 0; i < same.size(); i += 97) CHECK((turned[i] - Vec3d(-same[i][1], same[i][0], same[i][2])).norm() < 1e-4);

  // The same frames again into the same folders, one at a time (the run above lifted as
  // many at once as there are cores), writing the PLY and the threads only: the same
  // bytes, and the files this run did not write are gone rather than left from the other.
  const std::string ply0 = test::slurp(dir + "/out/f1_turned/fabric.ply"), threads0 = test::slurp(dir + "/out/f1_turned/threads.obj");
  const auto lean = test::runCli("apply " + dir + "/t_shape.json --frames '" + dir + "/frames/*.obj' --threads 1 --frame-files ply,threads -o " +
                                 dir + "/out");
  INFO(lean.err);
  REQUIRE(lean.exitCode == 0);
  CHECK(test::slurp(dir + "/out/f1_turned/fabric.ply") == ply0);
  CHECK(test::slurp(dir + "/out/f1_turned/threads.obj") == threads0);
  CHECK_FALSE(fs::exists(dir + "/out/f1_turned/fabric.obj"));
  CHECK_FALSE(fs::exists(dir + "/out/f1_turned/rest_angles.txt"));
  const std::string report = test::slurp(dir + "/out/f1_turned/report.json");
  CHECK(report.find("\"rest_angle_edges\": null") != std::string::npos);
  CHECK(report.find("\"threads.mtl\",\n    \"report.json\"") != std::string::npos);
  CHECK(report.find("\"fabric.obj\"") == std::string::npos);

  const auto unknown = test::runCli("apply " + dir + "/t_shape.json --frames '" + dir + "/frames/*.obj' --frame-files ply,stl -o " + dir + "/out5");
  CHECK(unknown.exitCode == 2);
  CHECK(unknown.err.find("unknown kind \"stl\"") != std::string::npos);
  CHECK_FALSE(fs::exists(dir + "/out5"));
  const auto alone = test::runCli("apply " + dir + "/t_shape.json --frame-files ply -o " + dir + "/out6");
  CHECK(alone.exitCode == 2);
  CHECK(alone.err.find("--frame-files needs --frames") != std::string::npos);
}

TEST_CASE("liftFrame with the frames set up once gives the setup per frame", "[pipeline][frames]") {
  const std::string dir = test::tempFolder("frames_setup");
  REQUIRE(test::runCli("fixture tube --shape cylinder -o " + dir).exitCode == 0);
  JobLoadResult jr = loadJob(dir + "/tube.json");
  REQUIRE(jr.status.ok());
  const PreparedFabric pf = prepareFabric(jr.job);
  REQUIRE(pf.status.ok());
  FrameReference ref;
  REQUIRE(readFrameReference(jr.job.plan.meshPath, ref).ok());
  writeMovedObj(jr.job.plan.meshPath, dir + "/bent.obj", [](const Vec3d& p) { return Vec3d(p[0], p[1] + 0.001 * p[2] * p[2], p[2]); });
  FrameDrape frame;
  REQUIRE(readFrame(dir + "/bent.obj", ref, frame).ok());
  const FrameSetup setup = prepareFrames(jr.job, pf);
  REQUIRE(setup.status.ok());
  const LiftedFrame once = liftFrame(jr.job, pf, setup, frame);
  REQUIRE(once.status.ok());
  // Against the lift that builds its surface and problem from the frame's drape itself
  // (not the plan's surface with the frame's positions put in).
  const LiftedFabric each = liftFabric(pf, once.drape);
  REQUIRE(each.status.ok());
  REQUIRE(once.lifted.positions.size() == each.positions.size());
  CHECK(once.lifted.positions == each.positions);
  CHECK(once.lifted.threads == each.threads);
  REQUIRE(once.lifted.restAngles.size() == each.restAngles.size());
  // And the frame's refined drape is the support refinement replayed on the frame's garment.
  JobLoadOptions lo;
  lo.drapedPositions = frame.positions;
  const JobLoadResult fj = loadJob(jr.job.plan.path, lo);
  REQUIRE(fj.status.ok());
  const lift::ReplayedRefinement again = lift::replayRefinement(fj.job.garment, pf.refinement.record);
  REQUIRE(again.status.ok());
  for (size_t p = 0; p < once.drape.pieces.size(); ++p)
    for (auto v : once.drape.pieces[p].mesh.vertices()) CHECK(once.drape.pieces[p].mesh.point(v) == again.positions[p][v.idx()]);
  // The setup is the plan's drape; the frame moved it: positions are the frame's, not the plan's.
  const LiftedFabric plan = liftFabric(pf);
  REQUIRE(plan.positions.size() == once.lifted.positions.size());
  CHECK(plan.positions != once.lifted.positions);
  ApplyOptions noAngles;
  noAngles.restAngles = false;
  const LiftedFrame lean = liftFrame(jr.job, pf, setup, frame, noAngles);
  REQUIRE(lean.status.ok());
  CHECK_FALSE(lean.lifted.restAnglesComputed);
  CHECK(lean.lifted.restAngles.empty());
  CHECK(lean.lifted.positions == once.lifted.positions);
  CHECK(once.lifted.restAnglesComputed);
}

TEST_CASE("apply --frames refuses a frame that is not the garment moved, naming it, before writing anything",
          "[pipeline][cli][frames]") {
  const std::string dir = test::tempFolder("frames_bad");
  REQUIRE(test::runCli("fixture two_panels --shape cylinder -o " + dir).exitCode == 0);
  const std::string garment = dir + "/two_panels.obj";
  const std::string text = test::slurp(garment);
  fs::create_directories(dir + "/short");
  fs::create_directories(dir + "/renumbered");
  fs::copy_file(garment, dir + "/short/a.obj");
  fs::copy_file(garment, dir + "/renumbered/a.obj");
  // One vertex more.
  test::writeText(dir + "/short/b.obj", text + "v 0 0 0\n");
  // The same vertices, two faces swapped.
  {
    const size_t f1 = text.find("\nf ");
    const size_t e1 = text.find('\n', f1 + 1);
    const size_t e2 = text.find('\n', e1 + 1);
    REQUIRE(text.compare(e1, 3, "\nf ") == 0);
    const std::string a = text.substr(f1, e1 - f1), b = text.substr(e1, e2 - e1);
    REQUIRE(a != b);
    test::writeText(dir + "/renumbered/b.obj", text.substr(0, f1) + b + a + text.substr(e2));
  }
  const std::string plan = dir + "/two_panels.json";
  const auto shortRun = test::runCli("apply " + plan + " --frames '" + dir + "/short/*.obj' -o " + dir + "/out1");
  CHECK(shortRun.exitCode == 2);
  CHECK(shortRun.err.find(dir + "/short/b.obj") != std::string::npos);
  CHECK(shortRun.err.find("vertices") != std::string::npos);
  CHECK_FALSE(fs::exists(dir + "/out1"));
  const auto renumbered = test::runCli("apply " + plan + " --frames '" + dir + "/renumbered/*.obj' -o " + dir + "/out2");
  CHECK(renumbered.exitCode == 2);
  CHECK(renumbered.err.find(dir + "/renumbered/b.obj: triangle") != std::string::npos);
  CHECK_FALSE(fs::exists(dir + "/out2"));
  const auto none = test::runCli("apply " + plan + " --frames '" + dir + "/nothing/*.obj' -o " + dir + "/out3");
  CHECK(none.exitCode == 2);
  CHECK(none.err.find("no file matches") != std::string::npos);
  CHECK_FALSE(fs::exists(dir + "/out3"));
  test::writeText(dir + "/short/c.ply", "not a ply\n");
  const auto broken = test::runCli("apply " + plan + " --frames '" + dir + "/short/c.*' -o " + dir + "/out4");
  CHECK(broken.exitCode == 2);
  CHECK(broken.err.find("c.ply") != std::string::npos);
  CHECK_FALSE(fs::exists(dir + "/out4"));
}

/// A reference to a garment.obj of `vertices` vertices in cm, and an empty frame f.obj.
static std::pair<FrameReference, FrameDrape> centimetreGarment(size_t vertices) {
  FrameReference ref;
  ref.garmentPath = "garment.obj";
  ref.vertices = vertices;
  ref.unit = Unit::Centimetre;
  FrameDrape frame;
  frame.path = "f.obj";
  return {ref, frame};
}

TEST_CASE("a frame's positions must be finite in millimetres, checked in the garment's unit", "[pipeline][frames]") {
  FrameReference ref;
  FrameDrape frame;
  std::tie(ref, frame) = centimetreGarment(3);
  frame.positions = {Vec3d(0, 0, 0), Vec3d(1e307, 0, 0), Vec3d(0, 1, 0)};
  CHECK(checkFrame(frame, {}, ref).ok());  // 1e308 mm
  frame.positions[1] = Vec3d(0, 0, 1e308);  // 1e309 mm
  const Status st = checkFrame(frame, {}, ref);
  CHECK(st.code == ExitCode::BadInput);
  CHECK(st.message.find("f.obj: vertex 2") != std::string::npos);
  CHECK(st.message.find("finite") != std::string::npos);
  ref.unit = Unit::Millimetre;
  CHECK(checkFrame(frame, {}, ref).ok());
}

TEST_CASE("apply --frames refuses a frame beyond any length in millimetres before any work", "[pipeline][cli][frames]") {
  const std::string dir = test::tempFolder("frames_huge");
  REQUIRE(test::runCli("fixture two_panels --shape cylinder -o " + dir).exitCode == 0);
  // The plan and its garment in centimetres: 1e308 is a number in the file and none in
  // millimetres.
  std::string plan = test::slurp(dir + "/two_panels.json");
  for (size_t at; (at = plan.find("\"mm\"")) != std::string::npos;) plan.replace(at, 4, "\"cm\"");
  test::writeText(dir + "/cm.json", plan);
  FrameReference ref;
  JobLoadResult jr = loadJob(dir + "/cm.json");
  REQUIRE(jr.status.ok());
  REQUIRE(readFrameReference(jr.job, ref).ok());
  CHECK(ref.unit == Unit::Centimetre);
  CHECK(ref.extent > 0);
  bool first = true;
  fs::create_directories(dir + "/frames");
  writeMovedObj(dir + "/two_panels.obj", dir + "/frames/huge.obj", [&](const Vec3d& p) {
    const Vec3d q = first ? Vec3d(p[0], 1e308, p[2]) : p;
    first = false;
    return q;
  });
  const auto run = test::runCli("apply " + dir + "/cm.json --frames '" + dir + "/frames/*.obj' -o " + dir + "/out");
  CHECK(run.exitCode == 2);
  CHECK(run.err.find(dir + "/frames/huge.obj: vertex 1:") != std::string::npos);
  CHECK_FALSE(fs::exists(dir + "/out"));
}

TEST_CASE("a frame far larger or smaller across than its garment is refused as another unit", "[pipeline][frames]") {
  FrameReference ref;  // not a structured binding: a lambda below captures it (C++17)
  FrameDrape frame;
  std::tie(ref, frame) = centimetreGarment(4);
  ref.triangles = {{{0, 1, 2}}};  // vertex 3 unused: it may lie anywhere
  ref.extent = std::sqrt(2.0) * 50;
  auto scaled = [&](double k, const Vec3d& shift) {
    frame.positions = {k * Vec3d(0, 0, 0) + shift, k * Vec3d(50, 0, 0) + shift, k * Vec3d(0, 50, 0) + shift, Vec3d(1e6, 0, 0)};
    return checkFrame(frame, {}, ref);
  };
  CHECK(scaled(1, Vec3d(0, 0, 0)).ok());
  CHECK(scaled(1, Vec3d(1e5, -3e4, 7)).ok());  // moved far: the size counts, not the place
  CHECK(scaled(0.5, Vec3d(0, 0, 0)).ok());
  CHECK(scaled(3, Vec3d(0, 0, 0)).ok());
  for (double k : {0.01, 0.1, 10.0, 1000.0}) {
    const Status st = scaled(k, Vec3d(0, 0, 0));
    CHECK(st.code == ExitCode::BadInput);
    CHECK(st.message.find("f.obj: the garment is") == 0);
    CHECK(st.message.find("cm across") != std::string::npos);
  }
  ref.extent = 0;  // not known: not checked
  CHECK(scaled(0.01, Vec3d(0, 0, 0)).ok());
}
