// Experience-database query time (targets, median: <= 1 ms on the five-object database and
// on a synthetic one of 2.3 M perturbed grasps, <= 5 ms at 25 M). One query = Algorithm 1 with the
// decision: the k = 20 nearest stable grasps, the 5 nearest local entries of each,
// Algorithm 3. Queries: 200 perturbed grasps of the database, every contact moved by
// N(0, 1 mm) per axis (new grasps near the experience, as in the experiment).
//
//   TG_EXPERIENCE_DB=FILE [TG_COPIES=100] [TG_LEAF=32] bench_experience
//   (default database: build-experience/experience.sqlite)
//
// real/index, real/brute: the database as built. synthetic/*: every stable grasp and its
// local experience copied TG_COPIES times (100: 500 stable grasps, 2.28 M perturbed grasps;
// 1096: 25 M), each copy shifted rigidly by N(0, 5 mm) per axis plus N(0, 0.5 mm) per contact.
// Counters: median_us and p90_us over the individual queries (wall clock), median_cpu_us
// (the thread's CPU time, less sensitive to a loaded machine); per query in the local
// searches, distances (entries considered, bounded in single precision first), exact (Eq. 6
// evaluations started in double), completed (not stopped early) and nodes (visited); MB held by the index,
// B_per_entry (those bytes per perturbed grasp) and peak_RSS_MB (the process's so far);
// build_s, the synthetic index's build time.
#include <benchmark/benchmark.h>
#include <sys/resource.h>
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <memory>
#include <string>

#include "tactigrasp/core/rng.hpp"
#include "tactigrasp/experience/database.hpp"

using namespace tg;
using namespace tg::experience;

namespace {

std::string db_path() {
  const char* e = std::getenv("TG_EXPERIENCE_DB");
  return e ? e : TG_SOURCE_DIR "/build-experience/experience.sqlite";
}

// TG_COPIES: copies of each stable grasp in the synthetic database (default 100).
int copies() {
  const char* e = std::getenv("TG_COPIES");
  return e ? std::max(1, std::atoi(e)) : 100;
}

// TG_LEAF: the index's leaf size (default 32).
int leaf() {
  const char* e = std::getenv("TG_LEAF");
  return e ? std::atoi(e) : 32;
}

GraspSignature jitter(const GraspSignature& s, Rng& rng, double sigma, const Vec3& shift = Vec3::Zero()) {
  GraspSignature out = s;
  for (auto& p : out.points) p += shift + sigma * Vec3(rng.normal(), rng.normal(), rng.normal());
  return out;
}

struct Setup {
  std::unique_ptr<ExperienceData> data;
  std::unique_ptr<ExperienceIndex> real, synthetic;
  std::vector<GraspSignature> queries;
  std::string error;

  Setup() {
    try {
      data = std::make_unique<ExperienceData>(load_experience(db_path()));
    } catch (const std::exception& e) {
      error = e.what();
      return;
    }
    real = std::make_unique<ExperienceIndex>(make_index(*data, -1, nullptr, leaf()));
    Rng rng(11);
    for (int i = 0; i < 200; ++i) {
      const auto& l = data->local[rng.below(data->local.size())];
      const auto& s = l.signatures[rng.below(l.signatures.size())];
      if (s.points.empty()) {
        --i;
        continue;
      }
      queries.push_back(jitter(s, rng, 0.001));
    }
  }

