// tactigrasp experiment lift-vs-quality: does static grasp quality predict the dynamic lift
// test? (experiments/lift_vs_quality.hpp)
#include <omp.h>

#include <algorithm>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "cli/commands.hpp"
#include "cli/grasp_options.hpp"
#include "tactigrasp/core/error.hpp"
#include "tactigrasp/experiments/lift_vs_quality.hpp"

namespace tg::cli {
namespace {

namespace xp = tg::experiments;

struct LiftVsQualityArgs {
  std::string hand = kDefaultHand.path();
  std::string catalog = kDefaultCatalog.path();
  xp::LiftVsQualitySpec spec;
  std::string out = ".";
  int jobs = std::max(1, omp_get_num_procs());
};

void run_lift_vs_quality(const LiftVsQualityArgs& a) {
  if (a.spec.grasps < 1) throw Error("--grasps: expected at least 1");
  if (a.jobs < 1) throw Error("--jobs: expected at least 1");
  const hand::HandModel hand = hand::HandModel::load(a.hand);
  xp::ExperimentOptions eo;
  eo.threads = a.jobs;
  eo.ranks = Ranks::of_job();
  const xp::LiftVsQualityResult r = xp::run_lift_vs_quality(a.spec, hand, a.catalog, eo);
  if (!eo.ranks.root()) return;
  std::cout << xp::write_lift_vs_quality_files(a.out, a.spec, hand, r, a.jobs).dump(2) << '\n';
}

}  // namespace

void add_experiment_commands(CLI::App& app) {
  auto* exp = app.add_subcommand("experiment", "Reproducible experiments (the paper's figures and the toolkit's own)");
  exp->require_subcommand(1);
  auto a = std::make_shared<LiftVsQualityArgs>();
  auto* lvq = exp->add_subcommand(
      "lift-vs-quality",
      "Lift score against static epsilon and volume over random Barrett grasps on the paper's five objects; writes "
      "OUT/lift_vs_quality.csv and prints a JSON summary");
  lvq->add_option("--grasps", a->spec.grasps, "Grasps (round-robin over the objects)")->capture_default_str();
  lvq->add_option("--seed", a->spec.seed, "Seed of the grasp sampling; lift test k uses ODE seed seed + k")
      ->capture_default_str();
  lvq->add_option("--out", a->out, "Output folder")->capture_default_str();
  lvq->add_option("--jobs", a->jobs, "Lift tests run at once (forked processes; default: the cores)")
      ->capture_default_str();
  lvq->add_option("--hand", a->hand, "Hand directory")->default_str(kDefaultHand.shown());
  lvq->add_option("--catalog", a->catalog, "Object catalog YAML")->default_str(kDefaultCatalog.shown());
  lvq->add_option("--epsilon-threshold", a->spec.epsilon_threshold, "Predicted good: epsilon above this")
      ->capture_default_str();
  lvq->add_option("--volume-threshold", a->spec.volume_threshold, "... and volume above this")->capture_default_str();
  lvq->callback([a] { run_lift_vs_quality(*a); });
}

}  // namespace tg::cli
