// Re-planning after a failed grasp, with and without the experience database's starts
// (pipeline::plan_from_experience): evaluations and seconds to epsilon >= 0.1 and >= 0.2,
// and success within the same budget.
//
//   bench_warm_start DB OUT.csv [failed=30] [seed=19] [budget=400] [k=4] [draws=300]
//                    [catalog=models/objects/objects.yaml] [objects=a,b,...] [scope=object|all]
//                    [below=0.1]
//
// Per object of the database, on the table: pose errors drawn uniformly over the
// database's uncertainty space (Rng::for_item(seed, object id << 32 | draw)); the object's
// planned grasp (its first stable grasp, as the closed loop executes it) under that error is
// a failed grasp when the planner's own epsilon of it (the first evaluation) is below
// `below` (0.1: it reaches neither target; 0.2: not the upper one);
// the first `failed` of them are re-planned three ways, LN_BOBYQA, `budget` evaluations in
// all, every start stopping at epsilon 0.2, planner seed seed + draw:
//   warm        from the failed grasp in warm bounds (plan --from-grasp)
//   local       from the failed grasp in local bounds (plan --from-grasp --local)
//   experience  from the k nearest stable grasps moved by their adjustments, then the
//               failed grasp, warm bounds (plan --experience DB --from-grasp); scope
//               object: the object's stable grasps (as plan does when the database holds
//               it), all: every object's
// Evaluations and seconds to a target are read from the plan's trace (the starts as if run
// one after another, which is how the first start to reach it stops a sequential run);
// experience's seconds include executing and reading the failed grasp and the query.
// OUT.csv: one row per object, draw and way (experience: the nearest neighbour's Eq. 6
// distance and Algorithm 3's M); stdout: a Markdown summary.
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "bench_util.hpp"
#include "tactigrasp/core/error.hpp"
#include "tactigrasp/core/progress.hpp"
#include "tactigrasp/core/rng.hpp"
#include "tactigrasp/experience/database.hpp"
#include "tactigrasp/pipeline/warm_start.hpp"
#include "tactigrasp/planning/scene_plan.hpp"
#include "tactigrasp/sim/pose_error.hpp"

using namespace tg;

