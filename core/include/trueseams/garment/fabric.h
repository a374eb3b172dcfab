#pragma once
#include <array>
#include <string>

namespace trueseams {

/// An sRGB colour, components in [0, 1].
using Color = std::array<double, 3>;

/// A fabric as the seam algorithm needs it (§3.3): a thickness and the colours that tell
/// its right side from its wrong side in outputs and renders.
struct Fabric {
  std::string name = "default";  ///< identifier used by the plan
  double thickness = 0.5;        ///< mm, > 0; one layer's thickness
  Color right = {0.16, 0.30, 0.55};  ///< colour of the right (public) side
  Color wrong = {0.55, 0.62, 0.75};  ///< colour of the wrong (inner) side
};

}  // namespace trueseams
