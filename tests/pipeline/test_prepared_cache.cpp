#include <catch2/catch.hpp>

#include <cstring>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "apps/cli_runner.h"
#include "trueseams/pipeline/frames.h"
#include "trueseams/pipeline/prepared_cache.h"
#include "trueseams/util/content_hash.h"

using namespace trueseams;
namespace fs = std::filesystem;

namespace {

const char* kFrameOutputs[] = {"fabric.ply", "fabric.obj", "rest_angles.txt", "threads.obj", "threads.mtl"};

/// The two-panel fixture (the smallest with seams, threads and a support refinement) at
/// `scale`, its job, its 2D work done once and cached (in a folder the write creates).
struct Prepared {
  std::string dir, plan, garment, cache;
  Job job;
  ApplyOptions options;
  PreparedFabric fabric;
  PreparedCacheKey key;
};

PreparedCacheKey keyOf(const Prepared& p, const ApplyOptions& options) {
  const PreparedCacheKeyResult kr = preparedCacheKey(p.job, options);
  REQUIRE(kr.status.ok());
  return kr.key;
}

Prepared prepareFixture(const std::string& tag, double scale = 1) {
  Prepared p;
  p.dir = test::tempFolder(tag);
  REQUIRE(test::runCli("fixture two_panels --shape cylinder --scale " + std::to_string(scale) + " -o " + p.dir).exitCode == 0);
  p.plan = p.dir + "/two_panels.json";
  p.garment = p.dir + "/two_panels.obj";
  JobLoadResult jr = loadJob(p.plan);
  REQUIRE(jr.status.ok());
  p.job = std::move(jr.job);
  p.fabric = prepareFabric(p.job, p.options);
  REQUIRE(p.fabric.status.ok());
  REQUIRE_FALSE(p.fabric.stitching.threads.empty());
  REQUIRE(p.fabric.refinement.verticesAfter > p.fabric.refinement.verticesBefore);
  p.cache = p.dir + "/cache/prepared.tscache";
  p.key = keyOf(p, p.options);
  REQUIRE(writePreparedCache(p.cache, p.key, p.fabric).ok());
  return p;
}

/// report.json without its wall times, which differ from run to run.
nlohmann::json reportWithoutTimes(const std::string& path) {
  nlohmann::json j = nlohmann::json::parse(test::slurp(path));
  j.erase("timings_s");
  j.erase("prepared_timings_s");
  for (auto& op : j["operations"]) {
    op.erase("seconds");
    if (op["stitching"].is_object()) op["stitching"].erase("seconds");
  }
  return j;
}

/// Where the payload starts: after magic, version, byte-order mark, the key and the three
/// u64 (key checksum, payload length, payload checksum) of the documented layout.
size_t payloadStart(const std::string& bytes) {
  uint64_t keyLength = 0;
  std::memcpy(&keyLength, bytes.data() + 16, 8);
  return 24 + keyLength + 24;
}

/// `bytes` with its payload checksum made right again: a corruption only the payload's
/// own checks can catch.
std::string forgeChecksum(std::string bytes) {
  const size_t start = payloadStart(bytes);
  const uint64_t h = checksum64(std::string_view(bytes).substr(start));
  std::memcpy(&bytes[start - 8], &h, 8);
  return bytes;
}

}  // namespace

