#pragma once
// Conservative clearance bounds (internal to collision): lower bounds on the distance from
// an oriented box to the object's BVH or to the table half-space, from separating-axis
// gaps. World uses them to answer "no overlap" without an FCL query when a link shape's
// bounding box is provably clear, and to keep that answer while the box moves less than
// the bound (conservative advancement).
#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/math/bv/OBBRSS.h>

#include "tactigrasp/core/pose.hpp"
#include "tactigrasp/geometry/trimesh.hpp"

namespace tg::collision {

/// A box: centre and axes (columns of R) in some frame, half extents along the axes.
struct OrientedBox {
  Mat3 R = Mat3::Identity();
  Vec3 centre = Vec3::Zero();
  Vec3 half = Vec3::Zero();
};

/// A lower bound on the distance from `box` (in the mesh frame) to `mesh`, whose BVH (built
/// from its vertices and faces in order) is `bvh`; at most
/// `cap`; 0 or less for a box the bound cannot separate from the mesh. Not the tightest:
/// subtrees already within a factor of the bound are not searched. The search stops as
/// soon as some triangle may be within `floor` (then it returns 0, or the negative gap).
double box_mesh_clearance(const fcl::BVHModel<fcl::OBBRSSd>& bvh, const geometry::TriMesh& mesh,
                          const OrientedBox& box, double cap, double floor);

/// Signed distance from `box` to the half-space {x : n.x <= d} (n unit): exact; <= 0 when
/// they overlap.
double box_halfspace_clearance(const Vec3& n, double d, const OrientedBox& box);

/// The largest distance any point of a box of half extents `half` moves between poses
/// (R1, c1) and (R2, c2): attained at a corner, since the displacement is affine in the point.
double box_displacement(const Vec3& half, const Mat3& R1, const Vec3& c1, const Mat3& R2, const Vec3& c2);

}  // namespace tg::collision
