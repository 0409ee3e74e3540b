#pragma once
// The closed loop of the paper's Fig. 2 (Sec. 5.2.4): a planned grasp (the object's stable
// grasp from the experience database) is executed on the object standing on the table
// under a pose error the robot does not know, then
//
//   sense     read the tactile pads (Eq. 1, Algorithm 4); true epsilon and volume are
//             computed for the trace only (the robot does not see them)
//   estimate  stability from the tactile frame: the shipped classifier (Sec. 3.3) or, in
//             mode ground_truth, Eq. 9 on the true quality (epsilon > 0.07 and v > 0.1)
//   stable -> lift (ODE lift-and-shake, physics::run_lift_test; score 0 / 0.5 / 1)
//   unstable -> query the experience (Algorithm 1, Eq. 6):
//             nearest stable grasp within t1 -> close enough: lift
//             within t2 -> adjust from experience (Algorithms 1-3), apply (Sec. 4.6)
//             beyond t2 -> explore the local geometry, fit patches (Eq. 8), plan on them
//             (Sec. 4.5), apply; then sense and estimate again.
//             Experience that stops helping counts as "nothing close" too: after
//             `stall_adjustments` experience adjustments in a row that bring the nearest
//             stable grasp no closer than the best distance so far minus `stall_distance`,
//             the next unstable grasp is explored (the irregular rock otherwise circles at
//             18-20 mm, between t1 and t2, until the cap).
//             With experience_starts, that plan also starts from the goals the k nearest
//             stable grasps' adjustments propose (warm_start.hpp).
//             When exploration finds no patch or no plan, the experience's adjustment
//             (Algorithm 1 proposes one beyond t2 too) is applied instead, if it is not the
//             identity (not in exploration_only).
// At most `max_adjustments` adjustments (experience or exploration) per trial. When the
// loop cannot go on (the cap is reached, the experience gives the identity, the start of
// the move overlaps the object or the table, exploration finds no patch or no plan and the experience has
// no adjustment either) it
// gives up: the object is not lifted and the trial scores 0, as the paper counts its
// detergent trials that were never lifted (Table 4: 8 of 10 lifted) -- unless
// `give_up_lift` says which grasp to lift instead:
//   current  the grasp the hand holds when the loop gives up;
//   best     the grasp of the trial's best estimate (the classifier's decision value, or
//            Eq. 9's margin in ground_truth; ties: the earliest, so a trial whose estimates
//            never rose lifts its planned grasp). The hand returns to it: the object does
//            not move while the hand adjusts (the hand closes kinematically), so the grasp
//            recorded at that step is the grasp the hand finds again.
//            With `best`, a give-up never ends worse than the robot's own estimate of the
//            grasps it has felt, and never worse than the conventional baseline when no
//            adjustment raised the estimate.
//
// Modes (the baselines and ablations):
//   full              as above
//   conventional      execute, then lift: no estimation, no adjustment (Fig. 18's baseline)
//   ground_truth      Eq. 9 on the true quality instead of the classifier
//   experience_only   never explore: the experience's adjustment is applied whatever the
//                     distance (identity -> give up)
//   exploration_only  never query the experience: every unstable grasp is explored
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "tactigrasp/experience/database.hpp"
#include "tactigrasp/learning/stability.hpp"
#include "tactigrasp/physics/lift_test.hpp"
#include "tactigrasp/planning/explore.hpp"
#include "tactigrasp/planning/patch_planning.hpp"
#include "tactigrasp/sim/grasp_quality.hpp"
#include "tactigrasp/sim/scene.hpp"

