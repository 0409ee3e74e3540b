#pragma once
// The eigengrasp planner: NLopt's local and global algorithms by name, GraspIt!'s
// simulated annealing and uniform random search as baselines, all on the same Objective
// and evaluation counter, over one or more SearchSpaces (local, global, warm).
//
// Algorithms are Planners looked up by name (PlannerOptions::algorithm) in a
// PlannerRegistry: the built-in one by default, or a copy extended by the caller. A
// planner searches one start at a time on the unit cube u in [0, 1]^D, mapped linearly
// onto the space's bounds, so step sizes and tolerances mean the same in every dimension.
//
// Starts: `starts` independent runs; start i searches space i mod (number of spaces), from
// that space's start point (the first time) or from a point drawn with Rng::for_item(seed,
// i) (later rounds), with max_evaluations / starts evaluations (the remainder to the first
// starts). An NLopt run that ends before its budget (converged or stalled) restarts:
// from a uniform random point while no force closure has been found, otherwise from the
// best point perturbed (normal, sigma restart_sigma of each range). Starts run in parallel
// (OpenMP, one World per thread) and stop on their own budget, target or deadline, so the
// result does not depend on the thread count (except with max_seconds).
//
// Best grasps: every force-closure grasp evaluated is a candidate; the best (lowest
// energy) are picked greedily, skipping any within distinct_position AND distinct_angle AND
// distinct_dofs of one already picked, then each is passed through its grasp-file text
// (sim::grasp_to_yaml + sim::parse_grasp_yaml) and re-evaluated with full quality: the
// figures reported are exactly those `tactigrasp quality --grasp` gives for the file.
#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "tactigrasp/core/registry.hpp"
#include "tactigrasp/core/rng.hpp"
#include "tactigrasp/planning/objective.hpp"
#include "tactigrasp/planning/search_space.hpp"

