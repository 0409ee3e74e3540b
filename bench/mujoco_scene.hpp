#pragma once
// The lift test's scene in MuJoCo 2.2.2 (Debian's libmujoco), an independent simulator for
// cross-checking the ODE lift test (bench/mujoco_crosscheck.cpp, docs/results/lift-crosscheck.md).
// The MJCF is generated in memory from the project's own models, so both simulators lift the
// same thing:
//   hand    physics::lift_link_bodies: every link's primitives (box, cylinder, sphere; a mesh
//           as its bounding box), mass, centre of mass and inertia, as the ODE scene has them;
//           bodies nested along the URDF's joints (hinge or slide, axis and origin from the
//           HandModel), created at the executed joint values; no joint stops (as in ODE, the
//           protocol's drives keep each joint in its range: the range is stored, not enforced).
//   drives  ODE's motor row (reach a velocity with at most a torque either way;
//           LiftSimulator::set_drive) as a constraint of the same solve as the contacts: each
//           joint is a rotor (a massless body of 1e6 armature, turned at the commanded
//           velocity) carrying the link through a drive joint whose friction loss is the
//           limit, so a blocked joint presses with exactly its limit. A softened row (cfm > 0,
//           the worm lock's spring) is the spring-damper it stands for, an actuator on the
//           drive joint implicit in the velocity, with the rotor held. (MuJoCo's velocity
//           servo is not bounded: the implicit integrator's correction to a clamped servo's
//           force is not clamped.)
//   palm    a free body of 1e6 armature whose velocity is set each step to reach the
//           protocol's target pose (kinematic, as ODE's), colliding with the object only.
//   object  a free body with the LiftObject's mass, centre of mass and inertia; its mesh as
//           convex pieces (MuJoCo collides the convex hull of a mesh geom): convex_pieces.
//   table   a plane at LiftOptions::table_height.
// Contacts: elliptic friction cones, hand-object mu (torsion as MuJoCo's torsional
// coefficient, condim 4, when > 0), table_mu with the table, multi-point convex collision
// (multiccd), MujocoContact; Newton solver; implicit integrator at
// LiftOptions::time_step. The protocol itself is physics::run_lift_protocol, unchanged.
#include <mujoco/mujoco.h>

#include <string>
#include <vector>

#include "tactigrasp/geometry/trimesh.hpp"
#include "tactigrasp/physics/lift_protocol.hpp"

