// `tactigrasp dataset generate`: the grasp-stability dataset (SQLite).
// `tactigrasp stability train | eval | predict`: the bag-of-words classifier (SVM or boosted trees).
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <sstream>

#include "cli/commands.hpp"
#include "cli/grasp_options.hpp"
#include "tactigrasp/core/data_dir.hpp"
#include "tactigrasp/core/error.hpp"
#include "tactigrasp/core/file.hpp"
#include "tactigrasp/geometry/surface_fit.hpp"
#include "tactigrasp/experiments/dataset.hpp"
#include "tactigrasp/learning/stability.hpp"
#include "tactigrasp/learning/store.hpp"
#include "tactigrasp/sim/grasp_quality.hpp"
#include "tactigrasp/quality/quality.hpp"
#include "tactigrasp/sim/tactile.hpp"

namespace tg::cli {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;

json interval_json(const learning::Interval& i) { return json::array({i.low, i.high}); }

// The paper's prior: its planner-made test grasps were 48 % stable (Table 2).
constexpr double kPaperStableShare = 0.48;

// The operating point and how it was chosen (what train_stability_model does).
json operating_point_json(double threshold, learning::ThresholdCriterion criterion) {
  std::string chosen =
      "fixed at 0 (the classifier's sign), not tuned; the SVM's C, gamma and negative weight were chosen by k-fold "
      "cross-validation on a stratified subsample of the training split (folds by object for an object split): "
      "best CV accuracy with CV false-positive rate <= grid_search.max_false_positive_rate (in the model's "
      "report.json). The test split is used for no choice.";
  if (criterion != learning::ThresholdCriterion::sign)
    chosen = std::string("chosen on the training split's objects, never the test split: every training grasp scored "
                         "by a model trained on the other folds of an object-disjoint split of the training objects, "
                         "the threshold the best accuracy on these scores under criterion '") +
             learning::to_string(criterion) + "' (see the model's report.json: threshold)";
  return {{"decision_value_threshold", threshold}, {"criterion", learning::to_string(criterion)}, {"chosen", chosen}};
}

// `w`: the stable share the re-weighted figures assume.
json confusion_json(const learning::Confusion& c, const learning::RocAuc& auc, double w) {
  const double fpr = c.false_positive_rate(), fnr = c.false_negative_rate();
  const learning::Interval fpr_i = learning::wilson_interval(c.fp, c.negatives());
  const learning::Interval fnr_i = learning::wilson_interval(c.fn, c.positives());
  auto scaled = [](const learning::Interval& i, double k) { return learning::Interval{k * i.low, k * i.high}; };
  return {{"grasps", c.total()},
          {"accuracy", c.accuracy()},
          {"false_positive_rate", fpr},
          {"false_negative_rate", fnr},
          {"confusion", {{"true_stable", {{"predicted_stable", c.tp}, {"predicted_unstable", c.fn}}},
                         {"true_unstable", {{"predicted_stable", c.fp}, {"predicted_unstable", c.tn}}}}},
          {"stable_share", c.stable_share()},
          {"balanced_accuracy", c.weighted_accuracy(0.5)},
          {"roc_auc", auc.defined() ? json(auc.value) : json(nullptr)},
          {"false_positives_of_all", c.false_positives_of_all()},
          {"false_negatives_of_all", c.false_negatives_of_all()},
          {"interval_95",
           {{"accuracy", interval_json(learning::wilson_interval(c.tp + c.tn, c.total()))},
            {"balanced_accuracy", interval_json(c.weighted_accuracy_interval(0.5))},
            {"roc_auc", auc.defined() ? interval_json(auc.interval) : json(nullptr)},
            {"false_positive_rate", interval_json(fpr_i)},
            {"false_negative_rate", interval_json(fnr_i)},
            {"false_positives_of_all", interval_json(learning::wilson_interval(c.fp, c.total()))},
            {"false_negatives_of_all", interval_json(learning::wilson_interval(c.fn, c.total()))}}},
          {"reweighted",
           {{"stable_share", w},
            {"accuracy", c.weighted_accuracy(w)},
            {"false_positives_of_all", (1 - w) * fpr},
            {"false_negatives_of_all", w * fnr},
            {"interval_95",
             {{"accuracy", interval_json(c.weighted_accuracy_interval(w))},
              {"false_positives_of_all", interval_json(scaled(fpr_i, 1 - w))},
              {"false_negatives_of_all", interval_json(scaled(fnr_i, w))}}}}}};
}

void check_stable_share(double w) {
  if (!(w > 0 && w < 1)) throw Error("--stable-share: expected a share in (0, 1), got " + std::to_string(w));
}

json metrics_json(const learning::Metrics& m, double w, const json& operating_point) {
  auto auc_of = [&m](const std::string& name) {
    const auto it = m.per_family_auc.find(name);
    return it == m.per_family_auc.end() ? learning::RocAuc{} : it->second;
  };
  json j = confusion_json(m.overall, m.overall_auc, w);
  json fam = json::object();
  for (const auto& [name, c] : m.per_family) fam[name] = confusion_json(c, auc_of(name), w);
  j["per_family"] = fam;
  j["operating_point"] = operating_point;
  j["interval_methods"] = {
      {"proportions", "Wilson score (accuracy, FPR, FNR, FP/all, FN/all; re-weighted FP/all and FN/all: the "
                      "scaled FPR and FNR intervals)"},
      {"balanced_and_reweighted_accuracy", "normal approximation over the independent TPR and TNR"},
      {"roc_auc", "Hanley & McNeil (1982)"},
      {"level", 0.95}};
  return j;
}

// ---- dataset generate ------------------------------------------------------------------

struct GenerateArgs {
  std::string spec, out, hand = kDefaultHand.path();
  std::vector<std::string> sets;
  std::optional<std::uint64_t> seed;
  std::vector<std::string> objects;
  int threads = 0;
  bool quiet = false;
};

void run_generate(const GenerateArgs& a) {
  experiments::DatasetSpec spec = experiments::load_dataset_spec(a.spec, a.sets);
  if (a.seed) spec.seed = *a.seed;
  for (const auto& f : a.objects)
    if (!fs::is_regular_file(f)) throw Error("--objects: " + f + ": no such mesh file");
  const hand::HandModel hand = hand::HandModel::load(a.hand);
  if (!a.out.empty() && fs::path(a.out).has_parent_path()) fs::create_directories(fs::path(a.out).parent_path());
  experiments::GenerateOptions o;
  o.out = a.out;
  o.extra_files = a.objects;
  o.hand_name = hand.name;
  o.threads = a.threads;
  o.progress = !a.quiet;
  o.ranks = Ranks::of_job();
  const experiments::GenerateSummary s = experiments::generate_dataset(spec, hand, o);
  if (!o.ranks.root()) return;
  json j = {{"file", a.out},
            {"objects", s.objects},
            {"objects_resumed", s.objects_resumed},
            {"objects_generated", s.objects_generated},
            {"grasps", s.grasps},
            {"stable", s.stable},
            {"attempts", s.attempts},
            {"rejected_fewer_pads", s.rejected_pads},
            {"rejected_autograsp", s.rejected_failed},
            {"seconds", s.seconds},
            {"attempt_seconds_per_attempt", s.attempts ? s.grasp_seconds / s.attempts : 0.0}};
  for (const auto& [name, sampler] : {std::pair{"random", &s.random}, std::pair{"planned", &s.planned}})
    j["samplers"][name] = {{"attempts", sampler->attempts},
                           {"grasps", sampler->grasps},
                           {"stable", sampler->stable},
                           {"seconds", sampler->seconds}};
  j["plan_seconds"] = s.plan_seconds;
  std::cout << j.dump(2) << "\n";
}

// ---- stability train -------------------------------------------------------------------

struct TrainArgs {
  std::string data, out, split = "object";
  std::uint64_t seed = 1;
  std::size_t grid_samples = 6000;
  int folds = 5;
  double max_fpr = 0.086;
  std::size_t train_samples = 0;
  std::string feature = "bag_of_words", classifier = "svm", threshold = "sign", tree_method = "hist";
  std::string hand = kDefaultHand.path();
  double threshold_max = 0.086;
  int threshold_folds = 5;
  bool proprio = false;
  learning::GbtParams gbt;
  bool no_standardize = false;
  bool all = false;
  double stable_share = kPaperStableShare;
};

json report_json(const learning::TrainReport& r, const learning::TrainOptions& o, const std::string& data,
                 double stable_share) {
  json grid = json::array();
  for (const auto& g : r.grid.grid)
    grid.push_back({{"C", g.C}, {"gamma", g.gamma}, {"negative_weight", g.negative_weight}, {"cv_accuracy", g.accuracy}, {"cv_false_positive_rate", g.false_positive_rate}});
  json j = {{"data", data},
            {"split", {{"kind", learning::to_string(o.split)}, {"test_fraction", o.test_fraction}, {"seed", o.seed},
                       {"use_all", o.use_all}}},
            {"train", {{"grasps", r.train_grasps}, {"stable", r.train_stable}, {"objects", r.train_objects}}},
            {"test", {{"grasps", r.test_grasps}, {"stable", r.test_stable}, {"objects", r.test_objects}}},
            {"dictionary", {{"k", o.dictionary.k}, {"sigma", o.dictionary.sigma}, {"seed", o.dictionary.seed},
                            {"points", r.dictionary_points}, {"iterations", r.kmeans.iterations},
                            {"converged", r.kmeans.converged}, {"inertia", r.kmeans.inertia}}},
            {"features", {{"kind", learning::to_string(o.feature)}, {"proprioception", !o.proprioception.empty()},
                          {"standardized", o.standardize}}},
            {"classifier", learning::to_string(o.classifier)},
            {"seconds", {{"dictionary", r.seconds_dictionary}, {"grid_search", r.seconds_grid}, {"train", r.seconds_train},
                         {"threshold", r.seconds_threshold}}}};
  if (o.classifier == learning::ClassifierKind::svm) {
    j["svm"] = {{"kernel", "rbf"}, {"C", r.grid.best.C}, {"gamma", r.grid.best.gamma},
                {"negative_weight", r.grid.best.negative_weight},
                {"support_vectors", r.support_vectors}, {"trained_on", r.final_samples}};
    j["grid_search"] = {{"folds", o.grid.folds}, {"folds_by", o.split == learning::SplitKind::object ? "object" : "grasp"},
                        {"samples", r.grid.samples}, {"max_false_positive_rate", o.grid.max_false_positive_rate},
                        {"best_cv_accuracy", r.grid.best_accuracy}, {"grid", grid}};
  } else {
    j["gbt"] = {{"trees", r.trees}, {"max_depth", o.gbt.max_depth}, {"learning_rate", o.gbt.learning_rate},
                {"min_child_weight", o.gbt.min_child_weight}, {"lambda", o.gbt.lambda},
                {"subsample", o.gbt.subsample}, {"colsample", o.gbt.colsample},
                {"negative_weight", o.gbt.negative_weight}, {"method", learning::to_string(o.gbt.method)},
                {"seed", o.seed}, {"trained_on", r.final_samples}};
  }
  const json op = operating_point_json(r.threshold, o.threshold.criterion);
  j["threshold"] = {{"value", r.threshold}, {"criterion", learning::to_string(o.threshold.criterion)},
                    {"max_rate", o.threshold.max_rate}, {"folds", o.threshold.folds}, {"fold_seed", o.seed + 2},
                    {"chosen", op.at("chosen")}};
  if (o.threshold.criterion != learning::ThresholdCriterion::sign)
    j["threshold"]["validation_metrics"] = metrics_json(r.validation_metrics, stable_share, op);
  j["train_metrics"] = metrics_json(r.train_metrics, stable_share, op);
  if (r.test_grasps) j["test_metrics"] = metrics_json(r.test_metrics, stable_share, op);
  return j;
}

void run_train(const TrainArgs& a) {
  learning::TrainOptions o;
  o.split = learning::split_kind_from_string(a.split);
  o.seed = a.seed;
  o.dictionary.seed = a.seed;
  o.grid.seed = a.seed;
  o.grid.max_samples = a.grid_samples;
  o.grid.folds = a.folds;
  o.grid.max_false_positive_rate = a.max_fpr;
  o.grid.show_progress = true;
  o.show_progress = true;
  o.use_all = a.all;
  o.max_train_samples = a.train_samples;
  o.feature = learning::feature_kind_from_string(a.feature);
  o.classifier = learning::classifier_kind_from_string(a.classifier);
  o.gbt = a.gbt;
  o.gbt.method = learning::tree_method_from_string(a.tree_method);
  o.threshold.criterion = learning::threshold_criterion_from_string(a.threshold);
  o.threshold.max_rate = a.threshold_max;
  o.threshold.folds = a.threshold_folds;
  o.standardize = !a.no_standardize;
  o.validate();
  check_stable_share(a.stable_share);
  const learning::GraspStore store(a.data, false);
  const auto grasps = store.grasps();
  if (grasps.empty()) throw Error(a.data + ": the dataset holds no grasps");
  const auto meta = store.metadata();
  if (a.proprio) {
    const hand::HandModel hand = hand::HandModel::load(a.hand);
    if (meta.count("hand") && meta.at("hand") != hand.name)
      throw Error("--hand: " + a.data + " was generated with hand '" + meta.at("hand") + "', not '" + hand.name + "'");
    o.proprioception = learning::finger_joints(hand);
    if (o.proprioception.empty()) throw Error("--proprio: hand '" + hand.name + "' has no closing DOF");
  }
  std::fprintf(stderr, "training on %s: %zu grasps\n", a.data.c_str(), grasps.size());
  learning::TrainReport r;
  learning::StabilityModel m = learning::train_stability_model(grasps, o, r);
  if (meta.count("hand")) m.hand = meta.at("hand");
  m.save(a.out);
  const json j = report_json(r, o, a.data, a.stable_share);
  const std::string path = (fs::path(a.out) / "report.json").string();
  write_file(path, j.dump(2) + "\n");
  std::cout << j.dump(2) << "\n";
}

// ---- stability eval --------------------------------------------------------------------

struct EvalArgs {
  std::string model = kDefaultStabilityModel.path(), data, subset = "test", plot, predictions;
  double stable_share = kPaperStableShare;
  bool json_out = false;
};

void run_eval(const EvalArgs& a) {
  check_stable_share(a.stable_share);
  const learning::StabilityModel m = learning::StabilityModel::load(a.model);
  const learning::GraspStore store(a.data, false);
  std::vector<learning::GraspRecord> grasps = store.grasps();
  if (a.subset != "all" && a.subset != "test" && a.subset != "train")
    throw Error("--subset: expected test, train or all, got '" + a.subset + "'");
  json split = nullptr;
  if (a.subset != "all") {
    // The split the model was trained with, from its report.
    const std::string rp = (fs::path(a.model) / "report.json").string();
    std::ifstream f(rp);
    if (!f) throw Error(rp + ": no training report, so no split to evaluate on (use --subset all)");
    json report;
    try {
      report = json::parse(f);
      split = report.at("split");
    } catch (const std::exception& e) {
      throw Error(rp + ": " + e.what());
    }
    if (split.value("use_all", false) && a.subset == "test")
      throw Error(rp + ": the model was trained on every grasp; evaluate another dataset with --subset all");
    std::vector<std::string> obj, fam;
    for (const auto& g : grasps) {
      obj.push_back(g.object);
      fam.push_back(g.family);
    }
    const auto test = learning::make_split(learning::split_kind_from_string(split.at("kind").get<std::string>()), obj,
                                           fam, split.at("test_fraction").get<double>(),
                                           split.at("seed").get<std::uint64_t>());
    std::vector<learning::GraspRecord> kept;
    for (std::size_t i = 0; i < grasps.size(); ++i)
      if (test[i] == (a.subset == "test")) kept.push_back(std::move(grasps[i]));
    grasps = std::move(kept);
  }
  if (grasps.empty()) throw Error(a.data + ": no grasps to evaluate");
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<double> dv;
  const learning::Metrics met = learning::evaluate_model(m, grasps, &dv);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!a.predictions.empty()) {
    std::ostringstream f;
    f.precision(17);
    f << "object,family,grasp_index,label,decision_value,predicted,sampler\n";
    for (std::size_t i = 0; i < grasps.size(); ++i)
      f << grasps[i].object << ',' << grasps[i].family << ',' << grasps[i].grasp_index << ',' << grasps[i].label << ','
        << dv[i] << ',' << (dv[i] > m.threshold ? 1 : -1) << ',' << learning::to_string(grasps[i].sampler) << '\n';
    write_file(a.predictions, f.str());
  }
  // The criterion from the training report, when there is one.
  learning::ThresholdCriterion criterion = learning::ThresholdCriterion::sign;
  {
    std::ifstream f(fs::path(a.model) / "report.json");
    if (f) {
      const json report = json::parse(f, nullptr, false);
      if (report.is_object() && report.contains("threshold"))
        criterion = learning::threshold_criterion_from_string(report["threshold"].value("criterion", "sign"));
    }
  }
  json j = metrics_json(met, a.stable_share, operating_point_json(m.threshold, criterion));
  j["model"] = a.model;
  j["data"] = a.data;
  j["subset"] = a.subset;
  j["split"] = split;
  j["seconds_per_prediction"] = seconds / static_cast<double>(grasps.size());
  if (!a.plot.empty()) {
    const std::string tmp = a.plot + ".json";
    write_file(tmp, j.dump());
    const ScriptRun plot = run_plot_script("plot_stability.py", {tmp, a.plot});
    if (!plot.ok) std::fprintf(stderr, "warning: the plot failed (%s)\n", plot.command.c_str());
    fs::remove(tmp);
    j["plot"] = a.plot;
  }
  if (a.json_out) {
    std::cout << j.dump(2) << "\n";
    return;
  }
  const double w = a.stable_share;
  std::printf("%-12s %7s %7s %9s %9s %6s %7s %7s %7s %7s | %9s %7s\n", "family", "grasps", "stable", "accuracy",
              "balanced", "AUC", "FP/all", "FP/neg", "FN/all", "FN/pos", "accuracy", "FP/all");
  auto row = [w](const std::string& n, const learning::Confusion& c, const learning::RocAuc& auc) {
    char auc_s[16] = "-";
    if (auc.defined()) std::snprintf(auc_s, sizeof auc_s, "%.3f", auc.value);
    std::printf("%-12s %7zu %6.1f%% %8.1f%% %8.1f%% %6s %6.1f%% %6.1f%% %6.1f%% %6.1f%% | %8.1f%% %6.1f%%\n", n.c_str(),
                c.total(), 100 * c.stable_share(), 100 * c.accuracy(), 100 * c.weighted_accuracy(0.5), auc_s,
                100 * c.false_positives_of_all(), 100 * c.false_positive_rate(), 100 * c.false_negatives_of_all(),
                100 * c.false_negative_rate(), 100 * c.weighted_accuracy(w), 100 * (1 - w) * c.false_positive_rate());
  };
  for (const auto& [n, c] : met.per_family) row(n, c, met.per_family_auc.at(n));
  row("all", met.overall, met.overall_auc);
  const learning::Confusion& c = met.overall;
  auto pct = [](const learning::Interval& i) {
    char b[40];
    std::snprintf(b, sizeof b, "%.1f-%.1f %%", 100 * i.low, 100 * i.high);
    return std::string(b);
  };
  std::printf("right of |: re-weighted to %.0f %% stable. Threshold: decision value > %.6g (%s).\n", 100 * w,
              m.threshold, learning::to_string(criterion));
  char auc_i[40] = "-";
  if (met.overall_auc.defined())
    std::snprintf(auc_i, sizeof auc_i, "%.3f-%.3f", met.overall_auc.interval.low, met.overall_auc.interval.high);
  std::printf("95 %% intervals (all): accuracy %s, balanced %s, AUC %s, FP/all %s, FP/neg %s, FN/all %s, FN/pos %s\n",
              pct(learning::wilson_interval(c.tp + c.tn, c.total())).c_str(), pct(c.weighted_accuracy_interval(0.5)).c_str(),
              auc_i,
              pct(learning::wilson_interval(c.fp, c.total())).c_str(),
              pct(learning::wilson_interval(c.fp, c.negatives())).c_str(),
              pct(learning::wilson_interval(c.fn, c.total())).c_str(),
              pct(learning::wilson_interval(c.fn, c.positives())).c_str());
}