  // Copy c of stable grasp s is item c * S + s: shifted rigidly by N(0, 5 mm) per axis, each
  // contact further by N(0, 0.5 mm); generated one local experience at a time.
  void make_synthetic() {
    if (synthetic || !data) return;
    const std::size_t S = data->stable.size(), n = S * static_cast<std::size_t>(copies());
    std::vector<GraspSignature> stable;
    std::vector<Vec3> shifts;
    for (std::size_t i = 0; i < n; ++i) {
      Rng rng = Rng::for_item(12, i);
      shifts.push_back(0.005 * Vec3(rng.normal(), rng.normal(), rng.normal()));
      stable.push_back(jitter(signature(data->stable[i % S]), rng, 0.0005, shifts.back()));
    }
    const auto t0 = std::chrono::steady_clock::now();
    synthetic = std::make_unique<ExperienceIndex>(
        stable,
        [&](std::size_t i) {
          Rng rng = Rng::for_item(13, i);
          LocalExperience l;
          l.adjustments = data->local[i % S].adjustments;
          l.signatures.reserve(data->local[i % S].signatures.size());
          for (const auto& e : data->local[i % S].signatures) l.signatures.push_back(jitter(e, rng, 0.0005, shifts[i]));
          return l;
        },
        data->spec.distance, leaf());
    synthetic_build_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  double synthetic_build_s = 0;
};

Setup& setup() {
  static Setup s;
  return s;
}

void run(benchmark::State& state, bool synthetic, bool brute) {
  Setup& s = setup();
  if (!s.error.empty()) {
    state.SkipWithError(("no database: " + s.error + " (set TG_EXPERIENCE_DB)").c_str());
    return;
  }
  if (synthetic) s.make_synthetic();
  const ExperienceIndex& index = synthetic ? *s.synthetic : *s.real;
  AdjustOptions o;
  o.brute_force = brute;
  std::vector<double> us, cpu_us;
  auto thread_cpu_us = [] {
    timespec t{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
    return 1e6 * static_cast<double>(t.tv_sec) + 1e-3 * static_cast<double>(t.tv_nsec);
  };
  IndexStats stats;
  std::size_t q = 0;
  for (auto _ : state) {
    const double c0 = thread_cpu_us();
    const auto t0 = std::chrono::steady_clock::now();
    const AdjustResult r = compute_adjustment(index, s.queries[q++ % s.queries.size()], o);
    us.push_back(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count());
    cpu_us.push_back(thread_cpu_us() - c0);
    stats += r.stats;
    benchmark::DoNotOptimize(r.adjustment.motion.data());
  }
  std::sort(us.begin(), us.end());
  state.counters["median_us"] = us[us.size() / 2];
  std::sort(cpu_us.begin(), cpu_us.end());
  state.counters["median_cpu_us"] = cpu_us[cpu_us.size() / 2];
  if (!brute) {
    const double n = static_cast<double>(us.size());
    state.counters["distances"] = static_cast<double>(stats.distances_computed) / n;
    state.counters["exact"] = static_cast<double>(stats.exact_distances) / n;
    state.counters["completed"] = static_cast<double>(stats.completed_distances) / n;
    state.counters["nodes"] = static_cast<double>(stats.nodes_visited) / n;
  }
  state.counters["p90_us"] = us[us.size() * 9 / 10];
  state.counters["stable"] = static_cast<double>(index.stable().size());
  state.counters["perturbed"] = static_cast<double>(index.local_size());
  state.counters["MB"] = static_cast<double>(index.memory_bytes()) / 1e6;
  state.counters["B_per_entry"] = static_cast<double>(index.memory_bytes()) / static_cast<double>(index.local_size());
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  state.counters["peak_RSS_MB"] = static_cast<double>(usage.ru_maxrss) * 1024.0 / 1e6;  // Linux: KiB
  if (synthetic) state.counters["build_s"] = s.synthetic_build_s;
}

void BM_real_index(benchmark::State& s) { run(s, false, false); }
void BM_real_brute(benchmark::State& s) { run(s, false, true); }
void BM_synthetic_index(benchmark::State& s) { run(s, true, false); }
void BM_synthetic_brute(benchmark::State& s) { run(s, true, true); }

}  // namespace

BENCHMARK(BM_real_index)->Unit(benchmark::kMicrosecond)->Iterations(1000);
BENCHMARK(BM_real_brute)->Unit(benchmark::kMicrosecond)->Iterations(200);
BENCHMARK(BM_synthetic_index)->Unit(benchmark::kMicrosecond)->Iterations(1000);
BENCHMARK(BM_synthetic_brute)->Unit(benchmark::kMicrosecond)->Iterations(20);
BENCHMARK_MAIN();
