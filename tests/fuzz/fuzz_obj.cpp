// libFuzzer target: OBJ text through the parser and the garment assembly. Any escaping
// exception, sanitizer report or hang is a bug; a failure Status is the expected outcome
// for most inputs.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "trueseams/io/garment_reader.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  for (auto layout : {trueseams::io::GarmentLayout::Auto, trueseams::io::GarmentLayout::Pieces}) {
    trueseams::io::GarmentReadOptions o;
    o.layout = layout;
    auto r = trueseams::io::readGarmentFromMemory(text, "fuzz.obj", o);
    if (!r.status.ok() && r.status.code != trueseams::ExitCode::BadInput) __builtin_trap();
  }
  return 0;
}
