#pragma once
// Exact point queries on the primitives hand links are made of, and on triangles. Used to
// measure contact gaps and link-surface normals without another FCL call.
#include "tactigrasp/core/pose.hpp"
#include "tactigrasp/hand/hand_model.hpp"

namespace tg::collision {

/// Closest point to `p` on the triangle (a, b, c) (Ericson, Real-Time Collision Detection 5.1.5).
Vec3 closest_point_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c);

/// Signed distance from `p` (in the shape frame) to the surface of `shape`: positive
/// outside, negative inside. `normal`, if given, receives the unit outward surface normal
/// at the closest surface point. Box, sphere and cylinder are exact; a mesh shape uses the
/// closest triangle, with the sign from that triangle's normal.
double shape_signed_distance(const hand::Shape& shape, const Vec3& p, Vec3* normal = nullptr);

/// Smallest extent of the shape across any direction through it (box: smallest side;
/// sphere and cylinder: the smaller of diameter and length; mesh: smallest bounding-box
/// side). A body moving less than this per step cannot pass through anything unseen.
double shape_thickness(const hand::Shape& shape);

}  // namespace tg::collision
