#pragma once
// Closed, watertight, outward-oriented triangle meshes of simple shapes, centred at the
// origin (metres). Every generator here returns a 2-manifold without boundary whose faces
// are counter-clockwise seen from outside (positive signed volume).
#include <vector>

#include "tactigrasp/geometry/trimesh.hpp"

namespace tg::geometry {

/// Axis-aligned box with side lengths `size` (x, y, z): 8 vertices, 12 triangles.
TriMesh make_box(const Vec3& size);

/// Cylinder about the z axis, z in [-height/2, height/2]; `segments` >= 3 around.
/// 4 * segments triangles (caps are fans to a centre vertex).
TriMesh make_cylinder(double radius, double height, int segments = 64);

/// Icosphere: the icosahedron subdivided `subdivisions` times (20 * 4^s triangles),
/// vertices on the sphere. Volume is slightly below 4/3 pi r^3 (inscribed polyhedron).
TriMesh make_sphere(double radius, int subdivisions = 3);

/// Icosphere scaled by `radii` along x, y, z.
TriMesh make_ellipsoid(const Vec3& radii, int subdivisions = 3);

/// A point (r, z) of a lathe profile: distance from the z axis and height.
struct ProfilePoint {
  double r = 0;
  double z = 0;
};

/// Surface of revolution about z. The profile runs from the axis (first point, r = 0)
/// to the axis (last point, r = 0); interior points need r > 0. Walking the profile,
/// the solid lies to the left in the (r, z) half-plane (e.g. bottom centre -> outer wall
/// upward -> rim -> inner wall downward -> inner bottom centre for a cup), which makes
/// the normals point out. Throws tg::Error for a malformed profile.
TriMesh make_lathe(const std::vector<ProfilePoint>& profile, int segments = 64);

/// The general ring-stacked surface behind make_lathe and make_tube: consecutive rings
/// (closed loops with the same number of points, >= 3) are joined by quads split into
/// triangles; the first and/or last ring may be a single point (a pole; the surface is
/// closed there by a fan). The caller orders each ring counter-clockwise about the
/// direction from the previous ring to the next, so the normals point out.
TriMesh make_ring_surface(const std::vector<std::vector<Vec3>>& rings);

/// A tube of elliptical cross-section (semi-axes `a` along N = binormal x tangent and `b`
/// along `binormal`) swept along the open polyline `path`, whose points must lie in a
/// plane perpendicular to `binormal`. The ends are closed by flat caps.
TriMesh make_tube(const std::vector<Vec3>& path, const Vec3& binormal, double a, double b,
                  int segments = 24);

}  // namespace tg::geometry
