#pragma once
// Solid operations implemented with CGAL (kept out of the public headers).
#include <vector>

#include "tactigrasp/geometry/trimesh.hpp"

namespace tg::geometry {

/// Boolean union of two closed, outward, non-self-intersecting meshes (CGAL
/// corefinement). Throws tg::Error when an input is unsuitable or the union fails.
TriMesh mesh_union(const TriMesh& a, const TriMesh& b);

/// Closed, outward convex hull of the points (CGAL), in a canonical form: each facet its
/// strictly convex polygon (no points inside it or on its edges) fanned from its smallest
/// vertex, vertices sorted by coordinates, faces sorted; so the same points, in any order,
/// give the same mesh on every call.
/// Throws tg::Error for fewer than four non-coplanar points.
TriMesh convex_hull(const std::vector<Vec3>& points);

/// True when some pair of non-adjacent faces intersects (CGAL). The mesh must be
/// edge-manifold (tg::Error otherwise).
bool self_intersects(const TriMesh& mesh);

}  // namespace tg::geometry
