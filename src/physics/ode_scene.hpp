#pragma once
// Internal: the ODE world of one lift test (bodies, geoms, joints, contacts). Owns every
// ODE object it creates and destroys them in its destructor.
#include <ode/ode.h>

#include <memory>
#include <stdexcept>
#include <vector>

#include "tactigrasp/physics/lift_protocol.hpp"

namespace tg::physics::detail {

/// Initialises ODE once per process (dInitODE2, throwing error handlers) and ODE's
/// per-thread data once per thread.
void ensure_ode_ready();

/// The input checks of run_lift_test (tg::Error).
void check_inputs(const hand::HandModel& hand, const LiftObject& object, const hand::HandState& state,
                  const LiftOptions& options);

/// Thrown by the installed ODE error/debug handlers.
struct OdeFailure : std::runtime_error {
  using std::runtime_error::runtime_error;
};

enum class GeomKind { object, table, link };

struct GeomTag {
  GeomKind kind = GeomKind::link;
  int link = -1;
};

struct JointDrive {
  int joint = -1;          ///< HandModel joint index
  dJointID id = nullptr;
  bool prismatic = false;
  double q0 = 0.0;         ///< joint value at creation (ODE's zero)
};

class OdeScene final : public LiftSimulator {
 public:
  OdeScene(const hand::HandModel& hand, const LiftObject& object, const Pose& T_world_palm,
           const Eigen::VectorXd& joint_values, const LiftOptions& options);
  ~OdeScene();
  OdeScene(const OdeScene&) = delete;
  OdeScene& operator=(const OdeScene&) = delete;

  /// Collides, steps once (QuickStep) and clears the contacts. Per-link normal forces on
  /// the object of this step are in link_normal_force() afterwards.
  void step() override;

  double joint_value(int j) const override;       ///< HandModel convention (q0 + ODE's reading)
  double joint_rate(int j) const override;
  /// Motor torque (revolute) or force (prismatic) the joint delivered in the last step,
  /// about its axis and anchor as they were when the step began (ODE's feedback frame).
  double joint_effort(int j) const override;
  /// The joint's one drive row (ODE's hinge or slider motor): reach `velocity` in this step
  /// with at most `limit` of torque (force) either way; `cfm` softens the row (a spring
  /// with the stop mapping), 0 keeps the world's. Joints have no other row about their axis
  /// (no ODE stops: their reaction would be unbounded), so `limit` bounds what the joint
  /// exerts whatever blocks it.
  void set_drive(int j, double velocity, double limit, double cfm) override;

  /// Kinematic palm: velocities that bring it to `target` in one step.
  void track_palm(const Pose& T_world_palm_target) override;
  Pose palm_pose() const override;    ///< T_world_palm (the palm link frame)
  Pose object_pose() const override;  ///< T_world_object (the mesh's frame)
  Pose link_pose(int link) const;
  Vec3 object_com() const override;
  /// False if any body's state is non-finite or faster than max_speed.
  bool healthy(double max_speed) const override;
  /// The object's kinetic energy (translation and rotation) per kilogram, J/kg.
  double object_specific_energy() const override;

  const std::vector<double>& link_normal_force() const override { return link_normal_; }
  int hand_contacts() const override { return hand_contacts_; }

 private:
  void build(const LiftObject& object, const Pose& T_world_palm, const Eigen::VectorXd& joint_values);
  void destroy();
  void collide_pair(dGeomID a, dGeomID b);
  void add_contact(const dContactGeom& g, dGeomID a, dGeomID b, bool table, int link);
  static void near_callback(void* data, dGeomID a, dGeomID b);
  static Pose body_pose(dBodyID b);

  const hand::HandModel& hand_;
  LiftOptions opt_;
  dWorldID world_ = nullptr;
  dSpaceID space_ = nullptr;
  dJointGroupID contact_group_ = nullptr;
  dTriMeshDataID mesh_data_ = nullptr;
  std::vector<double> mesh_vertices_;
  std::vector<int> mesh_indices_;
  dBodyID object_body_ = nullptr;
  Vec3 object_com_local_ = Vec3::Zero();  ///< COM in the object frame
  std::vector<dBodyID> link_bodies_;
  std::vector<Vec3> link_com_;             ///< body origin in the link frame
  std::vector<std::unique_ptr<GeomTag>> tags_;
  std::vector<JointDrive> joints_;         ///< per HandModel joint
  std::vector<dJointFeedback> joint_feedback_;
  // Per joint, its axis, anchor and child's centre of mass when the last step began: the
  // frame its feedback was computed in.
  struct EffortFrame {
    Vec3 axis = Vec3::Zero(), anchor = Vec3::Zero(), com = Vec3::Zero();
  };
  std::vector<EffortFrame> effort_frames_;
  std::vector<dJointFeedback> contact_feedback_;
  std::vector<int> contact_link_;
  std::vector<Vec3> contact_normal_;
  std::vector<dContactGeom> buffer_;
  std::vector<double> link_normal_;
  int hand_contacts_ = 0;
  dSurfaceParameters finger_surface_{};
  dSurfaceParameters table_surface_{};
};

}  // namespace tg::physics::detail
