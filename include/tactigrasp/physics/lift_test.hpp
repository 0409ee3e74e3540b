#pragma once
// physics::run_lift_test: the dynamic lift-and-shake check of Dang & Allen 2014, Sec. 5.2.4,
// in ODE 0.16 (double precision). After a grasp has been executed (palm pose plus joint
// state, e.g. from sim::autograsp) the hand squeezes with bounded torques, lifts, shakes
// about its approach axis and holds; the object's motion relative to the palm gives the
// paper's score.
//
// Scene (world z up, table plane z = table_height):
//   object  an ODE trimesh body; its body frame sits at the centre of mass (the mesh is
//           shifted by -COM, as ODE requires), mass and inertia from `LiftObject::mass`
//           (geometry::compute_mass_properties: catalog mass or a density).
//   hand    one body per link, its frame at the link's centre of mass; each collision
//           shape becomes the ODE primitive of the same kind and size (box -> box,
//           cylinder -> cylinder, sphere -> sphere, mesh -> its bounding box). Link
//           masses from the URDF (links without one get link_density). The palm is
//           kinematic and follows the protocol's trajectory by velocity tracking.
//   joints   revolute -> hinge, prismatic -> slider, created at the executed joint values.
//            Each has one row about its axis, its drive (ODE's motor: a velocity reached
//            with a bounded torque either way), and no ODE stops: a stop's reaction is
//            unbounded, so a finger held on its stop, a ratchet or a lock while the table
//            pushed it into the object pressed hundreds of newtons. The drive keeps the
//            joint in its URDF range (its velocity is clipped at the range's ends).
// Limits: no joint exerts more than its drive's bound, whatever blocks it (table, object,
// range end, lock, ratchet); LiftResult::joint_limit and peak_joint_effort report both.
//   press   a closing joint squeezes with the DOF's squeeze limit, within the hand's
//           drive limit (hand.yaml force_limits: fingertip force times the fingertip's
//           lever about the joint, Joint::drive_limit).
//   hold    with a worm-drive model (non_backdrivable, worm_lock), what the drive holds
//           against a load that opens it: the larger of press and the hand's holding
//           limit (the per-finger payload at the fingertip, Joint::holding_limit); without
//           one, press (a torque-limited motor is back-driven beyond it).
//   coupled a mimic joint kept on its coupling: its hold when the hand states limits,
//           else coupling_factor times its leader's limit (the parallel jaw's gear).
//   non-closing DOFs (spread) are position-held at their executed values with hold_torque.
// Actuation per DOF with `closes`:
//   leader joint   velocity squeeze_speed toward `upper` with at most press, so a blocked
//                  joint presses with exactly press: N = torque / lever.
//   mimic joints   a velocity servo (at most `coupled`) keeps
//                  q = ratio * q_leader + offset + d, where d is the joint's offset at the
//                  executed state (breakaway already taken).
//   breakaway      (Dof::breakaway_torque > 0, the Barrett TorqueSwitch) once the leader is
//                  blocked (moves slower than 5 % of squeeze_speed) while its torque limit
//                  is >= breakaway_torque, its mimic joints decouple and close on their
//                  own at squeeze_speed with their press, as the distal link does after
//                  the clutch slips; the clutch re-engages once the DOF opens below the
//                  value at which it slipped (by more than ratchet_backlash). With a limit
//                  below breakaway_torque the clutch never slips and the coupling holds.
// The closing DOFs keep squeezing throughout: a rigid position lock (the BH8's worm drives
// taken literally) loses the preload at the first tenth of a millimetre of slip, since
// nothing in the model has the drivetrain's compliance; on 100 sampled grasps it let 94
// fall against 63 with the squeeze held (docs/results/lift-fidelity.md). Two opt-in
// models of the worm drive, which can be combined, both bounded by hold:
//   non_backdrivable  a ratchet: a closing joint that a load opens by more than
//                  ratchet_backlash past the most closed value it reached is driven back
//                  there; otherwise it presses on, so the preload stays and a load up to
//                  hold cannot back-drive the finger open.
//   worm_lock      a compliant lock: from lift-off on, as soon as a closing joint is stalled
//                  at q_s its drive becomes a one-sided spring of stiffness k and damping c
//                  relaxed at q_s + press / k (implicit in the drive row, with the soft
//                  contacts' mapping ERP = h k / (h k + c), CFM = 1 / (h k + c)). So the
//                  preload is press at q_s, falls if the object slips inward (to 0 at
//                  q_s + press / k) and rises, up to hold, if a load pushes the finger open;
//                  the fingertips no longer wind in along a curved surface dragging the
//                  object, as the pushing motors do. Coupled followers stay on their servo
//                  (after breakaway they lock the same way). With non_backdrivable too, the
//                  ratchet holds until a joint locks.
//
// Protocol (phases in this order): settle (hand holds its pose, object settles), squeeze
// (motors close), lift (palm rises lift_height along world +z, minimum-jerk profile),
// shake (palm rotates shake_angle * sin(2 pi n t / T) about its approach axis through the
// palm origin), hold. The protocol stops early when the object has left the hand after
// lift-off: no contact with any hand link for drop_contact_time (LiftEnd::left_hand), or
// its centre of mass drop_depth below its height at lift-off (LiftEnd::below_height); a
// dropped object is not shaken on, and its fall is not counted as slip. Score (paper's
// rule): 0 if the object fell (it left the hand, had no hand contact at the end, or rose
// less than drop_fraction * lift_height); 0.5 if, after lift-off (start of the lift phase)
// and while touching the hand, it moved relative to the palm by more than slip_distance or
// slip_angle at any time but stayed; 1 otherwise.
//
// Numerics follow the measured set-up (shared reference ode-lift-test-facts.md): QuickStep,
// 50 iterations, 1 ms steps, soft finger contacts with dContactApprox1 (mu a Coulomb
// coefficient), table contacts collided into a large buffer and culled to a few spread-out
// points, ODE's random generator seeded per test, auto-disable off, metres.
//
// Failure handling: ODE's error and debug handlers are replaced (once per process) by one
// that throws; run_lift_test catches it and returns LiftStatus::ode_error. States out of
// physical bounds (non-finite, any body faster than max_speed, the object's mechanical
// energy grown by more than max_specific_energy) stop the run with LiftStatus::unstable_simulation. ODE can still abort() from code paths that bypass its handlers;
// run_lift_test_isolated runs the test in a forked child so that such an abort becomes
// LiftStatus::crashed instead of taking the caller down.
//
// Threads: ODE's random seed and its handlers are process-global, so concurrent
// run_lift_test calls in one process are not deterministic; run tests in parallel as
// separate processes (run_lift_test_isolated forks one per call).
#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "tactigrasp/core/pose.hpp"
#include "tactigrasp/geometry/mass_properties.hpp"
#include "tactigrasp/geometry/trimesh.hpp"
#include "tactigrasp/hand/hand_model.hpp"

