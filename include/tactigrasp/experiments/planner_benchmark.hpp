#pragma once
// The planners' convergence benchmark. For each problem of the spec and each algorithm,
// `repeats` seeded runs:
//   cold: from the problem's reference palm pose perturbed by a pose error (uniform
//         translation in a cube of ±cold.position, rotation about a uniform axis through
//         the object's centre of mass by an angle uniform in ±cold.angle_deg) and a
//         uniform random pre-shape, local bounds around that start (cold.space: offsets);
//         or (cold.space: approach_sphere) the whole sphere of approaches, from the
//         reference direction turned by the pose error's rotation, with a random pre-shape
//         (and, with cold.random_frame, the sphere's coordinates in a random frame);
//   warm: from a nearby stable grasp, i.e. the problem's stable grasp (planned once from
//         the unperturbed reference) moved by a smaller pose error (warm.position,
//         warm.angle_deg), warm-start bounds.
// The pose error of repeat r is the same for every algorithm. Runs are spread over the
// threads (one plan() per thread), so results do not depend on their number. Several ranks
// (ExperimentOptions::ranks): problem i's stable grasp is planned by rank i mod N and
// shared, run k (problem-, mode-, algorithm-, repeat-major) runs on rank k mod N, and rank 0
// gathers the runs and summarises them.
//
// Spec YAML: problems/planning/convergence.yaml; every key, its unit and default in
// docs/reference/planner-benchmark-spec.md (planner_benchmark_spec_schema()).
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "tactigrasp/core/schema.hpp"
#include "tactigrasp/experiments/options.hpp"
#include "tactigrasp/hand/hand_model.hpp"
#include "tactigrasp/planning/planner.hpp"

namespace tg::experiments {

struct PlannerBenchmarkProblem {
  std::string name, object, cgal_mesh;  ///< a catalog object or mesh file, or a libcgal-demo mesh
  double scale_to = 0;                  ///< metres; > 0 scales the mesh
  Vec3 approach = Vec3::UnitX();        ///< object frame: the reference palm's side
  double roll = 0;                      ///< rad
  bool paper = false;                   ///< one of the paper's objects
  std::string family;                   ///< or a procedural object (geometry::make_family_object)
  std::uint64_t family_seed = 1;
  int family_index = 0;
};

struct PlannerBenchmarkSpec {
  std::uint64_t seed = 1;
  int repeats = 10;
  int max_evaluations = 2000;  ///< per cold run
  double target = 0.1;
  bool stop_at_target = true;
  std::vector<std::string> algorithms;
  /// Success-versus-evaluations curves (curves.csv) at these epsilons, each <= target
  /// (empty: at the target alone).
  Eigen::VectorXd curve_targets;
  double cold_position = 0.02, cold_angle = 0.174532925199433;  ///< m, rad (10 degrees)
  /// offsets: local bounds about the perturbed reference palm; approach_sphere: the whole
  /// sphere of approaches (planning::approach_sphere_space), starting from the reference
  /// direction turned by the pose error's rotation.
  planning::SpaceKind cold_space = planning::SpaceKind::offsets;
  /// approach_sphere: the sphere's coordinates in a uniformly random frame per repeat (the
  /// same for every algorithm), so no algorithm profits from their alignment with the
  /// object (GN_DIRECT_L samples the box centre first: in the object's frame, a level side
  /// approach); false: poles on the object's z axis.
  bool cold_random_frame = false;
  std::vector<std::string> warm_algorithms;
  int warm_max_evaluations = 300;
  double warm_position = 0.005, warm_angle = 0.0523598775598299;  ///< m, rad (3 degrees)
  int reference_max_evaluations = 1000, reference_starts = 4;
  std::string reference_algorithm = "LN_SBPLX";
  std::vector<PlannerBenchmarkProblem> problems;
  void validate() const;  ///< throws tg::Error naming the field
};

/// The spec file's keys (docs/reference/planner-benchmark-spec.md is generated from it).
const Schema<PlannerBenchmarkSpec>& planner_benchmark_spec_schema();
/// Reads a spec; errors name the file, line and field (unknown algorithms included).
PlannerBenchmarkSpec load_planner_benchmark_spec(const std::string& path, const std::vector<std::string>& overrides = {});

struct PlannerBenchmarkRun {
  int problem = 0;
  std::string mode, algorithm;  ///< mode: cold or warm
  int repeat = 0;
  planning::StartResult start;  ///< one start per run
  double start_epsilon = 0;     ///< epsilon of the first evaluation
  double best_epsilon = 0;
  double evaluations_per_second = 0;
};

struct PlannerBenchmarkProblemResult {
  PlannerBenchmarkProblem problem;
  std::string skipped;  ///< why the problem was not run (empty: it was)
  std::size_t triangles = 0;
  std::optional<planning::PlannedGrasp> stable;  ///< the warm runs' stable grasp
};

/// Per (problem, mode, algorithm).
struct PlannerBenchmarkSummary {
  std::string problem, mode, algorithm;
  bool paper = false;
  int runs = 0;
  double success_rate = 0, start_success_rate = 0;
  double median_evaluations_to_target = 0, median_seconds_to_target = 0;  ///< +inf: most runs failed
  double median_best_epsilon = 0, max_best_epsilon = 0, evaluations_per_second = 0;
};

/// One point of a success-versus-evaluations curve: of `runs` runs of (problem, mode,
/// algorithm), `successes` reached epsilon >= target within `evaluations`, with the 95 %
/// Wilson score interval of the success fraction.
struct PlannerBenchmarkCurvePoint {
  std::string problem, mode, algorithm;
  double target = 0;
  long evaluations = 0;
  int runs = 0, successes = 0;
  double success_rate = 0, lower = 0, upper = 0;
};

struct PlannerBenchmarkResult {
  std::vector<PlannerBenchmarkProblemResult> problems;
  std::vector<PlannerBenchmarkRun> runs;
  std::vector<PlannerBenchmarkSummary> summary;
  /// Per (problem, mode, algorithm, curve target): evaluations 1, then about 40 per decade
  /// up to the budget.
  std::vector<PlannerBenchmarkCurvePoint> curves;
  double single_thread_evaluations_per_second = 0;
  int threads = 0;
};

/// Runs the benchmark with `hand`; catalog objects come from `catalog`, libcgal-demo
/// meshes are extracted into `mesh_dir` (a problem whose mesh is not available is
/// skipped, with the reason). options.trials_override replaces the repeats. Ranks other
/// than 0 return an empty result.
PlannerBenchmarkResult run_planner_benchmark(const PlannerBenchmarkSpec& spec, const hand::HandModel& hand,
                                             const std::string& catalog, const std::string& mesh_dir,
                                             const ExperimentOptions& options = {});

/// The first evaluation of a run whose best epsilon so far is >= target (from its trace),
/// -1 if none.
long first_evaluation_reaching(const planning::StartResult& run, double target);

/// Writes OUT/runs.csv (one row per run), OUT/traces.csv (every improvement), OUT/summary.csv,
/// OUT/curves.csv and OUT/summary.json (returned).
nlohmann::json write_planner_benchmark_files(const std::string& out, const std::string& spec_path,
                                             const PlannerBenchmarkSpec& spec, const PlannerBenchmarkResult& result);

}  // namespace tg::experiments
