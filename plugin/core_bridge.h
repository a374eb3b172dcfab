#pragma once
// The core side of the plugin: plain arrays in, one core call, log lines and a Status
// out. No Qt and no vcglib here, and no OpenMesh in this header, so the MeshLab
// translation unit can include it. Everything the filters compute is done by the core
// library `trueseams`; this file only adapts types.
#include <functional>
#include <string>
#include <vector>

#include "mesh_arrays.h"
#include "trueseams/util/status.h"
#include "trueseams/util/units.h"

namespace trueseams::plugin {

/// Progress report: percent in [0, 100] and a short description of the current step.
using ProgressFn = std::function<void(int percent, const std::string& what)>;

/// What a filter hands back to MeshLab.
struct BridgeResult {
  Status status;                   ///< Ok, else code and one-line message (nothing changed)
  std::vector<std::string> lines;  ///< log lines, in order (also filled on failure when useful)
};

/// The `trueseams inspect` report for one MeshLab layer: the layer is read as a welded
/// garment (DESIGN.md §7, GarmentCode layout: pieces are the texture-coordinate islands,
/// seams are edges whose two faces use different texcoords for the same vertex), with
/// positions and texcoords in `unit` (converted to mm inside the core). The report text
/// is the CLI's (inspect/inspect.h inspectionText), one log line per text line.
/// Never throws: internal errors come back as ExitCode::Internal.
BridgeResult inspectMeshArrays(const MeshArrays& mesh, Unit unit, const ProgressFn& progress = {});

/// `trueseams apply PLAN -o OUTDIR` (pipeline/apply.h): loads the plan and the garment it
/// names, cuts, meshes and lifts the fabric and writes OUTDIR/fabric.ply, fabric.obj and
/// report.json, exactly as the CLI does. The log lines are the CLI's summary and
/// warnings. When `fabric` is given and the run succeeds it receives the lifted fabric
/// (world positions in mm, per-wedge texcoords = fabric pattern positions in mm), for a
/// new MeshLab layer. On failure nothing is written and `fabric` is untouched.
/// Never throws.
BridgeResult applyPlanFile(const std::string& planPath, const std::string& outDir,
                           MeshArrays* fabric = nullptr, const ProgressFn& progress = {});

}  // namespace trueseams::plugin
