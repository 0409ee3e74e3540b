// The robust measure (robust_epsilon) in the planner's objective: against the nominal one at
// zero error and against a brute-force replay of each displaced pose through the closed
// loop's scene, determinism over thread counts (common random numbers), and bad options.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "tactigrasp/core/error.hpp"
#include "tactigrasp/core/units.hpp"
#include "tactigrasp/planning/planner.hpp"
#include "tactigrasp/sim/grasp_quality.hpp"
#include "tactigrasp/sim/pose_error.hpp"
#include "tactigrasp/sim/robustness.hpp"
#include "tactigrasp/sim/scene.hpp"
#include "test_models.hpp"

using namespace tg;

namespace {

using ::tg::test::barrett;

// The bottle: a side grasp holds it under small pose errors (the box's is marginal).
std::shared_ptr<const geometry::ResolvedObject> bottle() {
  static const auto obj = [] {
    geometry::ResolveOptions ro;
    ro.catalog_path = std::string(TG_SOURCE_DIR) + "/models/objects/objects.yaml";
    return sim::load_object("snapple_bottle", ro);
  }();
  return obj;
}

// A side grasp of the bottle from +x with the default pre-shape: in force closure nominally.
sim::GraspSpec side_grasp() {
  const auto& h = barrett();
  const auto& obj = *bottle();
  sim::GraspSpec g;
  g.dofs = h.default_dofs();
  g.T_object_palm = sim::palm_pose_from_direction(h, h.state_from_dofs(g.dofs), obj.mesh, obj.mass.center_of_mass,
                                                  Vec3::UnitX(), 0);
  return g;
}

planning::ObjectiveOptions robust_options(int samples) {
  planning::ObjectiveOptions o;
  o.measure = "robust_epsilon";
  o.mu = bottle()->info.friction;
  o.robustness.samples = samples;
  o.robustness.range.lower = {-0.01, -0.01, 0, 0, 0, -deg_to_rad(10)};
  o.robustness.range.upper = {0.01, 0.01, 0, 0, 0, deg_to_rad(10)};
  return o;
}

planning::Objective objective(const planning::ObjectiveOptions& o) {
  return planning::Objective(barrett(), bottle()->mesh, bottle()->mass.center_of_mass, o);
}

}  // namespace

TEST(RobustEpsilon, ZeroErrorsGiveTheNominalEpsilonExactly) {
  planning::ObjectiveOptions o = robust_options(5);
  o.robustness.range = {};
  o.robustness.range.upper = o.robustness.range.lower = sim::PoseError{};
  const planning::Objective robust = objective(o);
  planning::ObjectiveOptions n = o;
  n.measure = "epsilon";
  const planning::Objective nominal = objective(n);
  auto world = robust.make_world();
  const auto e = nominal.evaluate(side_grasp(), world);
  ASSERT_EQ(e.status, planning::EvaluationStatus::force_closure);
  ASSERT_GT(e.epsilon, 0);
  for (auto statistic : {sim::RobustStatistic::mean, sim::RobustStatistic::quantile}) {
    o.robustness.statistic = statistic;
    const auto r = objective(o).evaluate(side_grasp(), world);
    ASSERT_TRUE(r.robust.has_value());
    EXPECT_EQ(*r.robust, e.epsilon);
    EXPECT_EQ(r.energy, e.energy);
    EXPECT_EQ(r.epsilon, e.epsilon);
  }
  EXPECT_FALSE(e.robust.has_value());
}

