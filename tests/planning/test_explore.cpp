// Exploration and planning on patches (Sec. 4.4-4.5): explored points on a
// cylinder lie on it within a cell's size, in the start palm frame, grouped per sensor
// link; a grasp planned on a sphere's patches is stable on the sphere; bad options fail
// with the field named.
#include <gtest/gtest.h>

#include <cmath>

#include "tactigrasp/core/error.hpp"
#include "tactigrasp/geometry/mass_properties.hpp"
#include "tactigrasp/geometry/primitives.hpp"
#include "tactigrasp/planning/explore.hpp"
#include "tactigrasp/planning/patch_planning.hpp"
#include "tactigrasp/sim/placement.hpp"
#include "test_models.hpp"

using namespace tg;
using ::tg::test::barrett;

namespace {

// The object standing in the world at a generic pose, the grasp from the side (+x of the
// object), executed with autograsp: the start of the exploration.
struct Grasped {
  geometry::TriMesh mesh;
  sim::Scene scene;
  sim::AutograspResult grasp;
};

Grasped grasped(geometry::TriMesh mesh) {
  const auto& h = barrett();
  const Pose T_world_object = make_pose_rpy(Vec3(0.3, -0.1, 0.2), 0.0, 0.0, 0.6);
  sim::Scene scene(h, std::make_shared<const geometry::ResolvedObject>(geometry::object_from_mesh(mesh)), std::nullopt,
                   T_world_object);
  const hand::HandState open = h.state_from_dofs(h.default_dofs());
  const Pose T_object_palm = sim::palm_pose_from_direction(h, open, mesh, Vec3::Zero(), Vec3::UnitX(), 0.0);
  const sim::AutograspResult grasp = sim::autograsp(h, scene.world(), T_world_object * T_object_palm, open);
  return {std::move(mesh), std::move(scene), grasp};
}

planning::ExploreOptions coarse_grid() {
  planning::ExploreOptions o;  // 5 x 5 waypoints over the default extents
  o.step = 0.0125;
  o.threads = 2;
  return o;
}

}  // namespace

TEST(Explore, PointsOnACylinderLieOnItWithinACellSize) {
  const double r = 0.035, height = 0.2;
  const Grasped s = grasped(geometry::make_cylinder(r, height, 96));
  ASSERT_EQ(s.grasp.status, sim::AutograspStatus::ok);
  const auto& h = barrett();
  const planning::ExplorationResult e = planning::explore(s.scene, s.grasp.T_world_palm, s.grasp.state.dofs, coarse_grid());
  ASSERT_EQ(e.status, planning::ExplorationStatus::ok) << e.message;
  EXPECT_EQ(e.waypoints.size(), 25u);
  EXPECT_TRUE(e.T_world_frame.isApprox(s.grasp.T_world_palm));
  ASSERT_EQ(e.groups.size(), 4u);  // palm + 3 fingertips
  int total = 0, groups_with_points = 0;
  const Pose T_object_frame = s.scene.object_pose().inverse() * e.T_world_frame;
  for (const auto& g : e.groups) {
    groups_with_points += !g.points.empty();
    for (const auto& p : g.points) {
      ASSERT_EQ(p.link, g.link);
      const Vec3 size = h.cells[p.cell].box.sizes();
      const double cell = std::max({size.x(), size.y(), size.z()});
      const Vec3 q = T_object_frame * p.position;  // start palm frame -> object frame
      EXPECT_LT(std::abs(std::hypot(q.x(), q.y()) - r), cell) << g.name << " cell " << p.cell;
      // The pad faces the object: its normal points into the cylinder.
      const Vec3 n = T_object_frame.linear() * p.normal;
      EXPECT_LT(n.dot(Vec3(q.x(), q.y(), 0).normalized()), 0.0) << g.name;
      ++total;
    }
  }
  EXPECT_GT(total, 50);
  EXPECT_GE(groups_with_points, 3);
  // The same points whatever the thread count.
  planning::ExploreOptions one = coarse_grid();
  one.threads = 1;
  const planning::ExplorationResult e1 = planning::explore(s.scene, s.grasp.T_world_palm, s.grasp.state.dofs, one);
  ASSERT_EQ(e1.groups.size(), e.groups.size());
  for (std::size_t g = 0; g < e.groups.size(); ++g) {
    ASSERT_EQ(e1.groups[g].points.size(), e.groups[g].points.size());
    for (std::size_t i = 0; i < e.groups[g].points.size(); ++i)
      EXPECT_EQ(e1.groups[g].points[i].position, e.groups[g].points[i].position);
  }
}

