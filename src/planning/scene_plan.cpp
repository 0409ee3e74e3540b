#include "tactigrasp/planning/scene_plan.hpp"

#include "tactigrasp/core/error.hpp"

namespace tg::planning {

const char* to_string(PlanMode m) {
  switch (m) {
    case PlanMode::local: return "local";
    case PlanMode::warm: return "warm";
    case PlanMode::global: return "global";
  }
  return "?";
}

PlanMode plan_mode_from_string(const std::string& name, const std::string& field) {
  for (PlanMode m : {PlanMode::local, PlanMode::warm, PlanMode::global})
    if (name == to_string(m)) return m;
  throw Error(field + ": '" + name + "' is not a planning mode (expected local, warm or global)");
}

SearchBounds default_bounds(PlanMode mode) { return mode == PlanMode::warm ? warm_bounds() : SearchBounds{}; }

void ScenePlanOptions::validate() const {
  if (bounds) bounds->validate();
  if (mode == PlanMode::global && (directions < 1 || rolls < 1))
    throw Error("directions, rolls: expected >= 1 in global mode");
  if (starts < 0) throw Error("starts: expected >= 0 (0: one per search space)");
  robustness.validate();
}

ObjectiveOptions scene_objective_options(const sim::Scene& scene, const ScenePlanOptions& o) {
  ObjectiveOptions oo;
  oo.measure = o.measure;
  oo.robustness = o.robustness;
  oo.T_world_object = scene.nominal_object_pose();
  oo.mu = scene.object().info.friction;
  oo.autograsp.approach = o.approach;
  if (const auto& table = scene.table()) {
    // The table half-space n.x <= offset of the world, in the object frame.
    const Pose& T = scene.nominal_object_pose();
    oo.use_table = true;
    oo.table_normal = T.linear().transpose() * table->normal;
    oo.table_offset = table->offset - table->normal.dot(T.translation());
  }
  return oo;
}

ScenePlan plan_in_scene(const sim::Scene& scene, const sim::GraspSpec& reference, const ScenePlanOptions& o,
                        std::span<const sim::GraspSpec> more_starts) {
  o.validate();
  if (o.mode == PlanMode::global && !more_starts.empty())
    throw Error("plan_in_scene: more starts are searched around in local or warm mode, not in global mode");
  const auto& hand = scene.hand();
  const auto& obj = scene.object();
  const Vec3& com = obj.mass.center_of_mass;
  const Objective objective(hand, obj.mesh, com, scene_objective_options(scene, o));
  const SearchBounds bounds = o.bounds.value_or(default_bounds(o.mode));
  ScenePlan out;
  if (o.mode == PlanMode::global)
    out.spaces = global_search_spaces(hand, obj.mesh, com, reference.dofs, o.directions, o.rolls, bounds);
  else {
    std::vector<sim::GraspSpec> seeds{reference};
    seeds.insert(seeds.end(), more_starts.begin(), more_starts.end());
    out.spaces = warm_start_spaces(hand, seeds, com, bounds);
  }
  PlannerOptions po = o.planner;
  po.starts = o.starts > 0 ? o.starts : static_cast<int>(out.spaces.size());
  out.starts = po.starts;
  out.result = plan(objective, out.spaces, po);
  return out;
}

}  // namespace tg::planning