TEST_CASE("prepared cache: frames lifted from a loaded cache are the frames of a fresh 2D work, byte for byte",
          "[pipeline][frames][cache]") {
  Prepared p = prepareFixture("cache_roundtrip");
  const std::string& cache = p.cache;
  const PreparedCacheKey& key = p.key;
  PreparedFabric loaded;
  const CacheLoad load = readPreparedCache(cache, key, loaded);
  INFO(load.reason);
  REQUIRE(load.ok());
  CHECK(load.bytes == fs::file_size(cache));
  CHECK(loaded.status.ok());

  // Everything stored comes back: writing the loaded fabric gives the same file.
  const std::string again = p.dir + "/again.tscache";
  REQUIRE(writePreparedCache(again, key, loaded).ok());
  CHECK(test::slurp(again) == test::slurp(cache));

  // The plan's own drape and a quarter turn (exact in floating point).
  FrameReference reference;
  REQUIRE(readFrameReference(p.garment, reference).ok());
  FrameDrape same, turned;
  REQUIRE(readFrame(p.garment, reference, same).ok());
  turned = same;
  turned.path = p.dir + "/turned.obj";
  for (auto& v : turned.positions) v = Vec3d(-v[1], v[0], v[2]);
  for (const FrameDrape* frame : {&same, &turned}) {
    CAPTURE(frame->path);
    const LiftedFrame a = liftFrame(p.job, p.fabric, *frame, p.options);
    const LiftedFrame b = liftFrame(p.job, loaded, *frame, p.options);
    REQUIRE(a.status.ok());
    REQUIRE(b.status.ok());
    const std::string da = p.dir + "/fresh", db = p.dir + "/cached";
    REQUIRE(writeApplyOutputs(da, p.job, p.fabric, a.lifted, {}, true, frame->path).ok());
    REQUIRE(writeApplyOutputs(db, p.job, loaded, b.lifted, {}, true, frame->path).ok());
    for (const char* file : kFrameOutputs) {
      CAPTURE(file);
      const std::string bytes = test::slurp(da + "/" + file);
      CHECK_FALSE(bytes.empty());
      CHECK(test::slurp(db + "/" + file) == bytes);
    }
    CHECK(test::slurp(db + "/threads_tubes.ply") == test::slurp(da + "/threads_tubes.ply"));
    CHECK(reportWithoutTimes(db + "/report.json") == reportWithoutTimes(da + "/report.json"));
  }
}

TEST_CASE("prepared cache: another plan, garment file, option or tool makes it stale, threads do not",
          "[pipeline][frames][cache]") {
  Prepared p = prepareFixture("cache_stale", 0.3);
  const std::string& cache = p.cache;
  const PreparedCacheKey& key = p.key;
  auto expectStale = [&](const PreparedCacheKey& now, const std::string& reason) {
    PreparedFabric out;
    const CacheLoad load = readPreparedCache(cache, now, out);
    CHECK(load.state == CacheState::Stale);
    CHECK(load.reason == reason);
    CHECK(out.garment.pieces.empty());  // untouched
  };

  SECTION("a byte of the plan") {
    const std::string text = test::slurp(p.plan);
    test::writeText(p.plan, text + "\n");
    expectStale(keyOf(p, p.options), "plan changed");
    test::writeText(p.plan, text);
    PreparedFabric out;
    CHECK(readPreparedCache(cache, keyOf(p, p.options), out).ok());
  }
  SECTION("the garment file") {
    test::writeText(p.garment, test::slurp(p.garment) + "# touched\n");
    expectStale(keyOf(p, p.options), "garment file changed");
  }
  SECTION("an option of the 2D work") {
    ApplyOptions other = p.options;
    other.allowance.freeEdgeWidth = 2;
    expectStale(keyOf(p, other), "options changed");
    other = p.options;
    other.refineSupports = false;
    expectStale(keyOf(p, other), "options changed");
    other = p.options;
    other.supportEdgeLength = 3;
    expectStale(keyOf(p, other), "options changed");
  }
  SECTION("the tool") {
    PreparedCacheKey other = key;
    other.tool += "x";
    expectStale(other, "tool changed (trueseams version or build, or seam/stitch tables)");
  }
  SECTION("the job's resolution or a thickness changed in memory after loading (a caller's override)") {
    Prepared q = p;
    q.job.plan.resolution *= 2;
    expectStale(keyOf(q, p.options), "options changed");
    q = p;
    q.job.plan.fabrics.front().thickness += 0.1;
    expectStale(keyOf(q, p.options), "options changed");
  }
  SECTION("not the thread count, the node budget, the lift's options or who watches the progress") {
    ApplyOptions other = p.options;
    other.threads = 1;
    other.maxFabricNodes = 1e9;
    other.normals.tolerance *= 2;
    other.onProgress = [](const Progress&) {};
    CHECK(keyOf(p, other) == key);
  }
  SECTION("the build is the file this code runs from, named in the key") {
    CHECK(key.tool.find("; build fnv1a64:") != std::string::npos);
  }
}

