#pragma once
// collision::World: an FCL scene of hand links (each link's collision shapes), one object
// mesh (an OBBRSS BVH) and an optional table half-space, all in one "world" frame. Each
// thread owns its own World: queries mutate only this World's counters and FCL caches.
//
// Queries, in increasing cost (measured, 10k-triangle object, Barrett link):
//   link_collides   boolean, stops at the first overlapping triangle       ~5 us
//   contacts        every triangle overlapping the link (or the link grown by
//                   WorldOptions::contact_margin), one point per triangle   ~20-150 us
//   distance        link-object distance with closest points               ~0.2-1 ms
//
// Boolean and contact queries are first put to a clearance bound (WorldOptions::certify):
// a lower bound on the distance from the shape's bounding box to the object (separating-
// axis gaps against the object's BVH) or to the table. A shape proven farther than 10 um
// (sqrt(3) contact margins more for grown contacts: a grown box's corner reach) is
// answered "apart" without FCL, and the bound is kept as a certificate while the box moves
// less than it (conservative advancement: stepping and bisecting links re-use it). The answers are FCL's: only
// shapes that FCL also finds apart are skipped.
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "tactigrasp/core/pose.hpp"
#include "tactigrasp/geometry/trimesh.hpp"
#include "tactigrasp/hand/hand_model.hpp"

namespace tg::collision {

enum class Body { object, table };
const char* body_name(Body b);

/// One contact between a link and a body, in the world frame.
struct ContactPoint {
  int link = -1;
  Body body = Body::object;
  int triangle = -1;              ///< object face index (Body::table: -1)
  Vec3 point = Vec3::Zero();      ///< on the body's surface
  Vec3 normal = Vec3::UnitZ();    ///< the body's outward surface normal at `point` (unit)
  double depth = 0.0;             ///< FCL penetration depth of the (possibly grown) link
};

struct DistanceResult {
  bool in_collision = false;      ///< then distance is 0 and the points are not meaningful
  double distance = 0.0;          ///< metres, link to object
  Vec3 point_link = Vec3::Zero();    ///< closest point on the link, world frame
  Vec3 point_object = Vec3::Zero();  ///< closest point on the object, world frame
};

/// Number of FCL queries issued by a World (for benchmarks).
struct QueryCounts {
  std::uint64_t collide = 0;   ///< boolean link-body collide calls (per link shape)
  std::uint64_t contacts = 0;  ///< contact-returning collide calls (per link shape)
  std::uint64_t distance = 0;  ///< distance calls (per link shape)
  std::uint64_t certified = 0;  ///< boolean or contact queries answered by a clearance bound, not FCL
  std::uint64_t bounds = 0;     ///< clearance bounds searched in the object's BVH
  std::uint64_t total() const { return collide + contacts + distance; }  ///< FCL queries
};

struct WorldOptions {
  /// contacts(link, grown = true) grows every link shape by this much (metres) so that
  /// triangles within this gap count as touching. Default 0.2 mm (autograsp's invariant).
  double contact_margin = 2e-4;
  /// Cap on triangles reported by one contacts() call per link shape.
  int max_contacts = 2000;
  /// Answer boolean and contact queries from clearance bounds where they prove a shape
  /// apart (see above). false: every query goes to FCL, the reference the bounded path is
  /// tested against (same answers) and benchmarked against (bench_autograsp).
  bool certify = true;
  void validate() const;  ///< throws tg::Error
};

class World {
 public:
  /// The object mesh is given in the object frame; it must be non-empty (tg::Error).
  World(const hand::HandModel& hand, const geometry::TriMesh& object, WorldOptions options = {});
  ~World();
  World(World&&) noexcept;
  World& operator=(World&&) noexcept;
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  /// Table as the half-space {x : n.x <= offset} in the world frame (n is normalised).
  void set_table(const Vec3& normal, double offset);
  void clear_table();
  bool has_table() const;

  void set_object_pose(const Pose& T_world_object);
  const Pose& object_pose() const;
  const geometry::TriMesh& object() const;  ///< in the object frame

  /// Places every link: T_world_link = T_world_palm * k.T_palm_link[link].
  void set_hand_pose(const Pose& T_world_palm, const hand::Kinematics& k);
  void set_link_pose(int link, const Pose& T_world_link);
  const Pose& link_pose(int link) const;
  int num_links() const;
  /// True if the link has at least one collision shape.
  bool link_has_geometry(int link) const;

  /// Does any shape of the link overlap the object or the table?
  bool link_collides(int link) const;
  /// The first body the link overlaps, if any (object checked first).
  std::optional<Body> link_collision(int link) const;
  bool any_collision() const;

  /// One contact per overlapping object triangle (the point on that triangle closest to
  /// FCL's contact point, the face normal) and one per overlapping table contact. With
  /// `grown`, the link shapes are grown by contact_margin. Not reduced; see sim::reduce.
  std::vector<ContactPoint> contacts(int link, bool grown = false) const;

  /// Link-object distance (the table is ignored).
  DistanceResult distance(int link) const;

  /// Signed distance from a world point to the link's surface (min over its shapes;
  /// negative inside), with the link's outward normal there. +inf for a link without shapes.
  double link_signed_distance(int link, const Vec3& p_world, Vec3* normal_world = nullptr) const;

  const QueryCounts& counts() const;
  void reset_counts();
  const WorldOptions& options() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace tg::collision
