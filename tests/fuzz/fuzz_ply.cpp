// libFuzzer target: PLY bytes (ascii and binary) through the parser and the assembly.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "trueseams/io/garment_reader.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  auto r = trueseams::io::readGarmentFromMemory(bytes, "fuzz.ply");
  if (!r.status.ok() && r.status.code != trueseams::ExitCode::BadInput) __builtin_trap();
  return 0;
}
