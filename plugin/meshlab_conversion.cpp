#include "meshlab_conversion.h"

#ifdef TRUESEAMS_MESHLAB_2025
#include <common/ml_document/mesh_document.h>
#else
#include <common/meshmodel.h>
#endif
#include <vcg/complex/allocate.h>

#include <cmath>
#include <vector>

namespace trueseams::plugin {

std::string meshArraysFromModel(const MeshModel& model, MeshArrays& out, LayerNeeds needs) {
  const CMeshO& cm = model.cm;
  const std::string name = model.label().toStdString();
  if (cm.fn == 0)
    return "layer '" + name + "' has no faces; TrueSeams needs the garment's triangle mesh";

  const bool wedge = model.hasDataMask(MeshModel::MM_WEDGTEXCOORD);
  const bool perVertex = model.hasDataMask(MeshModel::MM_VERTTEXCOORD);
  if (!wedge && !perVertex && needs == LayerNeeds::Texcoords)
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
    if (!wedge && perVertex)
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
  const size_t nv = arrays.positions.size(), nf = arrays.triangles.size();
  const bool wedge = arrays.wedgeTexcoords.size() == nf && nf > 0;
  const bool vq = arrays.vertexQuality.size() == nv && nv > 0;
  const bool fq = arrays.faceQuality.size() == nf && nf > 0;
  const bool vc = arrays.vertexColor.size() == nv && nv > 0;
  const bool fc = arrays.faceColor.size() == nf && nf > 0;
  int mask = 0;
  if (wedge) mask |= MeshModel::MM_WEDGTEXCOORD;
  if (vq) mask |= MeshModel::MM_VERTQUALITY;
  if (fq) mask |= MeshModel::MM_FACEQUALITY;
  if (vc) mask |= MeshModel::MM_VERTCOLOR;
  if (fc) mask |= MeshModel::MM_FACECOLOR;
  if (mask) mm->updateDataMask(mask);
  CMeshO& cm = mm->cm;
  auto vi = vcg::tri::Allocator<CMeshO>::AddVertices(cm, nv);
  for (size_t i = 0; i < nv; ++i, ++vi) {
    vi->P() = Point3m(Scalarm(arrays.positions[i][0]), Scalarm(arrays.positions[i][1]),
                      Scalarm(arrays.positions[i][2]));
    if (vq) vi->Q() = arrays.vertexQuality[i];
    if (vc) vi->C() = vcg::Color4b(arrays.vertexColor[i][0], arrays.vertexColor[i][1], arrays.vertexColor[i][2], 255);
  }
  auto fi = vcg::tri::Allocator<CMeshO>::AddFaces(cm, nf);
  for (size_t f = 0; f < nf; ++f, ++fi) {
    if (fq) fi->Q() = arrays.faceQuality[f];
    if (fc) fi->C() = vcg::Color4b(arrays.faceColor[f][0], arrays.faceColor[f][1], arrays.faceColor[f][2], 255);
    for (int k = 0; k < 3; ++k) {
      fi->V(k) = &cm.vert[static_cast<size_t>(arrays.triangles[f][k])];
      if (wedge) {
        fi->WT(k).U() = Scalarm(arrays.wedgeTexcoords[f][k][0]);
        fi->WT(k).V() = Scalarm(arrays.wedgeTexcoords[f][k][1]);
        fi->WT(k).N() = 0;
      }
    }
  }
  if (!arrays.edges.empty()) {
    auto ei = vcg::tri::Allocator<CMeshO>::AddEdges(cm, arrays.edges.size());
    for (size_t e = 0; e < arrays.edges.size(); ++e, ++ei)
      for (int k = 0; k < 2; ++k) ei->V(k) = &cm.vert[static_cast<size_t>(arrays.edges[e][k])];
  }
#ifdef TRUESEAMS_MESHLAB_2025
  mm->updateBoxAndNormals();
#else
  mm->UpdateBoxAndNormals();
#endif
  md.setCurrentMesh(mm->id());
  return mm;
}

void selectFaces(MeshModel& model, const std::vector<int>& faceIndex, const std::vector<char>& selected) {
  CMeshO& cm = model.cm;
  for (auto& v : cm.vert) v.ClearS();
  for (auto& f : cm.face) f.ClearS();
  for (size_t i = 0; i < selected.size() && i < faceIndex.size(); ++i) {
    const int f = faceIndex[i];
    if (selected[i] && f >= 0 && size_t(f) < cm.face.size() && !cm.face[size_t(f)].IsD()) cm.face[size_t(f)].SetS();
  }
}

}  // namespace trueseams::plugin
