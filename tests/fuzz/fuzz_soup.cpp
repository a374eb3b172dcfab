// libFuzzer target: the validator's mesh reader (viz/, trueseams-validate). The first byte
// picks the format ('p' PLY, 'o' OBJ, anything else STL) so corpus files stay readable;
// the rest is the file. A mesh read must be consistent: indices in range, attributes sized
// like what they describe.
#include <cstddef>
#include <cstdint>
#include <string>

#include "trueseams/validate/triangle_soup.h"

namespace {
template <class V>
void requireSized(const V& v, size_t n) {
  if (!v.empty() && v.size() != n) __builtin_trap();
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  const std::string ext = data[0] == 'p' ? "ply" : data[0] == 'o' ? "obj" : "stl";
  const std::string bytes(reinterpret_cast<const char*>(data) + 1, size - 1);
  trueseams::validate::TriangleSoup soup;
  const trueseams::Status s = trueseams::validate::parseTriangleSoup("fuzz." + ext, ext, bytes, soup);
  if (!s.ok()) {
    if (s.code != trueseams::ExitCode::BadInput) __builtin_trap();
    return 0;
  }
  for (const auto& f : soup.faces)
    for (auto v : f)
      if (v >= soup.points.size()) __builtin_trap();
  requireSized(soup.facePiece, soup.faces.size());
  requireSized(soup.faceSide, soup.faces.size());
  requireSized(soup.faceColor, soup.faces.size());
  requireSized(soup.vertexColor, soup.points.size());
  requireSized(soup.vertexHeight, soup.points.size());
  requireSized(soup.vertexPiece, soup.points.size());
  requireSized(soup.vertexSide, soup.points.size());
  if (soup.points.size() <= 100000) (void)trueseams::validate::weldExactDuplicates(soup.points);
  return 0;
}
