#pragma once
// Shared by the fabric and folding tests: how close a fabric mesh's triangles keep their
// nodes in the node order (fabric_mesh.h renumberForLocality).
#include <algorithm>
#include <vector>

#include "trueseams/fabric/fabric_mesh.h"

namespace trueseams::test {

struct MeshLocality {
  bool sortedByLowestNode = true;  ///< triangles in order of their lowest node
  int medianSpread = 0;            ///< median of (highest − lowest node) over the triangles
};

inline MeshLocality meshLocality(const FabricMesh& m) {
  MeshLocality out;
  std::vector<int> spread;
  int lowestBefore = -1;
  for (const auto& t : m.triangles) {
    const int lo = std::min({t[0], t[1], t[2]});
    spread.push_back(std::max({t[0], t[1], t[2]}) - lo);
    out.sortedByLowestNode = out.sortedByLowestNode && lo >= lowestBefore;
    lowestBefore = lo;
  }
  if (spread.empty()) return out;
  std::nth_element(spread.begin(), spread.begin() + spread.size() / 2, spread.end());
  out.medianSpread = spread[spread.size() / 2];
  return out;
}

}  // namespace trueseams::test
