// The experiments as library calls, each on a small spec: the same seed gives the same
// numbers at 1 and 2 threads, the summaries agree with the trials they summarise, the
// files they write parse back, and bad specs name the file and the field.
#include <gtest/gtest.h>

#include <filesystem>
#include <set>
#include <tuple>
#include <map>
#include <functional>
#include <fstream>
#include <nlohmann/json.hpp>

#include "experience_fixtures.hpp"
#include "tactigrasp/core/error.hpp"
#include "tactigrasp/experience/database.hpp"
#include "tactigrasp/geometry/objects.hpp"
#include "tactigrasp/experiments/adjust.hpp"
#include "tactigrasp/experiments/closed_loop.hpp"
#include "tactigrasp/experiments/dataset.hpp"
#include "tactigrasp/experiments/lift_batch.hpp"
#include "tactigrasp/experiments/lift_vs_quality.hpp"
#include "tactigrasp/experiments/patches.hpp"
#include "tactigrasp/experiments/planner_benchmark.hpp"

namespace tg::experiments {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

std::string temp_file(const std::string& name) { return test::temp_file("experiments", name); }

ExperimentOptions quiet(int threads) {
  ExperimentOptions o;
  o.progress = false;
  o.threads = threads;
  return o;
}

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

PatchesExperimentSpec small_patches_spec() {
  PatchesExperimentSpec s;
  s.objects = {"cylinder"};
  s.trials = 2;
  s.explore.step = 0.0125;  // 5 x 5 waypoints
  s.plan.planner.max_evaluations = 60;
  return s;
}

TEST(PatchesExperiment, SameNumbersAtOneAndTwoThreadsAndSummariesAgree) {
  const PatchesExperimentSpec spec = small_patches_spec();
  const auto a = run_patches_experiment(spec, test::barrett(), test::catalog(), quiet(1));
  const auto b = run_patches_experiment(spec, test::barrett(), test::catalog(), quiet(2));
  ASSERT_EQ(a.trials.size(), 2u);
  int initial_above = 0;
  for (std::size_t i = 0; i < a.trials.size(); ++i) {
    const auto &x = a.trials[i], &y = b.trials[i];
    EXPECT_EQ(x.error.x, y.error.x);
    EXPECT_EQ(x.eps_initial, y.eps_initial);
    EXPECT_EQ(x.points, y.points);
    EXPECT_EQ(x.patches, y.patches);
    EXPECT_EQ(x.mesh_rms, y.mesh_rms);
    EXPECT_EQ(x.eps_patch_plan, y.eps_patch_plan);
    EXPECT_EQ(x.eps_true_plan, y.eps_true_plan);
    // Pose errors inside the spec's half-widths; explored points lie near the cylinder.
    EXPECT_LE(std::abs(x.error.x), spec.error_x);
    EXPECT_LE(std::abs(x.error.theta), spec.error_theta);
    EXPECT_GT(x.points, 0);
    if (x.patches > 0) {
      EXPECT_LT(x.points_rms, 0.003);
    }
    initial_above += x.eps_initial > spec.epsilon_threshold;
  }
  EXPECT_DOUBLE_EQ(a.all.no_adjustment, initial_above / 2.0);
  ASSERT_EQ(a.per_object.size(), 1u);
  EXPECT_EQ(a.per_object[0].trials, 2);

  const std::string out = temp_file("patches");
  const json j = write_patches_experiment_files(out, "spec.yaml", spec, a);
  std::ifstream f(fs::path(out) / "patches.json");
  EXPECT_EQ(json::parse(f)["all"]["trials"], 2);
  EXPECT_EQ(j["by_object"][0]["object"], "cylinder");
  std::ifstream csv(fs::path(out) / "patches.csv");
  int lines = 0;
  for (std::string l; std::getline(csv, l);) ++lines;
  EXPECT_EQ(lines, 3);  // header + 2 trials
}

TEST(PatchesExperiment, SpecErrorsNameTheFileAndKey) {
  const std::string p = temp_file("patches_bad.yaml");
  std::ofstream(p) << "objects: [box]\nexploraton: {step: 0.01}\n";
  const std::string m = message_of([&] { load_patches_experiment_spec(p); });
  EXPECT_NE(m.find(p), std::string::npos) << m;
  EXPECT_NE(m.find("exploraton"), std::string::npos) << m;
  std::ofstream(p) << "objects: []\n";
  EXPECT_NE(message_of([&] { load_patches_experiment_spec(p); }).find("objects"), std::string::npos);
  EXPECT_EQ(load_patches_experiment_spec(std::string(TG_SOURCE_DIR) + "/problems/paper/patches.yaml").objects.size(), 5u);
}

TEST(LiftVsQuality, SameNumbersAtOneAndTwoProcessesAndTheConfusionCountsTheGrasps) {
  LiftVsQualitySpec spec;
  spec.objects = {"box", "cylinder"};
  spec.grasps = 4;
  const auto a = run_lift_vs_quality(spec, test::barrett(), test::catalog(), quiet(1));
  const auto b = run_lift_vs_quality(spec, test::barrett(), test::catalog(), quiet(2));
  ASSERT_EQ(a.samples.size(), 4u);
  int predicted = 0, lifted = 0;
  for (std::size_t k = 0; k < a.samples.size(); ++k) {
    const auto &x = a.samples[k], &y = b.samples[k];
    EXPECT_EQ(x.object, static_cast<int>(k % 2));  // round-robin
    EXPECT_GT(x.contacts, 0u);
    EXPECT_GE(x.direction.z(), 0.0);  // upper hemisphere
    EXPECT_NEAR(x.direction.norm(), 1.0, 1e-12);
    EXPECT_EQ(x.grasp_quality.epsilon, y.grasp_quality.epsilon);
    EXPECT_EQ(x.lift.score, y.lift.score);
    EXPECT_TRUE(x.lift.score == 0 || x.lift.score == 0.5 || x.lift.score == 1);
    predicted += x.grasp_quality.epsilon > spec.epsilon_threshold && x.grasp_quality.volume > spec.volume_threshold;
    lifted += x.lift.score >= 0.5;
  }
  EXPECT_EQ(a.predicted_and_lifted + a.predicted_not_lifted, predicted);
  EXPECT_EQ(a.predicted_and_lifted + a.not_predicted_lifted, lifted);
  EXPECT_DOUBLE_EQ(a.agreement, (a.predicted_and_lifted + a.not_predicted_not_lifted) / 4.0);
  const json j = write_lift_vs_quality_files(temp_file("lvq"), spec, test::barrett(), a, 1);
  EXPECT_EQ(j["by_object"].size(), 2u);
  EXPECT_EQ(j["by_object"][0]["grasps"].get<int>() + j["by_object"][1]["grasps"].get<int>(), 4);
  std::ifstream csv(j["csv"].get<std::string>());
  int lines = 0;
  for (std::string l; std::getline(csv, l);) ++lines;
  EXPECT_EQ(lines, 5) << "the CSV the summary names: a header and a row per grasp";
}

TEST(PlannerBenchmark, SameRunsAtOneAndTwoThreadsAndSummaryCountsThem) {
  PlannerBenchmarkSpec spec;
  spec.repeats = 2;
  spec.max_evaluations = 80;
  spec.algorithms = {"LN_BOBYQA", "RANDOM"};
  spec.warm_algorithms = {"LN_BOBYQA"};
  spec.warm_max_evaluations = 40;
  spec.reference_max_evaluations = 120;
  spec.reference_starts = 2;
  spec.problems = {{"cylinder", "cylinder", "", 0, Vec3::UnitX(), 0, false, "", 1, 0}};
  const std::string meshes = temp_file("meshes");
  const auto a = run_planner_benchmark(spec, test::barrett(), test::catalog(), meshes, quiet(1));
  const auto b = run_planner_benchmark(spec, test::barrett(), test::catalog(), meshes, quiet(2));
  ASSERT_TRUE(a.problems[0].stable.has_value());
  ASSERT_EQ(a.runs.size(), 2u * 2 + 2u);  // cold: 2 algorithms x 2 repeats; warm: 1 x 2
  for (std::size_t i = 0; i < a.runs.size(); ++i) {
    EXPECT_EQ(a.runs[i].algorithm, b.runs[i].algorithm);
    EXPECT_EQ(a.runs[i].start.evaluations, b.runs[i].start.evaluations);
    EXPECT_EQ(a.runs[i].best_epsilon, b.runs[i].best_epsilon);
    EXPECT_LE(a.runs[i].start.evaluations, a.runs[i].mode == "cold" ? spec.max_evaluations : spec.warm_max_evaluations);
  }
  ASSERT_EQ(a.summary.size(), 3u);
  for (const auto& s : a.summary) {
    EXPECT_EQ(s.runs, 2);
    EXPECT_GE(s.max_best_epsilon, s.median_best_epsilon);
  }
  const json j = write_planner_benchmark_files(temp_file("bench"), "spec.yaml", spec, a);
  EXPECT_EQ(j["summary"].size(), 3u);
  EXPECT_EQ(j["problems"][0]["triangles"], a.problems[0].triangles);
}

// A tiny version of the shipped approach-sphere spec: its curves are monotone step functions
// over every run, bracketed by their interval, and end at the runs' own success counts.
TEST(PlannerBenchmark, ApproachSphereCurvesCountEveryRunAndNeverFall) {
  PlannerBenchmarkSpec spec =
      load_planner_benchmark_spec(std::string(TG_SOURCE_DIR) + "/problems/planning/convergence_sphere.yaml");
  ASSERT_EQ(spec.cold_space, planning::SpaceKind::approach_sphere);
  ASSERT_EQ(spec.curve_targets.size(), 2);
  spec.repeats = 3;
  spec.max_evaluations = 60;
  spec.algorithms = {"LN_BOBYQA", "SA", "RANDOM"};
  spec.problems.resize(2);
  const auto res = run_planner_benchmark(spec, test::barrett(), test::catalog(), temp_file("meshes"), quiet(2));
  ASSERT_EQ(res.runs.size(), 2u * 3 * 3);
  std::map<std::tuple<std::string, std::string, double>, std::vector<PlannerBenchmarkCurvePoint>> curves;
  for (const auto& c : res.curves) curves[{c.problem, c.algorithm, c.target}].push_back(c);
  ASSERT_EQ(curves.size(), 2u * 3 * 2);
  for (const auto& [key, pts] : curves) {
    const auto& [problem, algorithm, target] = key;
    EXPECT_EQ(pts.front().evaluations, 1);
    EXPECT_EQ(pts.back().evaluations, spec.max_evaluations);
    for (std::size_t i = 0; i < pts.size(); ++i) {
      EXPECT_EQ(pts[i].runs, spec.repeats);
      EXPECT_LE(pts[i].lower, pts[i].success_rate);
      EXPECT_GE(pts[i].upper, pts[i].success_rate);
      if (i == 0) continue;
      EXPECT_GT(pts[i].evaluations, pts[i - 1].evaluations);
      EXPECT_GE(pts[i].successes, pts[i - 1].successes) << problem << ' ' << algorithm;
    }
    // At the budget: the runs whose best epsilon reached the target, and at the run's own
    // target the planner's first-target count says the same.
    int reached = 0, first_target = 0;
    for (const auto& r : res.runs) {
      if (spec.problems[r.problem].name != problem || r.algorithm != algorithm) continue;
      reached += r.best_epsilon >= target;
      first_target += r.start.first_target_evaluation > 0;
    }
    EXPECT_EQ(pts.back().successes, reached) << problem << ' ' << algorithm << ' ' << target;
    if (target == spec.target) {
      EXPECT_EQ(pts.back().successes, first_target);
    }
  }
  const std::string out = temp_file("bench_sphere");
  write_planner_benchmark_files(out, "spec.yaml", spec, res);
  std::ifstream csv(out + "/curves.csv");
  std::size_t lines = 0;
  for (std::string l; std::getline(csv, l);) ++lines;
  EXPECT_EQ(lines, res.curves.size() + 1);
}

TEST(PlannerBenchmark, SpecErrorsNameTheFileAndField) {
  const std::string p = temp_file("bench_bad.yaml");
  std::ofstream(p) << "algorithms: [LN_BOBYQA, NO_SUCH]\nproblems: [{name: c, object: cylinder}]\n";
  const std::string m = message_of([&] { load_planner_benchmark_spec(p); });
  EXPECT_NE(m.find(p), std::string::npos) << m;
  EXPECT_NE(m.find("NO_SUCH"), std::string::npos) << m;
  std::ofstream(p) << "algorithms: [SA]\nproblems: [{name: c, family: no_such_family}]\n";
  const std::string f = message_of([&] { load_planner_benchmark_spec(p); });
  EXPECT_NE(f.find("problems[0].family"), std::string::npos) << f;
  EXPECT_NE(f.find("no_such_family"), std::string::npos) << f;
  EXPECT_EQ(load_planner_benchmark_spec(std::string(TG_SOURCE_DIR) + "/problems/planning/convergence.yaml")
                .problems.empty(),
            false);
}

// A hand without a spread DOF (the parallel-jaw gripper) runs the experiments that only
// sample the spread; asking it for a spread names the missing role.
TEST(ParallelJaw, RunsLiftVsQualityAndPatchesAndRefusesASpread) {
  const auto gripper = hand::HandModel::load(std::string(TG_SOURCE_DIR) + "/models/hands/parallel_jaw");
  LiftVsQualitySpec lvq;
  lvq.objects = {"cylinder"};
  lvq.grasps = 2;
  const auto r = run_lift_vs_quality(lvq, gripper, test::catalog(), quiet(1));
  ASSERT_EQ(r.samples.size(), 2u);
  for (const auto& s : r.samples) {
    EXPECT_EQ(s.spread, 0.0);
    EXPECT_GT(s.contacts, 0u);
  }
  PatchesExperimentSpec p = small_patches_spec();
  p.trials = 1;
  p.approach.direction = Vec3::UnitZ();  // from above: the jaws close across the cylinder
  EXPECT_EQ(run_patches_experiment(p, gripper, test::catalog(), quiet(1)).trials.size(), 1u);
  p.approach.spread = 0.3;
  const std::string m = message_of([&] { run_patches_experiment(p, gripper, test::catalog(), quiet(1)); });
  EXPECT_NE(m.find("spread"), std::string::npos) << m;
  EXPECT_NE(m.find("parallel_jaw"), std::string::npos) << m;
}

TEST(LiftBatch, SpecRunsAreSeededPerRunAndGiveTheSameScoresAtOneAndTwoProcesses) {
  const std::string p = temp_file("batch.yaml");
  std::ofstream(p) << "hand: " << TG_SOURCE_DIR << "/models/hands/barrett_bh8_280\nseed: 5\n"
                   << "runs:\n  - {object: cylinder, approach_dir: [1, 0, 0]}\n"
                   << "  - {object: box, approach_dir: [0.70710678118, 0.70710678118, 0], mu: 0.5, seed: 11}\n";
  const LiftBatchSpec spec = load_lift_batch_spec(p, test::catalog());
  ASSERT_EQ(spec.runs.size(), 2u);
  EXPECT_EQ(spec.runs[0].options.seed, 5u);  // seed + index
  EXPECT_EQ(spec.runs[1].options.seed, 11u);
  EXPECT_TRUE(spec.runs[1].mu_given);
  // Directions keep every digit (no text round trip).
  EXPECT_EQ(spec.runs[1].grasp.approach_dir->x(), 0.70710678118);
  const auto a = run_lift_batch(spec, test::barrett(), p, quiet(1));
  const auto b = run_lift_batch(spec, test::barrett(), p, quiet(2));
  double sum = 0;
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_TRUE(a.items[i].executed);
    EXPECT_EQ(a.items[i].lift.score, b.items[i].lift.score);
    EXPECT_EQ(a.items[i].lift.peak_slip_distance, b.items[i].lift.peak_slip_distance);
    sum += a.items[i].lift.score;
  }
  EXPECT_EQ(a.items[0].options.mu, a.items[0].friction);  // no mu: the catalog's friction
  EXPECT_EQ(a.items[1].options.mu, 0.5);
  EXPECT_DOUBLE_EQ(a.mean_score, sum / 2);
  const json j = lift_batch_json(a, test::barrett().name, p, 1);
  EXPECT_EQ(j["runs"].size(), 2u);
  EXPECT_EQ(j["runs"][1]["options"]["seed"], 11);