namespace tg::physics {

struct LiftOptions {
  // Contacts. Finger contacts are soft: soft_erp = h kp / (h kp + kd), soft_cfm = 1 / (h kp + kd).
  double mu = 1.0;                 ///< hand-object Coulomb coefficient (rubber on wood)
  double table_mu = 0.5;           ///< object-table and hand-table coefficient
  double contact_stiffness = 1e5;  ///< kp, N/m per contact point (working range 5e3-1e5)
  double contact_damping = 20;     ///< kd, N s/m per contact point
  /// m; torsional friction of finger contacts (soft finger): spin about the contact normal
  /// is resisted up to torsion * N per point (dContactRolling | dContactAxisDep, rhoN with
  /// dContactApprox1_N, rolling itself free). 0: point contacts, the object can spin about
  /// the finger-to-finger line (reference facts). Opt-in (3e-3 was measured).
  double torsion = 0.0;
  int link_contact_buffer = 16;    ///< link shape-object contacts collided before culling
  int link_contacts = 4;           ///< of which kept (deepest, then spread out)
  int table_contacts = 8;          ///< object-table contacts kept after culling
  int table_contact_buffer = 1024; ///< object-table contacts collided before culling

  // Integrator
  double time_step = 1e-3;         ///< s (2 ms: the pinch agrees, a Barrett grasp diverged; 5 ms slips)
  int iterations = 50;             ///< QuickStep iterations
  /// dWorldStep (direct LCP, exact friction cones of the linearised problem) instead of
  /// QuickStep; QuickStep's unconverged friction rows let a held object creep at a steady
  /// 2-3 mm/s relative to the palm (Barrett grasps, even in the hold phase). Opt-in: up to 2x
  /// the wall time (one grasp 9 s), and its per-step normal forces sway more (pinch end
  /// force -15..+17 % against the test's 10 %).
  bool exact_solver = false;
  double erp = 0.2;
  double cfm = 1e-5;
  double surface_layer = 1e-4;     ///< m, dWorldSetContactSurfaceLayer
  double gravity = 9.81;           ///< m/s^2 along world -z
  double table_height = 0.0;       ///< m; the table plane z = table_height
  bool table = true;               ///< false: no table (object starts in the hand)
  std::uint64_t seed = 1;          ///< ODE's generator (QuickStep's constraint order)

