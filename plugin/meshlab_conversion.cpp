#include "meshlab_conversion.h"

#include <common/meshmodel.h>
#include <vcg/complex/allocate.h>

#include <cmath>
#include <vector>

namespace trueseams::plugin {

std::string meshArraysFromModel(const MeshModel& model, MeshArrays& out) {
  const CMeshO& cm = model.cm;
  const std::string name = model.label().toStdString();
  if (cm.fn == 0)
    return "layer '" + name + "' has no faces; TrueSeams needs the garment's triangle mesh";

  const bool wedge = model.hasDataMask(MeshModel::MM_WEDGTEXCOORD);
  const bool perVertex = model.hasDataMask(MeshModel::MM_VERTTEXCOORD);
  if (!wedge && !perVertex)
    return "layer '" + name +
           "' has no texture coordinates; TrueSeams reads the sewing pattern (2D pieces) "
           "from them: load a PLY with per-wedge texcoords (face property 'texcoord') or "
           "per-vertex texture coordinates";

  MeshArrays arrays;
  arrays.name = name;

  // MeshLab keeps deleted elements in its vectors until compaction: renumber the live ones.
  std::vector<int> remap(cm.vert.size(), -1);
  for (size_t i = 0; i < cm.vert.size(); ++i) {
    const CVertexO& v = cm.vert[i];
    if (v.IsD()) continue;
    // Tr is the identity unless the user moved the layer; an identity product is exact.
    const Point3m p = cm.Tr * v.cP();
    remap[i] = static_cast<int>(arrays.positions.size());
    arrays.positions.push_back({double(p[0]), double(p[1]), double(p[2])});
    if (!wedge)
      arrays.vertexTexcoords.push_back({double(v.cT().U()), double(v.cT().V())});
  }

  for (size_t f = 0; f < cm.face.size(); ++f) {
    const CFaceO& face = cm.face[f];
    if (face.IsD()) continue;
    if (face.VN() != 3)
      return "layer '" + name + "': face " + std::to_string(f) + " is not a triangle";
    std::array<int, 3> tri{};
    for (int k = 0; k < 3; ++k) {
      const CVertexO* v = face.cV(k);
      const size_t vi = static_cast<size_t>(v - &cm.vert[0]);
      if (vi >= remap.size() || remap[vi] < 0)
        return "layer '" + name + "': face " + std::to_string(f) +
               " references a deleted vertex (run Cleaning > Remove Unreferenced Vertices)";
      tri[k] = remap[vi];
    }
    arrays.triangles.push_back(tri);
    arrays.faceIndex.push_back(static_cast<int>(f));
    if (wedge) {
      std::array<std::array<double, 2>, 3> uv{};
      for (int k = 0; k < 3; ++k)
        uv[k] = {double(face.cWT(k).U()), double(face.cWT(k).V())};
      arrays.wedgeTexcoords.push_back(uv);
    }
  }

  out = std::move(arrays);
  return {};
}

MeshModel* addLayerFromArrays(MeshDocument& md, const MeshArrays& arrays, const std::string& label) {
  MeshModel* mm = md.addNewMesh("", QString::fromStdString(label), true);
  const bool wedge = arrays.wedgeTexcoords.size() == arrays.triangles.size() && !arrays.triangles.empty();
  if (wedge) mm->updateDataMask(MeshModel::MM_WEDGTEXCOORD);
  CMeshO& cm = mm->cm;
  auto vi = vcg::tri::Allocator<CMeshO>::AddVertices(cm, arrays.positions.size());
  for (size_t i = 0; i < arrays.positions.size(); ++i, ++vi)
    vi->P() = Point3m(Scalarm(arrays.positions[i][0]), Scalarm(arrays.positions[i][1]),
                      Scalarm(arrays.positions[i][2]));
  auto fi = vcg::tri::Allocator<CMeshO>::AddFaces(cm, arrays.triangles.size());
  for (size_t f = 0; f < arrays.triangles.size(); ++f, ++fi) {
    for (int k = 0; k < 3; ++k) {
      fi->V(k) = &cm.vert[static_cast<size_t>(arrays.triangles[f][k])];
      if (wedge) {
        fi->WT(k).U() = Scalarm(arrays.wedgeTexcoords[f][k][0]);
        fi->WT(k).V() = Scalarm(arrays.wedgeTexcoords[f][k][1]);
        fi->WT(k).N() = 0;
      }
    }
  }
  mm->UpdateBoxAndNormals();
  md.setCurrentMesh(mm->id());
  return mm;
}

}  // namespace trueseams::plugin
