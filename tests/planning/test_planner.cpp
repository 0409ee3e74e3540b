// Planner tests: poor starts reach epsilon > 0.1, a planned grasp replays
// to the same quality through its grasp file, seeds determine results whatever the thread
// count, bounds hold, and the SA schedule follows GraspIt!'s formula.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>

#include "tactigrasp/core/error.hpp"
#include "tactigrasp/core/units.hpp"
#include "tactigrasp/geometry/objects.hpp"
#include "tactigrasp/planning/planner.hpp"
#include "tactigrasp/sim/grasp_quality.hpp"
#include "test_models.hpp"

using namespace tg;

namespace {

using ::tg::test::barrett;

const geometry::ResolvedObject& catalog_object(const std::string& name) {
  static std::map<std::string, geometry::ResolvedObject> cache;
  auto it = cache.find(name);
  if (it == cache.end()) {
    geometry::ResolveOptions ro;
    ro.catalog_path = std::string(TG_SOURCE_DIR) + "/models/objects/objects.yaml";
    it = cache.emplace(name, geometry::resolve_object(name, ro)).first;
  }
  return it->second;
}

struct Problem {
  const geometry::ResolvedObject& obj;
  planning::Objective objective;
  planning::SearchSpace space;
};

/// A poor start: spread 3.0 rad (all fingers beside the thumb) from `dir`; force closure
/// fails there for the cylinder from (1, 0, 1) and the box from (1, 0, 0) (checked below).
Problem poor_start(const std::string& name, const Vec3& dir) {
  const auto& obj = catalog_object(name);
  const auto& h = barrett();
  Eigen::VectorXd dofs = h.default_dofs();
  dofs[h.dof_index("spread")] = 3.0;
  const Pose T = sim::palm_pose_from_direction(h, h.state_from_dofs(dofs), obj.mesh, obj.mass.center_of_mass, dir, 0);
  planning::ObjectiveOptions oo;
  oo.mu = obj.info.friction;
  return {obj, planning::Objective(h, obj.mesh, obj.mass.center_of_mass, oo),
          planning::make_search_space(h, T, dofs, obj.mass.center_of_mass)};
}

planning::PlannerOptions quick(const std::string& algorithm, int evals) {
  planning::PlannerOptions o;
  o.algorithm = algorithm;
  o.max_evaluations = evals;
  o.target_epsilon = 0.1;
  o.threads = 1;
  return o;
}

}  // namespace

TEST(Annealing, TemperatureFollowsGraspItSchedule) {
  const planning::AnnealingOptions a;  // T0 1e6, c 7, D 8, k0 30000
  for (double k : {30000.0, 31000.0, 50000.0, 100000.0}) {
    // log T = log T0 - c k^(1/D), computed independently.
    const double expected = std::exp(std::log(1e6) - 7.0 * std::exp(std::log(k) / 8.0));
    EXPECT_NEAR(planning::annealing_temperature(a, k), expected, 1e-12 * expected) << k;
  }
  EXPECT_GT(planning::annealing_temperature(a, 30000), planning::annealing_temperature(a, 30001));
  planning::AnnealingOptions b = a;
  b.c = 2.0;
  b.d = 2.0;
  EXPECT_NEAR(planning::annealing_temperature(b, 16.0), 1e6 * std::exp(-8.0), 1e-9);
}

TEST(Annealing, IngberStepSpansTheUnitIntervalAndNarrowsWhenCold) {
  for (double T : {1e-5, 1e-2, 1.0}) {
    EXPECT_NEAR(planning::ingber_step(T, 0.0), -1.0, 1e-12);
    EXPECT_NEAR(planning::ingber_step(T, 1.0), 1.0, 1e-12);
    EXPECT_NEAR(planning::ingber_step(T, 0.5), 0.0, 1e-15);
    // |2u - 1| = 1/2: y = T (sqrt(1 + 1/T) - 1).
    EXPECT_NEAR(planning::ingber_step(T, 0.75), T * (std::sqrt(1.0 + 1.0 / T) - 1.0), 1e-12);
    EXPECT_NEAR(planning::ingber_step(T, 0.25), -planning::ingber_step(T, 0.75), 1e-15);
  }
  EXPECT_LT(std::abs(planning::ingber_step(1e-5, 0.75)), std::abs(planning::ingber_step(1e-2, 0.75)));
}

