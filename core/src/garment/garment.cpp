#include "trueseams/garment/garment.h"

namespace trueseams {

int Garment::findPiece(const std::string& name) const {
  for (size_t i = 0; i < pieces.size(); ++i)
    if (pieces[i].name == name) return static_cast<int>(i);
  return -1;
}

}  // namespace trueseams
