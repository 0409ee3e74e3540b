// The planner registry: the built-in names, errors that list them, and a planner added by
// a caller (a compass search written here) planning through the same plan() call.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "tactigrasp/core/error.hpp"
#include "tactigrasp/geometry/objects.hpp"
#include "tactigrasp/planning/planner.hpp"
#include "test_models.hpp"

using namespace tg;

namespace {

/// Compass search: poll u ± step along each axis, move to the first improvement, halve
/// the step after a full poll without one; stop below min_step.
class CompassPlanner final : public planning::Planner {
 public:
  explicit CompassPlanner(double step) : step0_(step) {}

  void search(planning::StartRun& run, const Eigen::VectorXd& u0, Rng&) const override {
    Eigen::VectorXd u = u0;
    double best = run.evaluate(u);
    for (double step = step0_; step > 1e-3 && !run.done();) {
      bool improved = false;
      for (int d = 0; d < run.dimension() && !improved && !run.done(); ++d)
        for (double sign : {1.0, -1.0}) {
          if (run.done()) break;
          Eigen::VectorXd v = u;
          v[d] = std::clamp(v[d] + sign * step, 0.0, 1.0);
          const double e = run.evaluate(v);
          if (e < best) {
            best = e;
            u = v;
            improved = true;
            break;
          }
        }
      if (!improved) step /= 2;
    }
  }

 private:
  double step0_;
};

std::unique_ptr<const planning::Planner> make_compass(const planning::PlannerOptions& o) {
  return std::make_unique<CompassPlanner>(o.initial_step);
}

const geometry::ResolvedObject& box() {
  static const geometry::ResolvedObject obj = [] {
    geometry::ResolveOptions ro;
    ro.catalog_path = std::string(TG_SOURCE_DIR) + "/models/objects/objects.yaml";
    return geometry::resolve_object("box", ro);
  }();
  return obj;
}

/// The Barrett hand on the box from +x with the spread at 3 rad: a start without force
/// closure (the planner tests' poor start).
struct BoxProblem {
  planning::Objective objective;
  planning::SearchSpace space;
};

BoxProblem box_problem() {
  const auto& h = test::barrett();
  const auto& obj = box();
  Eigen::VectorXd dofs = h.default_dofs();
  dofs[h.dof_index("spread")] = 3.0;
  const Pose T = sim::palm_pose_from_direction(h, h.state_from_dofs(dofs), obj.mesh, obj.mass.center_of_mass,
                                               Vec3(1, 0, 0), 0);
  planning::ObjectiveOptions oo;
  oo.mu = obj.info.friction;
  return {planning::Objective(h, obj.mesh, obj.mass.center_of_mass, oo),
          planning::make_search_space(h, T, dofs, obj.mass.center_of_mass)};
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

}  // namespace

TEST(PlannerRegistry, BuiltinHoldsTheNloptFamilySaAndRandom) {
  const auto r = planning::PlannerRegistry::builtin();
  for (const char* name : {"LN_BOBYQA", "LN_SBPLX", "LN_COBYLA", "LN_NELDERMEAD", "LN_PRAXIS", "LN_NEWUOA",
                           "GN_CRS2_LM", "GN_ISRES", "GN_DIRECT_L", "GN_ESCH", "GN_MLSL_LDS", "SA", "RANDOM"})
    EXPECT_TRUE(r.contains(name)) << name;
  // Only derivative-free algorithms: the objective has no gradient.
  for (const auto& name : r.names()) {
    EXPECT_TRUE(name == "SA" || name == "RANDOM" || name.rfind("LN_", 0) == 0 || name.rfind("GN_", 0) == 0) << name;
    EXPECT_TRUE(planning::is_known_algorithm(name)) << name;
  }
  for (const char* name : {"LD_LBFGS", "GD_STOGO", "sa", ""}) EXPECT_FALSE(planning::is_known_algorithm(name)) << name;
}

TEST(PlannerRegistry, UnknownNamesAndDuplicatesAreErrors) {
  auto r = planning::PlannerRegistry::builtin();
  planning::PlannerOptions o;
  o.algorithm = "COMPASS";
  const std::string msg = error_of([&] { o.validate(r); });
  EXPECT_NE(msg.find("PlannerOptions.algorithm: unknown algorithm 'COMPASS'"), std::string::npos) << msg;
  for (const char* listed : {"LN_BOBYQA", "GN_CRS2_LM", "SA", "RANDOM"}) EXPECT_NE(msg.find(listed), std::string::npos) << msg;
  r.add("COMPASS", make_compass);
  EXPECT_NO_THROW(o.validate(r));
  EXPECT_NE(error_of([&] { r.add("COMPASS", make_compass); }).find("'COMPASS' is already registered"), std::string::npos);
  EXPECT_NE(error_of([&] { r.add("", make_compass); }).find("needs a name"), std::string::npos);
}

TEST(PlannerRegistry, AddedPlannerPlansThroughPlan) {
  const BoxProblem p = box_problem();
  const planning::SearchSpace& space = p.space;
  auto planners = planning::PlannerRegistry::builtin();
  planners.add("COMPASS", make_compass);
  planning::PlannerOptions o;
  o.algorithm = "COMPASS";
  o.max_evaluations = 150;
  o.starts = 2;
  o.threads = 1;
  EXPECT_NE(error_of([&] { planning::plan(p.objective, std::span(&space, 1), o); }).find("unknown algorithm 'COMPASS'"),
            std::string::npos)
      << "the built-in registry does not know it";
  const planning::PlanResult r = planning::plan(p.objective, std::span(&space, 1), o, planners);
  ASSERT_EQ(r.starts.size(), 2u);
  EXPECT_LE(r.evaluations, 150);
  // The first start begins at the space's start point (no force closure there), so any
  // force closure found was found by the compass steps.
  auto world = p.objective.make_world();
  const auto start = p.objective.evaluate(space.grasp(space.start, test::barrett().eigengrasps), world);
  EXPECT_NE(start.status, planning::EvaluationStatus::force_closure);
  EXPECT_GT(r.starts[0].trace.size(), 1u) << "compass steps improved on the start";
  EXPECT_LT(r.starts[0].best_energy, start.energy);
  for (const auto& s : r.starts) EXPECT_TRUE(s.stop == "budget" || s.stop == "converged") << s.stop;
  // The result is the planner's: the same plan() twice (and on 2 threads) gives the same trace.
  o.threads = 2;
  const planning::PlanResult again = planning::plan(p.objective, std::span(&space, 1), o, planners);
  ASSERT_EQ(again.trace.size(), r.trace.size());
  for (std::size_t i = 0; i < r.trace.size(); ++i) {
    EXPECT_EQ(again.trace[i].evaluation, r.trace[i].evaluation);
    EXPECT_EQ(again.trace[i].best_energy, r.trace[i].best_energy);
  }
  ASSERT_EQ(r.status, planning::PlanStatus::ok) << r.message;
  EXPECT_GT(r.best[0].evaluation.epsilon, 0.0);
  EXPECT_EQ(r.best[0].evaluation.energy, again.best[0].evaluation.energy);
}
