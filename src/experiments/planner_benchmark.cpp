// The planners' convergence benchmark (planner_benchmark.hpp).
#include "tactigrasp/experiments/planner_benchmark.hpp"

#include <omp.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <limits>
#include <memory>
#include <optional>
#include <sstream>

#include "tactigrasp/core/error.hpp"
#include "tactigrasp/core/file.hpp"
#include "tactigrasp/core/progress.hpp"
#include "tactigrasp/core/draw.hpp"
#include "tactigrasp/core/rng.hpp"
#include "tactigrasp/core/units.hpp"
#include "tactigrasp/core/yaml.hpp"
#include "tactigrasp/geometry/families.hpp"
#include "tactigrasp/planning/objective.hpp"
#include "tactigrasp/planning/search_space.hpp"
#include "tactigrasp/sim/placement.hpp"
#include "tactigrasp/sim/scene.hpp"
#include "experiments/wire.hpp"

namespace tg::experiments {

namespace {

using json = nlohmann::json;
namespace fs = std::filesystem;

constexpr const char* kCgalData = "/usr/share/doc/libcgal-dev/data.tar.gz";

/// A pose error about the object's centre: T_err = Trans(c + t) R Trans(-c).
Pose pose_error(Rng& rng, double position, double angle, const Vec3& c) {
  const Vec3 t = draw3<Vec3>([&] { return rng.uniform(-position, position); });
  Vec3 axis = draw3<Vec3>([&] { return rng.normal(); });
  if (axis.norm() < 1e-12) axis = Vec3::UnitZ();
  const double a = rng.uniform(-angle, angle);
  return Eigen::Translation3d(c + t) * Eigen::AngleAxisd(a, axis.normalized()) * Eigen::Translation3d(-c);
}

double median(std::vector<double> v) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// The 95 % Wilson score interval of k successes in n trials.
std::pair<double, double> wilson_interval(int k, int n) {
  const double z = 1.959963984540054, p = static_cast<double>(k) / n, z2n = z * z / n;
  const double centre = (p + 0.5 * z2n) / (1 + z2n);
  const double half = z / (1 + z2n) * std::sqrt(p * (1 - p) / n + 0.25 * z2n / n);
  return {std::max(0.0, centre - half), std::min(1.0, centre + half)};
}

// The curves' evaluation counts: 1, then about 40 per decade (log-spaced), up to `budget`.
std::vector<long> curve_evaluations(long budget) {
  std::vector<long> e;
  for (int k = 0;; ++k) {
    const long v = std::min(budget, std::lround(std::pow(10.0, k / 40.0)));
    if (e.empty() || v > e.back()) e.push_back(v);
    if (v == budget) return e;
  }
}

json number_or_null(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

std::string unknown_algorithm(const std::string& name) {
  std::string known;
  for (const auto& n : planning::PlannerRegistry::builtin().names()) known += (known.empty() ? "" : ", ") + n;
  return "unknown algorithm '" + name + "' (registered: " + known + ")";
}

// A problem's stable grasp for the warm runs, as its rank planned it.
struct ReferencePlan {
  std::optional<planning::PlannedGrasp> stable;
  long evaluations = 0;
};

template <class A>
void visit(A& a, ReferencePlan& r) {
  a(r.stable, r.evaluations);
}

// A problem ready to run: its object, objective and reference grasp.
struct LoadedProblem {
  std::shared_ptr<const geometry::ResolvedObject> object;
  std::unique_ptr<planning::Objective> objective;
  sim::GraspSpec reference;
};

}  // namespace

namespace {

using Spec = PlannerBenchmarkSpec;

// A list of registered planner names (`access`: a generic lambda, s -> its list).
template <class A>
void algorithms_field(Schema<Spec>& d, const char* key, A access, const char* doc) {
  d.custom(
      key, "list of strings", unit::none,
      [access](Spec& s, const YamlNode& n, double) {
        if (!n.is_sequence()) n.fail("expected a list of algorithm names");
        std::vector<std::string> v;
        for (std::size_t i = 0; i < n.size(); ++i) {
          v.push_back(n[i].as<std::string>());
          if (!planning::is_known_algorithm(v.back())) n[i].fail(unknown_algorithm(v.back()));
        }
        access(s) = std::move(v);
      },
      [access](const Spec& s, double) { return access(s); }, doc);
}

const Schema<Spec>& cold_schema() {
  static const Schema<Spec> schema = [] {
    Schema<Spec> d("cold", "Cold starts: the reference palm moved by a pose error about the centre of mass.");
    d.field("position", &Spec::cold_position, unit::m, "translation uniform in +- this per axis");
    d.field("angle_deg", &Spec::cold_angle, unit::deg, "rotation about a uniform axis by up to +- this");
    d.choice("space", &Spec::cold_space,
             {{"offsets", planning::SpaceKind::offsets}, {"approach_sphere", planning::SpaceKind::approach_sphere}},
             "offsets: local bounds about the perturbed palm; approach_sphere: every approach direction and roll, "
             "from the reference direction turned by the pose error's rotation (position unused)");
    d.field("random_frame", &Spec::cold_random_frame,
            "approach_sphere: the sphere's coordinates in a uniformly random frame per repeat (false: poles on the "
            "object's z axis)");
    return d;
  }();
  return schema;
}

const Schema<Spec>& warm_schema() {
  static const Schema<Spec> schema = [] {
    Schema<Spec> d("warm", "Warm starts: the problem's stable grasp moved by a smaller pose error.");
    algorithms_field(d, "algorithms", [](auto& s) -> auto& { return s.warm_algorithms; },
                     "planners run warm (empty: none)");
    d.field("max_evaluations", &Spec::warm_max_evaluations, "evaluations per warm run");
    d.renamed("budget", "max_evaluations");
    d.field("position", &Spec::warm_position, unit::m, "translation uniform in +- this per axis");
    d.field("angle_deg", &Spec::warm_angle, unit::deg, "rotation about a uniform axis by up to +- this");
    d.field("reference_max_evaluations", &Spec::reference_max_evaluations,
            "evaluations of the plan of the stable grasp, over its starts");
    d.renamed("reference_budget", "reference_max_evaluations");
    d.field("reference_starts", &Spec::reference_starts, "starts of the plan of the stable grasp");
    d.custom(
        "reference_algorithm", "string", unit::none,
        [](Spec& s, const YamlNode& n, double) {
          s.reference_algorithm = n.as<std::string>();
          if (!planning::is_known_algorithm(s.reference_algorithm)) n.fail(unknown_algorithm(s.reference_algorithm));
        },
        [](const Spec& s, double) { return s.reference_algorithm; }, "the planner of the stable grasp");
    return d;
  }();
  return schema;
}

const Schema<PlannerBenchmarkProblem>& problem_schema() {
  static const Schema<PlannerBenchmarkProblem> schema = [] {
    using P = PlannerBenchmarkProblem;
    Schema<P> d("problem", "One object and its reference palm.");
    d.field("name", &P::name, "shown in the tables (required)");
    d.field("object", &P::object, "a catalog object or mesh file (or cgal_mesh)");
    d.field("cgal_mesh", &P::cgal_mesh, "a mesh of libcgal-demo's data (or object)");
    d.field("family", &P::family, "a procedural family (geometry/families.hpp; or object, cgal_mesh), unscaled");
    d.field("family_seed", &P::family_seed, "the family object's seed");
    d.field("family_index", &P::family_index, "the family object's index");
    d.field("scale_to", &P::scale_to, unit::m, "> 0: the largest bounding-box side scaled to this");
    d.field("approach_dir", &P::approach, "object frame: the reference palm's side");
    d.field("roll", &P::roll, unit::rad, "the reference palm's roll about the approach");
    d.field("paper", &P::paper, "one of the paper's objects");
    return d;
  }();
  return schema;
}

}  // namespace

const Schema<PlannerBenchmarkSpec>& planner_benchmark_spec_schema() {
  static const Schema<Spec> schema = [] {
    Schema<Spec> d("Planner benchmark spec",
                   "The spec of `tactigrasp bench planners` (`experiments::PlannerBenchmarkSpec`): per problem and "
                   "algorithm, seeded cold and warm runs to a target epsilon. `algorithms` and `problems` are "
                   "required.");
    d.field("seed", &Spec::seed, "the pose errors and planner seeds derive from it");
    d.field("repeats", &Spec::repeats, "runs per problem, mode and algorithm");
    d.field("max_evaluations", &Spec::max_evaluations, "evaluations per cold run");
    d.renamed("budget", "max_evaluations");
    d.field("target_epsilon", &Spec::target, unit::none, "a run succeeds when it reaches this epsilon");
    d.field("stop_at_target", &Spec::stop_at_target, "a run ends at the target");
    d.field("curve_targets", &Spec::curve_targets,
            "epsilons (each <= target_epsilon) of the success-versus-evaluations curves (empty: the target)");
    algorithms_field(d, "algorithms", [](auto& s) -> auto& { return s.algorithms; }, "planners run cold");
    d.block("cold", same_struct, cold_schema(), "cold starts");
    d.block("warm", same_struct, warm_schema(), "warm starts");
    d.list("problems", &Spec::problems, problem_schema(), "the objects");
    return d;
  }();
  return schema;
}

void PlannerBenchmarkSpec::validate() const {
  auto fail = [](const std::string& what) { throw Error("experiments::PlannerBenchmarkSpec." + what); };
  if (repeats < 1) fail("repeats: expected at least 1");
  if (max_evaluations < 1) fail("max_evaluations: expected at least 1");
  if (!(target > 0)) fail("target_epsilon: expected a value > 0");
  if (algorithms.empty()) fail("algorithms: expected at least one algorithm");
  if (warm_max_evaluations < 1) fail("warm.max_evaluations: expected at least 1");
  if (reference_starts < 1 || reference_max_evaluations < reference_starts)
    fail("warm.reference_max_evaluations: expected reference_max_evaluations >= reference_starts >= 1");
  if (problems.empty()) fail("problems: expected a non-empty list of problems");
  for (double t : curve_targets)
    if (!(t > 0 && t <= target)) fail("curve_targets: expected epsilons in (0, target_epsilon]");
  for (std::size_t i = 0; i < problems.size(); ++i) {
    const PlannerBenchmarkProblem& p = problems[i];
    const std::string at = "problems[" + std::to_string(i) + "].";
    if (p.name.empty()) fail(at + "name: expected a name");
    if (!p.object.empty() + !p.cgal_mesh.empty() + !p.family.empty() != 1)
      fail(at + "object: give exactly one of 'object', 'cgal_mesh' and 'family'");
    if (!p.family.empty()) {
      const auto& names = geometry::family_names();
      if (std::find(names.begin(), names.end(), p.family) == names.end())
        fail(at + "family: unknown family '" + p.family + "'");
      if (p.family_index < 0) fail(at + "family_index: expected an index >= 0");
      if (p.scale_to > 0) fail(at + "scale_to: a family object keeps its generated size");
    }
    if (!(p.scale_to >= 0)) fail(at + "scale_to: expected a length >= 0");
    if (!(p.approach.norm() > 0)) fail(at + "approach_dir: expected a non-zero direction");
  }
}

PlannerBenchmarkSpec load_planner_benchmark_spec(const std::string& path, const std::vector<std::string>& overrides) {
  return load_problem_file(planner_benchmark_spec_schema(), path, overrides);
}

PlannerBenchmarkResult run_planner_benchmark(const PlannerBenchmarkSpec& spec_in, const hand::HandModel& hand,
                                             const std::string& catalog, const std::string& mesh_dir,
                                             const ExperimentOptions& options) {
  PlannerBenchmarkSpec spec = spec_in;
  if (options.trials_override > 0) spec.repeats = options.trials_override;
  if (options.seed_override > 0) spec.seed = options.seed_override;
  if (options.threads < 0) throw Error("experiments::ExperimentOptions.threads: expected >= 0");
  const int jobs = options.threads > 0 ? options.threads : omp_get_max_threads();
  const Ranks& ranks = options.ranks;
  PlannerBenchmarkResult res;
  res.threads = jobs;

  // Load the problems; real meshes come from libcgal-demo's archive, extracted into mesh_dir.
  std::vector<LoadedProblem> problems(spec.problems.size());
  res.problems.resize(spec.problems.size());
  for (std::size_t i = 0; i < spec.problems.size(); ++i) {
    const PlannerBenchmarkProblem& p = spec.problems[i];
    PlannerBenchmarkProblemResult& pr = res.problems[i];
    LoadedProblem& lp = problems[i];
    pr.problem = p;
    std::string object = p.object;
    if (!p.cgal_mesh.empty()) {
      const fs::path dir = mesh_dir;
      const fs::path file = dir / "data" / "meshes" / p.cgal_mesh;
      if (!fs::exists(file) && fs::exists(kCgalData)) {
        // Extracted beside the destination and renamed over it, so that ranks sharing the
        // folder never read a half-written mesh.
        const fs::path part = dir / ("extracting." + std::to_string(getpid()));
        fs::create_directories(part);
        const std::string cmd = std::string("tar -xzf ") + kCgalData + " -C '" + part.string() + "' 'data/meshes/" +
                                p.cgal_mesh + "' 2>/dev/null";
        if (std::system(cmd.c_str()) == 0) {
          fs::create_directories(file.parent_path());
          fs::rename(part / "data" / "meshes" / p.cgal_mesh, file);
        }
        fs::remove_all(part);
      }
      if (!fs::exists(file)) {
        pr.skipped = "mesh " + p.cgal_mesh + " not available (" + kCgalData + " missing or without it)";
        if (ranks.root()) std::fprintf(stderr, "skipping problem %s: %s\n", p.name.c_str(), pr.skipped.c_str());
        continue;
      }
      object = file.string();
    }
    if (!p.family.empty()) {
      const geometry::GeneratedObject g = geometry::make_family_object(p.family, p.family_seed, p.family_index);
      lp.object = std::make_shared<const geometry::ResolvedObject>(
          geometry::object_from_mesh(g.mesh, g.info.name, 1000, g.info.friction, g.info.mass_kg));  // the mass wins
    } else {
      geometry::ResolveOptions ro;
      ro.catalog_path = fs::exists(catalog) ? catalog : "";
      ro.scale_to = p.scale_to;
      ro.recentre = p.scale_to > 0;
      lp.object = sim::load_object(object, ro);
    }
    if (ranks.root())
      for (const auto& w : lp.object->warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
    const auto& obj = *lp.object;
    pr.triangles = obj.mesh.num_faces();
    planning::ObjectiveOptions oo;
    oo.mu = obj.info.friction;
    lp.objective = std::make_unique<planning::Objective>(hand, obj.mesh, obj.mass.center_of_mass, oo);
    const hand::HandState open = hand.state_from_dofs(hand.default_dofs());
    lp.reference.dofs = open.dofs;
    lp.reference.T_object_palm =
        sim::palm_pose_from_direction(hand, open, obj.mesh, obj.mass.center_of_mass, p.approach, p.roll);
  }

  // Stable grasps for the warm runs: planned once per problem from the reference, problem i
  // by rank i mod N, and shared with every rank.
  if (!spec.warm_algorithms.empty()) {
    std::vector<ReferencePlan> refs(problems.size());
    for (std::size_t i = 0; i < problems.size(); ++i) {
      if (!res.problems[i].skipped.empty() || !ranks.owns(i)) continue;
      const LoadedProblem& lp = problems[i];
      planning::PlannerOptions po;
      po.algorithm = spec.reference_algorithm;
      po.max_evaluations = spec.reference_max_evaluations;
      po.starts = spec.reference_starts;
      po.seed = spec.seed;
      po.num_best = 1;
      po.threads = jobs;
      const planning::SearchSpace space = planning::make_search_space(
          hand, lp.reference.T_object_palm, lp.reference.dofs, lp.object->mass.center_of_mass);
      const auto r = planning::plan(*lp.objective, std::span(&space, 1), po);
      if (!r.best.empty()) refs[i].stable = r.best[0];
      refs[i].evaluations = r.evaluations;
    }
    gather_items(ranks, refs);
    share(ranks, refs);
    for (std::size_t i = 0; i < problems.size(); ++i) {
      if (!res.problems[i].skipped.empty()) continue;
      res.problems[i].stable = refs[i].stable;
      if (ranks.root())
        std::fprintf(stderr, "%s: stable grasp epsilon %.4f (%ld evaluations)\n", spec.problems[i].name.c_str(),
                     refs[i].stable ? refs[i].stable->evaluation.epsilon : 0.0, refs[i].evaluations);
    }
  }

  auto& runs = res.runs;
  for (int p = 0; p < static_cast<int>(problems.size()); ++p) {
    if (!res.problems[p].skipped.empty()) continue;
    for (const auto& alg : spec.algorithms)
      for (int r = 0; r < spec.repeats; ++r) runs.push_back({p, "cold", alg, r, {}, 0, 0, 0});
    if (res.problems[p].stable)
      for (const auto& alg : spec.warm_algorithms)
        for (int r = 0; r < spec.repeats; ++r) runs.push_back({p, "warm", alg, r, {}, 0, 0, 0});
  }

  const std::vector<std::size_t> mine = ranks.own_items(runs.size());
  Progress progress("bench planners", mine.size(), ProgressOptions{options.progress && ranks.root(), 5.0});
  std::vector<std::exception_ptr> errors(mine.size());
#pragma omp parallel for schedule(dynamic, 1) num_threads(jobs)
  for (std::size_t m = 0; m < mine.size(); ++m) {
    const std::size_t i = mine[m];
    try {
      PlannerBenchmarkRun& run = runs[i];
      const LoadedProblem& lp = problems[run.problem];
      const Vec3& com = lp.object->mass.center_of_mass;
      // The same pose error for every algorithm of a (problem, mode, repeat).
      Rng rng = Rng::for_item(spec.seed, static_cast<std::uint64_t>(run.problem) * 100003u +
                                             (run.mode == "warm" ? 50000u : 0u) + run.repeat);
      planning::SearchSpace space;
      if (run.mode == "cold") {
        const Pose error = pose_error(rng, spec.cold_position, spec.cold_angle, com);
        if (spec.cold_space == planning::SpaceKind::approach_sphere) {
          const PlannerBenchmarkProblem& p = spec.problems[run.problem];
          Mat3 axes = Mat3::Identity();
          if (spec.cold_random_frame) {
            // A uniform rotation: a normalised 4-D normal vector as a quaternion (drawn in order).
            const double w = rng.normal(), x = rng.normal(), y = rng.normal(), z = rng.normal();
            axes = Eigen::Quaterniond(w, x, y, z).normalized().toRotationMatrix();
          }
          space = planning::approach_sphere_space(hand, lp.object->mesh, com, lp.reference.dofs,
                                                  error.linear() * p.approach, p.roll, {}, axes);
        } else {
          space = planning::make_search_space(hand, error * lp.reference.T_object_palm, lp.reference.dofs, com);
        }
        for (int e = 0; e < hand.eigengrasps.num_eigengrasps(); ++e)
          space.start[e] = rng.uniform(space.lower[e], space.upper[e]);
      } else {
        sim::GraspSpec seed = res.problems[run.problem].stable->grasp;
        seed.T_object_palm = pose_error(rng, spec.warm_position, spec.warm_angle, com) * seed.T_object_palm;
        space = planning::warm_start_spaces(hand, std::span(&seed, 1), com)[0];
      }
      planning::PlannerOptions po;
      po.algorithm = run.algorithm;
      po.max_evaluations = run.mode == "cold" ? spec.max_evaluations : spec.warm_max_evaluations;
      po.target_epsilon = spec.target;
      po.stop_at_target = spec.stop_at_target;
      po.seed = spec.seed + run.repeat;
      po.num_best = 1;
      po.threads = 1;
      const auto r = planning::plan(*lp.objective, std::span(&space, 1), po);
      run.start = r.starts[0];
      run.start_epsilon = r.starts[0].trace.empty() ? 0.0 : r.starts[0].trace.front().best_epsilon;
      run.best_epsilon = r.starts[0].best_epsilon;
      run.evaluations_per_second = r.evaluations_per_second;
    } catch (...) {
      errors[m] = std::current_exception();
    }
    progress.advance();
  }
  progress.finish();
  for (const auto& e : errors)
    if (e) std::rethrow_exception(e);
  gather_items(ranks, runs, [](auto& archive, PlannerBenchmarkRun& run) {
    archive(run.start, run.start_epsilon, run.best_epsilon, run.evaluations_per_second);
  });
  if (!ranks.root()) return {};

  double total_evals = 0, total_seconds = 0;
  for (int p = 0; p < static_cast<int>(problems.size()); ++p) {
    for (const std::string mode : {"cold", "warm"}) {
      for (const auto& alg : mode == "cold" ? spec.algorithms : spec.warm_algorithms) {
        std::vector<double> evals, secs, best;
        int n = 0, ok = 0, start_ok = 0;
        double ev = 0, sec = 0;
        for (const PlannerBenchmarkRun& r : runs) {
          if (r.problem != p || r.mode != mode || r.algorithm != alg) continue;
          ++n;
          const bool success = r.start.first_target_evaluation > 0;
          ok += success;
          start_ok += r.start_epsilon >= spec.target;
          // Failures count as infinitely slow, so the median is over all runs.
          evals.push_back(success ? r.start.first_target_evaluation : std::numeric_limits<double>::infinity());
          secs.push_back(success ? r.start.first_target_seconds : std::numeric_limits<double>::infinity());
          best.push_back(r.best_epsilon);
          ev += r.start.evaluations;
          sec += r.start.seconds;
        }
        if (n == 0) continue;
        total_evals += ev;
        total_seconds += sec;
        PlannerBenchmarkSummary s;
        s.problem = spec.problems[p].name;
        s.paper = spec.problems[p].paper;
        s.mode = mode;
        s.algorithm = alg;
        s.runs = n;
        s.success_rate = static_cast<double>(ok) / n;
        s.start_success_rate = static_cast<double>(start_ok) / n;
        s.median_evaluations_to_target = median(evals);
        s.median_seconds_to_target = median(secs);
        s.median_best_epsilon = median(best);
        s.max_best_epsilon = *std::max_element(best.begin(), best.end());
        s.evaluations_per_second = sec > 0 ? ev / sec : 0.0;
        res.summary.push_back(s);
      }
    }
  }
  res.single_thread_evaluations_per_second = total_seconds > 0 ? total_evals / total_seconds : 0.0;

  std::vector<double> targets(spec.curve_targets.data(), spec.curve_targets.data() + spec.curve_targets.size());
  if (targets.empty()) targets = {spec.target};
  for (int p = 0; p < static_cast<int>(problems.size()); ++p)
    for (const std::string mode : {"cold", "warm"})
      for (const auto& alg : mode == "cold" ? spec.algorithms : spec.warm_algorithms)
        for (double target : targets) {
          std::vector<long> first;  // per run; -1: never
          for (const PlannerBenchmarkRun& r : runs)
            if (r.problem == p && r.mode == mode && r.algorithm == alg)
              first.push_back(first_evaluation_reaching(r.start, target));
          if (first.empty()) continue;
          const int n = static_cast<int>(first.size());
          for (long e : curve_evaluations(mode == "cold" ? spec.max_evaluations : spec.warm_max_evaluations)) {
            const int k = static_cast<int>(std::count_if(first.begin(), first.end(), [e](long f) { return f > 0 && f <= e; }));
            const auto [lo, hi] = wilson_interval(k, n);
            res.curves.push_back({spec.problems[p].name, mode, alg, target, e, n, k, static_cast<double>(k) / n, lo, hi});
          }
        }
  return res;
}

long first_evaluation_reaching(const planning::StartResult& run, double target) {
  for (const planning::TracePoint& t : run.trace)
    if (t.best_epsilon >= target) return t.evaluation;
  return -1;
}

json write_planner_benchmark_files(const std::string& out, const std::string& spec_path,
                                   const PlannerBenchmarkSpec& spec, const PlannerBenchmarkResult& res) {
  fs::create_directories(out);
  if (!fs::is_directory(out)) throw Error(out + ": cannot create the directory");
  // Per run, per trace point, per (problem, mode, algorithm).
  std::ostringstream runs_csv, trace_csv;
  runs_csv << "problem,mode,algorithm,repeat,evaluations,seconds,start_epsilon,best_epsilon,"
              "first_target_evaluation,first_target_seconds,success,evaluations_per_second,stop\n";
  trace_csv << "problem,mode,algorithm,repeat,evaluation,seconds,best_epsilon,best_energy\n";
  for (const PlannerBenchmarkRun& r : res.runs) {
    const auto& name = spec.problems[r.problem].name;
    const auto& s = r.start;
    runs_csv << name << ',' << r.mode << ',' << r.algorithm << ',' << r.repeat << ',' << s.evaluations << ','
             << s.seconds << ',' << r.start_epsilon << ',' << r.best_epsilon << ',' << s.first_target_evaluation << ','
             << s.first_target_seconds << ',' << (s.first_target_evaluation > 0 ? 1 : 0) << ','
             << r.evaluations_per_second << ',' << s.stop << '\n';
    for (const auto& t : s.trace)
      trace_csv << name << ',' << r.mode << ',' << r.algorithm << ',' << r.repeat << ',' << t.evaluation << ','
                << t.seconds << ',' << t.best_epsilon << ',' << t.best_energy << '\n';
  }
  write_file((fs::path(out) / "runs.csv").string(), runs_csv.str());
  write_file((fs::path(out) / "traces.csv").string(), trace_csv.str());
  json summary = json::array();
  std::ostringstream sum_csv;
  sum_csv << "problem,mode,algorithm,runs,success_rate,start_success_rate,median_evaluations_to_target,"
             "median_seconds_to_target,median_best_epsilon,max_best_epsilon,evaluations_per_second\n";
  for (const auto& s : res.summary) {
    summary.push_back({{"problem", s.problem},
                       {"paper_object", s.paper},
                       {"mode", s.mode},
                       {"algorithm", s.algorithm},
                       {"runs", s.runs},
                       {"success_rate", s.success_rate},
                       {"start_success_rate", s.start_success_rate},
                       {"median_evaluations_to_target", number_or_null(s.median_evaluations_to_target)},
                       {"median_seconds_to_target", number_or_null(s.median_seconds_to_target)},
                       {"median_best_epsilon", s.median_best_epsilon},
                       {"max_best_epsilon", s.max_best_epsilon},
                       {"evaluations_per_second", s.evaluations_per_second}});
    sum_csv << s.problem << ',' << s.mode << ',' << s.algorithm << ',' << s.runs << ',' << s.success_rate << ','
            << s.start_success_rate << ',' << s.median_evaluations_to_target << ',' << s.median_seconds_to_target
            << ',' << s.median_best_epsilon << ',' << s.max_best_epsilon << ',' << s.evaluations_per_second << '\n';
  }
  write_file((fs::path(out) / "summary.csv").string(), sum_csv.str());
  std::ostringstream curves_csv;
  curves_csv << "problem,mode,algorithm,target_epsilon,evaluations,runs,successes,success_rate,lower_95,upper_95\n";
  for (const auto& c : res.curves)
    curves_csv << c.problem << ',' << c.mode << ',' << c.algorithm << ',' << c.target << ',' << c.evaluations << ','
               << c.runs << ',' << c.successes << ',' << c.success_rate << ',' << c.lower << ',' << c.upper << '\n';
  write_file((fs::path(out) / "curves.csv").string(), curves_csv.str());
  json problems_json = json::array();
  for (const auto& p : res.problems) {
    json j = {{"name", p.problem.name}, {"paper_object", p.problem.paper}};
    if (!p.skipped.empty()) j["skipped"] = p.skipped;
    if (p.stable) {
      j["stable_epsilon"] = p.stable->evaluation.epsilon;
      j["stable_grasp"] = p.stable->yaml;
    }
    if (p.skipped.empty()) j["triangles"] = p.triangles;
    problems_json.push_back(j);
  }
  const json j = {{"spec", spec_path},
                  {"seed", spec.seed},
                  {"repeats", spec.repeats},
                  {"settings", planner_benchmark_spec_schema().to_json(spec)},
                  {"jobs", res.threads},
                  {"problems", problems_json},
                  {"single_thread_evaluations_per_second", res.single_thread_evaluations_per_second},
                  {"summary", summary}};
  write_file((fs::path(out) / "summary.json").string(), j.dump(2) + "\n");
  return j;
}

}  // namespace tg::experiments
