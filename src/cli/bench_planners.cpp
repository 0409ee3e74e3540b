// `tactigrasp bench planners`: the planners' convergence benchmark
// (experiments/planner_benchmark.hpp).
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>

#include "cli/commands.hpp"
#include "cli/grasp_options.hpp"
#include "tactigrasp/core/error.hpp"
#include "tactigrasp/experiments/planner_benchmark.hpp"

namespace tg::cli {

namespace {

namespace fs = std::filesystem;
namespace xp = tg::experiments;

struct BenchArgs {
  std::string spec, out, hand = kDefaultHand.path(), catalog = kDefaultCatalog.path();
  std::vector<std::string> sets;
  int jobs = 0;
  std::optional<int> repeats;
  bool quiet = false;
};

void run_bench(const BenchArgs& a) {
  xp::PlannerBenchmarkSpec spec = xp::load_planner_benchmark_spec(a.spec, a.sets);
  if (a.repeats) {
    if (*a.repeats < 1) throw Error("--repeats: expected at least 1");
    spec.repeats = *a.repeats;
  }
  if (a.jobs < 0) throw Error("--jobs: expected >= 0");
  xp::ExperimentOptions eo;
  eo.threads = a.jobs;
  eo.progress = !a.quiet;
  eo.ranks = Ranks::of_job();
  // Every rank extracts the libcgal-demo meshes it needs into its own OUT/meshes (the same
  // folder where the ranks share one file system).
  fs::create_directories(a.out);
  if (!fs::is_directory(a.out)) throw Error("--out: cannot create directory '" + a.out + "'");
  const hand::HandModel hand = hand::HandModel::load(a.hand);
  const xp::PlannerBenchmarkResult r =
      xp::run_planner_benchmark(spec, hand, a.catalog, (fs::path(a.out) / "meshes").string(), eo);
  if (!eo.ranks.root()) return;
  xp::write_planner_benchmark_files(a.out, a.spec, spec, r);
  std::fprintf(stderr, "wrote %s/{runs,traces,summary,curves}.csv and summary.json (%zu runs)\n", a.out.c_str(),
               r.runs.size());
}

}  // namespace

void add_bench_planners_command(CLI::App& app) {
  // `bench` may be shared with other benchmarks: reuse it if registered.
  CLI::App* bench = nullptr;
  for (CLI::App* sub : app.get_subcommands([](CLI::App* s) { return s->get_name() == "bench"; })) bench = sub;
  if (!bench) bench = app.add_subcommand("bench", "Benchmarks")->require_subcommand(1);
  auto a = std::make_shared<BenchArgs>();
  CLI::App* cmd = bench->add_subcommand("planners", "Convergence benchmark of the grasp planners (CSV + JSON in --out)");
  cmd->add_option("--spec", a->spec, "Benchmark spec YAML (problems/planning/convergence.yaml)")
      ->required()
      ->check(CLI::ExistingFile);
  add_set_option(*cmd, a->sets, "planner-benchmark-spec");
  cmd->add_option("--out", a->out, "Output directory")->required();
  cmd->add_option("--hand", a->hand, "Hand directory")->default_str(kDefaultHand.shown());
  cmd->add_option("--catalog", a->catalog, "Object catalog YAML")->default_str(kDefaultCatalog.shown());
  cmd->add_option("--jobs", a->jobs, "Parallel runs (0: OpenMP default)")->capture_default_str();
  cmd->add_option_function<int>("--repeats", [a](int v) { a->repeats = v; }, "Override the spec's repeats");
  cmd->add_flag("--quiet", a->quiet, "No progress on stderr");
  cmd->callback([a] { run_bench(*a); });
}

}  // namespace tg::cli
