#pragma once
// Generating the grasp-stability dataset (paper Sec. 5.1): procedural objects, grasps
// sampled around each, executed by sim::autograsp, read by the simulated pads, labelled by
// Eq. 9 (learning/dataset.hpp) and stored in SQLite (learning/store.hpp).
//
// Two samplers make an object's grasps. The random one draws palm poses around the object.
// The planned one resembles the paper's planner-made grasps (the Columbia Grasp Database's)
// as the closed loop meets them: the project's planner (planning::plan_in_scene, global
// mode) plans the object's force-closure grasps, and each is executed again on the object
// moved by pose errors of the paper's space (Sec. 4.1).
//
// Spec YAML: problems/stability/dataset.yaml; every key, its unit and default in
// docs/reference/dataset-spec.md (dataset_spec_schema()).
#include <cstdint>
#include <string>
#include <vector>

#include "tactigrasp/core/ranks.hpp"
#include "tactigrasp/core/schema.hpp"
#include "tactigrasp/hand/hand_model.hpp"
#include "tactigrasp/learning/dataset.hpp"
#include "tactigrasp/sim/pose_error.hpp"
#include "tactigrasp/sim/tactile.hpp"

namespace tg::experiments {

using learning::QualitySettings;

struct SamplingRanges {
  double elevation_min = -60, elevation_max = 90;  ///< degrees
  double roll_min = -180, roll_max = 180;          ///< degrees
  double spread_min = 0, spread_max = 180;         ///< degrees
  double aim_offset = 0.02;                        ///< metres
};

/// The planned sampler: the planner's search, which of its grasps are kept, and the pose
/// errors they are executed at.
struct PlannedSampling {
  int grasps = 8;          ///< distinct planned grasps per object, each executed at pose errors
  int candidates = 16;     ///< the planner's best distinct grasps re-executed to choose them
  std::string algorithm = "LN_BOBYQA";
  int max_evaluations = 2400;  ///< per object, over all starts
  int directions = 12;         ///< approach directions of the global search (one start each)
  int rolls = 2;               ///< palm rolls per direction
  /// true: each perturbed execution starts at the planned start pose and approaches the
  /// moved object (a guarded move finds it again); false: the hand is placed where the
  /// planned grasp ended on the unmoved object and closes there, as a grasp executed
  /// open-loop at its planned pose.
  bool approach = true;
  sim::PoseErrorDistribution distribution = sim::PoseErrorDistribution::uniform;
  sim::PoseErrorRange pose_error;  ///< default: the paper's <x, y, theta> space
  void validate() const;           ///< throws tg::Error naming the field
};

struct DatasetSpec {
  std::uint64_t seed = 1;
  std::vector<std::string> families;  ///< empty: all
  int objects_per_family = 18;
  int grasps_per_object = 100;
  int max_attempts_per_object = 400;  ///< per sampler
  int min_pads = 2;
  /// Share of each object's grasps the planned sampler makes: round(planned_fraction *
  /// grasps_per_object) of them, the rest random.
  double planned_fraction = 0;
  SamplingRanges sampling;
  PlannedSampling planned;
  QualitySettings quality;
  sim::TactileOptions tactile;
  void validate() const;  ///< throws tg::Error naming the field
  /// Canonical JSON text of every setting (stored in the dataset's metadata; a rerun
  /// compares it to resume safely). Without planned grasps, the planned sampler's
  /// settings are left out, so the record is the one of a spec that had no such keys.
  std::string to_json() const;
  /// Accepted grasps per object asked of each sampler.
  int planned_per_object() const;
  int random_per_object() const { return grasps_per_object - planned_per_object(); }
};

/// The spec file's keys (docs/reference/dataset-spec.md is generated from it).
const Schema<DatasetSpec>& dataset_spec_schema();
/// Reads a spec file; errors name the file, the field and its line.
DatasetSpec load_dataset_spec(const std::string& path, const std::vector<std::string>& overrides = {});

/// The objects of a spec in work order: families (spec order) x objects_per_family, then
/// the extra mesh files (family "file").
struct DatasetObject {
  int id = -1;
  std::string name, family, source;  ///< source: "family:<name>:<index>" or the file path
};
std::vector<DatasetObject> dataset_objects(const DatasetSpec& spec, const std::vector<std::string>& extra_files);

struct GenerateOptions {
  std::string out;                       ///< SQLite file (created, or resumed)
  std::vector<std::string> extra_files;  ///< meshes added after the families
  std::string hand_name;                 ///< stored in the metadata
  int threads = 0;                       ///< OpenMP threads (0: default)
  bool progress = true;
  Ranks ranks;  ///< the objects are shared over them; rank 0 alone opens `out` and reports
};

/// One sampler's work in a run.
struct SamplerSummary {
  std::size_t attempts = 0, grasps = 0, stable = 0;  ///< sampled, accepted, of which stable
  double seconds = 0;  ///< its attempts' work summed over threads (planned: with the planning)
};

/// On rank 0; the other ranks' summaries are empty.
struct GenerateSummary {
  std::size_t objects = 0, objects_resumed = 0, objects_generated = 0;
  std::size_t grasps = 0;          ///< stored in the file after this run
  std::size_t attempts = 0;        ///< sampled by this run
  std::size_t rejected_pads = 0, rejected_failed = 0;  ///< by this run
  std::size_t stable = 0;          ///< in the file
  double seconds = 0;              ///< this run, wall
  double grasp_seconds = 0;        ///< of which: per-attempt work summed over threads
  SamplerSummary random, planned;  ///< this run's, per sampler
  double plan_seconds = 0;         ///< of planned.seconds: planning and choosing the grasps
};

/// An object's planned grasps, as the planned sampler chooses them: the planner's best
/// `planned.candidates` grasps, each executed on the unmoved object as the perturbed ones
/// will be (planned.approach) and read by the pads, those in force closure (epsilon > 0
/// by the spec's labels) with at least min_pads pads, best epsilon first, at most
/// `planned.grasps`. Deterministic in (spec.seed, o.id).
struct PlannedGrasps {
  /// Palm start poses (object frame) and pre-shapes; without the approach, the palm
  /// where the planned grasp ended on the unmoved object.
  std::vector<sim::GraspSpec> grasps;
  std::vector<double> epsilons;        ///< of each on the unmoved object
  int candidates = 0;                  ///< the planner returned
  long evaluations = 0;                ///< the planner spent
};
PlannedGrasps plan_dataset_grasps(const DatasetSpec& spec, const hand::HandModel& hand, const DatasetObject& o);

/// Generates (or resumes) the dataset. Each object is one work unit committed in one
/// transaction with its grasps (the random sampler's first, then the planned one's);
/// objects already in the file are skipped. Random attempt a of object id draws from
/// Rng::for_item(seed, id * 2^24 + a); planned attempt a executes planned grasp a mod
/// (their number) at pose error a of a set drawn for the object (sim::sample_pose_errors,
/// its seed derived from (seed, id)), so the file's contents do not depend on the thread
/// count, the rank count or on interruptions. With several ranks,
/// object k of the pending ones is generated by rank k mod N and sent to rank 0, which
/// commits it as it arrives. Throws tg::Error if the file holds a dataset of another spec.
GenerateSummary generate_dataset(const DatasetSpec& spec, const hand::HandModel& hand, const GenerateOptions& options);

}  // namespace tg::experiments