// The objective's robust mean against each displaced pose replayed independently, as the
// closed loop executes it: a scene with the object moved by the error, the planned grasp
// started on the nominal pose, the run's quality of the contacts. In the object's own frame
// the replay repeats the objective's arithmetic; with the nominal pose rotated and moved
// (the world's axes not the object's) it agrees to the rounding of another frame.
void expect_brute_force_mean(const Pose& T_world_object, double tolerance) {
  planning::ObjectiveOptions o = robust_options(8);
  o.T_world_object = T_world_object;
  const planning::Objective robust = objective(o);
  auto world = robust.make_world();
  const sim::GraspSpec g = side_grasp();
  const auto r = robust.evaluate(g, world);
  ASSERT_EQ(r.status, planning::EvaluationStatus::force_closure);
  ASSERT_EQ(robust.pose_errors().size(), 8u);

  sim::Scene scene(barrett(), bottle(), std::nullopt, T_world_object);
  const sim::GraspQuality quality(bottle()->mesh, bottle()->mass.center_of_mass, o.mu, quality::GwsType::l1,
                                  o.cone_edges);
  const std::vector<double> values = robust.sample_values(g, world);
  double sum = 0;
  int held = 0;
  for (std::size_t i = 0; i < 8; ++i) {
    scene.set_object_pose(sim::apply_pose_error(scene.nominal_object_pose(), robust.pose_errors()[i], scene.nominal_com()));
    const sim::AutograspResult a = sim::execute_grasp(scene, g, o.autograsp);
    const quality::QualityResult q = quality(a.contacts, scene.object_pose(), true);
    const double eps = q.status == quality::QualityStatus::ok ? q.epsilon : 0.0;
    EXPECT_NEAR(values[i], eps, tolerance) << i;
    sum += eps;
    held += eps > 0;
  }
  EXPECT_NEAR(*r.robust, sum / 8, tolerance);
  EXPECT_DOUBLE_EQ(r.energy, -100 * *r.robust);
  EXPECT_GT(held, 0);
  EXPECT_NE(*r.robust, r.epsilon);  // the errors do change the grasp
  // The world is handed back with the object at the origin: the next evaluation is nominal.
  EXPECT_TRUE(world.object_pose().matrix() == Pose::Identity().matrix());
}

TEST(RobustEpsilon, MeanIsTheBruteForceMeanOverTheDisplacedPoses) {
  expect_brute_force_mean(Pose::Identity(), 1e-12);
  Pose T = Pose::Identity();
  T.linear() = Eigen::AngleAxisd(0.5 * kPi, Vec3::UnitX()).toRotationMatrix();
  T.translation() = Vec3(0.1, -0.2, 0.3);
  expect_brute_force_mean(T, 1e-4);
}

TEST(RobustEpsilon, CommonRandomNumbersMakeItAFunctionWhateverTheThreadCount) {
  const planning::ObjectiveOptions o = robust_options(4);
  const planning::Objective a = objective(o), b = objective(o);
  auto wa = a.make_world(), wb = b.make_world();
  const auto ea = a.evaluate(side_grasp(), wa), ea2 = a.evaluate(side_grasp(), wa), eb = b.evaluate(side_grasp(), wb);
  EXPECT_EQ(ea.energy, ea2.energy);
  EXPECT_EQ(ea.energy, eb.energy);
  planning::ObjectiveOptions other = o;
  other.robustness.seed = 2;
  auto wo = objective(other).make_world();
  EXPECT_NE(objective(other).evaluate(side_grasp(), wo).energy, ea.energy);

  const auto& h = barrett();
  const auto space = planning::make_search_space(h, side_grasp().T_object_palm, side_grasp().dofs,
                                                 bottle()->mass.center_of_mass);
  planning::PlannerOptions po;
  po.max_evaluations = 40;
  po.starts = 2;
  po.num_best = 2;
  po.threads = 1;
  const auto one = planning::plan(a, std::span(&space, 1), po);
  po.threads = 2;
  const auto two = planning::plan(a, std::span(&space, 1), po);
  ASSERT_FALSE(one.best.empty());
  ASSERT_EQ(one.best.size(), two.best.size());
  for (std::size_t i = 0; i < one.best.size(); ++i) {
    EXPECT_EQ(one.best[i].evaluation.energy, two.best[i].evaluation.energy);
    EXPECT_EQ(one.best[i].x, two.best[i].x);
    ASSERT_TRUE(one.best[i].evaluation.robust.has_value());
  }
}

TEST(RobustnessOptions, BadValuesNameTheField) {
  auto fails_naming = [](sim::RobustnessOptions r, const std::string& field) {
    planning::ObjectiveOptions o = robust_options(4);
    o.robustness = r;
    try {
      objective(o);
      ADD_FAILURE() << "no error for " << field;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  sim::RobustnessOptions r;
  r.samples = 0;
  fails_naming(r, "robustness.samples");
  r = {};
  r.quantile = 1.5;
  fails_naming(r, "robustness.quantile");
  r = {};
  r.range.lower.theta = 1, r.range.upper.theta = -1;
  fails_naming(r, "theta");
  r = {};
  r.range.upper.z = std::nan("");
  fails_naming(r, "z");
}
