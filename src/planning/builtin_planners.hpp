#pragma once
// The built-in planners' factories, each defined in a file of its own and listed once in
// PlannerRegistry::builtin() (planner_registry.cpp).
#include <memory>
#include <string>
#include <vector>

#include "tactigrasp/planning/planner.hpp"

namespace tg::planning::detail {

/// NLopt's derivative-free algorithm names (LN_*, GN_*), in NLopt's order.
std::vector<std::string> nlopt_algorithm_names();
/// The NLopt algorithm options.algorithm; GN_MLSL* take options.local_algorithm.
std::unique_ptr<const Planner> make_nlopt_planner(const PlannerOptions& options);
/// GraspIt!'s simulated annealing with options.annealing.
std::unique_ptr<const Planner> make_annealing_planner(const PlannerOptions& options);
/// Uniform random search.
std::unique_ptr<const Planner> make_random_planner(const PlannerOptions& options);

}  // namespace tg::planning::detail
