#include "tactigrasp/planning/planner.hpp"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <limits>
#include <optional>

#include "tactigrasp/core/error.hpp"
#include "tactigrasp/core/rng.hpp"

namespace tg::planning {

void PlannerOptions::validate(const PlannerRegistry& planners) const {
  planners.make(*this);  // the algorithm's name and the options it reads
  if (max_evaluations < 1) throw Error("PlannerOptions.max_evaluations: expected at least 1");
  if (!(max_seconds >= 0 && std::isfinite(max_seconds))) throw Error("PlannerOptions.max_seconds: expected seconds >= 0");
  if (!(target_epsilon >= 0 && std::isfinite(target_epsilon)))
    throw Error("PlannerOptions.target_epsilon: expected a value >= 0");
  if (starts < 1) throw Error("PlannerOptions.starts: expected at least 1");
  if (starts > max_evaluations) throw Error("PlannerOptions.starts: more starts than max_evaluations");
  if (num_best < 1) throw Error("PlannerOptions.num_best: expected at least 1");
  if (!(distinct_position >= 0) || !(distinct_angle >= 0) || !(distinct_dofs >= 0))
    throw Error("PlannerOptions.distinct_*: expected thresholds >= 0");
  if (!(initial_step > 0 && initial_step <= 1)) throw Error("PlannerOptions.initial_step: expected a fraction in (0, 1]");
  if (!(restart_sigma > 0 && restart_sigma <= 1))
    throw Error("PlannerOptions.restart_sigma: expected a fraction in (0, 1]");
  if (!(xtol > 0 && xtol < 1)) throw Error("PlannerOptions.xtol: expected a value in (0, 1)");
  if (!(ftol_rel >= 0 && ftol_rel < 1)) throw Error("PlannerOptions.ftol_rel: expected a value in [0, 1)");
  if (threads < 0) throw Error("PlannerOptions.threads: expected >= 0");
  annealing.validate();
}

const char* to_string(PlanStatus s) {
  switch (s) {
    case PlanStatus::ok: return "ok";
    case PlanStatus::below_target: return "below_target";
    case PlanStatus::no_force_closure: return "no_force_closure";
  }
  return "?";
}

namespace {

using Clock = std::chrono::steady_clock;

struct Candidate {
  double energy = 0;
  Eigen::VectorXd x;
  int start = 0, space = 0;
};

/// One start: the evaluation counter, stopping rules, best-so-far trace and candidates.
class Start final : public StartRun {
 public:
  Start(const Objective& objective, const SearchSpace& space, collision::World& world, const PlannerOptions& o,
        long budget, StartResult& result, std::vector<Candidate>& candidates)
      : objective_(objective), space_(space), world_(world), o_(o), budget_(budget), r_(result),
        candidates_(candidates), t0_(Clock::now()) {
    r_.best_energy = std::numeric_limits<double>::infinity();
  }

  int dimension() const override { return space_.dimension(); }
  bool done() const override { return !r_.stop.empty(); }
  long evaluations() const override { return r_.evaluations; }
  long remaining_evaluations() const override { return budget_ - r_.evaluations; }
  double remaining_seconds() const override {
    if (o_.max_seconds <= 0) return std::numeric_limits<double>::infinity();
    return o_.max_seconds - std::chrono::duration<double>(Clock::now() - t0_).count();
  }
  double best_energy() const override { return r_.best_energy; }
  const Eigen::VectorXd& best_point() const override { return best_u_; }

  double evaluate(const Eigen::VectorXd& u_in) override {
    const Eigen::VectorXd u = u_in.cwiseMax(0.0).cwiseMin(1.0);
    const Eigen::VectorXd x = space_.from_unit(u);
    const Evaluation e = objective_.evaluate(space_.grasp(x, objective_.hand().eigengrasps), world_);
    const long n = ++r_.evaluations;
    const double t = std::chrono::duration<double>(Clock::now() - t0_).count();
    r_.seconds = t;
    const bool better_energy = e.energy < r_.best_energy, better_eps = e.epsilon > r_.best_epsilon;
    if (better_energy) {
      r_.best_energy = e.energy;
      best_u_ = u;
    }
    if (better_eps) r_.best_epsilon = e.epsilon;
    if (better_energy || better_eps) r_.trace.push_back({n, t, r_.best_energy, r_.best_epsilon});
    if (e.status == EvaluationStatus::force_closure) candidates_.push_back({e.energy, x, r_.start, r_.space});
    if (o_.target_epsilon > 0 && e.epsilon >= o_.target_epsilon && r_.first_target_evaluation < 0) {
      r_.first_target_evaluation = n;
      r_.first_target_seconds = t;
      if (o_.stop_at_target) r_.stop = "target";
    }
    if (r_.stop.empty() && n >= budget_) r_.stop = "budget";
    if (r_.stop.empty() && o_.max_seconds > 0 && t >= o_.max_seconds) r_.stop = "time";
    return e.energy;
  }