TEST(SearchSpace, ReferenceAmplitudesPivotAndBounds) {
  const auto& h = barrett();
  const auto& obj = catalog_object("cylinder");
  const Eigen::VectorXd dofs = h.default_dofs();
  const Pose T = sim::palm_pose_from_direction(h, h.state_from_dofs(dofs), obj.mesh, obj.mass.center_of_mass,
                                               Vec3(1, 0, 0), 0.3);
  const auto s = planning::make_search_space(h, T, dofs, obj.mass.center_of_mass);
  ASSERT_EQ(s.dimension(), 8);
  EXPECT_EQ(planning::dimension_names(h).size(), 8u);
  // Zero offsets give the reference; the Barrett defaults lie in the eigengrasp span.
  const auto g0 = s.grasp(s.start, h.eigengrasps);
  EXPECT_LT((g0.T_object_palm.matrix() - T.matrix()).norm(), 1e-12);
  EXPECT_LT((g0.dofs - dofs).norm(), 1e-9);
  // Default bounds: ±30 mm, ±20°; each amplitude range keeps its DOFs within limits.
  EXPECT_DOUBLE_EQ(s.upper[2 + 3], 0.03);
  EXPECT_NEAR(s.upper[2], deg_to_rad(20), 1e-6);
  for (int e = 0; e < 2; ++e) {
    Eigen::VectorXd a = Eigen::VectorXd::Zero(2);
    for (double v : {s.lower[e], s.upper[e]}) {
      a[e] = v;
      const Eigen::VectorXd d = h.eigengrasps.origin + h.eigengrasps.directions.transpose() * a;  // unclamped
      EXPECT_TRUE(h.dof_values_problem(d).empty()) << h.dof_values_problem(d);
    }
  }
  // Rotations turn about the pivot, which lies on the approach axis level with the centre.
  Eigen::VectorXd x = s.start;
  x[2] = 0.2, x[3] = -0.1, x[4] = 0.15;
  const auto g = s.grasp(x, h.eigengrasps);
  EXPECT_LT((g.T_object_palm * s.pivot - T * s.pivot).norm(), 1e-12);
  const Vec3 c_palm = T.inverse() * obj.mass.center_of_mass;
  EXPECT_NEAR(s.pivot.dot(h.approach_direction), c_palm.dot(h.approach_direction), 1e-12);
  // Warm bounds shrink around the seed.
  const sim::GraspSpec seed{T, dofs};
  const auto w = planning::warm_start_spaces(h, std::span(&seed, 1), obj.mass.center_of_mass);
  ASSERT_EQ(w.size(), 1u);
  EXPECT_DOUBLE_EQ(w[0].upper[7], 0.01);
  for (int e = 0; e < 2; ++e) {
    EXPECT_LE(w[0].upper[e] - w[0].lower[e], 0.6 + 1e-12);
    EXPECT_GE(w[0].start[e], w[0].lower[e]);
    EXPECT_LE(w[0].start[e], w[0].upper[e]);
  }
  EXPECT_NEAR(w[0].start[0], planning::amplitudes_from_dofs(h.eigengrasps, dofs)[0], 1e-12);
  EXPECT_THROW(planning::make_search_space(h, T, Eigen::VectorXd::Zero(3), obj.mass.center_of_mass), Error);
}