// ---- stability predict -----------------------------------------------------------------

struct PredictArgs {
  std::string model = kDefaultStabilityModel.path();
  GraspArgs grasp;
  int repeat = 1;
  bool json_out = false;
};

void run_predict(const PredictArgs& a) {
  const learning::StabilityModel m = learning::StabilityModel::load(a.model);
  const GraspRun e = execute_grasp(a.grasp);
  const auto& h = e.scene.hand();
  m.check_hand(h);
  const auto& obj = e.scene.object();
  const sim::TactileOptions topt;
  const sim::TactileSensor sensor(h, topt);
  const geometry::SurfaceIndex index(obj.mesh, topt.soft.fit.radius);
  // Timed over `repeat` runs each: the tactile simulation and feature + SVM.
  const int n = std::max(1, a.repeat);
  auto t0 = std::chrono::steady_clock::now();
  sim::TactileReading t;
  for (int i = 0; i < n; ++i) t = sim::read_tactile(sensor, index, e.scene.object_pose(), e.result);
  const double tactile_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() / n;
  t0 = std::chrono::steady_clock::now();
  learning::StabilityPrediction p;
  for (int i = 0; i < n; ++i) p = m.predict(t.contacts, e.result.joints);
  const double predict_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() / n;
  json pads = json::object();
  for (int k = 0; k < static_cast<int>(h.pads.size()); ++k) pads[h.pads[k].name] = t.frame.pad_total(h, k);
  json j = {{"object", obj.info.name},
            {"autograsp", sim::status_name(e.result.status)},
            {"stable", p.stable},
            {"decision_value", p.decision_value},
            {"pads_in_contact", t.pads_in_contact},
            {"tactile_contacts", t.contacts.size()},
            {"pad_forces", pads},
            {"tactile_frame", t.frame.forces},
            {"seconds", {{"tactile", tactile_s}, {"feature_and_svm", predict_s}, {"repeat", n}}}};
  if (a.json_out) {
    std::cout << j.dump(2) << "\n";
    return;
  }
  std::printf("%s: %s (decision value %.4f, %d pads, %zu tactile contacts)\n", obj.info.name.c_str(),
              p.stable ? "stable" : "unstable", p.decision_value, t.pads_in_contact, t.contacts.size());
}

}  // namespace

