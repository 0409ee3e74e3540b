// Robust quality (robust_epsilon) on the paper's five objects standing on the table: what
// an evaluation costs against the nominal epsilon's, and how much its estimate spreads
// with the number of pose errors N.
//
//   bench_robust_quality [--benchmark_filter=cost|spread] [--benchmark_format=json]
//
// Grasps: per object, the 3 best distinct grasps `tactigrasp plan` finds from the +x side
// approach on the table (LN_BOBYQA, 400 evaluations, 2 starts, seed 1, epsilon). Pose
// errors: the paper's uncertainty space, uniform, x, y in [-30, 30] mm, theta in [-20, 20] deg.
//   cost/N     per grasp, the objective's evaluation with robust_epsilon (N errors) and
//              with epsilon, interleaved in the same run, thread CPU time: nominal_ms,
//              robust_ms and ratio = robust_ms / nominal_ms.
//   spread/OBJ the robust value's estimate re-drawn with 20 seeds of the pose errors: for
//              N = 4 .. 64, sd_mean_N (the standard deviation over seeds of the mean,
//              averaged over the grasps), se_mean_N (the standard error sd / sqrt(N) from
//              the 1,280 sampled values of each grasp, the mean's textbook figure) and
//              sd_q25_N (the spread of the 0.25 quantile); nominal (epsilon) and robust
//              (the mean over all 1,280 errors), averaged over the grasps.
#include <benchmark/benchmark.h>

#include "bench_util.hpp"

#include <cmath>
#include <ctime>
#include <map>
#include <string>
#include <vector>

#include "tactigrasp/geometry/objects.hpp"
#include "tactigrasp/hand/hand_model.hpp"
#include "tactigrasp/planning/scene_plan.hpp"
#include "tactigrasp/sim/robustness.hpp"
#include "tactigrasp/sim/scene.hpp"

using namespace tg;

