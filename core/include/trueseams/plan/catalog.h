#pragma once
// The seam and stitch types TrueSeams knows, loaded from the declarative tables in
// core/seam_types/ and core/stitch_types/ (installed to <datadir>/trueseams/). Users add
// their own types by dropping files there (or into $TRUESEAMS_DATA_DIR) — no recompile.
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "trueseams/plan/plan.h"
#include "trueseams/plan/seam_profile.h"
#include "trueseams/stitch/stitch_pattern.h"
#include "trueseams/util/status.h"

namespace trueseams {

/// One ISO 4916 seam type (or the piece fold), as listed in a seam-types table.
struct SeamTypeInfo {
  std::string code;                     ///< canonical code, e.g. "1.01.01"; "fold" for piece folds
  std::vector<std::string> names;       ///< accepted spellings in plans ("SSa 1.01", ...)
  int isoClass = 1;                     ///< 1 SS, 2 LS, 3 BS, 4 FS, 6 EF, 0 piece fold
  std::string name;                     ///< human-readable name
  int sides = 2;                        ///< fabric sides taken: 2 seam, 1 edge finish, 0 fold
  int layers = 2;                       ///< layers across the seam at its thickest
  int rows = 1;                         ///< needle rows
  std::vector<std::string> variations;  ///< accepted variation strings; the first is the default
  /// The profile geometry (§5.1) of every variation; null for a type listed without one
  /// (it can be named in plans but not folded: `apply` refuses it).
  std::shared_ptr<const SeamProfile> profile;
};

/// One ISO 4915 stitch type.
struct StitchTypeInfo {
  int code = 301;        ///< ISO 4915 number
  std::string name;      ///< human-readable name
  int threads = 2;       ///< threads per repeat
  int needles = 1;       ///< needle threads
  double length = 2.5;   ///< default stitch length, mm
  double thread = 0.2;   ///< default thread thickness (diameter), mm
  /// Each thread's path per repeat (§8; docs/stitch-types.md); null for a type listed
  /// without one (it can be named in plans, but `apply` builds no threads for it).
  std::shared_ptr<const stitch::StitchPattern> pattern;
};

struct Catalog {
  std::vector<SeamTypeInfo> seamTypes;
  std::vector<StitchTypeInfo> stitchTypes;
  /// Hash (16 hex digits) of every table read into this catalog, in the order read: what
  /// a result made with it depends on, for a batch's completion markers.
  std::string fingerprint;

  /// The seam type a plan string names (any of its spellings, case-insensitive), or null.
  const SeamTypeInfo* findSeamType(const std::string& text) const;
  const StitchTypeInfo* findStitchType(int code) const;
};

/// The diameter of the thread `op` is stitched with, mm: the plan's thread thickness, else
/// its stitch type's table value; 0 for a piece fold or an operation without a stitch type
/// (or one `catalog` does not know: stitching reports it). The seam profiles read it as
/// `thread`, stitching lays its threads at it.
double stitchThreadDiameter(const Operation& op, const Catalog& catalog);

/// Reads every *.json table in the seam_types/ and stitch_types/ folders under `dataDir`.
/// Fails with BadInput naming the file and JSON path on a malformed table.
Status loadCatalog(const std::string& dataDir, Catalog& out);

/// Adds the seam types of every *.json table in `paths` (folders, or files) to `out`.
/// Fails (BadInput naming the file and JSON path, `out` untouched) on a malformed table, a
/// missing path, or a type whose code or a name is already taken.
Status addSeamTypeTables(const std::vector<std::string>& paths, Catalog& out);

/// Adds the stitch types of every *.json table in `paths` (folders, or files) to `out`,
/// like addSeamTypeTables: a malformed table, a missing path or a code already taken fails
/// (BadInput naming the file and JSON path, `out` untouched).
Status addStitchTypeTables(const std::vector<std::string>& paths, Catalog& out);

/// The catalogue from the first folder that has tables: $TRUESEAMS_DATA_DIR, the source
/// tree's core/ (for builds run in place), then the installed <datadir>/trueseams; plus the
/// user's own seam types from the folders or files listed in $TRUESEAMS_SEAM_TYPES
/// (separated by ':') and their stitch types from $TRUESEAMS_STITCH_TYPES. Loaded once per process. Throws ContractError if no shipped tables
/// can be found or read, since that means a broken installation; a bad user table is
/// reported by defaultCatalogStatus() instead (the shipped types are then used alone).
const Catalog& defaultCatalog();

/// "trueseams <version>, tables fnv1a64:<catalog.fingerprint>": what a result made with
/// `catalog` depends on besides its input files and options, so a stored result (a batch's
/// completion marker, a cached prepared fabric) is redone after an upgrade or a table edit.
std::string toolFingerprint(const Catalog& catalog = defaultCatalog());

/// Ok, or why the user's tables of $TRUESEAMS_SEAM_TYPES or $TRUESEAMS_STITCH_TYPES could
/// not be added.
const Status& defaultCatalogStatus();

}  // namespace trueseams