namespace {

constexpr const char* kWays[] = {"warm", "local", "experience"};
constexpr double kTargets[] = {0.1, 0.2};

struct Run {
  std::string object;
  int draw = 0;
  std::string way;
  double failed_epsilon = 0;
  long evaluations[2] = {-1, -1};  // to each target; -1: never
  double seconds[2] = {-1, -1};
  double best_epsilon = 0;
  long total_evaluations = 0;
  double query_seconds = 0;
  int neighbour_used = -1;          // experience: Algorithm 3's M of the nearest neighbour
  double neighbour_distance = -1;   // experience: its Eq. 6 distance to the failed grasp
};

// The first evaluation and seconds of the trace at which the best epsilon reached `target`.
void first_reaching(const planning::PlanResult& r, double query_seconds, Run& run) {
  for (int t = 0; t < 2; ++t)
    for (const auto& p : r.trace)
      if (p.best_epsilon >= kTargets[t]) {
        run.evaluations[t] = p.evaluation;
        run.seconds[t] = p.seconds + query_seconds;
        break;
      }
  run.best_epsilon = r.best.empty() ? 0.0 : r.best[0].evaluation.epsilon;
  run.total_evaluations = r.evaluations;
  run.query_seconds = query_seconds;
}

// Wilson 95 % interval of k successes in n.
std::pair<double, double> wilson(int k, int n) {
  if (n == 0) return {0, 0};
  const double z = 1.96, p = static_cast<double>(k) / n, d = 1 + z * z / n;
  const double c = (p + z * z / (2 * n)) / d, h = z * std::sqrt(p * (1 - p) / n + z * z / (4.0 * n * n)) / d;
  return {c - h, c + h};
}

double median(std::vector<double> v) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace

int main(int argc, char** argv) try {
  if (argc < 3) {
    std::fprintf(stderr, "usage: bench_warm_start DB OUT.csv [failed=30] [seed=19] [budget=400] [k=4] [draws=300] "
                         "[catalog=FILE] [objects=a,b]\n");
    return 2;
  }
  const std::string db = argv[1], out = argv[2];
  std::map<std::string, std::string> kv{{"failed", "30"}, {"seed", "19"}, {"budget", "400"}, {"k", "4"},
                                        {"draws", "300"}, {"catalog", TG_SOURCE_DIR "/models/objects/objects.yaml"},
                                        {"objects", ""}, {"scope", "object"}, {"below", "0.1"}};
  for (int i = 3; i < argc; ++i) {
    const std::string a = argv[i];
    const auto eq = a.find('=');
    if (eq == std::string::npos || !kv.count(a.substr(0, eq))) throw Error("argument '" + a + "': expected KEY=VALUE");
    kv[a.substr(0, eq)] = a.substr(eq + 1);
  }
  const int failed_wanted = std::stoi(kv["failed"]), budget = std::stoi(kv["budget"]), k = std::stoi(kv["k"]),
            draws = std::stoi(kv["draws"]);
  const std::uint64_t seed = std::stoull(kv["seed"]);
  const double below = std::stod(kv["below"]);
  if (kv["scope"] != "object" && kv["scope"] != "all") throw Error("scope: expected object or all");
  std::vector<std::string> only;
  for (std::stringstream ss(kv["objects"]); ss.good();) {
    std::string name;
    std::getline(ss, name, ',');
    if (!name.empty()) only.push_back(name);
  }
  const hand::HandModel& hand = bench::barrett();
  const experience::ExperienceData data = experience::load_experience(db);
  geometry::ResolveOptions ro;
  ro.catalog_path = kv["catalog"];

  std::vector<Run> runs;
  for (const experience::ObjectRecord& o : data.objects) {
    if (!only.empty() && std::find(only.begin(), only.end(), o.name) == only.end()) continue;
    std::vector<int> ids;
    experience::ExperienceIndex index = pipeline::replanning_index(data, db, hand, o.name, &ids);
    if (ids.empty()) continue;
    if (kv["scope"] == "all") index = experience::make_index(data);
    const experience::StableGrasp& planned = data.stable[ids.front()];
    const sim::GraspSpec failed{planned.T_object_start, planned.start_dofs};
    const sim::Scene base = sim::Scene::on_table(hand, sim::load_object(o.name, ro));
    auto options = [&](planning::PlanMode mode, int d, int evaluations) {
      planning::ScenePlanOptions so;
      so.mode = mode;
      so.bounds = planning::default_bounds(mode);
      so.planner.max_evaluations = evaluations;
      so.planner.target_epsilon = 0.2;
      so.planner.threads = 1;
      so.planner.num_best = 1;
      so.planner.seed = seed + static_cast<std::uint64_t>(d);
      return so;
    };
    auto displaced = [&](int d) {
      Rng rng = Rng::for_item(seed, (static_cast<std::uint64_t>(o.id) << 32) | static_cast<std::uint64_t>(d));
      sim::Scene scene = base;
      scene.set_object_pose(sim::apply_pose_error(scene.nominal_object_pose(), data.spec.space.sample(rng).error,
                                                  scene.nominal_com()));
      return scene;
    };
    auto failed_start = [&](const sim::Scene& scene) {
      return sim::GraspSpec{scene.object_pose().inverse() * scene.nominal_object_pose() * failed.T_object_palm,
                            failed.dofs};
    };
    // Pass 1: which draws are failed grasps (the planner's epsilon of the start < below),
    // in blocks of draws until enough are found.
    std::vector<double> start_epsilon(draws, 1.0);
    std::vector<int> chosen;
    for (int begin = 0; begin < draws && static_cast<int>(chosen.size()) < failed_wanted; begin += 64) {
      const int end = std::min(draws, begin + 64);
#pragma omp parallel for schedule(dynamic, 1) num_threads(2)
      for (int d = begin; d < end; ++d) {
        const sim::Scene scene = displaced(d);
        const planning::ScenePlan p =
            planning::plan_in_scene(scene, failed_start(scene), options(planning::PlanMode::warm, d, 1));
        start_epsilon[d] = p.result.trace.front().best_epsilon;
      }
      for (int d = begin; d < end && static_cast<int>(chosen.size()) < failed_wanted; ++d)
        if (start_epsilon[d] < below) chosen.push_back(d);
    }
    std::fprintf(stderr, "%s: %zu failed grasps in %d draws\n", o.name.c_str(), chosen.size(),
                 static_cast<int>(chosen.size()) < failed_wanted ? draws : chosen.back() + 1);
    // Pass 2: the three ways on each failed grasp.
    std::vector<Run> mine(chosen.size() * 3);
    Progress progress("warm start " + o.name, mine.size());
#pragma omp parallel for schedule(dynamic, 1) num_threads(2)
    for (int i = 0; i < static_cast<int>(mine.size()); ++i) {
      const int d = chosen[i / 3], way = i % 3;
      sim::Scene scene = displaced(d);
      Run& run = mine[i];
      run.object = o.name;
      run.draw = d;
      run.way = kWays[way];
      run.failed_epsilon = start_epsilon[d];
      if (way < 2) {
        const auto mode = way == 0 ? planning::PlanMode::warm : planning::PlanMode::local;
        first_reaching(planning::plan_in_scene(scene, failed_start(scene), options(mode, d, budget)).result, 0.0, run);
      } else {
        pipeline::ExperiencePlanOptions eo;
        eo.k_starts = k;
        eo.plan = options(planning::PlanMode::warm, d, budget);
        const auto t0 = std::chrono::steady_clock::now();
        const pipeline::ExperiencePlan p = pipeline::plan_from_experience(scene, index, failed, eo);
        const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        first_reaching(p.plan.result, std::max(0.0, wall - p.plan.result.seconds), run);
        if (!p.goals.empty()) {
          run.neighbour_used = p.goals[0].neighbour.used;
          run.neighbour_distance = p.goals[0].neighbour.stable.distance;
        }
      }
      progress.advance();
    }
    progress.finish();
    runs.insert(runs.end(), mine.begin(), mine.end());
  }

  std::ofstream csv(out);
  csv << "object,draw,way,failed_epsilon,evaluations_to_0.1,seconds_to_0.1,evaluations_to_0.2,seconds_to_0.2,"
         "best_epsilon,evaluations,query_seconds,neighbour_used,neighbour_distance\n";
  for (const Run& r : runs)
    csv << r.object << ',' << r.draw << ',' << r.way << ',' << r.failed_epsilon << ',' << r.evaluations[0] << ','
        << r.seconds[0] << ',' << r.evaluations[1] << ',' << r.seconds[1] << ',' << r.best_epsilon << ','
        << r.total_evaluations << ',' << r.query_seconds << ',' << r.neighbour_used << ',' << r.neighbour_distance
        << '\n';

  // Summary: per object (and all) and way, success within the budget (Wilson 95 %), median
  // evaluations and seconds to each target over the successful re-plans, and the mean
  // evaluations counting a re-plan that never reached the target as the whole budget.
  std::vector<std::string> objects;
  for (const Run& r : runs)
    if (std::find(objects.begin(), objects.end(), r.object) == objects.end()) objects.push_back(r.object);
  objects.push_back("all");
  std::printf("| object | way | n | success eps>=0.1 | median evals | mean evals | median s | success eps>=0.2 | "
              "median evals | mean evals | median s |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (const std::string& object : objects)
    for (const char* way : kWays) {
      int n = 0, ok[2] = {0, 0};
      std::vector<double> evals[2], secs[2];
      double sum[2] = {0, 0};
      for (const Run& r : runs) {
        if ((object != "all" && r.object != object) || r.way != way) continue;
        ++n;
        for (int t = 0; t < 2; ++t) {
          sum[t] += r.evaluations[t] > 0 ? static_cast<double>(r.evaluations[t]) : budget;
          if (r.evaluations[t] > 0) {
            ++ok[t];
            evals[t].push_back(static_cast<double>(r.evaluations[t]));
            secs[t].push_back(r.seconds[t]);
          }
        }
      }
      std::printf("| %s | %s | %d", object.c_str(), way, n);
      for (int t = 0; t < 2; ++t) {
        const auto [lo, hi] = wilson(ok[t], n);
        std::printf(" | %d/%d (%.2f-%.2f) | %.1f | %.1f | %.3f", ok[t], n, lo, hi, median(evals[t]),
                    n > 0 ? sum[t] / n : std::nan(""), median(secs[t]));
      }
      std::printf(" |\n");
    }
  return 0;
} catch (const std::exception& e) {
  std::fprintf(stderr, "error: %s\n", e.what());
  return 2;
}
