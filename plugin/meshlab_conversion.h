#pragma once
// MeshLab layer -> plain arrays (mesh_arrays.h). Only this file and filter_trueseams.*
// see vcglib and Qt; the core never does.
#include <string>

#include "mesh_arrays.h"

class MeshDocument;
class MeshModel;

namespace trueseams::plugin {

/// Copies the live (non-deleted) vertices and faces of `model` into `out`, positions
/// with the layer's transformation matrix applied, texture coordinates per wedge when
/// the layer has them, else per vertex. Returns an empty string on success, else a
/// one-line message naming the layer and what is missing (no faces, no texture
/// coordinates, a non-triangle face); `out` is then left untouched.
std::string meshArraysFromModel(const MeshModel& model, MeshArrays& out);

/// Adds a new layer called `label` to `md` holding `arrays` (positions, triangles and,
/// when present, per-wedge texcoords), with normals and bounding box updated, and makes
/// it the current layer. Returns it.
MeshModel* addLayerFromArrays(MeshDocument& md, const MeshArrays& arrays, const std::string& label);

}  // namespace trueseams::plugin