  // With a checkpoint: each lift committed, a partial line redone, committed lifts reused.
  const std::string checkpoint = temp_file("batch.jsonl");
  std::filesystem::remove(checkpoint);
  const auto c = run_lift_batch(spec, test::barrett(), p, quiet(2), checkpoint);
  std::vector<std::string> lines;
  {
    std::ifstream in(checkpoint);
    for (std::string l; std::getline(in, l);) lines.push_back(l);
  }
  ASSERT_EQ(lines.size(), 3u);  // the settings, two lifts
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(c.items[i].lift.score, a.items[i].lift.score);
    EXPECT_EQ(c.items[i].lift.peak_slip_distance, a.items[i].lift.peak_slip_distance);
  }
  json kept = json::parse(lines[1]);
  const std::size_t kept_index = kept["index"];
  kept["lift"]["score"] = 0.25;  // no lift scores 0.25: it shows the line was reused
  std::ofstream(checkpoint, std::ios::trunc) << lines[0] << "\n" << kept.dump() << "\n" << lines[2].substr(0, 30);
  const auto d = run_lift_batch(spec, test::barrett(), p, quiet(1), checkpoint);
  EXPECT_EQ(d.items[kept_index].lift.score, 0.25);
  EXPECT_EQ(d.items[1 - kept_index].lift.score, a.items[1 - kept_index].lift.score);  // redone
  EXPECT_EQ(d.items[1 - kept_index].lift.peak_slip_distance, a.items[1 - kept_index].lift.peak_slip_distance);
  LiftBatchSpec other = spec;
  other.runs[0].options.mu = 0.3;
  EXPECT_THROW(run_lift_batch(other, test::barrett(), p, quiet(1), checkpoint), Error);
}

}  // namespace
}  // namespace tg::experiments

