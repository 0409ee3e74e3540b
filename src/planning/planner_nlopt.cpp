// NLopt's derivative-free algorithms, local (LN_*) and global (GN_*), on the unit cube.
#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <nlopt.hpp>

#include "planning/builtin_planners.hpp"
#include "tactigrasp/core/error.hpp"

namespace tg::planning::detail {
namespace {

bool is_nlopt_name(const std::string& name) {
  return (name.rfind("LN_", 0) == 0 || name.rfind("GN_", 0) == 0) && nlopt_algorithm_from_string(name.c_str()) >= 0;
}
bool needs_local(const std::string& name) { return name.rfind("GN_MLSL", 0) == 0; }

struct NloptContext {
  StartRun* run = nullptr;
  nlopt::opt* opt = nullptr;
  std::exception_ptr error;
};

double nlopt_objective(unsigned n, const double* x, double* grad, void* data) {
  auto* c = static_cast<NloptContext*>(data);
  if (grad) std::fill(grad, grad + n, 0.0);  // derivative-free algorithms only; never read
  try {
    if (c->run->done()) {
      c->opt->force_stop();
      return std::numeric_limits<double>::max();
    }
    const double e = c->run->evaluate(Eigen::Map<const Eigen::VectorXd>(x, n));
    if (c->run->done()) c->opt->force_stop();
    return e;
  } catch (...) {
    c->error = std::current_exception();
    c->opt->force_stop();
    return std::numeric_limits<double>::max();
  }
}

Eigen::VectorXd perturbed(const Eigen::VectorXd& u, double sigma, Rng& rng) {
  Eigen::VectorXd v(u.size());
  for (int i = 0; i < u.size(); ++i) v[i] = std::clamp(u[i] + sigma * rng.normal(), 0.0, 1.0);
  return v;
}

class NloptPlanner final : public Planner {
 public:
  explicit NloptPlanner(const PlannerOptions& o) : o_(o) {
    if (needs_local(o.algorithm) && o.local_algorithm.rfind("LN_", 0) != 0)
      throw Error("PlannerOptions.local_algorithm: expected a local derivative-free NLopt algorithm (LN_...), got '" +
                  o.local_algorithm + "'");
    if (needs_local(o.algorithm) && !is_nlopt_name(o.local_algorithm))
      throw Error("PlannerOptions.local_algorithm: unknown NLopt algorithm '" + o.local_algorithm + "'");
  }

  /// From u0, restarting from the best point perturbed whenever a run ends before the
  /// budget (local convergence, or a global algorithm's own termination).
  void search(StartRun& run, const Eigen::VectorXd& u0, Rng& rng) const override {
    const unsigned dim = static_cast<unsigned>(u0.size());
    Eigen::VectorXd u = u0;
    while (!run.done()) {
      nlopt::srand(rng.next_u64());  // NLopt's generator is per thread: seed it per round
      nlopt::opt opt = make(o_.algorithm, dim);
      if (needs_local(o_.algorithm)) opt.set_local_optimizer(make(o_.local_algorithm, dim));
      opt.set_maxeval(static_cast<int>(run.remaining_evaluations()));
      const double seconds = run.remaining_seconds();
      if (std::isfinite(seconds)) opt.set_maxtime(std::max(1e-3, seconds));
      NloptContext ctx{&run, &opt, nullptr};
      opt.set_min_objective(nlopt_objective, &ctx);
      std::vector<double> x(u.data(), u.data() + dim);
      double f = 0;
      const long before = run.evaluations();
      try {
        opt.optimize(x, f);
      } catch (const nlopt::forced_stop&) {
      } catch (const nlopt::roundoff_limited&) {
      } catch (const std::invalid_argument& e) {
        throw Error(std::string("NLopt ") + o_.algorithm + ": " + e.what());
      }
      if (ctx.error) std::rethrow_exception(ctx.error);
      if (run.done()) break;
      if (run.evaluations() == before) return;  // the algorithm cannot make progress
      if (run.best_energy() >= 0)
        for (int i = 0; i < u.size(); ++i) u[i] = rng.uniform();
      else
        u = perturbed(run.best_point(), o_.restart_sigma, rng);
    }
  }

 private:
  nlopt::opt make(const std::string& name, unsigned dim) const {
    nlopt::opt opt(name.c_str(), dim);
    opt.set_lower_bounds(std::vector<double>(dim, 0.0));
    opt.set_upper_bounds(std::vector<double>(dim, 1.0));
    opt.set_xtol_abs(o_.xtol);
    opt.set_ftol_rel(o_.ftol_rel);
    if (name.rfind("LN_", 0) == 0) opt.set_initial_step(o_.initial_step);
    return opt;
  }

  PlannerOptions o_;
};

}  // namespace

std::vector<std::string> nlopt_algorithm_names() {
  std::vector<std::string> names;
  for (int a = 0; a < NLOPT_NUM_ALGORITHMS; ++a) {
    const std::string name = nlopt_algorithm_to_string(static_cast<nlopt_algorithm>(a));
    if (is_nlopt_name(name)) names.push_back(name);
  }
  return names;
}

std::unique_ptr<const Planner> make_nlopt_planner(const PlannerOptions& options) {
  return std::make_unique<NloptPlanner>(options);
}

}  // namespace tg::planning::detail
