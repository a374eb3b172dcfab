#pragma once
// MeshLab layer <-> plain arrays (mesh_arrays.h). Only this file, filter_runner.* and the
// adapters see vcglib and Qt; the core never does. Compiled once per MeshLab API (2020.09
// float, 2025.07 double): the calls used here exist in both.
#include <string>
#include <vector>

#include "mesh_arrays.h"

class MeshDocument;
class MeshModel;

namespace trueseams::plugin {

/// What a filter needs from a layer.
enum class LayerNeeds {
  Texcoords,  ///< a garment: the pattern is the texture coordinates (per wedge, else per vertex)
  Geometry    ///< any triangle mesh (texture coordinates copied when present)
};

/// Copies the live (non-deleted) vertices and faces of `model` into `out`, positions
/// with the layer's transformation matrix applied, texture coordinates per wedge when
/// the layer has them, else per vertex. Returns an empty string on success, else a
/// one-line message naming the layer and what is missing (no faces, no texture
/// coordinates when `needs` is Texcoords, a non-triangle face); `out` is then untouched.
std::string meshArraysFromModel(const MeshModel& model, MeshArrays& out, LayerNeeds needs = LayerNeeds::Texcoords);

/// Adds a new layer called `label` to `md` holding `arrays` (positions, triangles and,
/// when present, per-wedge texcoords, vertex / face quality and colours), with normals
/// and bounding box updated, and makes it the current layer. Returns it.
MeshModel* addLayerFromArrays(MeshDocument& md, const MeshArrays& arrays, const std::string& label);

/// Selects exactly the faces of `model` whose `selected` entry is non-zero, where
/// `selected[i]` belongs to the face `faceIndex[i]` (MeshArrays::faceIndex of the arrays
/// made from this model); every other face is deselected. Vertex selection is cleared.
void selectFaces(MeshModel& model, const std::vector<int>& faceIndex, const std::vector<char>& selected);

}  // namespace trueseams::plugin
