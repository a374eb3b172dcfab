// `trueseams batch` as a scheduler runs it: shards, reruns, kills, failing jobs.
#include <catch2/catch.hpp>

#include <chrono>
#include <filesystem>
#include <map>
#include <set>
#include <signal.h>
#include <thread>

#include <nlohmann/json.hpp>

#include "apps/cli_runner.h"

using namespace trueseams::test;
namespace fs = std::filesystem;

namespace {

// Six small garments, two pairs of them sharing a plan stem, at a coarse 2 mm resolution
// (about 0.35 s each), listed in DIR/m.txt with a comment and a blank line.
std::vector<std::string> makeDataset(const std::string& dir) {
  const std::vector<std::pair<std::string, std::string>> garments = {
      {"a", "two_panels"}, {"b", "two_panels --shape cylinder"}, {"t", "t_shape"},
      {"u", "tube"},       {"v", "asymmetric_curved"},           {"c", "t_shape --shape sphere-cap"}};
  std::vector<std::string> plans;
  std::string manifest = "# six garments\n\n";
  for (const auto& [folder, args] : garments) {
    const std::string name = args.substr(0, args.find(' '));
    const auto r = runCli("fixture " + args + " -o " + dir + "/" + folder);
    REQUIRE(r.exitCode == 0);
    const std::string plan = dir + "/" + folder + "/" + name + ".json";
    auto j = nlohmann::json::parse(slurp(plan));
    j["resolution"] = 2.0;
    writeText(plan, j.dump(2));
    plans.push_back(folder + "/" + name + ".json");
    manifest += plans.back() + "\n";
  }
  writeText(dir + "/m.txt", manifest);
  return plans;
}

nlohmann::json summary(const std::string& outRoot, int i, int n) {
  const std::string text = slurp(outRoot + "/batch-summary-" + std::to_string(i) + "-of-" + std::to_string(n) + ".json");
  REQUIRE_FALSE(text.empty());
  return nlohmann::json::parse(text);
}

std::map<int, std::string> outputsByIndex(const nlohmann::json& s) {
  std::map<int, std::string> m;
  for (const auto& j : s["jobs"]) m[j["index"].get<int>()] = j["output"].get<std::string>();
  return m;
}

std::set<std::string> hiddenLeftovers(const std::string& dir) {
  std::set<std::string> found;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    const std::string n = e.path().filename().string();
    if (n.find(".partial-") != std::string::npos || n.find(".old-") != std::string::npos) found.insert(e.path().string());
  }
  return found;
}

}  // namespace

TEST_CASE("batch: three shards together are one unsharded run, byte for byte, and disjoint", "[batch]") {
  const std::string dir = tempFolder("batch_shards");
  const auto plans = makeDataset(dir);
  const auto all = runCli("batch " + dir + "/m.txt -o " + dir + "/all");
  INFO(all.out << all.err);
  REQUIRE(all.exitCode == 0);
  const auto s = summary(dir + "/all", 0, 1);
  CHECK(s["counts"]["done"] == 6);
  CHECK(s["counts"]["failed"] == 0);
  const auto allOutputs = outputsByIndex(s);
  REQUIRE(allOutputs.size() == 6);
  CHECK(std::set<std::string>{} == hiddenLeftovers(dir + "/all"));

  // The three shards at once into one output root, as GNU parallel starts them.
  std::string cmd = "(";
  for (int i = 0; i < 3; ++i)
    cmd += "{ " + std::string(TRUESEAMS_CLI) + " batch " + dir + "/m.txt --shard " + std::to_string(i) + "/3 -o " + dir +
           "/sharded >" + dir + "/log" + std::to_string(i) + " 2>&1; echo $? >" + dir + "/rc" + std::to_string(i) + "; } & ";
  REQUIRE(std::system((cmd + "wait) </dev/null").c_str()) == 0);
  std::set<int> seen;
  for (int i = 0; i < 3; ++i) {
    INFO(slurp(dir + "/log" + std::to_string(i)));
    REQUIRE(slurp(dir + "/rc" + std::to_string(i)) == "0\n");
    const auto ss = summary(dir + "/sharded", i, 3);
    CHECK(ss["counts"]["shard_jobs"] == 2);
    for (const auto& j : ss["jobs"]) {
      const int k = j["index"];
      CHECK(k % 3 == i);
      CHECK(seen.insert(k).second);  // no job in two shards
      CHECK(j["state"] == "done");
    }
  }
  CHECK(seen.size() == 6);

  // Same folder names, same bytes; a stem listed twice got two folders.
  std::set<std::string> names;
  for (const auto& [k, out] : allOutputs) {
    const std::string name = fs::path(out).filename().string();
    names.insert(name);
    INFO(name);
    for (const char* f : {"fabric.ply", "fabric.obj", "rest_angles.txt"}) {
      const std::string a = slurp(out + "/" + f), b = slurp(dir + "/sharded/" + name + "/" + f);
      CHECK(a.size() > 1000);
      CHECK(a == b);
    }
    CHECK(fs::exists(out + "/.trueseams-done"));
  }
  CHECK(names.size() == 6);
  CHECK(names.count("tube") == 1);
  CHECK(names.count("two_panels") == 0);  // repeated stem: both got a suffix

  // Each job is exactly `trueseams apply` of its plan.
  const auto direct = runCli("apply " + dir + "/" + plans[1] + " -o " + dir + "/direct");
  REQUIRE(direct.exitCode == 0);
  CHECK(slurp(dir + "/direct/fabric.ply") == slurp(allOutputs.at(1) + "/fabric.ply"));
}

