// Tactile simulation time per grasp (issue 5 goal: <= 50 us for Algorithm 4 itself) with
// the Barrett BH8-280 on the catalog objects. Grasps: 6 approach directions x 2 rolls per
// object, executed once by sim::autograsp outside the timed loop. Benchmarks:
//   simulate/<grid>:  TactileSensor::simulate (forward kinematics + Algorithm 4) of a
//                     grasp's soft contacts, grid x grid sub-regions per ellipse
//   soft_contacts:    the soft-contact model (curvature fits, forces, ellipses)
//   read_tactile:     soft contacts + frame + Eq. 1 contacts with a prepared sensor/index
//   read_tactile_cold: the convenience overload that builds sensor and index every call
// Counters: contacts (mean object contacts per grasp), pads (mean pads in contact).
#include <benchmark/benchmark.h>

#include <string>
#include <vector>

#include "tactigrasp/collision/world.hpp"
#include "tactigrasp/geometry/objects.hpp"
#include "tactigrasp/hand/hand_model.hpp"
#include "tactigrasp/sim/autograsp.hpp"
#include "tactigrasp/sim/placement.hpp"
#include "tactigrasp/sim/tactile.hpp"

using namespace tg;

namespace {

struct Case {
  std::string object;
  geometry::ResolvedObject resolved;
  sim::AutograspResult grasp;
  std::vector<sim::SoftContact> soft;
};

struct Fixture {
  hand::HandModel hand = hand::HandModel::load(TG_SOURCE_DIR "/models/hands/barrett_bh8_280");
  std::vector<Case> cases;
  Fixture() {
    geometry::ResolveOptions ro;
    ro.catalog_path = TG_SOURCE_DIR "/models/objects/objects.yaml";
    const std::vector<Vec3> dirs = {Vec3::UnitX(), Vec3::UnitY(), -Vec3::UnitX(), Vec3(1, 1, 0), -Vec3::UnitZ(),
                                    Vec3(1, 0, -1)};
    for (const std::string name : {"snapple_bottle", "box", "detergent_bottle", "cup", "rock"}) {
      const auto obj = geometry::resolve_object(name, ro);
      collision::World world(hand, obj.mesh);
      const geometry::SurfaceIndex index(obj.mesh);
      const auto open = hand.state_from_dofs(hand.default_dofs());
      for (const auto& d : dirs)
        for (double roll : {0.0, 1.5707963}) {
          const Pose T = sim::palm_pose_from_direction(hand, open, obj.mesh, obj.mass.center_of_mass, d, roll);
          Case c{name, obj, sim::autograsp(hand, world, T, open), {}};
          c.soft = sim::soft_contacts(hand, c.grasp.joints, c.grasp.T_world_palm, c.grasp.contacts, index,
                                      Pose::Identity());
          cases.push_back(std::move(c));
        }
    }
  }
};

const Fixture& fixture() {
  static const Fixture f;
  return f;
}

void contact_counters(benchmark::State& state, const sim::TactileSensor& sensor) {
  const auto& f = fixture();
  double contacts = 0, pads = 0;
  for (const auto& c : f.cases) {
    contacts += static_cast<double>(c.soft.size());
    pads += sim::pads_in_contact(f.hand, sensor.simulate(c.grasp.joints, c.grasp.T_world_palm, c.soft));
  }
  state.counters["contacts"] = contacts / static_cast<double>(f.cases.size());
  state.counters["pads"] = pads / static_cast<double>(f.cases.size());
}

void BM_simulate(benchmark::State& state) {
  const auto& f = fixture();
  sim::TactileOptions o;
  o.grid = static_cast<int>(state.range(0));
  const sim::TactileSensor sensor(f.hand, o);
  std::size_t i = 0;
  for (auto _ : state) {
    const auto& c = f.cases[i++ % f.cases.size()];
    benchmark::DoNotOptimize(sensor.simulate(c.grasp.joints, c.grasp.T_world_palm, c.soft));
  }
  contact_counters(state, sensor);
}
BENCHMARK(BM_simulate)->Arg(10)->Arg(100)->Unit(benchmark::kMicrosecond);

void BM_soft_contacts(benchmark::State& state) {
  const auto& f = fixture();
  std::vector<geometry::SurfaceIndex> index;
  for (const auto& c : f.cases) index.emplace_back(c.resolved.mesh);
  std::size_t i = 0;
  for (auto _ : state) {
    const std::size_t k = i++ % f.cases.size();
    const auto& c = f.cases[k];
    benchmark::DoNotOptimize(
        sim::soft_contacts(f.hand, c.grasp.joints, c.grasp.T_world_palm, c.grasp.contacts, index[k], Pose::Identity()));
  }
}
BENCHMARK(BM_soft_contacts)->Unit(benchmark::kMicrosecond);

void BM_read_tactile(benchmark::State& state) {
  const auto& f = fixture();
  const sim::TactileSensor sensor(f.hand);
  std::vector<geometry::SurfaceIndex> index;
  for (const auto& c : f.cases) index.emplace_back(c.resolved.mesh);
  std::size_t i = 0;
  for (auto _ : state) {
    const std::size_t k = i++ % f.cases.size();
    benchmark::DoNotOptimize(sim::read_tactile(sensor, index[k], Pose::Identity(), f.cases[k].grasp));
  }
}
BENCHMARK(BM_read_tactile)->Unit(benchmark::kMicrosecond);

void BM_read_tactile_cold(benchmark::State& state) {
  const auto& f = fixture();
  std::size_t i = 0;
  for (auto _ : state) {
    state.PauseTiming();
    const auto& c = f.cases[i++ % f.cases.size()];
    collision::World world(f.hand, c.resolved.mesh);
    state.ResumeTiming();
    benchmark::DoNotOptimize(sim::read_tactile(f.hand, world, c.grasp));
  }
}
BENCHMARK(BM_read_tactile_cold)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
