#pragma once
// The list of garments `trueseams batch` sews (docs/batch.md), and which of them one shard
// of a scheduler's array job takes. Everything here depends on the manifest alone, never
// on the shard or the machine, so every shard of an array agrees on each job's index and
// output folder.
#include <string>
#include <string_view>
#include <vector>

#include "trueseams/util/status.h"

namespace trueseams {

/// One garment of a batch: its plan and the folder its apply outputs go to.
struct BatchJob {
  int index = 0;             ///< 0-based position in the manifest: decides the shard
  std::string planAsListed;  ///< the plan path as the manifest writes it (messages, naming)
  std::string plan;          ///< resolved against the manifest's folder
  std::string output;        ///< resolved output folder
  std::string where;         ///< "line 7" or "/jobs/3": where the manifest lists it
};

struct BatchManifest {
  std::string path;  ///< the manifest file
  std::vector<BatchJob> jobs;
};

struct BatchManifestResult {
  BatchManifest manifest;  ///< valid when status.ok()
  Status status;           ///< BadInput, "manifest: line 3: what was expected"
};

/// Reads a manifest: plain text, one plan path a line (blank lines and lines starting with
/// '#' ignored), or JSON {"format": "trueseams-batch/1", "jobs": [{"plan", "output"?}]}
/// (told apart by a first non-blank '{'). Plan paths are relative to the manifest's folder;
/// outputs relative to `outRoot`, by default `outRoot`/<plan stem>, or, for a stem the
/// manifest names more than once, <stem>-<8 hex digits of the plan path as listed> (stable
/// when lines are added or moved). Refuses an empty manifest and two jobs with one output.
BatchManifestResult readBatchManifest(const std::string& path, const std::string& outRoot);

/// Same, from text already in memory; `path` names the manifest in messages and its folder
/// anchors relative plan paths.
BatchManifestResult parseBatchManifest(std::string_view text, const std::string& path, const std::string& outRoot);

/// Shard `index` of `count`: takes job k iff k mod count == index, so shards are disjoint,
/// cover the manifest, and differ in size by at most one job.
struct Shard {
  int index = 0;
  int count = 1;
  bool contains(int jobIndex) const { return jobIndex % count == index; }
};

struct ShardParseResult {
  Shard shard;
  Status status;  ///< BadInput, one line, on anything but "I/N" with 0 <= I < N
};

/// Parses "I/N" (decimal, 0 <= I < N, N >= 1).
ShardParseResult parseShard(std::string_view text);

}  // namespace trueseams