TEST(Explore, GraspPlannedOnASpheresPatchesIsStableOnTheSphere) {
  const auto& h = barrett();
  const Grasped s = grasped(geometry::make_sphere(0.045, 4));
  ASSERT_EQ(s.grasp.status, sim::AutograspStatus::ok);

  const Eigen::VectorXd dofs = s.grasp.state.dofs;
  const planning::ExplorationResult e = planning::explore(s.scene, s.grasp.T_world_palm, dofs, coarse_grid());
  ASSERT_EQ(e.status, planning::ExplorationStatus::ok);
  const std::vector<planning::Patch> patches = planning::fit_patches(h, e);
  const planning::PatchSet set = planning::make_patch_set(s.scene, e, dofs, patches, {});
  // The patches lie on the sphere (object frame) within 2 mm.
  const planning::PatchObject po = planning::patch_object(set);
  const Pose T_object_frame = s.scene.object_pose().inverse() * set.T_world_frame;
  double sum = 0;
  for (const auto& v : po.mesh.vertices) sum += std::pow((T_object_frame * v).norm() - 0.045, 2);
  EXPECT_LT(std::sqrt(sum / po.mesh.num_vertices()), 2e-3);

  planning::AdjustmentPlanOptions o;
  o.planner.seed = 3;
  const planning::AdjustmentPlan plan = planning::plan_on_patches(h, set, o);
  ASSERT_TRUE(plan.found) << plan.message;
  EXPECT_GT(plan.epsilon, 0.1);
  EXPECT_TRUE(plan.T_frame_goal.isApprox(set.T_frame_palm * plan.T_palm_goal));
  collision::World world(h, s.mesh);
  world.set_object_pose(s.scene.object_pose());
  const planning::ExecutedGrasp g = planning::evaluate_on_object(
      sim::execute_adjustment(h, world, set.T_world_frame * plan.T_frame_goal, plan.goal_dofs), s.mesh, Vec3::Zero(),
      s.scene.object_pose(), 1.0);
  EXPECT_EQ(g.quality.status, quality::QualityStatus::ok);
  EXPECT_GT(g.quality.epsilon, 0.1);
}

TEST(Explore, BadInputGetsClearErrors) {
  const auto& h = barrett();
  const geometry::TriMesh mesh = geometry::make_sphere(0.04, 2);
  auto message = [&](const planning::ExploreOptions& o, const sim::Scene& scene, const Eigen::VectorXd& d) {
    try {
      planning::explore(scene, Pose::Identity(), d, o);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  const sim::Scene scene =
      sim::Scene::free_space(h, std::make_shared<const geometry::ResolvedObject>(geometry::object_from_mesh(mesh)));
  planning::ExploreOptions o;
  o.step = 0;
  EXPECT_NE(message(o, scene, h.default_dofs()).find("step"), std::string::npos);
  o = {};
  o.z_min = 0.1;
  EXPECT_NE(message(o, scene, h.default_dofs()).find("z_min"), std::string::npos);
  o = {};
  o.move.standoff = -1;
  EXPECT_NE(message(o, scene, h.default_dofs()).find("standoff"), std::string::npos);
  EXPECT_NE(message({}, scene, Eigen::VectorXd::Zero(2)).find("DOF"), std::string::npos);
  EXPECT_EQ(planning::ExploreOptions{}.waypoints().size(), 121u);

  planning::PatchSet empty;
  empty.hand = h.name;
  empty.dofs = h.default_dofs();
  EXPECT_THROW(planning::plan_on_patches(h, empty), Error);
  empty.hand = "other";
  try {
    planning::plan_on_patches(h, empty);
    ADD_FAILURE();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("other"), std::string::npos);
  }
  planning::AdjustmentPlanOptions po;
  po.backoff = -0.1;
  EXPECT_THROW(po.validate(), Error);
}

// More goals (an experience database's, in the loop): one search space and at least one
// start each, within the same budget; each start begins behind its own goal.
TEST(Explore, MoreGoalsAddAStartBehindEachGoal) {
  const auto& h = barrett();
  const Grasped s = grasped(geometry::make_sphere(0.045, 4));
  const Eigen::VectorXd dofs = s.grasp.state.dofs;
  const planning::ExplorationResult e = planning::explore(s.scene, s.grasp.T_world_palm, dofs, coarse_grid());
  const planning::PatchSet set = planning::make_patch_set(s.scene, e, dofs, planning::fit_patches(h, e), {});
  planning::AdjustmentPlanOptions o;
  o.planner.max_evaluations = 30;
  o.planner.target_epsilon = 0;  // every start uses its share of the budget
  o.planner.threads = 1;
  const planning::AdjustmentPlan alone = planning::plan_on_patches(h, set, o);
  ASSERT_EQ(alone.plan.starts.size(), 2u);  // planner.starts
  // The current grasp again, and a goal half a metre off to the side (nothing to touch).
  const sim::GraspSpec same{set.T_frame_palm, dofs};
  const sim::GraspSpec away{set.T_frame_palm * Eigen::Translation3d(0.5, 0, 0), dofs};
  const std::vector<sim::GraspSpec> goals{same, away};
  const planning::AdjustmentPlan more = planning::plan_on_patches(h, set, o, goals);
  ASSERT_EQ(more.plan.starts.size(), 3u);
  EXPECT_EQ(more.plan.evaluations, 30);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(more.plan.starts[i].space, i);
  // A start's first evaluation is its space's start point: the same grasp gives the same energy.
  const auto first_energy = [](const planning::StartResult& r) { return r.trace.front().best_energy; };
  EXPECT_EQ(first_energy(more.plan.starts[1]), first_energy(more.plan.starts[0]));
  EXPECT_NE(first_energy(more.plan.starts[2]), first_energy(more.plan.starts[0]));
  EXPECT_EQ(first_energy(alone.plan.starts[0]), first_energy(more.plan.starts[0]));
}
