// Exploration, patch fitting and planning on patches (target: exploration + fits +
// planning <= 2 s for the default 121 waypoints on 2 cores), Barrett BH8-280 on the
// paper's five objects standing on the table, grasped from the side (+x) at the nominal
// pose (the rock, too low for the flat open hand beside it, at 45 deg from above, as in
// problems/paper/patches.yaml). Benchmarks (wall time, per object):
//   explore/<object>/<threads>:  the 11 x 11 waypoint exploration (Sec. 4.4)
//   fit/<object>:                the Ceres patch fits of that exploration's point groups
//   plan/<object>:               the adjustment planner on the patches (default budget)
// Counters: points (explored), waypoints_hit, evaluations, epsilon (on the patches).
#include <benchmark/benchmark.h>

#include <string>
#include <vector>

#include "tactigrasp/collision/world.hpp"
#include "tactigrasp/core/error.hpp"
#include "tactigrasp/geometry/objects.hpp"
#include "tactigrasp/hand/hand_model.hpp"
#include "tactigrasp/planning/explore.hpp"
#include "tactigrasp/planning/patch_planning.hpp"
#include "tactigrasp/sim/autograsp.hpp"
#include "tactigrasp/sim/placement.hpp"
#include "tactigrasp/sim/pose_error.hpp"
#include "tactigrasp/sim/scene.hpp"

using namespace tg;

namespace {

const char* const kObjects[] = {"snapple_bottle", "box", "detergent_bottle", "cup", "rock"};

struct Case {
  sim::Scene scene;
  sim::AutograspResult grasp;
  planning::ExplorationResult exploration;
  planning::PatchSet set;
};

struct Fixture {
  hand::HandModel hand = hand::HandModel::load(TG_SOURCE_DIR "/models/hands/barrett_bh8_280");
  std::vector<Case> cases;
  Fixture() {
    geometry::ResolveOptions ro;
    ro.catalog_path = TG_SOURCE_DIR "/models/objects/objects.yaml";
    cases.reserve(5);
    for (const char* name : kObjects) {
      const Vec3 direction = std::string(name) == "rock" ? Vec3(1, 0, 1) : Vec3::UnitX();
      Case c{sim::Scene::on_table(hand, sim::load_object(name, ro)), {}, {}, {}};
      const auto& obj = c.scene.object();
      const Pose& T_world_object = c.scene.nominal_object_pose();
      const auto open = hand.state_from_dofs(hand.default_dofs());
      c.grasp = sim::autograsp(hand, c.scene.world(),
                               T_world_object * sim::palm_pose_from_direction(hand, open, obj.mesh,
                                                                              obj.mass.center_of_mass, direction, 0.0),
                               open);
      c.exploration = planning::explore(c.scene, c.grasp.T_world_palm, c.grasp.state.dofs, {});
      c.set = planning::make_patch_set(c.scene, c.exploration, c.grasp.state.dofs,
                                       planning::fit_patches(hand, c.exploration), {});
      cases.push_back(std::move(c));
    }
  }
};

const Fixture& fixture() {
  static const Fixture f;
  return f;
}

void BM_Explore(benchmark::State& state) {
  const Fixture& f = fixture();
  const Case& c = f.cases[state.range(0)];
  planning::ExploreOptions o;
  o.threads = static_cast<int>(state.range(1));
  planning::ExplorationResult e;
  for (auto _ : state) e = planning::explore(c.scene, c.grasp.T_world_palm, c.grasp.state.dofs, o);
  int points = 0;
  for (const auto& g : e.groups) points += static_cast<int>(g.points.size());
  state.counters["points"] = points;
  state.counters["waypoints_hit"] = e.waypoints_with_contact;
  state.SetLabel(kObjects[state.range(0)]);
}

void BM_Fit(benchmark::State& state) {
  const Fixture& f = fixture();
  const Case& c = f.cases[state.range(0)];
  for (auto _ : state) benchmark::DoNotOptimize(planning::fit_patches(f.hand, c.exploration));
  state.SetLabel(kObjects[state.range(0)]);
}

void BM_Plan(benchmark::State& state) {
  const Fixture& f = fixture();
  const Case& c = f.cases[state.range(0)];
  planning::AdjustmentPlanOptions o;
  o.objective.mu = c.scene.friction();
  planning::AdjustmentPlan p;
  for (auto _ : state) {
    try {
      p = planning::plan_on_patches(f.hand, c.set, o);
    } catch (const Error& e) {
      state.SkipWithError(e.what());
      break;
    }
  }
  state.counters["evaluations"] = static_cast<double>(p.plan.evaluations);
  state.counters["epsilon"] = p.epsilon;
  state.SetLabel(kObjects[state.range(0)]);
}

}  // namespace

BENCHMARK(BM_Explore)->ArgsProduct({{0, 1, 2, 3, 4}, {1, 2}})->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);
BENCHMARK(BM_Fit)->DenseRange(0, 4)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Plan)->DenseRange(0, 4)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);
BENCHMARK_MAIN();
