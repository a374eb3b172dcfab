#pragma once
// The garment the fuzz targets sew: two 100 x 100 mm squares "a" and "b" sewn along one
// side, as a welded OBJ.
#include "trueseams/io/garment_reader.h"

namespace trueseams::fuzz {

inline const Garment& smallGarment() {
  static const Garment g = [] {
    const char* text =
        "v 0 0 0\nv 100 0 0\nv 100 100 0\nv 0 100 0\nv 100 0 -100\nv 100 100 -100\n"
        "vt 0 0\nvt 100 0\nvt 100 100\nvt 0 100\nvt 0 0\nvt 100 0\nvt 100 100\nvt 0 100\n"
        "g a\nf 1/1 2/2 3/3 4/4\ng b\nf 2/5 5/6 6/7 3/8\n";
    auto r = io::readGarmentFromMemory(text, "small.obj");
    if (!r.status.ok()) __builtin_trap();
    return r.garment;
  }();
  return g;
}

}  // namespace trueseams::fuzz
