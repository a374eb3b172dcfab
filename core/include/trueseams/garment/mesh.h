#pragma once
// The triangle mesh type shared by every stage. Points are double precision because
// seam geometry lives at 0.01 mm scale on garments a metre across.
#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>

namespace trueseams {

struct MeshTraits : public OpenMesh::DefaultTraits {
  typedef OpenMesh::Vec3d Point;
  typedef OpenMesh::Vec3d Normal;
  VertexAttributes(OpenMesh::Attributes::Status);
  EdgeAttributes(OpenMesh::Attributes::Status);
  FaceAttributes(OpenMesh::Attributes::Status);
  HalfedgeAttributes(OpenMesh::Attributes::PrevHalfedge);
};

using TriMesh = OpenMesh::TriMesh_ArrayKernelT<MeshTraits>;
using VertexHandle = OpenMesh::VertexHandle;
using FaceHandle = OpenMesh::FaceHandle;
using HalfedgeHandle = OpenMesh::HalfedgeHandle;
using EdgeHandle = OpenMesh::EdgeHandle;
using Vec2d = OpenMesh::Vec2d;
using Vec3d = OpenMesh::Vec3d;

/// Twice the signed area of triangle (a, b, c); > 0 when counter-clockwise.
inline double orient2d(const Vec2d& a, const Vec2d& b, const Vec2d& c) {
  return (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
}

}  // namespace trueseams