TEST_CASE("prepareCached prepares and keeps the 2D work, then reads it back, a changed input rebuilds it",
          "[pipeline][frames][cache]") {
  Prepared p = prepareFixture("cache_prepared", 0.3);
  const std::string cache = p.dir + "/again/prepared.tscache";
  const CachedPreparation first = prepareCached(p.job, p.options, cache);
  REQUIRE(first.prepared.status.ok());
  CHECK(first.checked);
  CHECK_FALSE(first.used);
  CHECK(first.load.state == CacheState::Missing);
  CHECK(first.written.ok());
  REQUIRE(fs::exists(cache));
  // The fresh result is prepareFabric's.
  REQUIRE(first.prepared.nodes.size() == p.fabric.nodes.size());
  CHECK(first.prepared.fabric.front().positions == p.fabric.fabric.front().positions);

  const CachedPreparation second = prepareCached(p.job, p.options, cache);
  REQUIRE(second.prepared.status.ok());
  CHECK(second.used);
  CHECK(second.prepared.fabric.front().positions == p.fabric.fabric.front().positions);
  CHECK(second.prepared.fabric.front().height == p.fabric.fabric.front().height);
  // Lifting what was read gives the fresh lift.
  const LiftedFabric a = liftFabric(first.prepared, p.options), b = liftFabric(second.prepared, p.options);
  REQUIRE(a.status.ok());
  REQUIRE(b.status.ok());
  CHECK(a.positions == b.positions);

  // An override after loading: not reused, rebuilt and kept.
  Job thicker = p.job;
  for (Fabric& f : thicker.plan.fabrics) f.thickness *= 2;
  const CachedPreparation third = prepareCached(thicker, p.options, cache);
  REQUIRE(third.prepared.status.ok());
  CHECK_FALSE(third.used);
  CHECK(third.load.state == CacheState::Stale);
  CHECK(third.written.ok());
  CHECK(prepareCached(thicker, p.options, cache).used);

  // No path: prepareFabric only, nothing read or written.
  const CachedPreparation none = prepareCached(p.job, p.options, "");
  CHECK(none.prepared.status.ok());
  CHECK_FALSE(none.checked);
  CHECK_FALSE(none.used);

  // A plan that cannot be read: its status, nothing prepared.
  Job gone = p.job;
  gone.plan.path = p.dir + "/no_such_plan.json";
  const CachedPreparation missing = prepareCached(gone, p.options, cache);
  CHECK(missing.prepared.status.code == ExitCode::BadInput);
  CHECK(missing.prepared.status.message.find("no_such_plan.json") != std::string::npos);
  CHECK_FALSE(missing.checked);
}

TEST_CASE("prepared cache: a truncated, flipped or foreign file is reported, never loaded and never a crash",
          "[pipeline][frames][cache]") {
  // Small (2.5 MB of cache): every case below writes and reads the whole file.
  Prepared p = prepareFixture("cache_corrupt", 0.3);
  const std::string& cache = p.cache;
  const PreparedCacheKey& key = p.key;
  const std::string good = test::slurp(cache);
  const size_t start = payloadStart(good);
  REQUIRE(start < good.size());
  auto load = [&](const std::string& bytes) {
    test::writeText(cache, bytes);
    PreparedFabric out;
    const CacheLoad r = readPreparedCache(cache, key, out);
    if (!r.ok()) CHECK(out.garment.pieces.empty());
    return r;
  };

  {
    PreparedFabric out;
    CHECK(readPreparedCache(p.dir + "/none.tscache", key, out).state == CacheState::Missing);
  }
  for (size_t size : {size_t(0), size_t(5), size_t(8), size_t(20), start - 1, start, start + 10, good.size() / 2, good.size() - 1}) {
    CAPTURE(size);
    const CacheLoad r = load(good.substr(0, size));
    CHECK(r.state == CacheState::Corrupt);
    CHECK_FALSE(r.reason.empty());
  }
  CHECK(load(good + "x").state == CacheState::Corrupt);
  for (size_t at : {start, start + 1, (start + good.size()) / 2, good.size() - 1}) {
    CAPTURE(at);
    std::string bytes = good;
    bytes[at] ^= 0x10;
    const CacheLoad r = load(bytes);
    CHECK(r.state == CacheState::Corrupt);
    CHECK(r.reason == "payload checksum mismatch");
  }
  // Bytes all over the header (every one of the fixed fields, every fifth of the key's
  // strings): some other state, never a load.
  for (size_t at = 0; at < start; at += at < 24 || at + 24 >= start ? 1 : 5) {
    std::string bytes = good;
    bytes[at] ^= 0x01;
    if (load(bytes).ok()) FAIL("loaded with header byte " << at << " flipped");
  }
  {
    std::string bytes = good;
    bytes[8] ^= 0x7f;  // the format version
    CHECK(load(bytes).state == CacheState::WrongVersion);
  }
  CHECK(load("not a cache at all, just text\n").state == CacheState::Corrupt);

  // Behind a forged checksum: a count past the end fails at once (the payload opens with
  // the piece count), and bytes changed anywhere load or are refused, never crash.
  {
    std::string bytes = good;
    std::memset(&bytes[start], 0xff, 8);
    const CacheLoad r = load(forgeChecksum(bytes));
    CHECK(r.state == CacheState::Corrupt);
    CHECK(r.reason.find("runs past the end") != std::string::npos);
  }
  const size_t payload = good.size() - start;
  for (size_t k = 0; k < 48; ++k) {
    std::string bytes = good;
    const size_t at = start + (k * 7919 * 104729) % payload;
    bytes[at] ^= static_cast<char>(1u << (k % 8));
    const CacheLoad r = load(forgeChecksum(bytes));
    CHECK((r.state == CacheState::Ok || r.state == CacheState::Corrupt));
  }

  // A whole file again loads.
  CHECK(load(good).ok());
}

