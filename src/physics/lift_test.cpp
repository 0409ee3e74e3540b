// The lift-and-shake protocol (Dang & Allen 2014, Sec. 5.2.4) on a LiftSimulator; run_lift_test
// runs it on an OdeScene.
#include "tactigrasp/physics/lift_test.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>

#include "physics/ode_scene.hpp"
#include "tactigrasp/physics/lift_protocol.hpp"
#include "tactigrasp/core/error.hpp"
#include "tactigrasp/core/file.hpp"

namespace tg::physics {
namespace {

void require(bool ok, const char* field, const char* what) {
  if (!ok) throw Error(std::string("lift options: ") + field + " " + what);
}

// Per-DOF actuation plan: the leader joint and its mimic followers.
struct DofDrive {
  int leader = -1;
  bool closes = false;
  double limit = 0.0;            // squeeze torque/force asked for
  bool can_break = false;        // breakaway possible at this limit
  bool broken = false;
  double broke_at = 0.0;         // the leader's value when the clutch slipped
  std::vector<int> followers;
  std::vector<double> follower_delta;  // offset from the coupling, kept while coupled
};

// What one joint's drive may exert (header comment, "Limits"): `press` closing, `hold`
// against a load that opens it, `coupled` keeping a mimic joint on its coupling.
struct JointBound {
  double press = 0.0, hold = 0.0, coupled = 0.0;
};

// `want` within the hand's stated limit (0: none stated).
double within(double want, double hand_limit) { return hand_limit > 0 ? std::min(want, hand_limit) : want; }

int to_steps(double seconds, double h) { return static_cast<int>(std::lround(seconds / h)); }

}  // namespace

void LiftOptions::validate() const {
  auto positive = [](double v) { return std::isfinite(v) && v > 0; };
  auto non_negative = [](double v) { return std::isfinite(v) && v >= 0; };
  require(non_negative(mu), "mu", "must be >= 0");
  require(non_negative(table_mu), "table_mu", "must be >= 0");
  require(non_negative(torsion), "torsion", "must be >= 0 (m)");
  require(positive(contact_stiffness), "contact_stiffness", "must be > 0 (N/m)");
  require(non_negative(contact_damping), "contact_damping", "must be >= 0 (N s/m)");
  require(link_contact_buffer >= 1 && link_contact_buffer <= 256, "link_contact_buffer", "must be in [1, 256]");
  require(link_contacts >= 1 && link_contacts <= link_contact_buffer, "link_contacts", "must be in [1, link_contact_buffer]");
  require(table_contacts >= 1, "table_contacts", "must be >= 1");
  require(table_contact_buffer >= table_contacts, "table_contact_buffer", "must be >= table_contacts");
  require(positive(time_step) && time_step <= 0.01, "time_step", "must be in (0, 0.01] s");
  require(iterations >= 1, "iterations", "must be >= 1");
  require(positive(erp) && erp <= 1, "erp", "must be in (0, 1]");
  require(non_negative(cfm), "cfm", "must be >= 0");
  require(non_negative(surface_layer), "surface_layer", "must be >= 0 (m)");
  require(non_negative(gravity), "gravity", "must be >= 0 (m/s^2)");
  require(std::isfinite(table_height), "table_height", "must be finite");
  require(non_negative(squeeze_torque), "squeeze_torque", "must be >= 0 (N m)");
  require(non_negative(squeeze_force), "squeeze_force", "must be >= 0 (N)");
  for (Eigen::Index i = 0; i < squeeze_limits.size(); ++i)
    require(non_negative(squeeze_limits[i]), "squeeze_limits", "entries must be >= 0");
  require(positive(squeeze_speed), "squeeze_speed", "must be > 0");
  require(non_negative(hold_torque), "hold_torque", "must be >= 0");
  require(positive(servo_time), "servo_time", "must be > 0 (s)");
  require(non_negative(ratchet_backlash), "ratchet_backlash", "must be >= 0 (rad)");
  require(non_negative(ratchet_backlash_prismatic), "ratchet_backlash_prismatic", "must be >= 0 (m)");
  require(positive(lock_stiffness), "lock_stiffness", "must be > 0 (N m/rad)");
  require(non_negative(lock_damping), "lock_damping", "must be >= 0 (N m s/rad)");
  require(positive(lock_stiffness_prismatic), "lock_stiffness_prismatic", "must be > 0 (N/m)");
  require(non_negative(lock_damping_prismatic), "lock_damping_prismatic", "must be >= 0 (N s/m)");
  require(std::isfinite(coupling_factor) && coupling_factor > 1, "coupling_factor", "must be > 1");
  require(positive(link_density), "link_density", "must be > 0 (kg/m^3)");
  require(non_negative(settle_time), "settle_time", "must be >= 0 (s)");
  require(non_negative(squeeze_time), "squeeze_time", "must be >= 0 (s)");
  require(positive(lift_height), "lift_height", "must be > 0 (m)");
  require(positive(lift_time), "lift_time", "must be > 0 (s)");
  require(non_negative(shake_angle) && shake_angle <= M_PI, "shake_angle", "must be in [0, pi] rad");
  require(non_negative(shake_time), "shake_time", "must be >= 0 (s)");
  require(shake_cycles >= 0, "shake_cycles", "must be >= 0");
  require(non_negative(hold_time), "hold_time", "must be >= 0 (s)");
  require(positive(slip_distance), "slip_distance", "must be > 0 (m)");
  require(positive(slip_angle), "slip_angle", "must be > 0 (rad)");
  require(std::isfinite(drop_fraction) && drop_fraction > 0 && drop_fraction < 1, "drop_fraction",
          "must be in (0, 1)");
  require(positive(drop_contact_time), "drop_contact_time", "must be > 0 (s)");
  require(positive(drop_depth), "drop_depth", "must be > 0 (m)");
  require(positive(max_speed), "max_speed", "must be > 0 (m/s)");
  require(positive(max_specific_energy), "max_specific_energy", "must be > 0 (J/kg)");
  require(non_negative(record_interval), "record_interval", "must be >= 0 (s)");
  require(total_time() / time_step < 1e8, "time_step", "gives too many steps for the protocol");
}

const char* status_name(LiftStatus s) {
  switch (s) {
    case LiftStatus::ok: return "ok";
    case LiftStatus::unstable_simulation: return "unstable_simulation";
    case LiftStatus::ode_error: return "ode_error";
    case LiftStatus::crashed: return "crashed";
  }
  return "?";
}

LiftStatus lift_status_from_string(const std::string& s) {
  for (LiftStatus v : {LiftStatus::ok, LiftStatus::unstable_simulation, LiftStatus::ode_error, LiftStatus::crashed})
    if (s == status_name(v)) return v;
  throw Error("lift status: unknown name '" + s + "'");
}

const char* end_name(LiftEnd e) {
  switch (e) {
    case LiftEnd::completed: return "completed";
    case LiftEnd::left_hand: return "left_hand";
    case LiftEnd::below_height: return "below_height";
    case LiftEnd::stopped: return "stopped";
  }
  return "?";
}

const char* phase_name(LiftPhase p) {
  switch (p) {
    case LiftPhase::settle: return "settle";
    case LiftPhase::squeeze: return "squeeze";
    case LiftPhase::lift: return "lift";
    case LiftPhase::shake: return "shake";
    case LiftPhase::hold: return "hold";
  }
  return "?";
}

void LiftTally::add(const LiftResult& r) {
  ++tests;
  ++statuses[static_cast<int>(r.status)];
  dropped += r.status == LiftStatus::ok && r.end_reason != LiftEnd::completed;
}

LiftObject make_lift_object(const geometry::TriMesh& mesh, double mass_kg, double density, const Pose& T_world_object) {
  geometry::MassOptions mo;
  mo.mass = mass_kg > 0 ? mass_kg : 0.0;
  mo.density = density;
  mo.validate();
  LiftObject o;
  o.mesh = mesh;
  o.mass = geometry::compute_mass_properties(mesh, mo);
  o.T_world_object = T_world_object;
  return o;
}

namespace detail {

// m; the deepest an object may start below the table plane (ODE's contacts rest within
// about 0.1 mm of it).
constexpr double kTablePenetrationTolerance = 1e-3;

void check_inputs(const hand::HandModel& hand, const LiftObject& object, const hand::HandState& state,
                  const LiftOptions& opt) {
  opt.validate();
  if (state.dofs.size() != hand.num_dofs())
    throw Error("lift test: the hand state has " + std::to_string(state.dofs.size()) + " DOF values, " + hand.name +
                " has " + std::to_string(hand.num_dofs()));
  if (state.frozen_joints.size() != 0 && state.frozen_joints.size() != hand.num_joints())
    throw Error("lift test: frozen_joints has " + std::to_string(state.frozen_joints.size()) + " entries, expected 0 or " +
                std::to_string(hand.num_joints()));
  if (opt.squeeze_limits.size() != 0 && opt.squeeze_limits.size() != hand.num_dofs())
    throw Error("lift options: squeeze_limits has " + std::to_string(opt.squeeze_limits.size()) +
                " entries, expected " + std::to_string(hand.num_dofs()));
  if (object.mesh.empty()) throw Error("lift test: the object mesh has no faces");
  if (!(object.mass.mass > 0) || !std::isfinite(object.mass.mass))
    throw Error("lift test: the object's mass must be positive (got " + std::to_string(object.mass.mass) + " kg)");
  if (opt.table) {
    // An object starting inside the table would be thrown out of it by the contact's
    // error correction; the grasp was executed with the object resting on it.
    double lowest = std::numeric_limits<double>::infinity();
    for (const Vec3& v : object.mesh.vertices) lowest = std::min(lowest, (object.T_world_object * v).z());
    if (lowest < opt.table_height - kTablePenetrationTolerance)
      throw Error("lift options: table_height: the table plane z = " + std::to_string(opt.table_height) +
                  " m is above the object's lowest point (z = " + std::to_string(lowest) +
                  " m); the object must rest on or above the table");
  }
}

}  // namespace detail

namespace {

// Palm trajectory: still, then a minimum-jerk rise, then a sine about the approach axis
// through the palm origin, then still.
class PalmPath {
 public:
  PalmPath(const Pose& T0, const Vec3& approach_world, const LiftOptions& o) : T0_(T0), axis_(approach_world), o_(o) {}
  Pose at(double t) const {
    const double lift_start = o_.settle_time + o_.squeeze_time;
    const double tau = std::clamp((t - lift_start) / o_.lift_time, 0.0, 1.0);
    const double s = tau * tau * tau * (10 - 15 * tau + 6 * tau * tau);
    Pose T = T0_;
    T.translation().z() += o_.lift_height * s;
    const double shake_start = lift_start + o_.lift_time;
    if (t > shake_start && o_.shake_time > 0) {
      const double u = std::min(t - shake_start, o_.shake_time);
      const double angle = o_.shake_angle * std::sin(2 * M_PI * o_.shake_cycles * u / o_.shake_time);
      T.linear() = Eigen::AngleAxisd(angle, axis_).toRotationMatrix() * T0_.linear();
    }
    return T;
  }

