#pragma once
// Fingerprints of file contents, for telling whether an input changed since an output was
// made from it (a batch's completion markers). Not a defence against anyone forging a
// collision: nothing here is secret.
#include <cstdint>
#include <string>
#include <string_view>

#include "trueseams/util/status.h"

namespace trueseams {

/// 64-bit FNV-1a of `bytes`.
uint64_t fnv1a64(std::string_view bytes);

/// A 64-bit checksum of `bytes` for integrity checks of large blobs (the prepared cache's
/// hundreds of MB): four FNV-1a lanes over 8-byte words in native byte order, whose
/// multiplies overlap, then the tail bytes and the length. Each step is a bijection of the
/// state for a fixed word, so any one changed word (or byte) changes the result. About ten
/// times faster than fnv1a64; not a published hash, and not the same on machines of
/// another byte order.
uint64_t checksum64(std::string_view bytes);

/// `value` as 16 lower-case hex digits.
std::string hex64(uint64_t value);

/// "fnv1a64:<16 hex digits>" of the file's bytes in `out`; BadInput naming the file when it
/// cannot be read (`out` untouched).
Status hashFile(const std::string& path, std::string& out);

}  // namespace trueseams
