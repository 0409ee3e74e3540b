#include "planning/builtin_planners.hpp"

namespace tg::planning {

PlannerRegistry PlannerRegistry::builtin() {
  PlannerRegistry r;
  for (const std::string& name : detail::nlopt_algorithm_names()) r.add(name, detail::make_nlopt_planner);
  r.add("SA", detail::make_annealing_planner);
  r.add("RANDOM", detail::make_random_planner);
  return r;
}

std::unique_ptr<const Planner> PlannerRegistry::make(const PlannerOptions& options) const {
  return get(options.algorithm, "PlannerOptions.algorithm")(options);
}

bool is_known_algorithm(const std::string& name) { return PlannerRegistry::builtin().contains(name); }

}  // namespace tg::planning
