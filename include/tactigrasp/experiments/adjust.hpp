#pragma once
// The paper's simulation experiment of hand adjustment (Sec. 5.2.3, Figs. 13 and 14): per
// object, random pose errors drawn uniformly over the uncertainty space are injected into
// the object, the object's stable grasp is executed (the "initial grasp"), then
// consecutive adjustments (Algorithm 1, applied as in Sec. 4.6) follow. After each step:
// the Eq. 6 distance to the nearest stable grasp and the grasp quality.
//
// Spec YAML: problems/paper/simulation.yaml; every key, its unit and default in
// docs/reference/adjust-spec.md (adjust_experiment_spec_schema()).
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "tactigrasp/experience/database.hpp"
#include "tactigrasp/core/schema.hpp"
#include "tactigrasp/experiments/options.hpp"
#include "tactigrasp/sim/adjustment.hpp"

namespace tg::experiments {

struct AdjustExperimentSpec {
  std::string experience_spec;  ///< absolute after loading (empty: none given)
  std::uint64_t seed = 1;
  int trials = 110;
  int steps = 5;
  bool all_objects = false;  ///< scope: all (false: the object's own stable grasps)
  double stable_epsilon = 0.1;
  bool stop_when_close = true;
  bool stop_when_stable = false;
  bool spread_errors = false;
  experience::AdjustOptions adjust;
  sim::AdjustmentOptions execution;
  void validate() const;  ///< throws tg::Error naming the field
};

/// The spec file's keys (docs/reference/adjust-spec.md is generated from it).
const Schema<AdjustExperimentSpec>& adjust_experiment_spec_schema();
/// Reads a simulation spec; errors name the file, field and line.
AdjustExperimentSpec load_adjust_experiment_spec(const std::string& path, const std::vector<std::string>& overrides = {});

struct AdjustStep {
  double epsilon = 0;       ///< point contacts, the database's quality settings
  double distance = 0;      ///< Eq. 6 to the nearest stable grasp (empty_distance: no contact)
  experience::Decision decision = experience::Decision::adjust;  ///< of the query on this grasp
  std::string status;       ///< what happened at this step: initial, adjusted, kept_close, kept_stable,
                            ///< kept_identity (no entry closer than its stable grasp, or no
                            ///< tactile contact), kept_blocked (the adjustment's start overlapped)
  int contacts = 0;         ///< tactile contacts
};

struct AdjustTrial {
  int object = 0;           ///< index into AdjustExperimentResult::objects
  int trial = 0;
  experience::Perturbation error;
  std::vector<AdjustStep> steps;  ///< steps + 1: index 0 = the initial grasp
};

struct AdjustSummary {
  std::vector<double> fraction_stable;  ///< per step
  std::vector<double> mean_distance;    ///< per step, over the grasps with contacts
  std::vector<int> no_contact;          ///< per step: grasps without tactile contact
  std::vector<std::map<std::string, int>> decisions;  ///< per step
  std::vector<std::map<std::string, int>> statuses;   ///< per step
};

struct AdjustExperimentResult {
  std::vector<std::string> objects;
  std::vector<AdjustTrial> trials;            ///< object-major
  std::vector<AdjustSummary> per_object;
  AdjustSummary overall;
  double stable_epsilon = 0;            ///< the spec's, as the fractions were counted
  double seconds = 0;
};


/// Runs the experiment on the database's objects. AdjustTrial t of object o draws its pose
/// error from Rng::for_item(seed, o * 2^32 + t): results do not depend on the thread count.
/// Several ranks (options.ranks): trial j (object-major) runs on rank j mod N, rank 0
/// gathers them and summarises; the other ranks return an empty result.
AdjustExperimentResult run_adjust_experiment(const AdjustExperimentSpec& spec, const experience::ExperienceData& data,
                                       const hand::HandModel& hand, const std::string& catalog,
                                       const ExperimentOptions& options = {});

/// Writes OUT/adjust.json (settings; per object and overall, per step: fraction stable,
/// mean distance, grasps without contact, decisions and statuses), OUT/adjust_summary.csv
/// and OUT/adjust_trials.csv (one row per trial and step); returns adjust.json's content.
/// `db_spec` is the database's spec (its quality settings are recorded).
nlohmann::json write_adjust_experiment_files(const std::string& out, const std::string& spec_path,
                                             const std::string& database, const experience::ExperienceSpec& db_spec,
                                             const AdjustExperimentResult& result);

/// Per-step summary of trials (fractions over all of them).
AdjustSummary summarise_adjust(const std::vector<const AdjustTrial*>& trials, int steps, double stable_epsilon,
                      double empty_distance);

}  // namespace tg::experiments
