#pragma once
// Thread points lifted as fabric nodes (§8: "stitching nodes are generated as new fabric
// nodes, with their own seamline space coordinates, and become supported by pattern
// pieces"). A point's anchor (stitch/fabric_anchor.h) puts it on a fabric triangle, offset
// along that triangle's normal; evaluated on the lifted triangle, the offset runs along a
// facet's normal, which at a tight turn of the lift (a pressed-open seam at a flat-packed
// garment's side edge) points across the turn, and the thread crossed the fabric there.
// Here the point gets the support and height a fabric node there would have: the
// triangle's corners' supports and heights interpolated, the offset taken in that
// (pattern, height) frame, so that Eq. 8 lifts it along the normal field with the fabric.
#include <utility>
#include <vector>

#include "trueseams/garment/garment.h"
#include "trueseams/lift/layer_separation.h"
#include "trueseams/lift/lift.h"
#include "trueseams/stitch/stitch.h"

namespace trueseams {
namespace stitch {

/// Per thread of `result`, per point, the fabric-node support of the point (piece -1 where
/// its triangle's corners lie on different pieces or far apart in pattern space: a
/// triangle across a seam, or on a cut-on-fold piece's mirrored half: such a point keeps
/// its anchor). `fabric`: the sewn meshes (supports and heights per node); `garment`: the
/// pieces those supports name. Depends on the 2D work only: made once for every frame.
std::vector<std::vector<lift::FabricNodeSupport>> threadNodeSupports(const StitchResult& result,
                                                                    const std::vector<FabricMesh>& fabric,
                                                                    const Garment& garment);

/// The world points of every thread: Eq. 8 on `supports` where a point has one (lifted by
/// `surface` and `normals` as liftNodes lifts fabric nodes), its anchor on the lifted
/// fabric (`positions`) where not. Empty on a support liftNodes refuses.
std::vector<std::vector<Vec3d>> liftThreadPoints(const StitchResult& result,
                                                 const std::vector<std::vector<lift::FabricNodeSupport>>& supports,
                                                 const lift::SeamedSurface& surface, const std::vector<Vec3d>& normals,
                                                 const std::vector<FabricMesh>& fabric, const std::vector<int>& nodeOffset,
                                                 const std::vector<Vec3d>& positions);

/// Re-lifts the thread points lifted by a support (piece >= 0 in `supports`) the way
/// lift::separateLayers re-lifted the fabric under them, after liftThreadPoints: a point's
/// weight and direction are its anchor triangle's corners' (`blends`, sorted by node;
/// a corner without one has weight 0) interpolated by the anchor's barycentric
/// coordinates, its direction normalise((1 − weight)·N + weight·direction) for Eq. 8, N
/// the field at its own support (`surface`, `normals`: the lift's), and its height scaled by
/// the corners' squeeze so interpolated (1 at a corner without one). Points kept on their
/// anchor were evaluated on the moved fabric already.
void moveThreadsWithFabric(const StitchResult& result, const std::vector<std::vector<lift::FabricNodeSupport>>& supports,
                           const lift::SeamedSurface& surface, const std::vector<Vec3d>& normals,
                           const std::vector<FabricMesh>& fabric, const std::vector<int>& nodeOffset,
                           const std::vector<lift::LayerBlend>& blends, std::vector<std::vector<Vec3d>>& world);

}  // namespace stitch
}  // namespace trueseams