namespace tg::experiments {
namespace {

// Every problem file shipped under problems/ loads with its reader (a new file must be
// added here, so that none goes stale when a format changes).
TEST(ShippedProblems, EveryFileLoads) {
  const std::filesystem::path root = std::filesystem::path(TG_SOURCE_DIR) / "problems";
  const std::string catalog = std::string(TG_SOURCE_DIR) + "/models/objects/objects.yaml";
  const std::map<std::string, std::function<void(const std::string&)>> readers = {
      {"generalization/experience.yaml", [](const std::string& p) { experience::load_experience_spec(p); }},
      {"generalization/objects.yaml", [](const std::string& p) { geometry::load_object_catalog(p); }},
      {"generalization/pipeline.yaml", [](const std::string& p) { load_closed_loop_spec(p); }},
      {"paper/experience.yaml", [](const std::string& p) { experience::load_experience_spec(p); }},
      {"paper/patches.yaml", [](const std::string& p) { load_patches_experiment_spec(p); }},
      {"paper/pipeline.yaml", [](const std::string& p) { load_closed_loop_spec(p); }},
      {"paper/simulation.yaml", [](const std::string& p) { load_adjust_experiment_spec(p); }},
      {"physics/lift_fidelity.yaml", [&](const std::string& p) { load_lift_batch_spec(p, catalog); }},
      {"physics/lift_drops.yaml", [&](const std::string& p) { load_lift_batch_spec(p, catalog); }},
      {"physics/lift_crosscheck.yaml", [&](const std::string& p) { load_lift_batch_spec(p, catalog); }},
      {"planning/convergence.yaml", [](const std::string& p) { load_planner_benchmark_spec(p); }},
      {"planning/convergence_eps03.yaml", [](const std::string& p) { load_planner_benchmark_spec(p); }},
      {"planning/convergence_hard.yaml", [](const std::string& p) { load_planner_benchmark_spec(p); }},
      {"planning/convergence_sphere.yaml", [](const std::string& p) { load_planner_benchmark_spec(p); }},
      {"stability/dataset.yaml", [](const std::string& p) { load_dataset_spec(p); }},
  };
  std::set<std::string> found;
  for (const auto& e : std::filesystem::recursive_directory_iterator(root))
    if (e.path().extension() == ".yaml") found.insert(std::filesystem::relative(e.path(), root).string());
  std::set<std::string> known;
  for (const auto& [name, read] : readers) known.insert(name);
  EXPECT_EQ(found, known);
  for (const auto& [name, read] : readers) EXPECT_NO_THROW(read((root / name).string())) << name;
  EXPECT_NO_THROW(load_lift_batch_spec(std::string(TG_SOURCE_DIR) + "/tests/physics/lift_batch_example.yaml", catalog));
}

}  // namespace
}  // namespace tg::experiments
