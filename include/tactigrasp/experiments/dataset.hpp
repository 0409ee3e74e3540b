#pragma once
// Generating the grasp-stability dataset (paper Sec. 5.1): procedural objects, grasps
// sampled around each, executed by sim::autograsp, read by the simulated pads, labelled by
// Eq. 9 (learning/dataset.hpp) and stored in SQLite (learning/store.hpp).
//
// Spec YAML: problems/stability/dataset.yaml; every key, its unit and default in
// docs/reference/dataset-spec.md (dataset_spec_schema()).
#include <cstdint>
#include <string>
#include <vector>

#include "tactigrasp/core/schema.hpp"
#include "tactigrasp/hand/hand_model.hpp"
#include "tactigrasp/learning/dataset.hpp"
#include "tactigrasp/sim/tactile.hpp"

namespace tg::experiments {

using learning::QualitySettings;

struct SamplingRanges {
  double elevation_min = -60, elevation_max = 90;  ///< degrees
  double roll_min = -180, roll_max = 180;          ///< degrees
  double spread_min = 0, spread_max = 180;         ///< degrees
  double aim_offset = 0.02;                        ///< metres
};

struct DatasetSpec {
  std::uint64_t seed = 1;
  std::vector<std::string> families;  ///< empty: all
  int objects_per_family = 18;
  int grasps_per_object = 100;
  int max_attempts_per_object = 400;
  int min_pads = 2;
  SamplingRanges sampling;
  QualitySettings quality;
  sim::TactileOptions tactile;
  void validate() const;  ///< throws tg::Error naming the field
  /// Canonical JSON text of every setting (stored in the dataset's metadata; a rerun
  /// compares it to resume safely).
  std::string to_json() const;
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
};

struct GenerateSummary {
  std::size_t objects = 0, objects_resumed = 0, objects_generated = 0;
  std::size_t grasps = 0;          ///< stored in the file after this run
  std::size_t attempts = 0;        ///< sampled by this run
  std::size_t rejected_pads = 0, rejected_failed = 0;  ///< by this run
  std::size_t stable = 0;          ///< in the file
  double seconds = 0;              ///< this run, wall
  double grasp_seconds = 0;        ///< of which: per-attempt work summed over threads
};

/// Generates (or resumes) the dataset. Each object is one work unit committed in one
/// transaction with its grasps; objects already in the file are skipped. Attempt a of
/// object id draws from Rng::for_item(seed, id * 2^24 + a), so the file's contents do not
/// depend on the thread count or on interruptions. Throws tg::Error if the file holds a
/// dataset of another spec.
GenerateSummary generate_dataset(const DatasetSpec& spec, const hand::HandModel& hand, const GenerateOptions& options);

}  // namespace tg::experiments
