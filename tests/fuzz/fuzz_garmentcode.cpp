// libFuzzer target: GarmentCode JSON through the parser, edge sampling and matching
// against a small two-piece garment.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "trueseams/io/garment_reader.h"
#include "trueseams/io/garmentcode.h"

namespace {
// Two 100 x 100 mm squares sewn along one side, as a welded OBJ.
const trueseams::Garment& smallGarment() {
  static const trueseams::Garment g = [] {
    const char* text =
        "v 0 0 0\nv 100 0 0\nv 100 100 0\nv 0 100 0\nv 100 0 -100\nv 100 100 -100\n"
        "vt 0 0\nvt 100 0\nvt 100 100\nvt 0 100\nvt 0 0\nvt 100 0\nvt 100 100\nvt 0 100\n"
        "g a\nf 1/1 2/2 3/3 4/4\ng b\nf 2/5 5/6 6/7 3/8\n";
    auto r = trueseams::io::readGarmentFromMemory(text, "small.obj");
    if (!r.status.ok()) __builtin_trap();
    return r.garment;
  }();
  return g;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  trueseams::io::GarmentCodePattern pattern;
  trueseams::Status s = trueseams::io::parseGarmentCode(text, "fuzz.json", pattern);
  if (!s.ok()) {
    if (s.code != trueseams::ExitCode::BadInput) __builtin_trap();
    return 0;
  }
  size_t vertices = 0;
  for (const auto& p : pattern.panels) {
    vertices += p.vertices.size();
    for (int e = 0; e < static_cast<int>(p.edges.size()); ++e) (void)trueseams::io::sampleEdge(p, e, 8);
  }
  if (pattern.panels.size() <= 8 && vertices <= 256) (void)trueseams::io::matchGarmentCode(smallGarment(), pattern);
  return 0;
}
