#pragma once
// TriMesh: an indexed triangle mesh in metres. Faces are counter-clockwise seen from
// outside (normals point out) once a mesh has been through repair (see mesh_io.hpp).
#include <Eigen/Geometry>
#include <array>
#include <vector>

#include "tactigrasp/core/pose.hpp"

namespace tg::geometry {

struct TriMesh {
  std::vector<Vec3> vertices;
  std::vector<std::array<int, 3>> faces;

  std::size_t num_vertices() const { return vertices.size(); }
  std::size_t num_faces() const { return faces.size(); }
  bool empty() const { return faces.empty(); }

  Eigen::AlignedBox3d bounding_box() const;
  /// Unit normal of face f (zero vector for a degenerate face).
  Vec3 face_normal(std::size_t f) const;
  double face_area(std::size_t f) const;
  double surface_area() const;
  /// Apply T to every vertex.
  void transform(const Pose& T);
};

}  // namespace tg::geometry