namespace tg::pipeline {

enum class Mode { full, conventional, ground_truth, experience_only, exploration_only };
const char* to_string(Mode m);
/// Throws tg::Error listing the valid names.
Mode parse_mode(const std::string& name);

/// Which grasp a trial lifts when the loop gives up (see above).
enum class GiveUpLift { none, current, best };
const char* to_string(GiveUpLift g);

/// States of Fig. 2 as they appear in a trace.
enum class State { execute, sense, estimate, query, adjust, explore, lift, give_up };
const char* to_string(State s);
State parse_state(const std::string& name);  ///< throws tg::Error

struct PipelineOptions {
  Mode mode = Mode::full;
  int max_adjustments = 10;     ///< adjustments (experience or exploration) per trial
  int stall_adjustments = 3;    ///< explore after this many non-improving experience adjustments (0: never; not experience_only)
  double stall_distance = 1e-3; ///< m; an adjustment improves when Eq. 6 falls by more than this
  /// Exploration's plan on the patches also starts from the goals of this many nearest
  /// stable grasps (warm_start.hpp; not exploration_only); 0: from the current grasp alone
  int experience_starts = 0;
  double stable_epsilon = 0.07; ///< Eq. 9, mode ground_truth
  double stable_volume = 0.1;   ///< Eq. 9, mode ground_truth
  int min_pads = 2;             ///< fewer pads in contact: estimated unstable (Sec. 5.1 rejects them)
  GiveUpLift give_up_lift = GiveUpLift::none;  ///< what a give-up lifts (default: nothing, score 0)
  bool lift_test = true;        ///< false: stop where the lift would start (tests without ODE)
  bool isolate_lift = true;     ///< run ODE in a forked child (physics::run_lift_test_isolated)
  experience::AdjustOptions adjust;     ///< k, local, t1 = 10 mm, t2 = 30 mm
  sim::AdjustmentOptions execution;     ///< Sec. 4.6; open_dofs empty: the planned pre-shape
  planning::ExploreOptions explore;     ///< 11 x 11 waypoints; threads 1 inside the loop
  planning::PatchFitOptions fit;
  planning::AdjustmentPlanOptions plan; ///< objective.mu: replaced by the object's catalog friction
  physics::LiftOptions lift;            ///< seed replaced per trial
  PipelineOptions();                    ///< explore and planner threads 1 (trials run in parallel)
  void validate() const;                ///< throws tg::Error naming the field
};

/// One visited state. Fields that do not apply to the state are NaN (or -1, empty).
struct TraceStep {
  State state = State::execute;
  int adjustment = 0;        ///< adjustments made before this state
  double seconds = 0;        ///< wall time of the state
  int contacts = -1;         ///< sense: activated cells
  int pads = -1;             ///< sense: pads in contact
  double epsilon = std::numeric_limits<double>::quiet_NaN();  ///< sense: true quality (point contacts)
  double volume = std::numeric_limits<double>::quiet_NaN();
  double estimate = std::numeric_limits<double>::quiet_NaN();  ///< estimate: SVM decision value (> 0 stable;
                                                                ///< ground truth: epsilon - stable_epsilon)
  int stable = -1;           ///< estimate: 1 stable, 0 unstable
  double distance = std::numeric_limits<double>::quiet_NaN();  ///< query: Eq. 6 to the nearest stable grasp
  std::string decision;      ///< query: close_enough / adjust / explore
  std::string note;          ///< status of a motion, a planner result, why the loop gave up, a lift status
  double score = std::numeric_limits<double>::quiet_NaN();     ///< lift: 0, 0.5, 1
};

struct TrialResult {
  Mode mode = Mode::full;
  int adjustments = 0;       ///< experience or exploration adjustments applied
  int explorations = 0;      ///< of which by exploration
  bool lifted = false;       ///< the pipeline decided to lift (lift-up; the ODE test runs if lift_test)
  bool gave_up = false;
  double score = 0;          ///< lift-and-shake score; 0 when not lifted
  /// The lift test's status (ok also when no test ran); unstable_simulation and the other
  /// failures score 0 and are counted in the reports.
  physics::LiftStatus lift_status = physics::LiftStatus::ok;
  double epsilon = 0, volume = 0;  ///< true quality of the final grasp
  double seconds = 0;
  std::vector<TraceStep> trace;
  /// Summed wall time per state (index: State).
  std::vector<double> stage_seconds() const;
};

/// Why a trial scored below 1 (the failure taxonomy of every run's report), read from what
/// the trial records (its trace, lift status and score); the first rule that applies:
///   none                 held (score 1)
///   unstable_simulation  lifted, the lift test stopped (status not ok: out of physical
///                        bounds, an ODE error, a crashed child); score 0
///   moved_in_hand        lifted, score 0.5
///   pads_blind           no sense step of the trial read a pad (only links without pads touched)
///   capped               gave up: the adjustment cap was reached
///   exploration_failed   gave up: exploration fitted no patch or found no plan and the
///                        experience had no adjustment, or the planned move's start collided
///   gave_up              gave up for another reason (identity adjustment, the adjustment's
///                        start in collision)
///   false_stable         lifted because the last estimate said stable; fell
///   false_close          lifted because the experience was within t1 (close_enough) or the
///                        exploration kept the current grasp; fell
///   fell                 lifted without an estimate (the conventional baseline); fell
/// docs/formats.md repeats the rules.
enum class LossReason {
  none, unstable_simulation, moved_in_hand, pads_blind, capped, exploration_failed, gave_up,
  false_stable, false_close, fell
};
constexpr int kLossReasons = 10;
const char* to_string(LossReason r);
LossReason loss_reason(const TrialResult& r);

/// What one object's trials share besides the scene (read-only, shared by threads).
struct TrialContext {
  const sim::GraspQuality* quality = nullptr;               ///< the true quality (the database's settings)
  const experience::ExperienceIndex* experience = nullptr;  ///< the object's stable grasps
  const experience::StableGrasp* planned = nullptr;         ///< the planned grasp (object frame)
  const learning::StabilityModel* model = nullptr;          ///< null: only ground_truth/conventional
};

/// What the hand did in a trial, for viewers: the trace's numbers do not say where the hand
/// was. Recording copies the state at each step and changes nothing the loop computes.
struct TrialRecording {
  /// Per trace step: the grasp the hand holds once the step is done (world frame; an
  /// adjustment's step holds the adjusted grasp).
  std::vector<sim::AutograspResult> grasps;
  /// Per trace step: the pads' last reading (that of the latest sense step; empty before it).
  std::vector<std::vector<double>> tactile;
  /// The lift test's result, with its recorded object motion when options.lift.record_interval > 0.
  std::optional<physics::LiftResult> lift;
};

/// One trial: the true object moved by `error` from the scene's nominal pose (about its
/// centre of mass), the planned grasp executed, the loop of Fig. 2. `scene` is this
/// thread's copy (its object pose is changed). `seed` seeds ODE. `recording`, if given, is
/// filled as the trial runs. Throws tg::Error for invalid options or a context without what
/// the mode needs (classifier, experience, planned grasp, quality).
TrialResult run_trial(sim::Scene& scene, const TrialContext& context, const sim::PoseError& error,
                      const PipelineOptions& options, std::uint64_t seed, TrialRecording* recording = nullptr);

/// Labelled traces: CSV with a header, one row per trace step
///   object,trial,mode,step,state,adjustment,seconds,contacts,pads,epsilon,volume,estimate,
///   stable,distance,decision,note,score
struct LabelledTrace {
  std::string object;
  int trial = 0;
  Mode mode = Mode::full;
  std::vector<TraceStep> trace;
};
void write_traces_csv(const std::string& path, const std::vector<LabelledTrace>& traces);
/// Reads what write_traces_csv wrote; tg::Error names the file and line.
std::vector<LabelledTrace> read_traces_csv(const std::string& path);

}  // namespace tg::pipeline
