// libFuzzer target: GarmentCode JSON through the parser, edge sampling and matching
// against a small two-piece garment.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "small_garment.h"
#include "trueseams/io/garmentcode.h"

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
  if (pattern.panels.size() <= 8 && vertices <= 256) (void)trueseams::io::matchGarmentCode(trueseams::fuzz::smallGarment(), pattern);
  return 0;
}
