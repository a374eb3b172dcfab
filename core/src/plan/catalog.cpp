#include "trueseams/plan/catalog.h"

#include "trueseams/util/content_hash.h"

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <filesystem>
#include <set>

#include <nlohmann/json.hpp>

#include "../stitch/stitch_pattern_reader.h"
#include "seam_profile_reader.h"
#include "trueseams/util/atomic_file.h"

namespace trueseams {
namespace {

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

using Json = nlohmann::ordered_json;  // ordered: a profile's `vars` are read in file order

template <class T>
T field(const Json& j, const char* key, const std::string& file, const std::string& path) {
  if (!j.contains(key)) throw InputError(file, path + "/" + key, "missing");
  try {
    return j.at(key).get<T>();
  } catch (const Json::exception&) {
    throw InputError(file, path + "/" + key, "has the wrong type");
  }
}

void readTable(const std::string& file, Catalog& out) {
  std::string text;
  Status st = readFileToString(file, text);
  if (!st.ok()) throw InputError(file, "", st.message);
  out.fingerprint = hex64(fnv1a64(out.fingerprint + "\n" + text));
  Json j;
  try {
    j = Json::parse(text);
  } catch (const Json::parse_error& e) {
    throw InputError(file, "byte " + std::to_string(e.byte), "not valid JSON");
  }
  const std::string format = j.is_object() ? j.value("format", "") : "";
  if (!j.is_object() || !j.contains("types") || !j["types"].is_array())
    throw InputError(file, "/types", "expected an array of types");
  const auto& types = j["types"];
  for (size_t i = 0; i < types.size(); ++i) {
    const std::string path = "/types/" + std::to_string(i);
    const auto& t = types[i];
    if (format == "trueseams/seam-types/1") {
      SeamTypeInfo s;
      s.code = field<std::string>(t, "code", file, path);
      s.names = field<std::vector<std::string>>(t, "names", file, path);
      s.isoClass = field<int>(t, "class", file, path);
      s.name = field<std::string>(t, "name", file, path);
      s.sides = field<int>(t, "sides", file, path);
      s.layers = field<int>(t, "layers", file, path);
      s.rows = field<int>(t, "rows", file, path);
      s.variations = field<std::vector<std::string>>(t, "variations", file, path);
      if (s.sides < 0 || s.sides > 2) throw InputError(file, path + "/sides", "must be 0, 1 or 2");
      if (s.variations.empty()) throw InputError(file, path + "/variations", "needs at least one variation");
      if (t.contains("profile"))
        s.profile = std::make_shared<const SeamProfile>(
            readSeamProfile(t.at("profile"), file, path + "/profile", s.variations, s.sides == 0 ? 1 : s.sides));
      out.seamTypes.push_back(std::move(s));
    } else if (format == "trueseams/stitch-types/1") {
      StitchTypeInfo s;
      s.code = field<int>(t, "code", file, path);
      s.name = field<std::string>(t, "name", file, path);
      s.threads = field<int>(t, "threads", file, path);
      s.needles = field<int>(t, "needles", file, path);
      s.length = field<double>(t, "length", file, path);
      if (!(s.length > 0)) throw InputError(file, path + "/length", "must be > 0 mm");
      if (t.contains("thread")) s.thread = field<double>(t, "thread", file, path);
      if (!(s.thread > 0)) throw InputError(file, path + "/thread", "must be > 0 mm");
      if (s.threads < 1) throw InputError(file, path + "/threads", "must be >= 1");
      if (t.contains("paths"))
        s.pattern = std::make_shared<const stitch::StitchPattern>(stitch::readStitchPattern(t, file, path, s.threads));
      for (auto it = t.begin(); it != t.end(); ++it)
        if (!std::set<std::string>{"code", "name", "threads", "needles", "length", "thread", "vars", "repeat", "edge",
                                   "paths", "comment"}.count(it.key()))
          throw InputError(file, path + "/" + it.key(),
                           "unknown key (expected code, name, threads, needles, length, thread, vars, repeat, edge, paths, comment)");
      out.stitchTypes.push_back(s);
    } else {
      throw InputError(file, "/format", "expected \"trueseams/seam-types/1\" or \"trueseams/stitch-types/1\"");
    }
  }
}

}  // namespace

const SeamTypeInfo* Catalog::findSeamType(const std::string& text) const {
  const std::string t = lower(text);
  for (const auto& s : seamTypes) {
    if (lower(s.code) == t) return &s;
    for (const auto& n : s.names)
      if (lower(n) == t) return &s;
  }
  return nullptr;
}

double stitchThreadDiameter(const Operation& op, const Catalog& catalog) {
  if (op.kind == OperationKind::PieceFold || op.stitchType == 0) return 0;
  if (op.threadThickness > 0) return op.threadThickness;
  const StitchTypeInfo* st = catalog.findStitchType(op.stitchType);
  return st ? st->thread : 0;
}

const StitchTypeInfo* Catalog::findStitchType(int code) const {
  for (const auto& s : stitchTypes)
    if (s.code == code) return &s;
  return nullptr;
}

Status loadCatalog(const std::string& dataDir, Catalog& out) {
  namespace fs = std::filesystem;
  Catalog result;
  try {
    for (const char* sub : {"seam_types", "stitch_types"}) {
      const fs::path dir = fs::path(dataDir) / sub;
      std::error_code ec;
      if (!fs::is_directory(dir, ec)) continue;
      std::vector<fs::path> files;
      for (const auto& e : fs::directory_iterator(dir, ec))
        if (e.path().extension() == ".json") files.push_back(e.path());
      std::sort(files.begin(), files.end());
      for (const auto& f : files) readTable(f.string(), result);
    }
  } catch (const InputError& e) {
    return Status::fromInputError(e);
  }
  if (result.seamTypes.empty() || result.stitchTypes.empty())
    return Status::failure(ExitCode::BadInput, formatLocated(dataDir, "", "no seam or stitch type tables found"));
  out = std::move(result);
  return Status::success();
}

namespace {

/// Adds the tables of `paths` (`what` names their kind in messages); a type whose code or a
/// name is already taken (seam types) or whose code is (stitch types) is refused.
Status addTables(const std::vector<std::string>& paths, const char* what, Catalog& out) {
  namespace fs = std::filesystem;
  Catalog result = out;
  const size_t shippedSeams = result.seamTypes.size(), shippedStitches = result.stitchTypes.size();
  try {
    for (const auto& p : paths) {
      std::error_code ec;
      std::vector<fs::path> files;
      if (fs::is_directory(p, ec)) {
        for (const auto& e : fs::directory_iterator(p, ec))
          if (e.path().extension() == ".json") files.push_back(e.path());
        std::sort(files.begin(), files.end());
      } else if (fs::exists(p, ec)) {
        files.push_back(p);
      } else {
        throw InputError(p, "", std::string("no such ") + what);
      }
      for (const auto& f : files) {
        const size_t before = result.seamTypes.size(), stitchesBefore = result.stitchTypes.size();
        readTable(f.string(), result);
        for (size_t i = before; i < result.seamTypes.size(); ++i)
          for (size_t j = 0; j < i; ++j) {
            const auto& a = result.seamTypes[i];
            const auto& b = result.seamTypes[j];
            bool clash = lower(a.code) == lower(b.code);
            for (const auto& n : a.names)
              for (const auto& m : b.names) clash = clash || lower(n) == lower(m);
            if (clash)
              throw InputError(f.string(), "/types/" + std::to_string(i - before),
                               "type " + a.code + " clashes with " + (j < shippedSeams ? "the shipped type " : "type ") + b.code +
                                   " (a code or a name is taken)");
          }
        for (size_t i = stitchesBefore; i < result.stitchTypes.size(); ++i)
          for (size_t j = 0; j < i; ++j)
            if (result.stitchTypes[i].code == result.stitchTypes[j].code)
              throw InputError(f.string(), "/types/" + std::to_string(i - stitchesBefore) + "/code",
                               "stitch type " + std::to_string(result.stitchTypes[i].code) + " is taken" +
                                   (j < shippedStitches ? " by a shipped type" : ""));
      }
    }
  } catch (const InputError& e) {
    return Status::fromInputError(e);
  }
  out = std::move(result);
  return Status::success();
}

std::vector<std::string> envPaths(const char* name) {
  std::vector<std::string> paths;
  const char* env = std::getenv(name);
  if (!env) return paths;
  std::string item;
  for (const char* q = env;; ++q) {
    if (*q == ':' || *q == 0) {
      if (!item.empty()) paths.push_back(item);
      item.clear();
      if (*q == 0) break;
    } else {
      item += *q;
    }
  }
  return paths;
}

}  // namespace

Status addSeamTypeTables(const std::vector<std::string>& paths, Catalog& out) {
  return addTables(paths, "seam-types file or folder (from $TRUESEAMS_SEAM_TYPES)", out);
}

Status addStitchTypeTables(const std::vector<std::string>& paths, Catalog& out) {
  return addTables(paths, "stitch-types file or folder (from $TRUESEAMS_STITCH_TYPES)", out);
}

namespace {
Status userTablesStatus;
}

const Status& defaultCatalogStatus() {
  defaultCatalog();
  return userTablesStatus;
}

const Catalog& defaultCatalog() {
  static const Catalog catalog = [] {
    std::vector<std::string> dirs;
    if (const char* env = std::getenv("TRUESEAMS_DATA_DIR")) dirs.emplace_back(env);
    dirs.emplace_back(TRUESEAMS_DATA_DIR);
    dirs.emplace_back(TRUESEAMS_INSTALL_DATA_DIR);
    std::string why;
    for (const auto& d : dirs) {
      Catalog c;
      Status st = loadCatalog(d, c);
      if (st.ok()) {
        // Users' own types, from the folders or files of $TRUESEAMS_SEAM_TYPES and
        // $TRUESEAMS_STITCH_TYPES.
        if (std::getenv("TRUESEAMS_SEAM_TYPES")) userTablesStatus = addSeamTypeTables(envPaths("TRUESEAMS_SEAM_TYPES"), c);
        if (userTablesStatus.ok() && std::getenv("TRUESEAMS_STITCH_TYPES"))
          userTablesStatus = addStitchTypeTables(envPaths("TRUESEAMS_STITCH_TYPES"), c);
        return c;
      }
      why += (why.empty() ? "" : "; ") + st.message;
    }
    throw ContractError(__FILE__, __LINE__, "no seam/stitch type tables: " + why);
  }();
  return catalog;
}

std::string toolFingerprint(const Catalog& catalog) {
  return std::string("trueseams " TRUESEAMS_VERSION ", tables fnv1a64:") + catalog.fingerprint;
}

}  // namespace trueseams
