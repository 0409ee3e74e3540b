#pragma once
// Helpers shared by the geometry sources (not part of the public API).
#include <array>
#include <functional>
#include <vector>

#include "tactigrasp/core/pose.hpp"
#include "tactigrasp/core/rng.hpp"
#include "tactigrasp/geometry/primitives.hpp"
#include "tactigrasp/geometry/trimesh.hpp"

namespace tg::geometry::internal {

/// Triangles (indices into `polygon`) of a simple, possibly non-planar polygon by
/// CGAL's minimal-area hole triangulation; empty when CGAL finds none.
std::vector<std::array<int, 3>> triangulate_polygon(const std::vector<Vec3>& polygon);

// Builders of the procedural objects (objects.cpp), shared with families.cpp.
using Profile = std::vector<ProfilePoint>;

/// Appends n points of the circular arc (centre (rc, zc), radius) from angle a0 to a1;
/// the arc's start is the profile's last point already.
void arc(Profile& p, double rc, double zc, double radius, double a0, double a1, int n);

/// Appends n points of a cosine-eased transition from the last point to (r1, z1).
void ease(Profile& p, double r1, double z1, int n);

/// Appends a glass bowl with 2 mm walls: the outer wall bowl(u) for u in [0, 1] (bowl(0)
/// at height z0), a round rim, the inner wall 2 mm inside down to z0 + 8 mm, and the
/// inner floor's centre at z0 + 7 mm.
void glass_bowl(Profile& p, const std::function<ProfilePoint(double)>& bowl, double z0);

void translate(TriMesh& m, const Vec3& t);

/// Box of sides `size` centred at the origin whose faces are grids of squares of side
/// <= max_edge (so local surface fits find vertices near every contact).
TriMesh make_grid_box(const Vec3& size, double max_edge);

/// n points of the superellipse |x/ax|^e + |y/ay|^e = 1 at height z, centred at (cx, 0),
/// counter-clockwise about +z.
std::vector<Vec3> superellipse(double ax, double ay, double e, double cx, double z, int n);

/// Rock: an ellipsoidal icosphere with `radii` and 14 seeded radial bumps, standing on
/// z = 0 with its footprint centred on the z axis.
TriMesh make_rock(Rng& rng, const Vec3& radii);

/// The same mesh with vertices sorted by coordinates and faces sorted (each starting at
/// its smallest index): CGAL's corefinement returns its triangles in a run-dependent order.
TriMesh canonical_order(TriMesh m);

}  // namespace tg::geometry::internal