TEST(SearchSpace, ApproachSphereCoversEveryDirectionFacingTheCentre) {
  const auto& h = barrett();
  const auto& obj = catalog_object("mug");
  const Vec3 c = obj.mass.center_of_mass;
  const Eigen::VectorXd dofs = h.default_dofs();
  const Vec3 from = Vec3(1, -2, 0.5).normalized();
  const auto s = planning::approach_sphere_space(h, obj.mesh, c, dofs, from, 4.0);
  ASSERT_EQ(s.kind, planning::SpaceKind::approach_sphere);
  ASSERT_EQ(s.dimension(), 8);
  EXPECT_EQ(planning::dimension_names(h, s.kind)[3], "cos_polar");
  // In the object's own frame the start is palm_pose_from_direction's palm (the roll wrapped by 2 pi).
  const Pose T = sim::palm_pose_from_direction(h, h.state_from_dofs(dofs), obj.mesh, c, from, 4.0);
  EXPECT_LT((s.grasp(s.start, h.eigengrasps).T_object_palm.matrix() - T.matrix()).norm(), 1e-9);
  EXPECT_NEAR(s.start[4], 4.0 - 2 * kPi, 1e-12);
  // Bounds: the whole sphere in area-uniform coordinates, every roll.
  EXPECT_DOUBLE_EQ(s.lower[2], -kPi);
  EXPECT_DOUBLE_EQ(s.upper[2], kPi);
  EXPECT_DOUBLE_EQ(s.lower[3], -1.0);
  EXPECT_DOUBLE_EQ(s.upper[3], 1.0);
  // In any frame, the start faces the centre from `from`; anywhere in the box the approach
  // axis points along -direction, the palm sits at standoff + z along it and (x, y) across.
  const Mat3 axes = Eigen::AngleAxisd(1.1, Vec3(0.3, -1, 2).normalized()).toRotationMatrix();
  const auto r = planning::approach_sphere_space(h, obj.mesh, c, dofs, from, 4.0, {}, axes);
  const Pose Tr = r.grasp(r.start, h.eigengrasps).T_object_palm;
  EXPECT_LT((Tr.translation() - (c + r.standoff * from)).norm(), 1e-9);
  EXPECT_LT((Tr.linear() * h.approach_direction.normalized() + from).norm(), 1e-9);
  Rng rng(3);
  for (const auto* space : {&s, &r})
    for (int i = 0; i < 50; ++i) {
      Eigen::VectorXd x(8);
      for (int k = 0; k < 8; ++k) x[k] = rng.uniform(space->lower[k], space->upper[k]);
      const auto g = space->grasp(x, h.eigengrasps);
      const double sin_polar = std::sqrt(1 - x[3] * x[3]);
      const Vec3 d = space->T_object_sphere.linear() * Vec3(sin_polar * std::cos(x[2]), sin_polar * std::sin(x[2]), x[3]);
      EXPECT_LT((g.T_object_palm.linear() * h.approach_direction.normalized() + d).norm(), 1e-9);
      const Vec3 p = g.T_object_palm.translation() - c;
      EXPECT_NEAR(p.dot(d), space->standoff + x[7], 1e-9);
      EXPECT_NEAR((p - p.dot(d) * d).norm(), std::hypot(x[5], x[6]), 1e-9);
    }
  EXPECT_THROW(planning::approach_sphere_space(h, obj.mesh, c, dofs, Vec3::Zero(), 0.0), Error);
  EXPECT_THROW(planning::approach_sphere_space(h, obj.mesh, c, dofs, from, 0.0, {}, 2 * axes), Error);
}

