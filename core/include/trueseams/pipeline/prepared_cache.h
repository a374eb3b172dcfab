#pragma once
// The 2D work of a job (prepareFabric, pipeline/apply.h) kept on disk, so that a later
// `apply --frames` run of the same plan lifts its frames without redoing it (issue 12).
// A cache is only ever a shortcut: it is checked against what the 2D work depends on
// (the key) and against its own checksum on every load, and a stale, foreign or damaged
// one is reported and rebuilt, never used.
//
// File layout (all integers little-endian as written by this machine, doubles bitwise):
//   "TSPREP\r\n" (8 bytes) | u32 format version | u32 byte-order mark 0x01020304 |
//   u64 key length | key | u64 checksum64(key) | u64 payload length |
//   u64 checksum64(payload) | payload
// The key is the five strings of PreparedCacheKey; the payload the fields listed under
// readPreparedCache. The checksum (util/content_hash.h) catches any flipped byte (each of
// its steps changes its state on every word that differs) and the length any truncation;
// behind them, every length read
// is checked against the bytes left, so not even a forged checksum can make a read run
// past the end or allocate more than a small multiple of the file.
#include <string>

#include "trueseams/pipeline/apply.h"
#include "trueseams/plan/catalog.h"
#include "trueseams/util/status.h"

namespace trueseams {

/// Bumped whenever a serialised struct gains, loses or reorders a field: a cache of
/// another format version is rebuilt.
constexpr unsigned kPreparedCacheFormat = 10;  // 2: ChunkRef::edge; 3: SeamlineSide::extendAtHandovers; 4: patternOptimization; 5: Thread::layerThickness; 6: PreparedFabric::threadSupports; 7: ThreadPoint::repeat; 8: refined supports from the edge curves' normals; 9: NormalResult::angleFactor; 10: checksum64 (was fnv1a64, byte by byte: 6 % of a three-frame run)

/// What prepareFabric's result depends on. Two keys are equal exactly when the cached 2D
/// work may be reused.
struct PreparedCacheKey {
  std::string plan;     ///< "fnv1a64:<hex>" of the plan file's bytes
  std::string garment;  ///< the same of the garment mesh file the plan names
  std::string pattern;  ///< the same of its GarmentCode pattern JSON; empty without one
  std::string options;  ///< preparedOptionsTag of the ApplyOptions
  std::string tool;     ///< toolFingerprint (plan/catalog.h) of the seam and stitch tables used, and the build

  bool operator==(const PreparedCacheKey& o) const {
    return plan == o.plan && garment == o.garment && pattern == o.pattern && options == o.options && tool == o.tool;
  }
  bool operator!=(const PreparedCacheKey& o) const { return !(*this == o); }
};

/// Every ApplyOptions field that can change prepareFabric's result, written out
/// ("name=value;...", doubles to 17 digits). Left out: `threads` and `onStage` (the output
/// does not depend on them), `maxFabricNodes` and `normals` (a refusal and the per-frame
/// lift, not the 2D result), mesh.resolution and mesh.computeSupport (prepareFabric sets
/// them). A new option that changes the 2D work must be added here.
std::string preparedOptionsTag(const ApplyOptions& options);

struct PreparedCacheKeyResult {
  PreparedCacheKey key;
  Status status;  ///< BadInput naming the file when the plan, garment or pattern cannot be read
};

/// Hashes the files `job` was read from (job.plan.path, job.plan.meshPath and, if any,
/// job.plan.patternPath) as they are now, and adds the options (with the job's resolution
/// and fabric thicknesses, which a caller may have changed after loading) and the tool:
/// the toolFingerprint of defaultCatalog() (the allowance plan always reads it), followed
/// by the fingerprints of options.sew.catalog and options.stitching.catalog when they are
/// other catalogues, and a hash of the file this library is linked into (the build: the
/// executable, or the MeshLab plugin).
PreparedCacheKeyResult preparedCacheKey(const Job& job, const ApplyOptions& options);

enum class CacheState {
  Ok,            ///< loaded: the key matches and the payload is whole
  Missing,       ///< no file at the path
  WrongVersion,  ///< not this format version or byte order: written by another build
  Stale,         ///< a whole, current file made from other inputs, options or tables
  Corrupt        ///< not a cache, truncated, or a checksum or a payload field is wrong
};

/// "ok", "missing", "wrong version", "stale", "corrupt".
const char* cacheStateName(CacheState state);

struct CacheLoad {
  CacheState state = CacheState::Missing;
  /// One line for the user, without the path: which key part changed ("plan changed"),
  /// which check failed ("payload checksum mismatch"), ...; empty when Ok.
  std::string reason;
  size_t bytes = 0;  ///< size of the file read (0 when missing)
  bool ok() const { return state == CacheState::Ok; }
};

/// Writes `prepared` with `key` to `path` atomically (util/atomic_file.h), creating its
/// folder. Refused (BadInput naming the file, nothing written): a prepared fabric that
/// failed (prepared.status not ok), or a garment mesh with deleted elements (never the
/// case after prepareFabric; the halfedge structure is stored as it is). WriteFailed naming
/// the file when it cannot be written.
Status writePreparedCache(const std::string& path, const PreparedCacheKey& key, const PreparedFabric& prepared);

/// Loads the cache at `path` into `out` when its key equals `expected` and it is whole;
/// otherwise says why and leaves `out` untouched. Never throws on a bad file.
///
/// A loaded PreparedFabric is for liftFrame / liftFabric / writeApplyOutputs only. It
/// holds, bit for bit as prepareFabric made them: garment (pieces with their exact mesh
/// connectivity, world and pattern positions, world ids, source indices, boundary loops;
/// detected seams, source, unit, warnings), resolved (operations, uncovered seams,
/// warnings), outlines, fabric, nodes, restNodes, nodeOffset, refinement, stitching (every
/// thread, pierce and per-operation figure) and timings (those of the run that made it).
/// Of `sewing`: nodeMesh, nodeLocal, the counts, and per operation its index, name,
/// seamline, capturesAllOutside, figures and warnings, with `profile` and `variation`
/// looked up again in `catalog` by seam type and variation name; its locators, heightmaps,
/// base inputs and captured nodes are left empty (only stitching and replaying nodes
/// through the folds read them, and both are done by then).
CacheLoad readPreparedCache(const std::string& path, const PreparedCacheKey& expected, PreparedFabric& out,
                            const Catalog& catalog = defaultCatalog());

/// What prepareCached did.
struct CachedPreparation {
  /// prepareFabric's result, from the cache or made now; its status is the run's (a plan,
  /// garment or pattern file that cannot be hashed is BadInput naming it).
  PreparedFabric prepared;
  bool checked = false;      ///< the cache was read (a path, and the inputs could be hashed)
  bool used = false;         ///< the 2D work came from the cache
  CacheLoad load;            ///< how reading went, when checked (why it was not used)
  Status written;            ///< writing the fresh result: ok, or why not (the run goes on)
  double readSeconds = 0;    ///< hashing the inputs and reading the cache
  double writeSeconds = 0;   ///< writing it
};

/// The 2D work of `job` (prepareFabric) through the cache at `path`: read from it when it
/// holds this job's (same key, whole), else prepared now and written there for the next
/// run. An empty path: prepareFabric alone. A cache that cannot be written costs the next
/// run the time, not this one its result (`written` says why).
CachedPreparation prepareCached(const Job& job, const ApplyOptions& options, const std::string& path);

}  // namespace trueseams
