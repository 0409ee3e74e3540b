#pragma once
// Combinatorial checks of a TriMesh: edges, boundaries, manifoldness, components and
// orientation. Edges are undirected vertex pairs; a manifold edge has exactly two faces,
// a boundary edge one, a non-manifold edge three or more.
#include <array>
#include <string>
#include <vector>

#include "tactigrasp/geometry/trimesh.hpp"

namespace tg::geometry {

struct MeshReport {
  std::size_t num_vertices = 0;
  std::size_t num_faces = 0;
  std::size_t num_edges = 0;
  std::size_t num_components = 0;      ///< face components connected through edges
  std::size_t boundary_edges = 0;      ///< edges with one face
  std::size_t boundary_loops = 0;      ///< connected chains of boundary edges
  std::size_t non_manifold_edges = 0;  ///< edges with three or more faces
  std::size_t non_manifold_vertices = 0;  ///< vertices whose faces form several fans
  std::size_t inconsistent_edges = 0;  ///< two-face edges traversed the same way by both
  std::size_t degenerate_faces = 0;    ///< repeated index or zero area
  bool manifold = false;  ///< no non-manifold edge or vertex
  bool closed = false;    ///< manifold, no boundary, consistently oriented, non-empty
  double signed_volume = 0;  ///< divergence-theorem volume; > 0 when closed and outward
  /// First non-manifold edge (vertex indices), for error messages; {-1,-1} if none.
  std::array<int, 2> first_non_manifold_edge{-1, -1};
};

/// Full report of `mesh` (O(F log F)).
MeshReport analyze_mesh(const TriMesh& mesh);

/// Connected component id of every face (through shared edges), ids 0.. in order of
/// first face; returns the number of components.
std::size_t face_components(const TriMesh& mesh, std::vector<int>& component);

/// Give each extra fan of faces around a non-manifold vertex its own copy of the vertex
/// (same position). Returns the number of vertices split.
std::size_t split_non_manifold_vertices(TriMesh& mesh);

/// Signed volume enclosed by the faces (sum of signed tetrahedra from the bbox centre).
double signed_volume(const TriMesh& mesh);

/// One-line summary, e.g. "closed manifold, 1 component, 0 boundary edges".
std::string describe(const MeshReport& report);

}  // namespace tg::geometry
