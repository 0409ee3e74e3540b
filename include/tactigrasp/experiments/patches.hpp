#pragma once
// Planning on explored patches (paper Sec. 4.4-4.5) with pose errors, against planning on
// the true mesh and against no adjustment. Per object and trial: the object stands on the
// table moved by a uniform pose error <x, y, theta>; the initial grasp (planned for the
// nominal pose from the spec's approach) is executed; the hand explores around it, fits
// patches and plans an adjustment on them, which is executed on the true object. The upper
// bound plans with the same local planner and budget on the true mesh at its true pose.
// Figures: the fraction of trials with epsilon > epsilon_threshold on the true object for
// each of the three, patch accuracy, and time.
//
// Spec YAML: problems/paper/patches.yaml; every key, its unit and default in
// docs/reference/patches-spec.md (patches_experiment_spec_schema()).
#include <cstdint>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "tactigrasp/core/schema.hpp"
#include "tactigrasp/experiments/options.hpp"
#include "tactigrasp/hand/hand_model.hpp"
#include "tactigrasp/planning/patch_planning.hpp"
#include "tactigrasp/sim/pose_error.hpp"

namespace tg::experiments {

/// The initial grasp: the palm on the ray from the centre of mass along `direction`
/// (object frame), rolled by `roll`, with the spread DOF at `spread` (rad).
struct InitialApproach {
  Vec3 direction = Vec3::UnitX();
  double roll = 0, spread = 0;
};

struct PatchesExperimentSpec {
  std::vector<std::string> objects;
  int trials = 10;
  std::uint64_t seed = 1;
  double error_x = 0.03, error_y = 0.03;  ///< metres, half-widths
  double error_theta = 0.349065850398866;  ///< radians (20 degrees), half-width
  InitialApproach approach;
  std::map<std::string, InitialApproach> approach_for;  ///< per-object overrides
  planning::ExploreOptions explore;
  planning::PatchFitOptions fit;
  planning::AdjustmentPlanOptions plan;
  double epsilon_threshold = 0.1;
  void validate() const;  ///< throws tg::Error naming the field
};

/// The spec file's keys (docs/reference/patches-spec.md is generated from it).
const Schema<PatchesExperimentSpec>& patches_experiment_spec_schema();
/// Reads a spec; errors name the file, line and field.
PatchesExperimentSpec load_patches_experiment_spec(const std::string& path, const std::vector<std::string>& overrides = {});

struct PatchesTrial {
  std::string object;
  int trial = 0;
  sim::PoseError error;
  double eps_initial = 0;     ///< the initial grasp on the true object
  double eps_patches = 0;     ///< the patch plan as the patches score it
  double eps_patch_plan = 0;  ///< the patch plan executed on the true object (0: none)
  double eps_true_plan = 0;   ///< the true-mesh plan executed (0: none)
  bool patch_found = false, true_found = false;
  int points = 0, patches = 0;
  double mesh_rms = 0, points_rms = 0;  ///< metres (patch_set_error)
  double explore_s = 0, fit_s = 0, plan_s = 0, true_plan_s = 0;
};

struct PatchesSummary {
  std::string object;  ///< or "all"
  int trials = 0;
  double no_adjustment = 0, patch_plan = 0, true_mesh_plan = 0;  ///< fractions above the threshold
  double patch_mesh_rms = 0, patch_points_rms = 0;                ///< metres, over trials with patches
  double mean_explore_fit_plan_s = 0, max_explore_fit_plan_s = 0, mean_true_plan_s = 0;
};

/// The first trial's patches of an object, with the true object in the patch frame: what
/// the experiment's figure shows.
struct PatchesPicture {
  std::string object;
  planning::PatchSet set;
  geometry::TriMesh truth;  ///< the object's mesh at its true pose, in the patch frame
};

struct PatchesExperimentResult {
  std::vector<PatchesTrial> trials;  ///< object-major
  std::vector<PatchesSummary> per_object;
  PatchesSummary all;
  std::vector<PatchesPicture> pictures;
  double seconds = 0;
  int threads = 0;  ///< the exploration's and the planners' threads, as run
};

/// Runs the experiment. Trial k of object o draws its pose error from
/// Rng::for_item(seed, o * 2^32 + k) and plans with seed + k; the exploration and the
/// planners run with options.threads threads, and results do not depend on them. Several
/// ranks (options.ranks): trial k of object o (item o * trials + k) runs on the rank that
/// owns the item; rank 0 gathers the trials, the others return an empty result.
PatchesExperimentResult run_patches_experiment(const PatchesExperimentSpec& spec, const hand::HandModel& hand,
                                               const std::string& catalog, const ExperimentOptions& options = {});

/// Writes OUT/patches.csv (one row per trial), OUT/patches.json (the summaries; returned)
/// and per object OUT/patches_<object>.json (patch file), _mesh.obj and _object.obj.
nlohmann::json write_patches_experiment_files(const std::string& out, const std::string& spec_path,
                                              const PatchesExperimentSpec& spec,
                                              const PatchesExperimentResult& result);

/// The summaries as written to patches.json (without file names).
nlohmann::json patches_experiment_json(const std::string& spec_path, const PatchesExperimentSpec& spec,
                                       const PatchesExperimentResult& result);

}  // namespace tg::experiments