  // Actuation
  double squeeze_torque = 1.0;     ///< N m per closing revolute DOF
  double squeeze_force = 10.0;     ///< N per closing prismatic DOF
  /// Per-DOF override (N m or N by the leader joint's type); empty: the two above.
  Eigen::VectorXd squeeze_limits;
  double squeeze_speed = 0.5;      ///< rad/s or m/s closing target of the leader motors
  double hold_torque = 10.0;       ///< N m or N holding non-closing DOFs (spread)
  /// Mimic joints' servo limit / their leader's limit (> 1), for hands whose hand.yaml
  /// states no force limits (header comment, "Limits").
  double coupling_factor = 10.0;
  double servo_time = 0.02;        ///< s, time constant of the position servos
  /// Non-backdrivable closing joints (the BH8's worm drives): from the start of the
  /// squeeze a ratchet drives each closing joint back to the most closed value it reached
  /// (less the backlash), with at most its hold, while it keeps pressing with its squeeze
  /// limit, so the preload stays but a load below the hold cannot push the finger open
  /// (coupled followers stay on their servo; after breakaway they ratchet too). false
  /// (default): fingers are held by their torque-limited drives alone.
  bool non_backdrivable = false;
  /// Ratchet backlash: the ratchet holds the joint this far on the open side of the most
  /// closed value reached (rad for revolute, m for prismatic joints). Without it the
  /// ratchet catches the soft contacts' jitter and winds the squeeze up.
  double ratchet_backlash = 0.01;
  double ratchet_backlash_prismatic = 1e-3;
  /// Compliant worm-drive lock (header comment): from lift-off on, each stalled closing
  /// joint's drive becomes a one-sided spring (lock_stiffness, lock_damping) preloaded
  /// with the squeeze limit, at most its hold. false (default): the drives squeeze throughout.
  bool worm_lock = false;
  /// Lock spring of revolute closing joints, N m/rad; the preload (1 N m by default) winds
  /// it 3.3 mrad. On problems/physics/lift_fidelity.yaml 100 and 1000 did worse.
  double lock_stiffness = 300.0;
  double lock_damping = 0.05;              ///< N m s/rad
  double lock_stiffness_prismatic = 1e4;   ///< N/m (10 N: 1 mm)
  double lock_damping_prismatic = 20.0;    ///< N s/m
  double link_density = 1000.0;    ///< kg/m^3 for links without a URDF mass

