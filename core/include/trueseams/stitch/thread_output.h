#pragma once
// Files for the threads of a sewn garment (§8): threads.obj (polylines, one group per
// operation, row and thread, declared needle punctures as OBJ points, colours in
// threads.mtl) for trueseams-validate --threads and viewers, and threads_tubes.ply (tube
// meshes of the thread thickness, vertex colours) for renderers.
#include <string>
#include <vector>

#include "trueseams/garment/mesh.h"
#include "trueseams/stitch/stitch.h"

namespace trueseams {
namespace stitch {

/// The world polyline of every thread of `result` (points in order), evaluated on the
/// lifted fabric: `positions` are the fabric nodes, each mesh's from `nodeOffset[mesh]`.
std::vector<std::vector<Vec3d>> threadWorldPoints(const StitchResult& result, const std::vector<FabricMesh>& fabric,
                                                  const std::vector<int>& nodeOffset, const std::vector<Vec3d>& positions);

/// Where later folds pressed two threads closer than a thread's thickness (the inside of a
/// tight turn shortens every offset), slides them apart in `world` by the shortfall, as
/// flexible threads would, each point along the layer it is attached to only (a stitch node
/// stays where it pierces, a thread on a face keeps its distance to it), and never so that
/// one of its segments would meet fabric more often than before, or farther from the
/// thread's stitch nodes than before and than Thread::layerThickness (a segment that passes
/// a layer beside a stitch node, as a lifted interlock at a tight turn does, may slide on; a
/// clean one stays clean); up to `rounds` passes. `fabric`, `nodeOffset`, `positions`
/// as for threadWorldPoints.
/// Pairs as trueseams-validate sees them: two segments of different threads, or of one
/// thread more than two thicknesses apart along it as it lies after the last slide. Returns the pairs moved. Rounds after the
/// first look only at what moved, and stop when nothing does; 40, because a pair whose
/// closest point lies by a stitch node (which stays on its layer) gains a little each round:
/// the round bag's side seams under its base seam needed 13-20, and kept 3 pairs 0.004 mm
/// too close with 12.
int separateThreads(const StitchResult& result, const std::vector<FabricMesh>& fabric, const std::vector<int>& nodeOffset,
                    const std::vector<Vec3d>& positions, std::vector<std::vector<Vec3d>>& world, int rounds = 40);

/// threads.obj: `mtllib <mtlName>`, then per thread `g <operation>/row<k>/<thread>`,
/// `usemtl thread_<rrggbb>`, its `v` lines, one `l` over them and one `p` naming its stitch
/// nodes (where it crosses fabric). `operationNames[i]` names SewResult operation i.
/// `kept` (stitch/thread_clearance.h ThreadClearance::kept; empty: every point): only the
/// points it keeps are written, one `l` per kept run; a thread with none has no group.
std::string threadsObj(const StitchResult& result, const std::vector<std::vector<Vec3d>>& world,
                       const std::vector<std::string>& operationNames, const std::string& mtlName,
                       const std::vector<std::vector<char>>& kept = {});

/// threads.mtl: one material `thread_<rrggbb>` (Kd = the colour) per colour in use.
std::string threadsMtl(const StitchResult& result);

/// threads_tubes.ply (binary): every thread as a tube of its thickness, `sides` vertices
/// around (>= 3), rings at its points, frames carried along by parallel transport, ends
/// capped; vertex colours. `kept` as for threadsObj: a tube per kept run.
std::string threadTubesPly(const StitchResult& result, const std::vector<std::vector<Vec3d>>& world, int sides = 8,
                           const std::vector<std::vector<char>>& kept = {});

}  // namespace stitch
}  // namespace trueseams
