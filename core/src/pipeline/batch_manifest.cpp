#include "trueseams/pipeline/batch_manifest.h"

#include <cctype>
#include <charconv>
#include <filesystem>
#include <map>

#include <nlohmann/json.hpp>

#include "trueseams/util/atomic_file.h"
#include "trueseams/util/content_hash.h"

namespace trueseams {
namespace {

namespace fs = std::filesystem;

std::string_view trimmed(std::string_view s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.remove_prefix(1);
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.remove_suffix(1);
  return s;
}

// Relative paths stay relative to their anchor; lexically_normal so "a/./b" and "a/b"
// count as one output when checking for two jobs writing one folder.
std::string anchored(const fs::path& anchor, const std::string& p) {
  const fs::path path(p);
  return (path.is_absolute() ? path : anchor / path).lexically_normal().string();
}

BatchManifestResult failure(const std::string& path, const std::string& where, const std::string& what) {
  BatchManifestResult r;
  r.status = Status::failure(ExitCode::BadInput, formatLocated(path, where, what));
  return r;
}

struct Listed {
  std::string plan, output, where;
};

// Lines of a text manifest, or jobs of a JSON one, as written.
BatchManifestResult listJobs(std::string_view text, const std::string& path, std::vector<Listed>& listed) {
  if (trimmed(text).substr(0, 1) != "{") {
    int line = 0;
    while (!text.empty()) {
      const size_t nl = text.find('\n');
      const std::string_view raw = text.substr(0, nl);
      text = nl == std::string_view::npos ? std::string_view{} : text.substr(nl + 1);
      ++line;
      const std::string_view s = trimmed(raw);
      if (s.empty() || s.front() == '#') continue;
      listed.push_back({std::string(s), "", "line " + std::to_string(line)});
    }
    return {};
  }
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    return failure(path, "", std::string("not valid JSON: ") + e.what());
  }
  if (!j.is_object()) return failure(path, "", "expected an object");
  for (const auto& [key, value] : j.items())
    if (key != "format" && key != "jobs" && key != "comment") return failure(path, "/" + key, "unknown key");
  if (!j.contains("format") || j["format"] != "trueseams-batch/1")
    return failure(path, "/format", "expected \"trueseams-batch/1\"");
  if (!j.contains("jobs") || !j["jobs"].is_array()) return failure(path, "/jobs", "expected an array of jobs");
  for (size_t i = 0; i < j["jobs"].size(); ++i) {
    const auto& job = j["jobs"][i];
    const std::string where = "/jobs/" + std::to_string(i);
    if (!job.is_object()) return failure(path, where, "expected an object {\"plan\": ..., \"output\": ...}");
    Listed l{"", "", where};
    for (const auto& [key, value] : job.items()) {
      if (key != "plan" && key != "output" && key != "comment") return failure(path, where + "/" + key, "unknown key");
      if (key == "comment") continue;
      if (!value.is_string() || trimmed(value.get<std::string>()).empty())
        return failure(path, where + "/" + key, "expected a non-empty path");
      (key == "plan" ? l.plan : l.output) = value.get<std::string>();
    }
    if (l.plan.empty()) return failure(path, where + "/plan", "required");
    listed.push_back(l);
  }
  return {};
}

}  // namespace

BatchManifestResult parseBatchManifest(std::string_view text, const std::string& path, const std::string& outRoot) {
  std::vector<Listed> listed;
  BatchManifestResult r = listJobs(text, path, listed);
  if (!r.status.ok()) return r;
  if (listed.empty()) return failure(path, "", "lists no plans");

  std::map<std::string, int> stemCount;
  std::map<std::string, std::string> planOwner;  // resolved plan -> where it was first listed
  for (const auto& l : listed) ++stemCount[fs::path(l.plan).stem().string()];
  const fs::path planAnchor = fs::path(path).parent_path();
  const fs::path outAnchor = outRoot.empty() ? fs::path(".") : fs::path(outRoot);
  std::map<std::string, std::string> outputOwner;  // output folder -> where it was listed
  r.manifest.path = path;
  for (size_t k = 0; k < listed.size(); ++k) {
    const Listed& l = listed[k];
    BatchJob job;
    job.index = static_cast<int>(k);
    job.planAsListed = l.plan;
    job.plan = anchored(planAnchor, l.plan);
    job.where = l.where;
    const auto [first, newPlan] = planOwner.emplace(job.plan, l.where);
    if (!newPlan) return failure(path, l.where, "lists the plan " + job.plan + " again (first at " + first->second + ")");
    std::string name = l.output;
    if (name.empty()) {
      // Repeated stems (shirt.json in two folders) take a hash of the path as listed, not
      // the job's index, so adding or moving a line does not rename every output after it.
      const std::string stem = fs::path(l.plan).stem().string();
      const std::string listedPath = fs::path(l.plan).lexically_normal().string();
      name = stemCount[stem] == 1 ? stem : stem + "-" + hex64(fnv1a64(listedPath)).substr(0, 8);
    }
    job.output = anchored(outAnchor, name);
    const auto [it, fresh] = outputOwner.emplace(job.output, l.where);
    if (!fresh)
      return failure(path, l.where, "writes the same output folder " + job.output + " as " + it->second);
    r.manifest.jobs.push_back(job);
  }
  return r;
}

BatchManifestResult readBatchManifest(const std::string& path, const std::string& outRoot) {
  std::string text;
  Status st = readFileToString(path, text);
  if (!st.ok()) return {{}, st};
  return parseBatchManifest(text, path, outRoot);
}

ShardParseResult parseShard(std::string_view text) {
  ShardParseResult r;
  const auto bad = [&] {
    r.status = Status::failure(ExitCode::BadInput, "--shard: expected I/N with 0 <= I < N, such as 0/4 (got \"" +
                                                       std::string(text) + "\")");
    return r;
  };
  const size_t slash = text.find('/');
  if (slash == std::string_view::npos) return bad();
  const auto number = [](std::string_view s, int& v) {
    if (s.empty() || s.size() > 9) return false;  // at most 9 digits: no overflow of int
    for (char c : s)
      if (!std::isdigit(static_cast<unsigned char>(c))) return false;
    return std::from_chars(s.data(), s.data() + s.size(), v).ec == std::errc{};
  };
  if (!number(text.substr(0, slash), r.shard.index) || !number(text.substr(slash + 1), r.shard.count)) return bad();
  if (r.shard.count < 1 || r.shard.index >= r.shard.count) return bad();
  return r;
}

}  // namespace trueseams