  // Protocol, seconds and metres
  double settle_time = 0.2;
  double squeeze_time = 0.5;
  double lift_height = 0.15;
  double lift_time = 1.0;
  double shake_angle = 1.0471975511965976;  ///< rad (60 deg) amplitude about the approach axis
  double shake_time = 2.0;
  int shake_cycles = 1;            ///< full periods of the sine within shake_time
  double hold_time = 0.5;

  // Scoring
  double slip_distance = 2e-3;     ///< m (2 mm): "moved" beyond this
  double slip_angle = 0.03490658503988659;  ///< rad (2 deg)
  double drop_fraction = 0.5;      ///< fell if the object rose less than this * lift_height
  /// s; after lift-off, no contact between the object and any hand link for this long: the
  /// object has left the hand, the test ends (fell). A held object always touches a link.
  double drop_contact_time = 0.2;
  /// m; after lift-off, the object's centre of mass this far below its height at lift-off
  /// (the palm has risen: it toppled out of the hand, or fell with no table to catch it):
  /// the test ends (fell).
  double drop_depth = 0.05;

  // Safety and output
  double max_speed = 20.0;         ///< m/s; any body faster than this: unstable_simulation
  /// J/kg; the object's mechanical energy per kilogram (kinetic + g z) grown by more than
  /// this since the start: unstable_simulation. Only the hand adds energy (a fall keeps it):
  /// lifting a held object gives g * lift_height = 1.5 J/kg plus under 0.1 J/kg of motion
  /// (palm below 0.4 m/s, finger motors at 0.5 rad/s); 10 J/kg is 4.5 m/s on top.
  double max_specific_energy = 10.0;
  double record_interval = 0.0;    ///< s; > 0 records the trace every this often