 private:
  const Objective& objective_;
  const SearchSpace& space_;
  collision::World& world_;
  const PlannerOptions& o_;
  long budget_;
  StartResult& r_;
  std::vector<Candidate>& candidates_;
  Clock::time_point t0_;
  Eigen::VectorXd best_u_;
};

bool same_grasp(const sim::GraspSpec& a, const sim::GraspSpec& b, const PlannerOptions& o) {
  return (a.T_object_palm.translation() - b.T_object_palm.translation()).norm() < o.distinct_position &&
         rotation_angle(a.T_object_palm.inverse() * b.T_object_palm) < o.distinct_angle &&
         (a.dofs - b.dofs).cwiseAbs().maxCoeff() < o.distinct_dofs;
}

}  // namespace

PlanResult plan(const Objective& objective, std::span<const SearchSpace> spaces, const PlannerOptions& o,
                const PlannerRegistry& planners) {
  o.validate(planners);
  const std::unique_ptr<const Planner> planner = planners.make(o);
  const auto& hand = objective.hand();
  const int dim = hand.eigengrasps.num_eigengrasps() + 6;
  if (spaces.empty()) throw Error("plan: no search space given");
  for (const auto& s : spaces) {
    if (s.dimension() != dim || s.upper.size() != dim || s.start.size() != dim)
      throw Error("plan: a search space has " + std::to_string(s.dimension()) + " dimensions; hand '" + hand.name +
                  "' needs " + std::to_string(dim));
    if ((s.upper - s.lower).minCoeff() < 0) throw Error("plan: a search space has lower > upper bounds");
  }
  const auto t0 = Clock::now();
  PlanResult result;
  result.starts.resize(o.starts);
  std::vector<std::vector<Candidate>> candidates(o.starts);
  std::vector<std::exception_ptr> errors(o.starts);
  const int threads = o.threads > 0 ? o.threads : omp_get_max_threads();
  std::vector<std::optional<collision::World>> worlds(threads);

#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
  for (int i = 0; i < o.starts; ++i) {
    try {
      auto& world = worlds[omp_get_thread_num()];
      if (!world) world.emplace(objective.make_world());
      StartResult& sr = result.starts[i];
      sr.start = i;
      sr.space = i % static_cast<int>(spaces.size());
      const SearchSpace& space = spaces[sr.space];
      const long budget = o.max_evaluations / o.starts + (i < o.max_evaluations % o.starts ? 1 : 0);
      Rng rng = Rng::for_item(o.seed, static_cast<std::uint64_t>(i));
      // The first round over the spaces starts at each space's start point; later rounds
      // at random points of their space.
      Eigen::VectorXd u0 = space.to_unit(space.start);
      if (i >= static_cast<int>(spaces.size()))
        for (int d = 0; d < dim; ++d) u0[d] = rng.uniform();
      Start run(objective, space, *world, o, budget, sr, candidates[i]);
      planner->search(run, u0, rng);
      if (sr.stop.empty()) sr.stop = "converged";
    } catch (...) {
      errors[i] = std::current_exception();
    }
  }
  for (const auto& e : errors)
    if (e) std::rethrow_exception(e);

  // Merge: starts in order; the trace as if the starts ran one after another.
  long offset = 0;
  double time_offset = 0;
  std::vector<Candidate> all;
  double best_energy = std::numeric_limits<double>::infinity(), best_eps = 0;
  for (int i = 0; i < o.starts; ++i) {
    const StartResult& sr = result.starts[i];
    for (const TracePoint& p : sr.trace) {
      if (p.best_energy < best_energy || p.best_epsilon > best_eps) {
        best_energy = std::min(best_energy, p.best_energy);
        best_eps = std::max(best_eps, p.best_epsilon);
        result.trace.push_back({p.evaluation + offset, p.seconds + time_offset, best_energy, best_eps});
      }
    }
    offset += sr.evaluations;
    time_offset += sr.seconds;
    all.insert(all.end(), candidates[i].begin(), candidates[i].end());
  }
  result.evaluations = offset;
  std::stable_sort(all.begin(), all.end(), [](const Candidate& a, const Candidate& b) { return a.energy < b.energy; });

  // Best distinct grasps, re-evaluated from their grasp-file text with full quality.
  if (!worlds[0]) worlds[0].emplace(objective.make_world());
  for (const Candidate& c : all) {
    if (static_cast<int>(result.best.size()) >= o.num_best) break;
    const sim::GraspSpec g = spaces[c.space].grasp(c.x, hand.eigengrasps);
    bool duplicate = false;
    for (const auto& b : result.best) duplicate = duplicate || same_grasp(b.grasp, g, o);
    if (duplicate) continue;
    PlannedGrasp p;
    p.yaml = sim::grasp_to_yaml(g, hand);
    p.grasp = sim::parse_grasp_yaml(p.yaml, hand, "planned grasp");
    p.x = c.x;
    p.start = c.start;
    p.space = c.space;
    p.evaluation = objective.evaluate(p.grasp, *worlds[0], true);
    result.best.push_back(std::move(p));
  }
  std::stable_sort(result.best.begin(), result.best.end(), [](const PlannedGrasp& a, const PlannedGrasp& b) {
    return a.evaluation.energy < b.evaluation.energy;
  });

  result.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  result.evaluations_per_second = result.seconds > 0 ? result.evaluations / result.seconds : 0;
  if (result.best.empty() || result.best[0].evaluation.status != EvaluationStatus::force_closure) {
    result.status = PlanStatus::no_force_closure;
    result.message = "no force-closure grasp in " + std::to_string(result.evaluations) + " evaluations";
  } else if (o.target_epsilon > 0 && result.best[0].evaluation.epsilon < o.target_epsilon) {
    result.status = PlanStatus::below_target;
    result.message = "best epsilon " + std::to_string(result.best[0].evaluation.epsilon) + " is below the target " +
                     std::to_string(o.target_epsilon);
  } else {
    result.status = PlanStatus::ok;
    result.message = "best epsilon " + std::to_string(result.best[0].evaluation.epsilon);
  }
  return result;
}

}  // namespace tg::planning
