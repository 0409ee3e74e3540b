#pragma once
// sim::autograsp: GraspIt!-style closing of a hand on an object in a collision::World.
//
// 1. Optional guarded approach: the palm moves along the hand's approach direction until
//    the first contact of any link, then bisects back to a gap <= gap_tolerance.
// 2. Closing: every DOF with `closes` moves toward its upper limit (spread and other DOFs
//    stay). A link that touches stops the joints of its chain driven by that DOF up to
//    itself; with breakaway (Dof::breakaway_torque > 0) the joints beyond it keep closing
//    (Barrett: proximal blocked -> distal closes on), without breakaway the whole DOF stops
//    (a rigid coupling). Each touch is found by a boolean collide at the end of a large
//    step and bisected to a gap <= gap_tolerance. Joint limits come from the HandModel.
// 3. Contacts, once at the end: each link grown by the World's contact_margin against the
//    object and the table, reduced with sim::reduce_contacts.
//
// Stepping: the step of each DOF is chosen so that no point of any link moves more than
// max_sweep per step (bounded through each joint's lever arm to the link's bounding
// sphere). max_sweep defaults to half the thinnest link shape: a body that moves less than
// its own thickness per step overlaps, at the start or the end of the step, everything its
// sweep passes through, so no object part however thin can be jumped over.
//
// Invariants (tested): contacts lie on the object surface (points are on its triangles),
// every reported gap is in [-gap_tolerance, contact_margin], and nothing penetrates.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "tactigrasp/collision/world.hpp"
#include "tactigrasp/hand/hand_model.hpp"
#include "tactigrasp/sim/contacts.hpp"

namespace tg::sim {

struct AutograspOptions {
  bool approach = true;             ///< guarded approach before closing
  double approach_distance = 0.5;   ///< metres: the farthest the palm travels
  double gap_tolerance = 1e-4;      ///< bisection ends with a gap <= this (0.1 mm)
  double max_sweep = 0.0;           ///< metres per step for any link point; 0: automatic
  int max_steps = 500;              ///< failsafe, as GraspIt! (steps of the closing loop)
  ReduceOptions reduce;             ///< contact reduction
  void validate() const;            ///< throws tg::Error
};

enum class AutograspStatus {
  ok,                     ///< closed: every closing DOF stopped at contact or its limit
  no_contact,             ///< closed to the limits without touching anything
  approach_missed,        ///< the approach travelled approach_distance without contact
  in_collision_at_start,  ///< a link overlaps the object or table before moving
  failsafe,               ///< max_steps reached before every DOF stopped
};
const char* status_name(AutograspStatus s);

struct AutograspResult {
  AutograspStatus status = AutograspStatus::ok;
  std::string message;
  Pose T_world_palm = Pose::Identity();  ///< final palm pose (after the approach)
  double approach_travel = 0.0;          ///< metres moved by the approach
  hand::HandState state;                 ///< final DOFs and joints frozen by contact
  Eigen::VectorXd joints;                ///< final joint values
  std::vector<Contact> contacts;         ///< reduced; world frame
  std::vector<int> links_in_contact;     ///< ascending link indices
  std::vector<int> breakaway_joints;     ///< joints that kept closing after a proximal stop
  int steps = 0;                         ///< closing steps taken
  int collision_checks = 0;              ///< step and bisection configurations tested
  collision::QueryCounts queries;        ///< FCL queries issued by this call
  double max_sweep = 0.0;                ///< the step bound used (metres)
  double seconds = 0.0;                  ///< wall time of this call
  double contact_seconds = 0.0;          ///< of which: contact extraction and reduction
};

/// Runs approach and closing from the palm pose T_world_palm (T_object_palm when the
/// object sits at the World's origin) and `start` (DOFs clamped to limits). Leaves the
/// World's links at the final configuration. Throws tg::Error only for invalid options or
/// a state of the wrong size.
AutograspResult autograsp(const hand::HandModel& hand, collision::World& world,
                          const Pose& T_world_palm, const hand::HandState& start,
                          const AutograspOptions& options = {});

/// Half the smallest shape thickness over all links (the default max_sweep).
double default_max_sweep(const hand::HandModel& hand);

}  // namespace tg::sim