TEST(Planner, PoorStartsReachEpsilonAboveTenthWithinBudget) {
  for (const auto& [name, dir] : {std::pair{"cylinder", Vec3(1, 0, 1)}, std::pair{"box", Vec3(1, 0, 0)}}) {
    const Problem p = poor_start(name, dir);
    auto world = p.objective.make_world();
    const auto start = p.objective.evaluate(p.space.grasp(p.space.start, barrett().eigengrasps), world);
    ASSERT_LT(start.epsilon, 0.1) << name << ": the start must be poor";
    const auto r = planning::plan(p.objective, std::span(&p.space, 1), quick("LN_BOBYQA", 400));
    EXPECT_EQ(r.status, planning::PlanStatus::ok) << name << ": " << r.message;
    ASSERT_FALSE(r.best.empty());
    EXPECT_GE(r.best[0].evaluation.epsilon, 0.1) << name;
    EXPECT_LE(r.evaluations, 400);
    EXPECT_EQ(r.starts[0].stop, "target");
    // The trace is monotone and ends at the first evaluation reaching the target.
    for (std::size_t i = 1; i < r.trace.size(); ++i) {
      EXPECT_GT(r.trace[i].evaluation, r.trace[i - 1].evaluation);
      EXPECT_LE(r.trace[i].best_energy, r.trace[i - 1].best_energy);
      EXPECT_GE(r.trace[i].best_epsilon, r.trace[i - 1].best_epsilon);
    }
    EXPECT_EQ(r.trace.back().evaluation, r.starts[0].first_target_evaluation);
  }
}

TEST(Planner, PlannedGraspReplaysToTheSameQualityFromItsFile) {
  const Problem p = poor_start("box", Vec3(1, 0, 0));
  auto o = quick("LN_BOBYQA", 150);
  o.target_epsilon = 0;
  o.num_best = 3;
  const auto r = planning::plan(p.objective, std::span(&p.space, 1), o);
  ASSERT_FALSE(r.best.empty());
  const auto dir = std::filesystem::path(TG_BINARY_DIR) / "test_planning";
  std::filesystem::create_directories(dir);
  const auto& h = barrett();
  for (std::size_t i = 0; i < r.best.size(); ++i) {
    const auto path = (dir / ("planned_" + std::to_string(i) + ".yaml")).string();
    std::ofstream(path) << r.best[i].yaml;
    // What `tactigrasp quality --grasp` does: load, autograsp with defaults, L1 quality.
    const sim::GraspSpec g = sim::load_grasp_file(path, h);
    collision::World world(h, p.obj.mesh);
    const auto ag = sim::autograsp(h, world, g.T_object_palm, h.state_from_dofs(g.dofs));
    quality::Contact proto;
    proto.mu = p.obj.info.friction;
    const auto contacts = sim::quality_contacts(ag.contacts, Pose::Identity(), proto);
    const auto ws = quality::build_wrench_set(contacts, sim::object_wrench_options(p.obj.mesh, p.obj.mass.center_of_mass));
    const auto q = quality::evaluate(ws.wrenches);
    EXPECT_EQ(q.epsilon, r.best[i].evaluation.epsilon) << i;
    EXPECT_EQ(q.volume, r.best[i].evaluation.volume) << i;
    EXPECT_GT(q.epsilon, 0.0);
  }
  // Best first, and distinct.
  for (std::size_t i = 1; i < r.best.size(); ++i) {
    EXPECT_LE(r.best[i - 1].evaluation.energy, r.best[i].evaluation.energy);
    const auto& a = r.best[i - 1].grasp;
    const auto& b = r.best[i].grasp;
    const bool same = (a.T_object_palm.translation() - b.T_object_palm.translation()).norm() < o.distinct_position &&
                      rotation_angle(a.T_object_palm.inverse() * b.T_object_palm) < o.distinct_angle &&
                      (a.dofs - b.dofs).cwiseAbs().maxCoeff() < o.distinct_dofs;
    EXPECT_FALSE(same) << i;
  }
}