TEST_CASE("apply --frames keeps the 2D work in OUTDIR/prepared.tscache and reuses it", "[pipeline][cli][frames][cache]") {
  const std::string dir = test::tempFolder("cache_cli");
  REQUIRE(test::runCli("fixture two_panels --shape cylinder --scale 0.3 -o " + dir).exitCode == 0);
  fs::create_directories(dir + "/frames");
  fs::copy_file(dir + "/two_panels.obj", dir + "/frames/f0.obj");
  const std::string apply = "apply " + dir + "/two_panels.json --frames '" + dir + "/frames/*.obj' ";
  const std::string cache = dir + "/out/prepared.tscache";

  const auto first = test::runCli(apply + "-o " + dir + "/out");
  INFO(first.out << first.err);
  REQUIRE(first.exitCode == 0);
  CHECK(first.out.find("cache missing: " + cache) != std::string::npos);
  REQUIRE(fs::exists(cache));
  const std::string firstPly = test::slurp(dir + "/out/f0/fabric.ply");

  const auto second = test::runCli(apply + "-o " + dir + "/out");
  INFO(second.out << second.err);
  REQUIRE(second.exitCode == 0);
  CHECK(second.out.find("cache used: " + cache) != std::string::npos);
  CHECK(test::slurp(dir + "/out/f0/fabric.ply") == firstPly);
  for (const char* file : kFrameOutputs) CHECK_FALSE(test::slurp(dir + "/out/f0/" + file).empty());

  const auto other = test::runCli(apply + "--free-edge 2 -o " + dir + "/out");
  REQUIRE(other.exitCode == 0);
  CHECK(other.out.find("cache stale: " + cache + ": options changed; preparing and rebuilding it") != std::string::npos);

  test::writeText(cache, test::slurp(cache).substr(0, 100));
  const auto truncated = test::runCli(apply + "--free-edge 2 -o " + dir + "/out");
  REQUIRE(truncated.exitCode == 0);
  CHECK(truncated.out.find("cache corrupt: " + cache) != std::string::npos);
  const auto rebuilt = test::runCli(apply + "--free-edge 2 -o " + dir + "/out");
  REQUIRE(rebuilt.exitCode == 0);
  CHECK(rebuilt.out.find("cache used: " + cache) != std::string::npos);

  const auto moved = test::runCli(apply + "--cache " + dir + "/elsewhere.tscache -o " + dir + "/out2");
  REQUIRE(moved.exitCode == 0);
  CHECK(fs::exists(dir + "/elsewhere.tscache"));
  CHECK_FALSE(fs::exists(dir + "/out2/prepared.tscache"));
  const auto off = test::runCli(apply + "--no-cache -o " + dir + "/out3");
  REQUIRE(off.exitCode == 0);
  CHECK(off.out.find("cache not used (--no-cache)") != std::string::npos);
  CHECK_FALSE(fs::exists(dir + "/out3/prepared.tscache"));
  CHECK(test::slurp(dir + "/out3/f0/fabric.ply") == firstPly);

  const auto plain = test::runCli("apply " + dir + "/two_panels.json --no-cache -o " + dir + "/out4");
  CHECK(plain.exitCode == 2);
  CHECK(plain.err.find("--frames") != std::string::npos);
}
