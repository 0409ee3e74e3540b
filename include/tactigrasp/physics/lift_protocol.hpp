#pragma once
// The lift-and-shake protocol of run_lift_test (lift_test.hpp: drives, palm path, drop rules,
// score) over any rigid-body simulator, and the hand's rigid bodies as the lift test builds
// them. run_lift_test runs the protocol on ODE; a second simulator that builds the same
// bodies and implements LiftSimulator runs exactly the same test (bench/mujoco_crosscheck
// does so in MuJoCo).
#include <Eigen/Core>
#include <vector>

#include "tactigrasp/core/pose.hpp"
#include "tactigrasp/hand/hand_model.hpp"
#include "tactigrasp/physics/lift_test.hpp"

namespace tg::physics {

/// One simulated scene of a lift test: the object, the hand's links (joint j moves link
/// j + 1, HandModel order), the table. The protocol sets every joint's drive and the palm's
/// target before each step.
class LiftSimulator {
 public:
  virtual ~LiftSimulator() = default;
  /// Advances one LiftOptions::time_step. Afterwards link_normal_force() and hand_contacts()
  /// describe this step's hand-object contacts.
  virtual void step() = 0;
  virtual double joint_value(int j) const = 0;  ///< rad or m, HandModel convention
  virtual double joint_rate(int j) const = 0;
  /// Torque (force) the joint's drive delivered about its axis in the last step.
  virtual double joint_effort(int j) const = 0;
  /// The joint's one drive row: reach `velocity` in the coming step with at most `limit`
  /// of torque (force) either way. `cfm` > 0 softens the row as ODE's constraint force
  /// mixing does (with velocity = ERP / h * error and CFM = 1 / (h k + c), a spring k and
  /// damper c); 0: a stiff row.
  virtual void set_drive(int j, double velocity, double limit, double cfm) = 0;
  /// Kinematic palm: velocities that bring it to `T_world_palm_target` in the coming step.
  virtual void track_palm(const Pose& T_world_palm_target) = 0;
  virtual Pose palm_pose() const = 0;    ///< T_world_palm (the palm link frame)
  virtual Pose object_pose() const = 0;  ///< T_world_object (the mesh's frame)
  virtual Vec3 object_com() const = 0;   ///< world
  /// False if any body's state is non-finite or faster than max_speed (and 100 rad/s per m/s).
  virtual bool healthy(double max_speed) const = 0;
  /// The object's kinetic energy (translation and rotation) per kilogram, J/kg.
  virtual double object_specific_energy() const = 0;
  /// Per link: the normal force it exerted on the object in the last step, N.
  virtual const std::vector<double>& link_normal_force() const = 0;
  /// Hand-object contact points in the last step.
  virtual int hand_contacts() const = 0;
};

/// Runs the protocol (lift_test.hpp) on `sim`, built at `T_world_palm` and `joint_values`
/// (hand.joint_values of the executed state), into `result` (all but status failures of the
/// simulator itself and wall_time). `options` must be valid.
void run_lift_protocol(const hand::HandModel& hand, LiftSimulator& sim, const Pose& T_world_palm,
                       const Eigen::VectorXd& joint_values, const LiftOptions& options, LiftResult& result);

/// A link's collision shape as the simulated primitive that replaces it, in the link frame:
/// boxes, cylinders (along z) and spheres as they are; a mesh becomes its bounding box in
/// the shape frame (a box collides robustly with the object's mesh; a mesh-mesh pair needs
/// 4-20x the time and many contacts).
struct LinkPrimitive {
  hand::Shape::Type type = hand::Shape::Type::box;  ///< never mesh
  Vec3 size = Vec3::Zero();                          ///< box: full extents, m
  double radius = 0, length = 0;                     ///< cylinder, sphere; m
  Pose T_link_prim = Pose::Identity();
  double volume() const;  ///< m^3
};

/// A hand link as a rigid body of the lift test: its primitives, its mass (the URDF's, else
/// link_density times the primitives' volume, at least 1 g) spread over the primitives by
/// volume, and the resulting centre of mass and inertia.
struct LinkBody {
  std::vector<LinkPrimitive> primitives;
  double mass = 0;                    ///< kg
  Vec3 center_of_mass = Vec3::Zero(); ///< link frame
  Mat3 inertia = Mat3::Zero();        ///< about the centre of mass, link axes, kg m^2
};

/// Every link's body (HandModel link order), with LiftOptions::link_density.
std::vector<LinkBody> lift_link_bodies(const hand::HandModel& hand, double link_density);

}  // namespace tg::physics