  void validate() const;           ///< throws tg::Error naming the field
  double total_time() const {
    return settle_time + squeeze_time + lift_time + shake_time + hold_time;
  }
};

/// The object to lift: its mesh in the object frame (closed and outward), its mass
/// properties (mass, centre of mass, inertia about it, in object axes) and its pose.
struct LiftObject {
  geometry::TriMesh mesh;
  geometry::MassProperties mass;
  Pose T_world_object = Pose::Identity();
};

/// mesh + compute_mass_properties(mesh, {mass_kg or, if <= 0, density}) at the pose.
LiftObject make_lift_object(const geometry::TriMesh& mesh, double mass_kg, double density = 1000.0,
                            const Pose& T_world_object = Pose::Identity());

enum class LiftStatus {
  ok,         ///< the protocol ran to the end; the score is meaningful
  unstable_simulation,  ///< out of physical bounds (non-finite, max_speed, max_specific_energy): stopped, score 0
  ode_error,  ///< ODE reported an error through its handler: stopped, score 0
  crashed,    ///< (isolated runs) the child process died, e.g. ODE abort()
};
const char* status_name(LiftStatus s);
/// Inverse of status_name; throws tg::Error for an unknown name.
LiftStatus lift_status_from_string(const std::string& name);

enum class LiftPhase { settle, squeeze, lift, shake, hold };
const char* phase_name(LiftPhase p);

/// Why the protocol ended.
enum class LiftEnd {
  completed,     ///< it ran to the end of the hold
  left_hand,     ///< no hand contact for drop_contact_time after lift-off: dropped
  below_height,  ///< the object fell drop_depth below its lift-off height: dropped
  stopped,       ///< a status other than ok stopped it
};
const char* end_name(LiftEnd e);

/// Force of one hand link on the object, summed over its contact points (newtons).
struct LinkForce {
  int link = -1;
  std::string name;
  double normal_squeeze = 0.0;  ///< normal force at the end of the squeeze
  double normal_end = 0.0;      ///< normal force at the end of the test
  double normal_peak = 0.0;     ///< largest normal force after lift-off
};

/// One recorded sample; the pose is T_palm_object (the object frame in the palm frame).
struct TracePoint {
  double time = 0.0;
  LiftPhase phase = LiftPhase::settle;
  Vec3 position = Vec3::Zero();
  Eigen::Vector4d quaternion_wxyz = Eigen::Vector4d(1, 0, 0, 0);
  double slip_distance = 0.0;   ///< m, relative to the pose at lift-off (0 before)
  double slip_angle = 0.0;      ///< rad
  double object_height = 0.0;   ///< world z of the centre of mass
  int hand_contacts = 0;
  double normal_force = 0.0;    ///< sum over links, N
};

// A field added here goes into the ranks' layout too (src/experiments/wire.hpp), or MPI runs
// drop it.
struct LiftResult {
  LiftStatus status = LiftStatus::ok;
  std::string message;
  double score = 0.0;            ///< 0, 0.5 or 1
  bool fell = false;
  bool moved = false;
  LiftEnd end_reason = LiftEnd::completed;
  double ended_at = 0.0;            ///< s, simulated time at which the protocol stopped
  LiftPhase ended_phase = LiftPhase::settle;  ///< the phase it stopped in
  double last_contact_at = 0.0;     ///< s, the last time the object touched a hand link (0: never)
  double peak_slip_distance = 0.0;  ///< m, after lift-off, up to the last hand contact
  double peak_slip_angle = 0.0;     ///< rad, after lift-off, up to the last hand contact
  double rise = 0.0;                ///< m, object COM height gained from lift-off to the end
  int final_hand_contacts = 0;
  std::vector<LinkForce> forces;    ///< links that touched the object at some point
  double normal_force_squeeze = 0.0;  ///< sum over links, end of squeeze
  double normal_force_end = 0.0;
  /// Per DOF: the leader motor's delivered torque (or force) about its axis at the end of
  /// the squeeze, from joint feedback; equals the limit when the joint is blocked.
  Eigen::VectorXd delivered;
  /// Per joint: the bound on its torque (force) about its axis, the larger of what its
  /// drive presses and holds with (header comment), and the largest magnitude that joint
  /// feedback measured in any step from the squeeze on.
  Eigen::VectorXd joint_limit;
  Eigen::VectorXd peak_joint_effort;
  std::vector<int> breakaway_joints;  ///< joints that decoupled during the test
  double simulated_time = 0.0;   ///< s
  double wall_time = 0.0;        ///< s
  int steps = 0;
  std::vector<TracePoint> trace;  ///< when record_interval > 0
};

/// Lift outcomes counted for a batch's or a report's summary.
struct LiftTally {
  int tests = 0;
  int statuses[4] = {};  ///< by LiftStatus (ok, unstable_simulation, ode_error, crashed)
  int dropped = 0;       ///< status ok, ended early: the object left the hand
  void add(const LiftResult& r);
  int count(LiftStatus s) const { return statuses[static_cast<int>(s)]; }
};

/// Runs the protocol on an executed grasp: T_world_palm and `state` as sim::autograsp left
/// them (state.dofs sized num_dofs; frozen joints respected). Throws tg::Error only for
/// invalid options, a state of the wrong size, an object without positive mass or one
/// starting more than 1 mm below the table plane; every simulation failure is a status.
LiftResult run_lift_test(const hand::HandModel& hand, const LiftObject& object, const Pose& T_world_palm,
                         const hand::HandState& state, const LiftOptions& options = {});

/// The same in a forked child process; an abort or crash there gives LiftStatus::crashed.
/// Input errors are checked in the caller first (same tg::Error as run_lift_test).
LiftResult run_lift_test_isolated(const hand::HandModel& hand, const LiftObject& object, const Pose& T_world_palm,
                                  const hand::HandState& state, const LiftOptions& options = {});

/// Writes the trace as CSV: time,phase,x,y,z,qw,qx,qy,qz,slip_mm,slip_deg,object_height,
/// hand_contacts,normal_force. Throws tg::Error naming the file if it cannot be written.
void write_trace_csv(const LiftResult& result, const std::string& path);

}  // namespace tg::physics