TEST(Planner, SameSeedSameResultWhateverTheThreadCount) {
  const Problem p = poor_start("cylinder", Vec3(1, 0, 1));
  for (const std::string alg : {"LN_SBPLX", "SA", "GN_CRS2_LM"}) {
    auto o = quick(alg, 120);
    o.target_epsilon = 0;
    o.starts = 3;
    o.seed = 7;
    const auto a = planning::plan(p.objective, std::span(&p.space, 1), o);
    o.threads = 2;
    const auto b = planning::plan(p.objective, std::span(&p.space, 1), o);
    ASSERT_EQ(a.evaluations, b.evaluations) << alg;
    EXPECT_EQ(a.evaluations, 120) << alg;
    ASSERT_EQ(a.trace.size(), b.trace.size()) << alg;
    for (std::size_t i = 0; i < a.trace.size(); ++i) {
      EXPECT_EQ(a.trace[i].evaluation, b.trace[i].evaluation);
      EXPECT_EQ(a.trace[i].best_energy, b.trace[i].best_energy);
    }
    ASSERT_EQ(a.best.size(), b.best.size()) << alg;
    if (!a.best.empty()) {
      EXPECT_EQ(a.best[0].x, b.best[0].x) << alg;
    }
    o.seed = 8;
    const auto c = planning::plan(p.objective, std::span(&p.space, 1), o);
    EXPECT_NE(c.trace.back().best_energy, a.trace.back().best_energy) << alg << ": another seed, another search";
  }
}

TEST(Planner, EveryAlgorithmStaysWithinBoundsOnTheSharedCounter) {
  const Problem p = poor_start("box", Vec3(1, 0, 0));
  for (const std::string alg : {"LN_BOBYQA", "LN_COBYLA", "LN_NELDERMEAD", "GN_DIRECT_L", "GN_ISRES", "GN_ESCH",
                                "GN_MLSL_LDS", "SA", "RANDOM"}) {
    auto o = quick(alg, 60);
    o.target_epsilon = 0;
    o.num_best = 50;
    o.distinct_position = o.distinct_angle = o.distinct_dofs = 0;  // keep every candidate
    const auto r = planning::plan(p.objective, std::span(&p.space, 1), o);
    EXPECT_EQ(r.evaluations, 60) << alg;
    for (const auto& g : r.best)
      for (int d = 0; d < p.space.dimension(); ++d) {
        EXPECT_GE(g.x[d], p.space.lower[d]) << alg << " dim " << d;
        EXPECT_LE(g.x[d], p.space.upper[d]) << alg << " dim " << d;
      }
  }
}

TEST(Planner, OptionsAreValidated) {
  const Problem p = poor_start("box", Vec3(1, 0, 0));
  auto message = [&](planning::PlannerOptions o) {
    try {
      planning::plan(p.objective, std::span(&p.space, 1), o);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  auto o = quick("LD_LBFGS", 10);
  EXPECT_NE(message(o).find("PlannerOptions.algorithm"), std::string::npos);
  o = quick("GN_MLSL_LDS", 10);
  o.local_algorithm = "GN_DIRECT";
  EXPECT_NE(message(o).find("PlannerOptions.local_algorithm"), std::string::npos);
  o = quick("SA", 0);
  EXPECT_NE(message(o).find("max_evaluations"), std::string::npos);
  o = quick("SA", 10);
  o.annealing.t0 = -1;
  EXPECT_NE(message(o).find("AnnealingOptions.t0"), std::string::npos);
  planning::SearchSpace bad = p.space;
  bad.lower.conservativeResize(5);
  EXPECT_THROW(planning::plan(p.objective, std::span(&bad, 1), quick("SA", 10)), Error);
  planning::ObjectiveOptions oo;
  oo.measure = "force";
  try {
    planning::Objective(barrett(), p.obj.mesh, p.obj.mass.center_of_mass, oo);
    ADD_FAILURE() << "an unknown measure was accepted";
  } catch (const Error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("ObjectiveOptions.measure: unknown quality measure 'force'"), std::string::npos) << m;
    EXPECT_NE(m.find("epsilon, graspit, robust_epsilon, volume"), std::string::npos) << m;
  }
}