TEST_CASE("batch: a rerun skips what is done and redoes stale and interrupted jobs only", "[batch]") {
  const std::string dir = tempFolder("batch_resume");
  const auto plans = makeDataset(dir);
  const std::string out = dir + "/out";
  REQUIRE(runCli("batch " + dir + "/m.txt -o " + out).exitCode == 0);
  const auto outputs = outputsByIndex(summary(out, 0, 1));
  std::map<int, fs::file_time_type> mtime;
  for (const auto& [k, o] : outputs) mtime[k] = fs::last_write_time(o + "/fabric.ply");
  const std::string oldPly1 = slurp(outputs.at(1) + "/fabric.ply");

  // Job 1: its plan changed since (a finer resolution), so its marker is stale.
  auto p1 = nlohmann::json::parse(slurp(dir + "/" + plans[1]));
  p1["resolution"] = 3.0;
  writeText(dir + "/" + plans[1], p1.dump(2));
  // Job 3: a run was killed while writing it: no output, a half-written partial folder.
  const fs::path o3(outputs.at(3));
  fs::remove_all(o3);
  const fs::path partial = o3.parent_path() / ("." + o3.filename().string() + ".partial-elsewhere-123");
  fs::create_directories(partial);
  writeText((partial / "fabric.ply").string(), "ply\nformat binary_little_endian 1.0\n");
  writeText((partial / ".trueseams-done").string(), "{\"format\": \"trueseams-batch-done/1\"");
  // Job 4: its plan is as it was, but the garment mesh it names was re-exported since.
  const std::string mesh4 = (fs::path(dir) / plans[4]).replace_extension(".obj").string();
  REQUIRE(fs::exists(mesh4));
  writeText(mesh4, slurp(mesh4) + "# re-exported\n");

  const auto r = runCli("batch " + dir + "/m.txt -o " + out);
  INFO(r.out << r.err);
  REQUIRE(r.exitCode == 0);
  const auto s = summary(out, 0, 1);
  CHECK(s["counts"]["done"] == 3);
  CHECK(s["counts"]["skipped"] == 3);
  for (const auto& j : s["jobs"]) {
    const int k = j["index"];
    INFO(k);
    const bool redo = k == 1 || k == 3 || k == 4;
    CHECK(j["state"] == (redo ? "done" : "skipped"));
    if (!redo) CHECK(fs::last_write_time(outputs.at(k) + "/fabric.ply") == mtime[k]);
  }
  CHECK(r.out.find("skipped 0 " + plans[0]) != std::string::npos);
  CHECK(r.out.find("done 1 " + plans[1]) != std::string::npos);
  CHECK(slurp(outputs.at(1) + "/fabric.ply") != oldPly1);
  CHECK(slurp(outputs.at(3) + "/fabric.ply").size() > 1000);
  CHECK(std::set<std::string>{} == hiddenLeftovers(out));

  // Nothing changed since: everything is skipped.
  REQUIRE(runCli("batch " + dir + "/m.txt -o " + out).exitCode == 0);
  CHECK(summary(out, 0, 1)["counts"]["skipped"] == 6);
}