namespace tg::crosscheck {

/// MuJoCo's contact model: the settings that have no ODE counterpart.
struct MujocoContact {
  /// s; the contacts' time constant (solref, critically damped). MuJoCo's default 0.02 s is
  /// soft for a grasp; 2 time steps is its floor.
  double time_constant = 0.005;
  /// Frictional over normal impedance: at 1 MuJoCo's soft friction lets a squeezed object
  /// creep down; 10 holds it as Coulomb friction does.
  double impratio = 10;
  /// Iterations of the no-slip post-solve of the friction forces (0: off): without it a held
  /// Barrett grasp crept 1-8 mm relative to the palm.
  int noslip_iterations = 10;
  void validate(double time_step) const;  ///< throws tg::Error naming the field
};

/// kg m^2 (kg); the palm's armature: the contacts and the fingers move it by under 1e-6 of
/// what the tracking sets.
constexpr double kPalmArmature = 1e6;
/// kg m^2 (kg); a drive rotor's armature: it turns at the commanded velocity whatever loads it.
constexpr double kRotorArmature = 1e6;

/// The object as convex pieces, and how well their hulls cover it (volumes in m^3, measured
/// on a grid of cell `grid` m: in the mesh, in some hull, in a hull but not the mesh, in the
/// mesh but no hull).
struct ConvexPieces {
  std::vector<std::vector<Vec3>> pieces;  ///< point sets; MuJoCo collides their hulls
  bool convex = false;                    ///< one piece: the mesh's hull is within 2 % of it
  double mesh_volume = 0, hull_sum = 0;   ///< exact: the mesh's, and the pieces' hulls summed
  double grid = 0, grid_mesh = 0, grid_union = 0, grid_outside = 0, grid_missed = 0;
};

struct DecompositionOptions {
  int pieces = 64;              ///< clusters for a non-convex mesh (cup: 32 overfill its walls by 51 %, 64 by 23 %, 96 by 14 %)
  double convex_tolerance = 0.02;  ///< hull volume / mesh volume - 1 below this: convex
  double max_cell = 1.5e-3;     ///< m; grid cell at most this, and at most 1/40 of the longest side
  int iterations = 25;          ///< Lloyd iterations of the k-means
  std::uint64_t seed = 1;
  void validate() const;        ///< throws tg::Error naming the field
};

/// Voxel-cluster hulls: the mesh's interior sampled on a grid (z-ray parity per column),
/// the interior cells split by k-means into `pieces` clusters; each piece is its cells'
/// centres plus the mesh's vertices and face centroids nearest its centroid. A convex mesh
/// is one piece (its vertices). The mesh must be closed.
ConvexPieces convex_pieces(const geometry::TriMesh& mesh, const DecompositionOptions& options = {});

/// The MJCF of the lift scene (header comment) with the palm at T_world_palm and every hand
/// joint at 0 (MujocoScene sets the executed joint values).
std::string lift_mjcf(const hand::HandModel& hand, const physics::LiftObject& object, const ConvexPieces& pieces,
                      const Pose& T_world_palm, const physics::LiftOptions& options,
                      const MujocoContact& contact = {});

/// One lift scene in MuJoCo; owns its mjModel and mjData.
class MujocoScene final : public physics::LiftSimulator {
 public:
  /// Throws tg::Error with MuJoCo's message if the generated model does not compile.
  MujocoScene(const hand::HandModel& hand, const physics::LiftObject& object, const ConvexPieces& pieces,
              const Pose& T_world_palm, const Eigen::VectorXd& joint_values, const physics::LiftOptions& options,
              const MujocoContact& contact = {});
  ~MujocoScene() override;
  MujocoScene(const MujocoScene&) = delete;
  MujocoScene& operator=(const MujocoScene&) = delete;

  void step() override;
  double joint_value(int j) const override;
  double joint_rate(int j) const override;
  double joint_effort(int j) const override;
  void set_drive(int j, double velocity, double limit, double cfm) override;
  void track_palm(const Pose& T_world_palm_target) override;
  Pose palm_pose() const override;
  Pose object_pose() const override;
  Vec3 object_com() const override;
  bool healthy(double max_speed) const override;
  double object_specific_energy() const override;
  const std::vector<double>& link_normal_force() const override { return link_normal_; }
  int hand_contacts() const override { return hand_contacts_; }

  const mjModel* model() const { return m_; }
  const mjData* data() const { return d_; }
  int link_body(int link) const { return link_body_[link]; }  ///< MuJoCo body id
  int object_body() const { return object_body_; }
  int joint_id(int j) const { return joint_id_[j]; }  ///< MuJoCo joint id of the joint's rotor

 private:
  const hand::HandModel& hand_;
  physics::LiftOptions opt_;
  mjModel* m_ = nullptr;
  mjData* d_ = nullptr;
  std::vector<int> link_body_, joint_id_, body_link_;  // body_link_: MuJoCo body -> link, -1 else
  int object_body_ = -1;
  std::vector<double> link_normal_;
  std::vector<int> drive_dof_, drive_qpos_;  // per joint, its drive joint's (link on rotor) dof, qpos
  std::vector<double> rotor_rate_;   // per joint, its rotor's velocity in the coming step
  int hand_contacts_ = 0;
};

/// physics::run_lift_protocol on a MujocoScene; a model that does not compile or a MuJoCo
/// warning (e.g. a diverged step) is the status ode_error ("simulator error") with its message.
physics::LiftResult run_mujoco_lift_test(const hand::HandModel& hand, const physics::LiftObject& object,
                                         const ConvexPieces& pieces, const Pose& T_world_palm,
                                         const hand::HandState& state, const physics::LiftOptions& options,
                                         const MujocoContact& contact = {});

}  // namespace tg::crosscheck
