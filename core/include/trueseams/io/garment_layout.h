#pragma once
// The two ways garment meshes lay out their pieces (DESIGN.md §7), shared by the readers
// (io/garment_assembly.h) and the construction plan (plan/plan.h).

namespace trueseams::io {

enum class GarmentLayout {
  Auto,    ///< Pieces when there are several groups and no v is shared between groups, else Welded
  Welded,  ///< pieces are vt islands of one welded mesh; world id = source vertex
  Pieces   ///< one group per piece; world ids from clustering coincident boundary vertices
};

/// "auto", "welded" or "pieces".
const char* layoutName(GarmentLayout layout);

}  // namespace trueseams::io
