#pragma once
// Planning a grasp on a scene's object, as `tactigrasp plan` does: the objective on the
// object's mesh (its friction, the scene's table if any), the search spaces of the mode
// around a reference grasp, and plan(). The command line and the Python bindings both
// call it, so the same options give the same grasps.
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "tactigrasp/planning/planner.hpp"
#include "tactigrasp/planning/search_space.hpp"
#include "tactigrasp/sim/placement.hpp"
#include "tactigrasp/sim/robustness.hpp"
#include "tactigrasp/sim/scene.hpp"

namespace tg::planning {

/// Where the planner searches.
enum class PlanMode {
  local,   ///< bounds around the reference grasp (SearchBounds{})
  warm,    ///< the same with warm_bounds(): re-planning around a failed or nearby grasp
  global,  ///< references over the sphere of approach directions, the reference's DOFs
};
const char* to_string(PlanMode m);
/// "local", "warm" or "global"; tg::Error naming `field` otherwise.
PlanMode plan_mode_from_string(const std::string& name, const std::string& field = "mode");

/// The search bounds of a mode when none are given: warm_bounds() for warm, else SearchBounds{}.
SearchBounds default_bounds(PlanMode mode);

struct ScenePlanOptions {
  PlanMode mode = PlanMode::local;
  std::string measure = "epsilon";     ///< a name in the built-in measure registry
  sim::RobustnessOptions robustness;   ///< of a robust measure; errors in the scene's world
  bool approach = true;                ///< the objective's guarded approach (false: close in place)
  std::optional<SearchBounds> bounds;  ///< unset: default_bounds(mode)
  int directions = 12;                 ///< global mode: approach directions
  int rolls = 2;                       ///< global mode: rolls per direction
  int starts = 0;                      ///< multi-start count; 0: one per search space
  PlannerOptions planner;              ///< planner.starts is replaced by the starts above
  void validate() const;               ///< throws tg::Error naming the field
};

struct ScenePlan {
  PlanResult result;
  std::vector<SearchSpace> spaces;  ///< as searched (one, or one per global reference)
  int starts = 0;                   ///< as run
};

/// The objective plan_in_scene maximises: the options' measure and robustness, the object's
/// friction, the scene's table mapped into the object frame, the pose errors expressed in
/// the scene's world.
ObjectiveOptions scene_objective_options(const sim::Scene& scene, const ScenePlanOptions& options);

/// Plans on the scene's object in its own frame (the object at the origin; the scene's
/// table, if any, mapped into that frame) around `reference` (palm start pose in the object
/// frame and pre-shape DOFs, e.g. sim::request_start) and, in local or warm mode, around
/// each of `more_starts` too (one search space each, after the reference's; starts 0: one
/// per space). Throws tg::Error for invalid options or more starts in global mode.
ScenePlan plan_in_scene(const sim::Scene& scene, const sim::GraspSpec& reference, const ScenePlanOptions& options,
                        std::span<const sim::GraspSpec> more_starts = {});

}  // namespace tg::planning
