#pragma once
// The one grasping scene every module executes grasps in: a hand, an object (mesh, mass
// properties, friction), where the object is believed to be, where it really is, an
// optional table, and the collision world of all of them.
//
// Pose uncertainty (paper Sec. 4.1) is explicit: the nominal pose is where the object was
// placed and where grasps are planned; set_object_pose moves the true object (a pose
// error) without changing the nominal pose, and reset_object_pose puts it back.
//
// The object and its surface index are shared and immutable, so a copy is cheap; every
// copy owns a new collision world (FCL objects are not shared between threads): a parallel
// loop copies the scene once per thread. The scene keeps a pointer to the hand, which must
// outlive it (as TactileSensor does).
#include <memory>
#include <optional>
#include <string>

#include "tactigrasp/collision/world.hpp"
#include "tactigrasp/geometry/objects.hpp"
#include "tactigrasp/geometry/surface_fit.hpp"
#include "tactigrasp/hand/hand_model.hpp"
#include "tactigrasp/sim/autograsp.hpp"
#include "tactigrasp/sim/placement.hpp"

namespace tg::sim {

/// The support plane as the half-space {x : normal . x <= offset} of the world; it blocks
/// the hand and carries the object.
struct Table {
  Vec3 normal = Vec3::UnitZ();
  double offset = 0.0;
};

class Scene {
 public:
  /// The object at `T_world_object` (its nominal and true pose), with or without a table.
  Scene(const hand::HandModel& hand, std::shared_ptr<const geometry::ResolvedObject> object,
        std::optional<Table> table, const Pose& T_world_object);
  /// The world is the object frame; no table.
  static Scene free_space(const hand::HandModel& hand,
                          std::shared_ptr<const geometry::ResolvedObject> object);
  /// The object standing on the table top z = 0 (table_top_pose), the paper's set-up.
  static Scene on_table(const hand::HandModel& hand,
                        std::shared_ptr<const geometry::ResolvedObject> object);

  Scene(const Scene& other);  ///< shares the object; a new world in the same state
  Scene& operator=(const Scene& other);
  Scene(Scene&&) noexcept;
  Scene& operator=(Scene&&) noexcept;
  ~Scene();

  const hand::HandModel& hand() const { return *hand_; }
  const geometry::ResolvedObject& object() const { return *object_; }
  const std::shared_ptr<const geometry::ResolvedObject>& object_ptr() const { return object_; }
  const geometry::TriMesh& mesh() const { return object_->mesh; }
  /// The object's Coulomb friction coefficient (its catalog entry's, or the default).
  double friction() const { return object_->info.friction; }
  /// The object surface's index for the tactile pads' local fits (object frame).
  const geometry::SurfaceIndex& surface() const { return *surface_; }
  const std::optional<Table>& table() const { return table_; }

  /// Where the object was placed: grasps are planned and started relative to this pose.
  const Pose& nominal_object_pose() const { return T_world_nominal_; }
  /// Where the object really is (the collision world's object pose).
  const Pose& object_pose() const;
  /// Moves the true object (a pose error); the nominal pose stays.
  void set_object_pose(const Pose& T_world_object);
  void reset_object_pose() { set_object_pose(T_world_nominal_); }
  /// The centre of mass at the nominal pose, world frame.
  Vec3 nominal_com() const { return T_world_nominal_ * object_->mass.center_of_mass; }

  collision::World& world() { return *world_; }
  const collision::World& world() const { return *world_; }

 private:
  const hand::HandModel* hand_;
  std::shared_ptr<const geometry::ResolvedObject> object_;
  std::shared_ptr<const geometry::SurfaceIndex> surface_;
  std::optional<Table> table_;
  Pose T_world_nominal_ = Pose::Identity();
  std::unique_ptr<collision::World> world_;
};

/// Executes a grasp planned relative to the object's nominal pose on the scene's true
/// object: the palm starts at nominal_object_pose() * grasp.T_object_palm with the grasp's
/// DOF values, approaches (options.approach) and closes (autograsp). The result is in the
/// world frame.
AutograspResult execute_grasp(Scene& scene, const GraspSpec& grasp, const AutograspOptions& options = {});

/// A catalog name or mesh file resolved (geometry::resolve_object) into the shared form a
/// scene holds.
std::shared_ptr<const geometry::ResolvedObject> load_object(const std::string& name_or_file,
                                                            const geometry::ResolveOptions& options);

}  // namespace tg::sim
