// Uniform random search: the baseline every algorithm must beat.
#include "planning/builtin_planners.hpp"

namespace tg::planning::detail {
namespace {

class RandomPlanner final : public Planner {
 public:
  void search(StartRun& run, const Eigen::VectorXd& u0, Rng& rng) const override {
    run.evaluate(u0);
    Eigen::VectorXd u(u0.size());
    while (!run.done()) {
      for (int i = 0; i < u.size(); ++i) u[i] = rng.uniform();
      run.evaluate(u);
    }
  }
};

}  // namespace

std::unique_ptr<const Planner> make_random_planner(const PlannerOptions&) { return std::make_unique<RandomPlanner>(); }

}  // namespace tg::planning::detail
