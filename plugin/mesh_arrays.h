#pragma once
// The plain-array form of one MeshLab layer that the plugin hands to the core. It exists
// so that the MeshLab side (Qt, vcglib) and the core side (OpenMesh) never meet in one
// translation unit: meshlab_conversion.cpp fills it from a CMeshO, core_bridge.cpp reads
// it. Values are in the layer's own units (the user states them with the filter's
// "units" parameter); nothing here is scaled.
#include <array>
#include <string>
#include <vector>

namespace trueseams::plugin {

struct MeshArrays {
  std::string name;  ///< layer label (file name), for messages
  /// 3D positions (world space of the garment), one per live MeshLab vertex, with the
  /// layer's transformation matrix applied.
  std::vector<std::array<double, 3>> positions;
  /// 0-based into `positions`, one per live MeshLab face (MeshLab meshes are triangles).
  std::vector<std::array<int, 3>> triangles;
  /// Per-wedge (face corner) texture coordinates = pattern space 2D, one triple per
  /// triangle; empty when the layer has none.
  std::vector<std::array<std::array<double, 2>, 3>> wedgeTexcoords;
  /// Per-vertex texture coordinates, one per position; empty when the layer has none.
  /// Used only when there are no wedge texcoords.
  std::vector<std::array<double, 2>> vertexTexcoords;
  /// 0-based into `positions`: the edges of a polyline layer (the threads); empty for a
  /// surface. A layer has triangles or edges.
  std::vector<std::array<int, 2>> edges;
  /// Per triangle, its index among the layer's faces counting deleted ones (what
  /// MeshLab's own "face N" selection tools show), for messages.
  std::vector<int> faceIndex;

  // Attributes for layers the core makes (the fabric); empty when absent. The MeshLab
  // side copies them into MeshLab's per-vertex / per-face quality and colour.
  std::vector<double> vertexQuality;                      ///< one per position
  std::vector<double> faceQuality;                        ///< one per triangle
  std::vector<std::array<unsigned char, 3>> vertexColor;  ///< sRGB, one per position
  std::vector<std::array<unsigned char, 3>> faceColor;    ///< sRGB, one per triangle
};

}  // namespace trueseams::plugin
