#pragma once
// The tactile-experience database (paper Sec. 4.1, 5.2.2): the spec it was built from,
// its SQLite store, and loading it for queries (Eq. 6 distance, Algorithms 1 and 3 in
// adjustment.hpp). Building it (Algorithm 2) is experiments/experience_builder.hpp.
//
// Spec YAML: problems/paper/experience.yaml; every key, its unit and default in
// docs/reference/experience-spec.md (experience_spec_schema()).
//
// SQLite schema (version 2; JSON text columns, readable with the sqlite3 shell):
//   metadata(key TEXT PRIMARY KEY, value TEXT)
//       schema_version ("2"; "1": the spec in SI values, still read), spec
//       (ExperienceSpec::to_json), hand, selected_dofs (JSON names),
//       space_size, created_utc
//   objects(id INTEGER PRIMARY KEY, name TEXT UNIQUE, source TEXT,
//           world_object TEXT,   -- JSON [x, y, z, qx, qy, qz, qw]: T_world_object on the table
//           com TEXT)            -- JSON [x, y, z], object frame
//   stable_grasps(id INTEGER PRIMARY KEY, object_id INTEGER, grasp_index INTEGER,
//           start_palm TEXT,     -- JSON pose: planned palm start, object frame
//           start_dofs TEXT,     -- JSON: planned pre-shape
//           palm TEXT,           -- JSON pose: T_object_palm after approach and closing
//           dofs TEXT, joints TEXT, selected TEXT,   -- JSON arrays
//           frame TEXT,          -- JSON array, one force (N) per tactile cell (Barrett: 96)
//           contacts TEXT,       -- JSON [[cell, pad, link, x, y, z, qx, qy, qz, qw, force], ...] palm frame
//           status TEXT, epsilon REAL, volume REAL,
//           UNIQUE(object_id, grasp_index))
//   experience(stable_id INTEGER, idx INTEGER,     -- idx: index in the uncertainty space
//           perturbation TEXT,   -- JSON [x, y, z, roll, pitch, theta, spread] (m, rad)
//           status TEXT,         -- sim::status_name of the perturbed grasp
//           palm TEXT,           -- JSON pose: T_object'_palm, perturbed object frame
//           adj TEXT,            -- JSON pose: Adj, current palm frame
//           adj_selected TEXT,   -- JSON: change of the selected DOFs (stable - perturbed)
//           dofs TEXT, joints TEXT, selected TEXT, frame TEXT, contacts TEXT,
//           PRIMARY KEY (stable_id, idx))
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "tactigrasp/core/rng.hpp"
#include "tactigrasp/core/schema.hpp"
#include "tactigrasp/core/units.hpp"
#include "tactigrasp/experience/adjustment.hpp"
#include "tactigrasp/geometry/objects.hpp"
#include "tactigrasp/quality/wrench_set.hpp"
#include "tactigrasp/sim/grasp_quality.hpp"
#include "tactigrasp/sim/pose_error.hpp"
#include "tactigrasp/sim/robustness.hpp"
#include "tactigrasp/sim/tactile.hpp"

struct sqlite3;