namespace tg::planning {

/// GraspIt!'s annealing schedule (simAnn.cpp, ANNEAL_DEFAULT): T(k) = T0 exp(-c k^(1/D))
/// for both acceptance and neighbours, k starting at k0; neighbour steps by Ingber's
/// distribution times max_jump; accept with probability exp(-err_adj (E_new - E_old) / T).
struct AnnealingOptions {
  double t0 = 1e6;
  double c = 7.0;
  double d = 8.0;
  double k0 = 30000;
  double err_adj = 1e-6;   ///< energy scale in the acceptance test
  double max_jump = 0.5;   ///< largest step, fraction of each variable's range
  void validate() const;   ///< throws tg::Error naming the field
};

/// T(k) = t0 exp(-c k^(1/d)) at absolute step k (the first SA step is k = k0).
double annealing_temperature(const AnnealingOptions& options, double k);
/// Ingber's neighbour distribution: y = sgn(u - 1/2) T ((1 + 1/T)^|2u - 1| - 1), in [-1, 1]
/// for u in [0, 1].
double ingber_step(double temperature, double u);

struct PlannerOptions;

/// One start of plan() as a planner sees it: the objective's energy on the unit cube
/// [0, 1]^dimension(), with the start's evaluation budget, target and deadline. Every
/// evaluate() counts against the budget, extends the start's trace and offers a
/// force-closure grasp as a candidate for the best grasps.
class StartRun {
 public:
  virtual ~StartRun() = default;
  virtual int dimension() const = 0;
  /// The energy (minimised) at u, clamped into the cube.
  virtual double evaluate(const Eigen::VectorXd& u) = 0;
  /// The budget, the target (with stop_at_target) or max_seconds is reached: stop.
  virtual bool done() const = 0;
  virtual long evaluations() const = 0;
  virtual long remaining_evaluations() const = 0;
  /// Seconds left of max_seconds; infinity without a time limit.
  virtual double remaining_seconds() const = 0;
  /// The lowest energy so far (infinity before the first evaluation) and its point.
  virtual double best_energy() const = 0;
  virtual const Eigen::VectorXd& best_point() const = 0;
};

/// A search algorithm of plan().
class Planner {
 public:
  virtual ~Planner() = default;
  /// Searches one start from u0 until run.done(); returning earlier ends the start as
  /// "converged". `rng` is the start's own generator: drawing every random number from it
  /// keeps results a function of the seed. Called concurrently for different starts.
  virtual void search(StartRun& run, const Eigen::VectorXd& u0, Rng& rng) const = 0;
};

/// Makes a planner from the options it reads; throws tg::Error naming a field it cannot use.
using PlannerFactory = std::function<std::unique_ptr<const Planner>(const PlannerOptions&)>;

/// Planners by name. To add one: a Planner and its factory in a file of their own, then
/// `registry.add("NAME", make_name)` on a copy of builtin() (or in builtin() itself).
class PlannerRegistry : public Registry<PlannerFactory> {
 public:
  PlannerRegistry() : Registry("algorithm") {}
  /// NLopt's derivative-free algorithms (every LN_* and GN_* name), "SA" (GraspIt!'s
  /// simulated annealing) and "RANDOM" (uniform random search).
  static PlannerRegistry builtin();
  /// The planner named by options.algorithm, made from the options; throws tg::Error
  /// naming PlannerOptions.algorithm and the registered names if it is unknown.
  std::unique_ptr<const Planner> make(const PlannerOptions& options) const;
};

struct PlannerOptions {
  /// A name in the planner registry: by default an NLopt algorithm (LN_BOBYQA, LN_SBPLX,
  /// LN_COBYLA, LN_NELDERMEAD, GN_CRS2_LM, GN_ISRES, GN_DIRECT_L, GN_ESCH, GN_MLSL_LDS,
  /// ...), "SA" (simulated annealing) or "RANDOM" (uniform random search).
  std::string algorithm = "LN_BOBYQA";  ///< the best local algorithm of the benchmark
  std::string local_algorithm = "LN_SBPLX";  ///< the local optimiser of GN_MLSL / GN_MLSL_LDS
  int max_evaluations = 2000;      ///< over all starts
  double max_seconds = 0.0;        ///< per start, wall time; 0: no limit
  /// The first evaluation reaching this epsilon is recorded (StartResult) and, with
  /// stop_at_target, ends the start; 0: no target (use the budget).
  double target_epsilon = 0.0;
  bool stop_at_target = true;
  int starts = 1;
  std::uint64_t seed = 1;
  int num_best = 5;                ///< distinct grasps returned
  double distinct_position = 0.01; ///< metres (palm start positions)
  double distinct_angle = 0.1745;  ///< radians (10°, palm orientations)
  double distinct_dofs = 0.1;      ///< max DOF difference, rad
  double initial_step = 0.25;      ///< local NLopt first step, fraction of each range
  double restart_sigma = 0.15;     ///< restarts: perturbation, fraction of each range
  double xtol = 1e-4;              ///< NLopt x tolerance on the unit cube
  /// NLopt relative energy tolerance: a run that stalls (typically crawling on the contact
  /// energy without reaching force closure) ends and restarts.
  double ftol_rel = 1e-3;
  int threads = 0;                 ///< OpenMP threads; 0: the OpenMP default
  AnnealingOptions annealing;
  /// Throws tg::Error naming the field; the algorithm must be in `planners`, which also
  /// checks the options that algorithm reads (NLopt: local_algorithm).
  void validate(const PlannerRegistry& planners = PlannerRegistry::builtin()) const;
};

/// One improvement of the best energy (or of the best epsilon).
struct TracePoint {
  long evaluation = 0;      ///< 1-based evaluation count at which it happened
  double seconds = 0.0;
  double best_energy = 0.0;
  double best_epsilon = 0.0;
};

struct StartResult {
  int start = 0;
  int space = 0;
  long evaluations = 0;
  double seconds = 0.0;
  double best_energy = 0.0;
  double best_epsilon = 0.0;
  long first_target_evaluation = -1;  ///< first evaluation with epsilon >= target (-1: never)
  double first_target_seconds = -1.0;
  std::string stop;                   ///< "budget", "target", "time", "converged"
  std::vector<TracePoint> trace;
};

struct PlannedGrasp {
  sim::GraspSpec grasp;       ///< palm start pose (object frame) and pre-shape DOFs
  Eigen::VectorXd x;          ///< the search-space point (amplitudes, offsets)
  int start = 0;
  int space = 0;
  Evaluation evaluation;      ///< full quality of the grasp as written to its file
  std::string yaml;           ///< its grasp-file text
};

enum class PlanStatus {
  ok,                ///< a force-closure grasp found (reaching target_epsilon, if set)
  below_target,      ///< force closure found, but below target_epsilon
  no_force_closure,  ///< nothing evaluated reached force closure
};
const char* to_string(PlanStatus s);

struct PlanResult {
  PlanStatus status = PlanStatus::no_force_closure;
  std::string message;
  std::vector<PlannedGrasp> best;    ///< best first, at most num_best
  long evaluations = 0;              ///< over all starts
  double seconds = 0.0;              ///< wall time of plan()
  double evaluations_per_second = 0.0;
  /// The starts' traces concatenated in start order, as if run one after another:
  /// evaluation counts and seconds accumulate over the starts before.
  std::vector<TracePoint> trace;
  std::vector<StartResult> starts;
};

/// True for the names of PlannerRegistry::builtin().
bool is_known_algorithm(const std::string& name);

/// Plans over the spaces (at least one) with the planner options.algorithm names in
/// `planners`. Throws tg::Error for invalid options or spaces of the wrong dimension for
/// the objective's hand.
PlanResult plan(const Objective& objective, std::span<const SearchSpace> spaces, const PlannerOptions& options,
                const PlannerRegistry& planners = PlannerRegistry::builtin());

}  // namespace tg::planning
