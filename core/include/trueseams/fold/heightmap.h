#pragma once
// Thickness heightmap (§5.2). Each side of a seam is folded as a flat plate (§5.1) whose
// thickness may vary along the seam, where it crosses earlier seams. The heightmap samples
// the side at regular steps of arc length σ: at sample k, over the captured nodes whose σ
// lies between samples k−1 and k+1, the plate's extent above h = 0 is the largest h + t and
// its extent below the largest t − h (t half the node's fabric thickness), kept apart
// (§5.2 tracks h + t; a plate with layers only beneath it must not be folded as if centred).
// Both are then smoothed, only upwards, until no slope along σ exceeds the smoothness
// threshold: a decrease could fold a thick part onto itself. Profiles read it through a
// linear interpolation of the two nearest samples.
#include <vector>

#include "trueseams/fold/profile.h"

namespace trueseams {
namespace fold {

struct HeightmapOptions {
  double spacing = 1.0;     ///< mm between samples along the seamline (> 0)
  double smoothness = 0.3;  ///< largest slope of up and down along σ, mm per mm (> 0), §5.2
};

/// One captured node as the heightmap sees it.
struct HeightSample {
  double sigma = 0;          ///< arc length along the side, mm (may leave [0, length])
  double h = 0;              ///< height, mm
  double halfThickness = 0;  ///< half the node's fabric thickness, mm
};

class Heightmap {
 public:
  Heightmap() = default;

  /// Builds the heightmap of a side of `length` mm from `samples`. Where no node falls,
  /// the plate is a single layer of half thickness `minHalfThickness` (mm, > 0) centred on
  /// h = 0; every sample is at least that. Precondition: length >= 0, options valid.
  Heightmap(double length, const std::vector<HeightSample>& samples, double minHalfThickness,
            const HeightmapOptions& options = {});

  /// The plate at arc length σ (clamped to the side), linear between samples.
  Plate at(double sigma) const;

  int sampleCount() const { return static_cast<int>(up_.size()); }
  double spacing() const { return spacing_; }
  double maxUp() const;
  double maxDown() const;
  /// Largest plate thickness up + down, mm.
  double maxThickness() const;
  /// Largest |slope| of up or down between neighbouring samples (<= smoothness).
  double maxSlope() const;

 private:
  double spacing_ = 1;
  std::vector<double> up_, down_;
};

}  // namespace fold
}  // namespace trueseams