namespace {

constexpr const char* kObjects[] = {"snapple_bottle", "box", "detergent_bottle", "cup", "rock"};
constexpr int kNs[] = {4, 8, 16, 32, 64};
constexpr int kSeeds = 20;

using bench::barrett;
using bench::cpu_ms;

struct Planned {
  sim::Scene scene;
  std::vector<sim::GraspSpec> grasps;
};

// The object on the table and its planned grasps, once per object.
const Planned& planned(const std::string& name) {
  static std::map<std::string, Planned> cache;
  auto it = cache.find(name);
  if (it != cache.end()) return it->second;
  geometry::ResolveOptions ro;
  ro.catalog_path = TG_SOURCE_DIR "/models/objects/objects.yaml";
  sim::Scene scene = sim::Scene::on_table(barrett(), sim::load_object(name, ro));
  const auto& h = barrett();
  const auto& obj = scene.object();
  sim::GraspSpec reference;
  reference.dofs = h.default_dofs();
  reference.T_object_palm = sim::palm_pose_from_direction(h, h.state_from_dofs(reference.dofs), obj.mesh,
                                                          obj.mass.center_of_mass, Vec3::UnitX(), 0);
  planning::ScenePlanOptions so;
  so.starts = 2;
  so.planner.max_evaluations = 400;
  so.planner.num_best = 3;
  so.planner.threads = 1;
  const planning::ScenePlan plan = planning::plan_in_scene(scene, reference, so);
  Planned p{scene, {}};
  for (const auto& b : plan.result.best) p.grasps.push_back(b.grasp);
  return cache.emplace(name, std::move(p)).first->second;
}

planning::Objective objective(const sim::Scene& scene, const std::string& measure, int samples, std::uint64_t seed) {
  planning::ScenePlanOptions so;
  so.measure = measure;
  so.robustness.samples = samples;
  so.robustness.seed = seed;
  const auto& obj = scene.object();
  return planning::Objective(scene.hand(), obj.mesh, obj.mass.center_of_mass,
                             planning::scene_objective_options(scene, so));
}

void cost(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  double nominal = 0, robust = 0;
  int grasps = 0;
  for (auto _ : state) {
    for (const char* name : kObjects) {
      const Planned& p = planned(name);
      const planning::Objective a = objective(p.scene, "epsilon", n, 1), b = objective(p.scene, "robust_epsilon", n, 1);
      auto world = a.make_world();
      for (const auto& g : p.grasps) {
        double t0 = cpu_ms();
        benchmark::DoNotOptimize(a.evaluate(g, world));
        nominal += cpu_ms() - t0;
        t0 = cpu_ms();
        benchmark::DoNotOptimize(b.evaluate(g, world));
        robust += cpu_ms() - t0;
        ++grasps;
      }
    }
  }
  state.counters["nominal_ms"] = nominal / grasps;
  state.counters["robust_ms"] = robust / grasps;
  state.counters["ratio"] = robust / nominal;
}

double sd(const std::vector<double>& v) {
  double m = 0, s = 0;
  for (double x : v) m += x / static_cast<double>(v.size());
  for (double x : v) s += (x - m) * (x - m);
  return std::sqrt(s / static_cast<double>(v.size() - 1));
}

void spread(benchmark::State& state, const char* name) {
  const Planned& p = planned(name);
  const int n_max = kNs[std::size(kNs) - 1];
  std::map<int, double> sd_mean, se_mean, sd_q25;
  double nominal = 0, robust = 0;
  for (auto _ : state) {
    for (const auto& g : p.grasps) {
      std::vector<std::vector<double>> values;  // per seed, n_max values
      std::vector<double> pooled;
      for (int s = 1; s <= kSeeds; ++s) {
        const planning::Objective o = objective(p.scene, "robust_epsilon", n_max, static_cast<std::uint64_t>(s));
        auto world = o.make_world();
        values.push_back(o.sample_values(g, world));
        pooled.insert(pooled.end(), values.back().begin(), values.back().end());
      }
      {
        const planning::Objective o = objective(p.scene, "epsilon", 1, 1);
        auto world = o.make_world();
        nominal += o.evaluate(g, world).epsilon;
      }
      sim::RobustnessOptions mean, q25;
      q25.statistic = sim::RobustStatistic::quantile;
      q25.quantile = 0.25;
      robust += sim::robust_statistic(pooled, mean);
      for (int n : kNs) {
        std::vector<double> means, quantiles;
        for (const auto& v : values) {  // a seed's first n errors are its set of n
          const std::vector<double> first(v.begin(), v.begin() + n);
          means.push_back(sim::robust_statistic(first, mean));
          quantiles.push_back(sim::robust_statistic(first, q25));
        }
        sd_mean[n] += sd(means);
        sd_q25[n] += sd(quantiles);
        se_mean[n] += sd(pooled) / std::sqrt(n);
      }
    }
  }
  const double k = static_cast<double>(p.grasps.size());
  state.counters["grasps"] = k;
  state.counters["nominal"] = nominal / k;
  state.counters["robust"] = robust / k;
  for (int n : kNs) {
    state.counters["sd_mean_N" + std::to_string(n)] = sd_mean[n] / k;
    state.counters["se_mean_N" + std::to_string(n)] = se_mean[n] / k;
    state.counters["sd_q25_N" + std::to_string(n)] = sd_q25[n] / k;
  }
}

}  // namespace

BENCHMARK(cost)->Arg(4)->Arg(8)->Arg(16)->Arg(32)->Arg(64)->Iterations(1)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(spread, snapple_bottle, "snapple_bottle")->Iterations(1)->Unit(benchmark::kSecond);
BENCHMARK_CAPTURE(spread, box, "box")->Iterations(1)->Unit(benchmark::kSecond);
BENCHMARK_CAPTURE(spread, detergent_bottle, "detergent_bottle")->Iterations(1)->Unit(benchmark::kSecond);
BENCHMARK_CAPTURE(spread, cup, "cup")->Iterations(1)->Unit(benchmark::kSecond);
BENCHMARK_CAPTURE(spread, rock, "rock")->Iterations(1)->Unit(benchmark::kSecond);

BENCHMARK_MAIN();