void add_stability_commands(CLI::App& app) {
  auto* dataset = app.add_subcommand("dataset", "Grasp-stability datasets");
  dataset->require_subcommand(1);
  auto ga = std::make_shared<GenerateArgs>();
  auto* gen = dataset->add_subcommand("generate", "Generate (or resume) a grasp-stability dataset in SQLite");
  gen->add_option("--spec", ga->spec, "Dataset spec YAML (problems/stability/dataset.yaml)")->required();
  add_set_option(*gen, ga->sets, "dataset-spec");
  gen->add_option("--out", ga->out, "SQLite file; an existing one of the same spec is resumed")->required();
  gen->add_option("--seed", ga->seed, "Override the spec's seed");
  gen->add_option("--objects", ga->objects, "Extra mesh files grasped after the families");
  gen->add_option("--hand", ga->hand, "Hand directory")->default_str(kDefaultHand.shown());
  gen->add_option("--threads", ga->threads, "OpenMP threads (0: all)");
  gen->add_flag("--quiet", ga->quiet, "No progress on stderr");
  gen->callback([ga] { run_generate(*ga); });

  auto* stab = app.add_subcommand("stability", "Grasp-stability classifier (bag of words + SVM or boosted trees)");
  stab->require_subcommand(1);
  auto ta = std::make_shared<TrainArgs>();
  auto* train = stab->add_subcommand("train", "Train the dictionary and classifier on a dataset");
  train->add_option("--data", ta->data, "Dataset SQLite file")->required();
  train->add_option("--out", ta->out,
                    "Model folder (dictionary.json, features.json, svm_model.txt or gbt_model.json, report.json)")
      ->required();
  train->add_option("--split", ta->split, "Held-out split: object (no test object in training) or grasp")
      ->capture_default_str();
  train->add_option("--seed", ta->seed, "Seed of split, k-means++ and grid search")->capture_default_str();
  train->add_option("--grid-samples", ta->grid_samples, "Training grasps used by the C/gamma grid search (0: all)")
      ->capture_default_str();
  train->add_option("--train-samples", ta->train_samples,
                    "The final SVM learns from a stratified subsample of N training grasps (0: all; fewer support "
                    "vectors, faster predictions)")
      ->capture_default_str();
  train->add_option("--folds", ta->folds, "Cross-validation folds")->capture_default_str();
  train->add_option("--max-fpr", ta->max_fpr,
                    "Grid search: best CV accuracy among points with CV false-positive rate <= this (default: the "
                    "paper's 8.6 %; 1: plain accuracy)")
      ->capture_default_str();
  train->add_option("--feature", ta->feature,
                    "bag_of_words (the paper's Eqs. 2-4) or bag_of_words_hand (plus joint values and per-pad force "
                    "shares and activated cells)")
      ->capture_default_str();
  train->add_flag("--proprio", ta->proprio,
                  "Append the proprioceptive features: joint values and per finger breakaway, stall and the last "
                  "joint's torque at rest (from the joint values and --hand's coupling)");
  train->add_option("--hand", ta->hand, "Hand directory (for --proprio)")->default_str(kDefaultHand.shown());
  train->add_option("--classifier", ta->classifier, "svm (RBF C-SVC, the paper's) or gbt (gradient-boosted trees)")
      ->capture_default_str();
  train->add_option("--trees", ta->gbt.trees, "gbt: boosting rounds")->capture_default_str();
  train->add_option("--depth", ta->gbt.max_depth, "gbt: maximum tree depth")->capture_default_str();
  train->add_option("--learning-rate", ta->gbt.learning_rate, "gbt: shrinkage (eta)")->capture_default_str();
  train->add_option("--min-child-weight", ta->gbt.min_child_weight, "gbt: minimum hessian sum in a leaf")
      ->capture_default_str();
  train->add_option("--subsample", ta->gbt.subsample, "gbt: share of rows per tree")->capture_default_str();
  train->add_option("--colsample", ta->gbt.colsample, "gbt: share of features per tree")->capture_default_str();
  train->add_option("--negative-weight", ta->gbt.negative_weight, "gbt: loss weight of an unstable grasp")
      ->capture_default_str();
  train->add_option("--tree-method", ta->tree_method, "gbt: exact or hist")->capture_default_str();
  train->add_option("--threads", ta->gbt.threads, "gbt: training threads (0: all; the trees do not depend on it)")
      ->capture_default_str();
  train->add_option("--threshold", ta->threshold,
                    "Operating threshold: sign (0), or chosen on object-disjoint out-of-fold scores of the training "
                    "split: accuracy, fp_of_all or fp_of_negatives (best accuracy with that rate <= --threshold-max)")
      ->capture_default_str();
  train->add_option("--threshold-max", ta->threshold_max, "Bound of --threshold's rate (default: the paper's 8.6 %)")
      ->capture_default_str();
  train->add_option("--threshold-folds", ta->threshold_folds, "Object-disjoint folds of the threshold's scores")
      ->capture_default_str();
  train->add_flag("--no-standardize", ta->no_standardize,
                  "Feed the raw features to the SVM (default: zero mean, unit variance per dimension)");
  train->add_flag("--all", ta->all, "Train on every grasp (no held-out set)");
  train->add_option("--stable-share", ta->stable_share,
                    "Stable share the report's re-weighted figures assume (default: the paper's 48 %)")
      ->capture_default_str();
  train->callback([ta] { run_train(*ta); });

  auto ea = std::make_shared<EvalArgs>();
  auto* ev = stab->add_subcommand("eval", "Accuracy, balanced accuracy, ROC AUC, FP and FN rates (of all grasps and of their class), 95 % intervals, re-weighted figures, per family");
  ev->add_option("--model", ea->model, "Model folder")->default_str(kDefaultStabilityModel.shown());
  ev->add_option("--data", ea->data, "Dataset SQLite file")->required();
  ev->add_option("--subset", ea->subset, "test or train (the model's split, from report.json) or all")
      ->capture_default_str();
  ev->add_option("--plot", ea->plot, "Write a per-family bar chart PNG (<data>/scripts/plot_stability.py)");
  ev->add_option("--stable-share", ea->stable_share,
                 "Stable share the re-weighted figures assume (default: the paper's 48 %)")
      ->capture_default_str();
  ev->add_option("--predictions", ea->predictions,
                 "Write every grasp's label, decision value and prediction to this CSV file");
  ev->add_flag("--json", ea->json_out, "JSON on stdout");
  ev->callback([ea] { run_eval(*ea); });

  auto pa = std::make_shared<PredictArgs>();
  auto* pr = stab->add_subcommand("predict", "Execute a grasp, read the pads and predict its stability");
  pr->add_option("--model", pa->model, "Model folder")->default_str(kDefaultStabilityModel.shown());
  add_grasp_options(*pr, pa->grasp);
  pr->add_option("--repeat", pa->repeat, "Time the tactile simulation and the prediction over N runs")
      ->capture_default_str();
  pr->add_flag("--json", pa->json_out, "JSON on stdout");
  pr->callback([pa] { run_predict(*pa); });
}

}  // namespace tg::cli