TEST_CASE("batch: killed mid-run, it leaves only whole outputs, and the rerun finishes the rest", "[batch]") {
  const std::string dir = tempFolder("batch_kill");
  makeDataset(dir);
  const std::string out = dir + "/out";
  const std::string pidFile = dir + "/pid";
  REQUIRE(std::system((std::string(TRUESEAMS_CLI) + " batch " + dir + "/m.txt -o " + out + " >" + dir +
                       "/log 2>&1 </dev/null & echo $! >" + pidFile)
                          .c_str()) == 0);
  const pid_t pid = std::stoi(slurp(pidFile));
  // Kill it hard as soon as the first job is in place, while the second is being sewn.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  bool first = false;
  while (!first && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    std::error_code ec;
    for (fs::directory_iterator it(out, ec), end; !ec && it != end; it.increment(ec))
      first |= it->is_directory() && it->path().filename().string()[0] != '.';
  }
  REQUIRE(first);
  ::kill(pid, SIGKILL);
  std::this_thread::sleep_for(std::chrono::milliseconds(200));  // the shell reaps it

  int whole = 0;
  for (const auto& e : fs::directory_iterator(out)) {
    if (!e.is_directory() || e.path().filename().string()[0] == '.') continue;
    INFO(e.path());
    CHECK(fs::exists(e.path() / ".trueseams-done"));
    CHECK(slurp((e.path() / "fabric.ply").string()).size() > 1000);
    ++whole;
  }
  CHECK(whole >= 1);
  CHECK_FALSE(fs::exists(out + "/batch-summary-0-of-1.json"));

  const auto r = runCli("batch " + dir + "/m.txt -o " + out);
  INFO(r.out << r.err);
  REQUIRE(r.exitCode == 0);
  const auto s = summary(out, 0, 1);
  CHECK(s["counts"]["skipped"] == whole);
  CHECK(s["counts"]["done"] == 6 - whole);
  CHECK(std::set<std::string>{} == hiddenLeftovers(out));
}

TEST_CASE("batch: failing jobs are listed with their message, the others complete, exit 1", "[batch]") {
  const std::string dir = tempFolder("batch_fail");
  const auto plans = makeDataset(dir);
  auto bad = nlohmann::json::parse(slurp(dir + "/" + plans[0]));
  bad["garment"]["mesh"] = "no_such_mesh.obj";
  writeText(dir + "/bad.json", bad.dump(2));
  fs::create_directories(dir + "/out/in_the_way");
  writeText(dir + "/out/in_the_way/notes.txt", "mine");
  nlohmann::json m = {{"format", "trueseams-batch/1"},
                      {"jobs",
                       {{{"plan", plans[2]}, {"output", "t"}},
                        {{"plan", "bad.json"}},
                        {{"plan", "missing.json"}},
                        {{"plan", plans[3]}, {"output", "in_the_way"}},
                        {{"plan", plans[4]}}}}};
  writeText(dir + "/m.json", m.dump(2));

  for (int round = 0; round < 2; ++round) {
    INFO("round " << round);
    const auto r = runCli("batch " + dir + "/m.json -o " + dir + "/out");
    INFO(r.out << r.err);
    CHECK(r.exitCode == 1);
    CHECK(r.out.find("failed 1 bad.json: ") != std::string::npos);
    CHECK(r.out.find("no_such_mesh.obj") != std::string::npos);
    CHECK(r.out.find("failed 2 missing.json: ") != std::string::npos);
    CHECK(r.out.find("failed 3 " + plans[3] + ": ") != std::string::npos);
    const auto s = summary(dir + "/out", 0, 1);
    CHECK(s["counts"]["failed"] == 3);
    CHECK(s["counts"][round == 0 ? "done" : "skipped"] == 2);
    for (const auto& j : s["jobs"]) {
      if (j["state"] != "failed") continue;
      CHECK(j["exit_code"] == 2);
      CHECK(j["error"].get<std::string>().find('\n') == std::string::npos);
    }
    CHECK(s["jobs"][1]["error"].get<std::string>().find("no_such_mesh.obj") != std::string::npos);
    CHECK(fs::exists(dir + "/out/t/fabric.ply"));
    CHECK(fs::exists(dir + "/out/asymmetric_curved/fabric.ply"));
    CHECK_FALSE(fs::exists(dir + "/out/bad"));
    CHECK_FALSE(fs::exists(dir + "/out/missing"));
    CHECK(slurp(dir + "/out/in_the_way/notes.txt") == "mine");  // never deleted
    CHECK_FALSE(fs::exists(dir + "/out/in_the_way/fabric.ply"));
    CHECK(std::set<std::string>{} == hiddenLeftovers(dir + "/out"));
  }
}

