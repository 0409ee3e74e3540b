// GraspIt!'s simulated annealing (simAnn.cpp, ANNEAL_DEFAULT): Ingber neighbours, one step
// per evaluation.
#include <algorithm>
#include <cmath>

#include "planning/builtin_planners.hpp"
#include "tactigrasp/core/error.hpp"

namespace tg::planning {

void AnnealingOptions::validate() const {
  if (!(t0 > 0 && std::isfinite(t0))) throw Error("AnnealingOptions.t0: expected a temperature > 0");
  if (!(c > 0 && std::isfinite(c))) throw Error("AnnealingOptions.c: expected a value > 0");
  if (!(d > 0 && std::isfinite(d))) throw Error("AnnealingOptions.d: expected a value > 0");
  if (!(k0 >= 0 && std::isfinite(k0))) throw Error("AnnealingOptions.k0: expected a step >= 0");
  if (!(err_adj > 0 && std::isfinite(err_adj))) throw Error("AnnealingOptions.err_adj: expected a value > 0");
  if (!(max_jump > 0 && max_jump <= 1)) throw Error("AnnealingOptions.max_jump: expected a fraction in (0, 1]");
}

double annealing_temperature(const AnnealingOptions& o, double k) { return o.t0 * std::exp(-o.c * std::pow(k, 1.0 / o.d)); }

double ingber_step(double temperature, double u) {
  const double y = temperature * (std::pow(1.0 + 1.0 / temperature, std::abs(2.0 * u - 1.0)) - 1.0);
  return u < 0.5 ? -y : y;
}

namespace detail {
namespace {

class AnnealingPlanner final : public Planner {
 public:
  explicit AnnealingPlanner(const AnnealingOptions& a) : a_(a) {}

  void search(StartRun& run, const Eigen::VectorXd& u0, Rng& rng) const override {
    Eigen::VectorXd u = u0;
    double energy = run.evaluate(u);
    for (double k = a_.k0; !run.done(); k += 1) {
      const double T = annealing_temperature(a_, k);
      Eigen::VectorXd v = u;
      for (int i = 0; i < u.size(); ++i) {
        // Redraw until inside the bounds, as GraspIt! does (clamped after 100 tries).
        double w = u[i] + ingber_step(T, rng.uniform()) * a_.max_jump;
        for (int tries = 0; (w < 0 || w > 1) && tries < 100; ++tries)
          w = u[i] + ingber_step(T, rng.uniform()) * a_.max_jump;
        v[i] = std::clamp(w, 0.0, 1.0);
      }
      const double e = run.evaluate(v);
      const double p = e < energy ? 1.0 : std::exp(a_.err_adj * (energy - e) / T);
      if (p > rng.uniform()) {
        u = v;
        energy = e;
      }
    }
  }

 private:
  AnnealingOptions a_;
};

}  // namespace

std::unique_ptr<const Planner> make_annealing_planner(const PlannerOptions& options) {
  return std::make_unique<AnnealingPlanner>(options.annealing);
}

}  // namespace detail
}  // namespace tg::planning