 private:
  Pose T0_;
  Vec3 axis_;
  LiftOptions o_;
};

}  // namespace

void run_lift_protocol(const hand::HandModel& hand, LiftSimulator& scene, const Pose& T_world_palm,
                       const Eigen::VectorXd& q0, const LiftOptions& opt, LiftResult& r) {
  const double h = opt.time_step;

  std::vector<DofDrive> drives(hand.dofs.size());
  for (std::size_t d = 0; d < hand.dofs.size(); ++d) {
    const auto& dof = hand.dofs[d];
    DofDrive& dr = drives[d];
    dr.leader = dof.joints.front();
    dr.closes = dof.closes();
    const bool prismatic = hand.joints[dr.leader].type == hand::Joint::Type::prismatic;
    dr.limit = opt.squeeze_limits.size() ? opt.squeeze_limits[static_cast<Eigen::Index>(d)]
                                         : (prismatic ? opt.squeeze_force : opt.squeeze_torque);
    dr.can_break = dof.closes() && dof.breakaway_torque > 0 && dr.limit >= dof.breakaway_torque;
    for (std::size_t i = 1; i < dof.joints.size(); ++i) {
      const int j = dof.joints[i];
      const auto& J = hand.joints[j];
      dr.followers.push_back(j);
      dr.follower_delta.push_back(q0[j] - (J.ratio * q0[dr.leader] + J.offset));
    }
  }
  // Every joint's bounds (header comment, "Limits").
  const bool worm_drive = opt.non_backdrivable || opt.worm_lock;
  std::vector<JointBound> bounds(hand.joints.size());
  for (std::size_t j = 0; j < hand.joints.size(); ++j) {
    const auto& J = hand.joints[j];
    const DofDrive& dr = drives[static_cast<std::size_t>(J.dof)];
    JointBound& b = bounds[j];
    if (!dr.closes) {
      b.press = b.hold = b.coupled = opt.hold_torque;
      continue;
    }
    b.press = within(dr.limit, J.drive_limit);
    b.hold = worm_drive ? std::max(b.press, J.holding_limit) : b.press;
    const bool stated = J.drive_limit > 0 || J.holding_limit > 0;
    b.coupled = stated ? b.hold : opt.coupling_factor * dr.limit;
  }
  r.joint_limit = Eigen::VectorXd::Zero(hand.num_joints());
  r.peak_joint_effort = Eigen::VectorXd::Zero(hand.num_joints());
  // Every command goes through here: the velocity is kept from driving the joint out of its
  // URDF range (the drive, not a stop, keeps it there), and the largest limit is recorded.
  auto drive = [&](int j, double velocity, double limit, double cfm = 0.0) {
    const auto& J = hand.joints[j];
    const double q = scene.joint_value(j);
    velocity = std::clamp(velocity, (J.lower - q) / opt.servo_time, (J.upper - q) / opt.servo_time);
    scene.set_drive(j, velocity, limit, cfm);
    r.joint_limit[j] = std::max(r.joint_limit[j], limit);
  };

  const int n_settle = to_steps(opt.settle_time, h);
  const int n_lift_start = n_settle + to_steps(opt.squeeze_time, h);
  const int n_shake = n_lift_start + to_steps(opt.lift_time, h);
  const int n_hold = n_shake + to_steps(opt.shake_time, h);
  const int n_total = n_hold + to_steps(opt.hold_time, h);
  const int record_every = opt.record_interval > 0 ? std::max(1, to_steps(opt.record_interval, h)) : 0;
  const PalmPath path(T_world_palm, (T_world_palm.linear() * hand.approach_direction).normalized(), opt);
  auto phase_of = [&](int n) {
    if (n < n_settle) return LiftPhase::settle;
    if (n < n_lift_start) return LiftPhase::squeeze;
    if (n < n_shake) return LiftPhase::lift;
    if (n < n_hold) return LiftPhase::shake;
    return LiftPhase::hold;
  };

  std::vector<LinkForce> forces(hand.links.size());
  for (std::size_t l = 0; l < forces.size(); ++l) {
    forces[l].link = static_cast<int>(l);
    forces[l].name = hand.links[l].name;
  }
  std::vector<bool> touched(hand.links.size(), false);
  Vec3 ref_com = Vec3::Zero();
  Mat3 ref_R = Mat3::Identity();
  double ref_height = 0.0;
  r.delivered = Eigen::VectorXd::Zero(hand.num_dofs());
  if (n_lift_start == 0) {  // no settle or squeeze: lift-off is the executed state
    const Pose T = scene.palm_pose().inverse() * scene.object_pose();
    ref_com = scene.palm_pose().inverse() * scene.object_com();
    ref_R = T.linear();
    ref_height = scene.object_com().z();
  }

  // A joint is blocked (stalled) below this fraction of squeeze_speed.
  auto stalled = [&](int j) { return std::abs(scene.joint_rate(j)) < 0.05 * opt.squeeze_speed; };
  std::vector<bool> locked(hand.joints.size(), false);
  std::vector<double> lock_stop(hand.joints.size(), 0.0);  // where the lock's spring is relaxed
  std::vector<double> furthest(q0.data(), q0.data() + q0.size());  // ratchet positions
  const int n_drop = std::max(1, to_steps(opt.drop_contact_time, h));
  int last_contact = 0;          // last step with a hand-object contact
  const double start_height = scene.object_com().z();
  double peak_d = 0, peak_a = 0;  // peak slip so far, in contact or not
  int n = 0;
  // A closing joint presses with its limit. With worm_lock it locks at the first step from
  // lift-off on at which it is stalled (a finger still closing at the end of the squeeze
  // goes on until it grips): a one-sided spring of stiffness k and damping c, relaxed at
  // q_s + press / k, implicit in the drive row (the stop mapping ERP = h k / (h k + c),
  // CFM = 1 / (h k + c)), at most `hold`. With non_backdrivable, a joint opened by more
  // than the backlash past the most closed value it reached is driven back there with at
  // most `hold` (a ratchet).
  auto close_joint = [&](int j) {
    const JointBound& b = bounds[j];
    const bool prismatic = hand.joints[j].type == hand::Joint::Type::prismatic;
    const double k = prismatic ? opt.lock_stiffness_prismatic : opt.lock_stiffness;
    const double q = scene.joint_value(j);
    if (!locked[j] && opt.worm_lock && n >= n_lift_start && stalled(j)) {
      locked[j] = true;
      lock_stop[j] = q + b.press / k;
    }
    if (locked[j]) {
      const double c = prismatic ? opt.lock_damping_prismatic : opt.lock_damping;
      if (q >= lock_stop[j])
        drive(j, 0.0, 0.0);  // one-sided: the spring only pushes closed
      else
        drive(j, k / (h * k + c) * (lock_stop[j] - q), b.hold, 1.0 / (h * k + c));
      return;
    }
    const double backlash = prismatic ? opt.ratchet_backlash_prismatic : opt.ratchet_backlash;
    if (opt.non_backdrivable && n >= n_settle && q < furthest[j] - backlash)
      drive(j, (furthest[j] - backlash - q) / opt.servo_time, b.hold);
    else
      drive(j, opt.squeeze_speed, b.press);
  };
  for (; n < n_total; ++n) {
    const LiftPhase phase = phase_of(n);
    const bool squeezing = phase != LiftPhase::settle;
    for (std::size_t d = 0; d < drives.size(); ++d) {
      DofDrive& dr = drives[d];
      const double q_lead = scene.joint_value(dr.leader);
      const bool closing = dr.closes && squeezing;
      if (closing) {
        close_joint(dr.leader);
        // Breakaway (the BH8's TorqueSwitch): the leader is blocked, so the clutch slips and
        // the followers go on; it re-engages once the DOF opens below where it slipped (by
        // more than the drive's play, ratchet_backlash).
        if (dr.broken && q_lead < dr.broke_at - opt.ratchet_backlash) {
          dr.broken = false;
          for (std::size_t i = 0; i < dr.followers.size(); ++i) {
            const int j = dr.followers[i];
            const auto& J = hand.joints[j];
            dr.follower_delta[i] = scene.joint_value(j) - (J.ratio * q_lead + J.offset);
            locked[j] = false;
          }
        } else if (dr.can_break && !dr.broken && n >= n_settle + to_steps(0.05, h) && stalled(dr.leader)) {
          dr.broken = true;
          dr.broke_at = q_lead;
          r.breakaway_joints.insert(r.breakaway_joints.end(), dr.followers.begin(), dr.followers.end());
        }
      } else {
        drive(dr.leader, (q0[dr.leader] - q_lead) / opt.servo_time, bounds[dr.leader].press);
      }
      for (std::size_t i = 0; i < dr.followers.size(); ++i) {
        const int j = dr.followers[i];
        if (closing && dr.broken) {
          close_joint(j);
          continue;
        }
        const auto& J = hand.joints[j];
        const double target = J.ratio * q_lead + J.offset + dr.follower_delta[i];
        const double feed = J.ratio * scene.joint_rate(dr.leader);
        drive(j, (target - scene.joint_value(j)) / opt.servo_time + feed, bounds[j].coupled);
      }
    }
    scene.track_palm(path.at((n + 1) * h));
    scene.step();
    r.ended_phase = phase;
    // Energy the object gained per kilogram since the start (kinetic + potential): a free
    // fall keeps it, only the hand's motion and drives can add to it.
    const double gained = scene.object_specific_energy() + opt.gravity * (scene.object_com().z() - start_height);
    if (!scene.healthy(opt.max_speed) || !(gained <= opt.max_specific_energy)) {
      r.status = LiftStatus::unstable_simulation;
      r.end_reason = LiftEnd::stopped;
      r.message = "unstable simulation (a non-finite state, a body faster than " + std::to_string(opt.max_speed) +
                  " m/s or an object that gained more than " + std::to_string(opt.max_specific_energy) +
                  " J/kg of mechanical energy) at t = " + std::to_string((n + 1) * h) + " s, phase " + phase_name(phase);
      ++n;
      break;
    }

    for (int j = 0; j < hand.num_joints(); ++j) {
      r.peak_joint_effort[j] = std::max(r.peak_joint_effort[j], std::abs(scene.joint_effort(j)));
      if (opt.non_backdrivable && phase != LiftPhase::settle) furthest[j] = std::max(furthest[j], scene.joint_value(j));
    }
    const auto& link_normal = scene.link_normal_force();
    double total_normal = 0;
    for (std::size_t l = 0; l < link_normal.size(); ++l) {
      total_normal += link_normal[l];
      if (link_normal[l] > 0) touched[l] = true;
    }
    const Pose T_palm_world = scene.palm_pose().inverse();
    const Vec3 com_palm = T_palm_world * scene.object_com();
    const Pose T_palm_object = T_palm_world * scene.object_pose();
    if (n + 1 == n_lift_start) {
      ref_com = com_palm;
      ref_R = T_palm_object.linear();
      ref_height = scene.object_com().z();
      r.normal_force_squeeze = total_normal;
      for (std::size_t l = 0; l < link_normal.size(); ++l) forces[l].normal_squeeze = link_normal[l];
      for (std::size_t d = 0; d < drives.size(); ++d) r.delivered[static_cast<Eigen::Index>(d)] = scene.joint_effort(drives[d].leader);
    }
    double slip_d = 0, slip_a = 0;
    const bool in_hand = scene.hand_contacts() > 0;
    if (in_hand) last_contact = n + 1;
    if (n + 1 > n_lift_start) {
      slip_d = (com_palm - ref_com).norm();
      slip_a = Eigen::AngleAxisd(ref_R.transpose() * T_palm_object.linear()).angle();
      peak_d = std::max(peak_d, slip_d);
      peak_a = std::max(peak_a, slip_a);
      // The motion after the last contact is the fall of a dropped object, not a slip.
      if (in_hand) {
        r.peak_slip_distance = peak_d;
        r.peak_slip_angle = peak_a;
      }
      for (std::size_t l = 0; l < link_normal.size(); ++l)
        forces[l].normal_peak = std::max(forces[l].normal_peak, link_normal[l]);
    }
    if (record_every && (n + 1) % record_every == 0) {
      TracePoint p;
      p.time = (n + 1) * h;
      p.phase = phase;
      p.position = T_palm_object.translation();
      const Eigen::Quaterniond qt(T_palm_object.linear());
      p.quaternion_wxyz = Eigen::Vector4d(qt.w(), qt.x(), qt.y(), qt.z());
      p.slip_distance = slip_d;
      p.slip_angle = slip_a;
      p.object_height = scene.object_com().z();
      p.hand_contacts = scene.hand_contacts();
      p.normal_force = total_normal;
      r.trace.push_back(p);
    }
    // The object has left the hand: no contact with any link for drop_contact_time since
    // lift-off (or since the last contact after it), or it fell drop_depth below its height
    // at lift-off. The protocol stops: a dropped object is not carried on being shaken.
    if (n + 1 > n_lift_start) {
      if (n + 1 - std::max(last_contact, n_lift_start) >= n_drop) r.end_reason = LiftEnd::left_hand;
      else if (scene.object_com().z() < ref_height - opt.drop_depth) r.end_reason = LiftEnd::below_height;
      if (r.end_reason != LiftEnd::completed) {
        ++n;
        break;
      }
    }
  }
  r.steps = n;
  r.ended_at = n * h;
  r.last_contact_at = last_contact * h;
  r.simulated_time = n * h;
  const bool ok = r.status == LiftStatus::ok;  // an unstable step's forces are not numbers
  const auto& link_normal = scene.link_normal_force();
  for (std::size_t l = 0; l < link_normal.size(); ++l) {
    forces[l].normal_end = ok ? link_normal[l] : 0.0;
    r.normal_force_end += forces[l].normal_end;
    if (touched[l]) r.forces.push_back(forces[l]);
  }
  if (!ok) {
    r.score = 0;
    r.fell = true;
    return;
  }
  r.final_hand_contacts = scene.hand_contacts();
  r.rise = scene.object_com().z() - ref_height;
  const bool dropped = r.end_reason != LiftEnd::completed;
  r.fell = dropped || r.final_hand_contacts == 0 || r.rise < opt.drop_fraction * opt.lift_height;
  r.moved = r.peak_slip_distance > opt.slip_distance || r.peak_slip_angle > opt.slip_angle;
  r.score = r.fell ? 0.0 : (r.moved ? 0.5 : 1.0);
  const std::string when = std::to_string(last_contact * h) + " s";
  r.message = dropped ? (r.end_reason == LiftEnd::left_hand
                             ? "fell: the object left the hand (last contact at t = " + when + ")"
                             : "fell: the object dropped " + std::to_string(opt.drop_depth) +
                                   " m below its height at lift-off (last contact at t = " + when + ")")
              : r.fell ? (r.final_hand_contacts == 0 ? "fell: the object left the hand"
                                                     : "fell: the object ended near the table")
                       : (r.moved ? "held, but moved relative to the palm" : "held still");
}

namespace {

void simulate(const hand::HandModel& hand, const LiftObject& object, const Pose& T_world_palm,
              const hand::HandState& state, const LiftOptions& opt, LiftResult& r) {
  const Eigen::VectorXd q0 = hand.joint_values(state);
  detail::OdeScene scene(hand, object, T_world_palm, q0, opt);
  run_lift_protocol(hand, scene, T_world_palm, q0, opt, r);
}

}  // namespace

LiftResult run_lift_test(const hand::HandModel& hand, const LiftObject& object, const Pose& T_world_palm,
                         const hand::HandState& state, const LiftOptions& options) {
  detail::check_inputs(hand, object, state, options);
  const auto start = std::chrono::steady_clock::now();
  LiftResult r;
  try {
    detail::ensure_ode_ready();
    dRandSetSeed(static_cast<unsigned long>(options.seed));
    simulate(hand, object, T_world_palm, state, options, r);
  } catch (const detail::OdeFailure& e) {
    r.status = LiftStatus::ode_error;
    r.end_reason = LiftEnd::stopped;
    r.message = e.what();
    r.score = 0;
    r.fell = true;
  }
  r.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

void write_trace_csv(const LiftResult& result, const std::string& path) {
  std::ostringstream out;
  out << "time,phase,x,y,z,qw,qx,qy,qz,slip_mm,slip_deg,object_height,hand_contacts,normal_force\n";
  out.precision(9);
  for (const auto& p : result.trace) {
    out << p.time << ',' << phase_name(p.phase) << ',' << p.position.x() << ',' << p.position.y() << ','
        << p.position.z() << ',' << p.quaternion_wxyz[0] << ',' << p.quaternion_wxyz[1] << ',' << p.quaternion_wxyz[2]
        << ',' << p.quaternion_wxyz[3] << ',' << p.slip_distance * 1e3 << ',' << p.slip_angle * 180.0 / M_PI << ','
        << p.object_height << ',' << p.hand_contacts << ',' << p.normal_force << '\n';
  }
  write_file(path, out.str());
}

}  // namespace tg::physics