TEST_CASE("batch: bad --shard values and bad manifests are refused with one line, exit 2", "[batch]") {
  const std::string dir = tempFolder("batch_args");
  writeText(dir + "/m.txt", "a.json\n");
  writeText(dir + "/empty.txt", "# nothing yet\n\n");
  writeText(dir + "/twice.txt", "a.json\n./a.json\n");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"m.txt --shard 3/3", "--shard"},     {"m.txt --shard=-1/3", "--shard"}, {"m.txt --shard 1", "--shard"},
      {"m.txt --shard a/b", "--shard"},     {"m.txt --shard 0/0", "--shard"},  {"m.txt --shard 1/2/3", "--shard"},
      {"nowhere.txt", "nowhere.txt"},       {"empty.txt", "lists no plans"},   {"twice.txt", "line 2"}};
  for (const auto& [args, expect] : cases) {
    INFO(args);
    const auto r = runCli("batch " + dir + "/" + args + " -o " + dir + "/out");
    CHECK(r.exitCode == 2);
    CHECK(r.err.find(expect) != std::string::npos);
    CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
    CHECK_FALSE(fs::exists(dir + "/out"));
  }
}

TEST_CASE("batch: the apply's flags mean what they mean for apply, and changing them redoes the jobs", "[batch]") {
  const std::string dir = tempFolder("batch_flags");
  const auto plans = makeDataset(dir);
  writeText(dir + "/two.txt", plans[2] + "\n" + plans[3] + "\n");
  const std::string out = dir + "/out";
  const auto states = [&](const std::string& flags) {
    const auto r = runCli("batch " + dir + "/two.txt -o " + out + " " + flags);
    INFO(r.out << r.err);
    CHECK(r.exitCode == 0);
    const auto s = summary(out, 0, 1);
    return std::make_pair(s["counts"]["done"].get<int>(), s["counts"]["skipped"].get<int>());
  };
  CHECK(states("") == std::make_pair(2, 0));
  CHECK(states("--free-edge 4") == std::make_pair(2, 0));
  CHECK(states("--free-edge 4") == std::make_pair(0, 2));
  CHECK(states("--free-edge 4 --max-nodes 1e7") == std::make_pair(0, 2));  // a budget changes no output
  REQUIRE(runCli("apply " + dir + "/" + plans[2] + " --free-edge 4 -o " + dir + "/direct").exitCode == 0);
  CHECK(slurp(dir + "/direct/fabric.ply") == slurp(out + "/t_shape/fabric.ply"));
  // A budget too small refuses each job as apply does (exit 2 each), and the shard exits 1.
  const auto r = runCli("batch " + dir + "/two.txt -o " + dir + "/small --max-nodes 10");
  CHECK(r.exitCode == 1);
  CHECK(summary(dir + "/small", 0, 1)["jobs"][0]["exit_code"] == 2);
  CHECK(r.out.find("failed 0 " + plans[2] + ": ") != std::string::npos);
  CHECK(runCli("batch " + dir + "/two.txt --free-edge=-1").exitCode == 2);
}

TEST_CASE("batch: the user's seam or stitch tables changing redoes the jobs, the same tables skip them", "[batch]") {
  const std::string dir = tempFolder("batch_tables");
  makeDataset(dir);
  const std::string out = dir + "/out";
  REQUIRE(runCli("batch " + dir + "/m.txt -o " + out).exitCode == 0);
  // A user's table with one stitch type of their own (the shipped 301, renumbered): no
  // plan uses it, yet the outputs were made by a tool that did not have it.
  auto shipped = nlohmann::json::parse(slurp(std::string(TRUESEAMS_DATA_DIR) + "/stitch_types/iso4915.json"));
  REQUIRE(shipped["types"].is_array());
  nlohmann::json mine = shipped;
  mine["types"] = nlohmann::json::array();
  for (const auto& t : shipped["types"])
    if (t["code"] == 301) mine["types"].push_back(t);
  REQUIRE(mine["types"].size() == 1);
  mine["types"][0]["code"] = 398;
  writeText(dir + "/mine.json", mine.dump(2));
  const std::string withTable = "env TRUESEAMS_STITCH_TYPES=" + dir + "/mine.json " TRUESEAMS_CLI;
  auto r = runTool(withTable, "batch " + dir + "/m.txt -o " + out);
  INFO(r.out << r.err);
  REQUIRE(r.exitCode == 0);
  CHECK(summary(out, 0, 1)["counts"]["done"] == 6);
  r = runTool(withTable, "batch " + dir + "/m.txt -o " + out);
  REQUIRE(r.exitCode == 0);
  CHECK(summary(out, 0, 1)["counts"]["skipped"] == 6);
  // The table edited: redone again.
  mine["types"][0]["name"] = "lockstitch, mine";
  writeText(dir + "/mine.json", mine.dump(2));
  r = runTool(withTable, "batch " + dir + "/m.txt -o " + out);
  REQUIRE(r.exitCode == 0);
  CHECK(summary(out, 0, 1)["counts"]["done"] == 6);
}