namespace tg::experience {

/// One axis of the uncertainty space: min, min + step, ..., max (SI units).
struct SpaceAxis {
  double min = 0, max = 0, step = 0;  ///< step 0: the single value min (== max)
  std::vector<double> values() const;
};

struct Perturbation {
  sim::PoseError error;
  double spread = 0;  ///< change of the selected DOFs (rad)
};

struct UncertaintySpace {
  SpaceAxis x{-0.03, 0.03, 0.005}, y{-0.03, 0.03, 0.005}, z, roll, pitch;
  SpaceAxis theta{-deg_to_rad(20), deg_to_rad(20), deg_to_rad(5)};
  SpaceAxis spread{-deg_to_rad(5), deg_to_rad(5), deg_to_rad(5)};
  std::size_t size() const;
  /// Perturbation `i` (0 <= i < size()): spread outermost (Algorithm 2), then theta,
  /// pitch, roll, z, y, x innermost.
  Perturbation at(std::size_t i) const;
  /// A uniform random perturbation within the axes' ranges (the experiment's pose errors).
  Perturbation sample(Rng& rng) const;
  void validate() const;  ///< throws tg::Error naming the axis
};

struct ExperienceSpec {
  std::uint64_t seed = 1;
  std::string hand;     ///< empty: the caller's default (resolved against the spec's directory)
  std::string catalog;  ///< empty: the caller's default
  std::vector<std::string> objects{"snapple_bottle", "box", "detergent_bottle", "cup", "rock"};
  int stable_grasps_per_object = 1;
  Vec3 approach_dir = Vec3::UnitX();
  double roll = 0;
  std::string algorithm = "LN_BOBYQA";
  /// The planner's quality measure (quality::MeasureRegistry::builtin()); a robust one
  /// (robust_epsilon) also ranks the re-executed candidates by its value.
  std::string measure = "epsilon";
  sim::RobustnessOptions robustness;  ///< of a robust measure; errors in the table's world
  int max_evaluations = 600;  ///< over all starts
  int starts = 2;
  int candidates = 8;   ///< distinct plans re-executed (>= stable_grasps_per_object)
  int min_pads = 2;     ///< pads in contact a kept stable grasp needs (fewer: a warning, best kept)
  UncertaintySpace space;
  double mu = 1.0;
  quality::GwsType gws = quality::GwsType::l1;
  int cone_edges = 8;
  DistanceOptions distance;
  int batch = 512;
  void validate() const;        ///< throws tg::Error naming the field
  std::string to_json() const;  ///< canonical settings (metadata; a rerun must match)
};

/// The spec file's keys (docs/reference/experience-spec.md is generated from it).
const Schema<ExperienceSpec>& experience_spec_schema();
/// Reads a spec; errors name the file, field and line. Relative hand/catalog paths are
/// made absolute against the spec's directory.
ExperienceSpec load_experience_spec(const std::string& path, const std::vector<std::string>& overrides = {});

struct ObjectRecord {
  int id = -1;
  std::string name, source;
  Pose T_world_object = Pose::Identity();
  Vec3 center_of_mass = Vec3::Zero();
};

struct StableGrasp {
  int id = -1, object_id = -1, grasp_index = -1;
  Pose T_object_start = Pose::Identity();
  Eigen::VectorXd start_dofs;
  Pose T_object_palm = Pose::Identity();
  Eigen::VectorXd dofs, joints, selected;
  std::vector<double> frame;
  std::vector<sim::TactileContact> contacts;
  std::string status;
  double epsilon = 0, volume = 0;
};

struct ExperienceRecord {
  int stable_id = -1, index = -1;
  Perturbation perturbation;
  std::string status;
  Pose T_object_palm = Pose::Identity();  ///< perturbed object frame
  Adjustment adj;
  Eigen::VectorXd dofs, joints, selected;
  std::vector<double> frame;
  std::vector<sim::TactileContact> contacts;
};

class ExperienceStore {
 public:
  /// Opens the file (create: make it and the tables if needed; otherwise it must exist and
  /// hold an experience database). tg::Error names the file.
  explicit ExperienceStore(const std::string& path, bool create = false);
  ~ExperienceStore();
  ExperienceStore(const ExperienceStore&) = delete;
  ExperienceStore& operator=(const ExperienceStore&) = delete;

  std::map<std::string, std::string> metadata() const;
  void set_metadata(const std::map<std::string, std::string>& pairs);  ///< in one transaction
  void insert_object(const ObjectRecord& o);
  std::vector<ObjectRecord> objects() const;
  /// One transaction (an object's stable grasps); assigns and returns the ids.
  std::vector<int> insert_stable(const std::vector<StableGrasp>& grasps);
  std::vector<StableGrasp> stable_grasps() const;
  /// One transaction.
  void insert_experience(const std::vector<ExperienceRecord>& records);
  /// Stored space indices of a stable grasp.
  std::vector<int> experience_indices(int stable_id) const;
  std::size_t count_experience() const;
  /// Every record of a stable grasp, by index; `full` false skips frame, joints and dofs.
  std::vector<ExperienceRecord> experience(int stable_id, bool full = true) const;
  const std::string& path() const { return path_; }

 private:
  void exec(const std::string& sql) const;
  sqlite3* db_ = nullptr;
  std::string path_;
};

/// The grasp quality of the database's settings on an object: point contacts, the spec's
/// mu, GWS type and cone edges (labels, experiment figures and the loop's ground truth).
sim::GraspQuality spec_quality(const ExperienceSpec& spec, const geometry::ResolvedObject& object);

/// Everything a query needs, read from a file.
struct ExperienceData {
  std::map<std::string, std::string> metadata;
  ExperienceSpec spec;                 ///< from the metadata (hand and catalog empty)
  std::vector<ObjectRecord> objects;
  std::vector<StableGrasp> stable;
  std::vector<LocalExperience> local;  ///< per stable grasp, in space-index order
};
ExperienceData load_experience(const std::string& path);

/// The index of the stable grasps of object `object_id` (-1: all) and their experience;
/// `stable_ids` receives the positions in data.stable of the index's stable grasps.
ExperienceIndex make_index(const ExperienceData& data, int object_id = -1, std::vector<int>* stable_ids = nullptr,
                           int leaf_size = 32);

/// The signature of a stable grasp or a perturbed grasp.
GraspSignature signature(const StableGrasp& g);

}  // namespace tg::experience
