#include "tactigrasp/planning/patch_planning.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "tactigrasp/collision/shape_distance.hpp"
#include "tactigrasp/core/error.hpp"
#include "tactigrasp/sim/grasp_quality.hpp"
#include "tactigrasp/sim/autograsp.hpp"

namespace tg::planning {

PlannerOptions adjustment_planner_defaults() {
  PlannerOptions p;
  p.max_evaluations = 400;
  p.starts = 2;
  p.target_epsilon = 0.2;
  p.num_best = 5;
  return p;
}

void AdjustmentPlanOptions::validate() const {
  objective.validate();
  planner.validate();
  bounds.validate();
  if (!(backoff >= 0 && std::isfinite(backoff)))
    throw Error("AdjustmentPlanOptions.backoff: expected a finite distance >= 0 (metres)");
  if (!(replay_offset >= 0 && std::isfinite(replay_offset)))
    throw Error("AdjustmentPlanOptions.replay_offset: expected a finite distance >= 0 (metres)");
}

AdjustmentPlan plan_adjustment(const hand::HandModel& hand, const geometry::TriMesh& mesh, const Vec3& torque_centre,
                               const Pose& T_frame_palm, const Eigen::VectorXd& dofs,
                               const AdjustmentPlanOptions& options, std::span<const sim::GraspSpec> more_goals) {
  options.validate();
  auto check_dofs = [&](const Eigen::VectorXd& d) {
    if (d.size() != hand.num_dofs())
      throw Error("plan_adjustment: expected " + std::to_string(hand.num_dofs()) + " DOF values, got " +
                  std::to_string(d.size()));
  };
  check_dofs(dofs);
  for (const sim::GraspSpec& g : more_goals) check_dofs(g.dofs);
  const auto t0 = std::chrono::steady_clock::now();
  const Objective objective(hand, mesh, torque_centre, options.objective);
  // A search space around each goal: the palm backed off along its approach, the fingers open.
  auto space_behind = [&](const Pose& T_frame_goal, const Eigen::VectorXd& goal_dofs) {
    Pose T_reference = T_frame_goal;
    T_reference.translation() -= options.backoff * (T_frame_goal.linear() * hand.approach_direction.normalized());
    return make_search_space(hand, T_reference, sim::opened_state(hand, goal_dofs).dofs, torque_centre,
                             options.bounds);
  };
  std::vector<SearchSpace> spaces{space_behind(T_frame_palm, dofs)};
  for (const sim::GraspSpec& g : more_goals) spaces.push_back(space_behind(g.T_object_palm, g.dofs));
  PlannerOptions po = options.planner;
  po.starts = std::max(po.starts, static_cast<int>(spaces.size()));

  AdjustmentPlan a;
  a.plan = plan(objective, spaces, po);
  a.status = a.plan.status;
  a.message = a.plan.message;
  a.torque_centre = torque_centre;
  a.torque_scale = options.objective.torque_scale;
  // Each candidate is replayed as it will be executed (Sec. 4.6: open, standoff, guarded
  // move to the goal, close) on the planning mesh, at the goal and at the goal shifted by
  // ±replay_offset along the palm's x and y (the patches and the object's pose are only
  // known to a few millimetres); the candidate with the best worst replay is the
  // adjustment. The goal is where the planned grasp's approach stopped. With
  // keep_current, the current grasp is scored too and kept unless a candidate beats it.
  collision::World world = objective.make_world();
  std::vector<Vec3> shifts = {Vec3::Zero()};
  if (options.replay_offset > 0)
    for (const Vec3& d : {Vec3(1, 0, 0), Vec3(-1, 0, 0), Vec3(0, 1, 0), Vec3(0, -1, 0)})
      shifts.push_back(options.replay_offset * d);
  auto worst_replay = [&](const Pose& T_frame_goal, const Eigen::VectorXd& goal_dofs, double& at_goal) {
    double worst = std::numeric_limits<double>::infinity();
    for (const Vec3& shift : shifts) {
      const ExecutedGrasp replay = evaluate_on_object(
          sim::execute_adjustment(hand, world, T_frame_goal * Eigen::Translation3d(shift), goal_dofs), mesh,
          torque_centre, Pose::Identity(), options.objective.mu);
      worst = std::min(worst, replay.quality.epsilon);
      if (shift.isZero()) at_goal = replay.quality.epsilon;
    }
    return worst;
  };
  auto choose = [&](const Pose& T_frame_goal, const Eigen::VectorXd& goal_dofs, double planned, double at_goal,
                    double worst) {
    a.found = true;
    a.T_frame_goal = T_frame_goal;
    a.goal_dofs = goal_dofs;
    a.planned_epsilon = planned;
    a.epsilon = at_goal;
    a.worst_replay_epsilon = worst;
  };
  double best = -1;
  for (const PlannedGrasp& candidate : a.plan.best) {
    const sim::AutograspResult planned =
        sim::autograsp(hand, world, candidate.grasp.T_object_palm, hand.state_from_dofs(candidate.grasp.dofs),
                       objective.options().autograsp);
    double at_goal = 0;
    const double worst = worst_replay(planned.T_world_palm, candidate.grasp.dofs, at_goal);
    if (worst <= best) continue;
    best = worst;
    choose(planned.T_world_palm, candidate.grasp.dofs, candidate.evaluation.epsilon, at_goal, worst);
  }
  if (options.keep_current) {
    double at_goal = 0;
    const double worst = worst_replay(T_frame_palm, dofs, at_goal);
    if (worst > 0 && worst >= best) {
      choose(T_frame_palm, dofs, at_goal, at_goal, worst);
      a.kept_current = true;
    }
  }
  a.T_palm_goal = T_frame_palm.inverse() * a.T_frame_goal;
  a.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return a;
}

PatchObject patch_object(const PatchSet& set) {
  PatchObject o;
  o.mesh = patches_mesh(set.patches, set.fit);
  if (o.mesh.empty()) throw Error("planning on patches: no patch was fitted (too few explored points)");
  for (const auto& p : set.patches)
    if (p.status == PatchStatus::ok)
      for (const auto& q : p.points) o.torque_centre += q, ++o.points;
  o.torque_centre /= o.points;
  for (const auto& v : o.mesh.vertices) o.torque_scale = std::max(o.torque_scale, (v - o.torque_centre).norm());
  return o;
}

AdjustmentPlan plan_on_patches(const hand::HandModel& hand, const PatchSet& set, const AdjustmentPlanOptions& options,
                               std::span<const sim::GraspSpec> more_goals) {
  if (set.hand != hand.name)
    throw Error("planning on patches: the patches were explored with hand '" + set.hand + "', not '" + hand.name + "'");
  if (set.dofs.size() != hand.num_dofs())
    throw Error("planning on patches: the patch set's current.dofs has " + std::to_string(set.dofs.size()) +
                " values; hand '" + hand.name + "' has " + std::to_string(hand.num_dofs()) + " DOFs");
  const PatchObject object = patch_object(set);
  AdjustmentPlanOptions o = options;
  if (o.objective.torque_scale == 0) o.objective.torque_scale = object.torque_scale;
  o.objective.use_table = set.has_table;
  o.objective.table_normal = set.table_normal;
  o.objective.table_offset = set.table_offset;
  return plan_adjustment(hand, object.mesh, object.torque_centre, set.T_frame_palm, set.dofs, o, more_goals);
}

ExecutedGrasp evaluate_on_object(sim::AutograspResult grasp, const geometry::TriMesh& mesh, const Vec3& center_of_mass,
                                 const Pose& T_world_object, double mu) {
  ExecutedGrasp e;
  e.grasp = std::move(grasp);
  e.contacts = static_cast<int>(std::count_if(e.grasp.contacts.begin(), e.grasp.contacts.end(),
                                              [](const sim::Contact& c) { return c.body == collision::Body::object; }));
  if (e.contacts > 0) {  // none: the default result (not evaluated), as the pipeline reports it
    const quality::WrenchOptions defaults;
    e.quality = sim::GraspQuality(mesh, center_of_mass, mu, defaults.type, defaults.cone_edges)(e.grasp.contacts,
                                                                                                T_world_object, true);
  }
  return e;
}

SurfaceError surface_error(std::span<const Vec3> points, const geometry::TriMesh& mesh) {
  SurfaceError e;
  e.points = static_cast<int>(points.size());
  if (points.empty() || mesh.empty()) return e;
  double sum2 = 0, sum = 0;
  for (const auto& p : points) {
    double best = std::numeric_limits<double>::infinity();
    for (const auto& f : mesh.faces)
      best = std::min(best, (collision::closest_point_on_triangle(p, mesh.vertices[f[0]], mesh.vertices[f[1]],
                                                                   mesh.vertices[f[2]]) - p).squaredNorm());
    sum2 += best;
    sum += std::sqrt(best);
    e.max = std::max(e.max, std::sqrt(best));
  }
  e.rms = std::sqrt(sum2 / e.points);
  e.mean = sum / e.points;
  return e;
}

ExplorePlanResult explore_and_plan(const sim::Scene& scene, const Pose& T_world_palm, const Eigen::VectorXd& dofs,
                                   const ExploreOptions& explore_options, const PatchFitOptions& fit_options,
                                   AdjustmentPlanOptions plan_options, std::span<const sim::GraspSpec> more_goals) {
  using Clock = std::chrono::steady_clock;
  auto since = [](Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); };
  const hand::HandModel& hand = scene.hand();
  ExplorePlanResult r;
  auto t0 = Clock::now();
  r.exploration = explore(scene, T_world_palm, dofs, explore_options);
  r.explore_seconds = since(t0);
  t0 = Clock::now();
  r.set = make_patch_set(scene, r.exploration, dofs, fit_patches(hand, r.exploration, fit_options), fit_options);
  r.fit_seconds = since(t0);
  r.fitted = std::any_of(r.set.patches.begin(), r.set.patches.end(),
                         [](const Patch& q) { return q.status == PatchStatus::ok; });
  if (!r.fitted) {
    r.plan.message = "no patch fitted: " + r.exploration.message;
    return r;
  }
  t0 = Clock::now();
  plan_options.objective.mu = scene.friction();
  r.plan = plan_on_patches(hand, r.set, plan_options, more_goals);
  r.plan_seconds = since(t0);
  return r;
}

PatchSetError patch_set_error(const PatchSet& set, const sim::Scene& scene) {
  const Pose T_object_frame = scene.object_pose().inverse() * set.T_world_frame;
  std::vector<Vec3> vertices, above;
  for (const auto& v : patches_mesh(set.patches, set.fit).vertices) vertices.push_back(T_object_frame * v);
  for (const auto& p : set.patches) {
    if (p.status != PatchStatus::ok) continue;
    const Pose T_patch_ref = p.T_ref_patch.inverse();
    for (const auto& q : p.points) {
      const Vec3 l = T_patch_ref * q;
      above.push_back(T_object_frame * (p.T_ref_patch * Vec3(l.x(), l.y(), quadric_height(p.coefficients, l.x(), l.y()))));
    }
  }
  return {surface_error(vertices, scene.mesh()), surface_error(above, scene.mesh())};
}

}  // namespace tg::planning
