#include "tactigrasp/learning/stability.hpp"

#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>

#include "tactigrasp/core/error.hpp"

namespace tg::learning {

namespace fs = std::filesystem;

StabilityPrediction StabilityModel::predict(std::span<const sim::TactileContact> contacts) const {
  StabilityPrediction p;
  p.feature = grasp_feature(dictionary, contacts);
  p.decision_value = svm.decision_value(p.feature);
  p.stable = p.decision_value > 0;
  return p;
}

void StabilityModel::save(const std::string& dir) const {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw Error(dir + ": cannot create directory: " + ec.message());
  nlohmann::json j;
  j["k"] = dictionary.size();
  j["sigma"] = dictionary.sigma;
  j["centres"] = nlohmann::json::array();
  for (const Vec3& c : dictionary.centres) j["centres"].push_back({c.x(), c.y(), c.z()});
  const std::string path = (fs::path(dir) / "dictionary.json").string();
  std::ofstream f(path);
  f.precision(17);
  f << j.dump(1) << "\n";
  if (!f) throw Error(path + ": cannot write");
  svm.save((fs::path(dir) / "svm_model.txt").string());
}

StabilityModel StabilityModel::load(const std::string& dir) {
  const std::string path = (fs::path(dir) / "dictionary.json").string();
  std::ifstream f(path);
  if (!f) throw Error(path + ": cannot read the dictionary (is " + dir + " a model folder?)");
  StabilityModel m;
  try {
    const nlohmann::json j = nlohmann::json::parse(f);
    m.dictionary.sigma = j.at("sigma").get<double>();
    for (const auto& c : j.at("centres")) {
      const auto v = c.get<std::vector<double>>();
      if (v.size() != 3) throw Error("a centre has " + std::to_string(v.size()) + " coordinates, expected 3");
      m.dictionary.centres.emplace_back(v[0], v[1], v[2]);
    }
    if (j.at("k").get<int>() != m.dictionary.size()) throw Error("'k' differs from the number of centres");
  } catch (const std::exception& e) {
    throw Error(path + ": " + e.what());
  }
  if (m.dictionary.centres.empty() || !(m.dictionary.sigma > 0)) throw Error(path + ": empty dictionary or sigma <= 0");
  m.svm = SvmClassifier::load((fs::path(dir) / "svm_model.txt").string(), m.dictionary.size());
  return m;
}

void TrainOptions::validate() const {
  if (!use_all && !(test_fraction > 0 && test_fraction < 1)) throw Error("test fraction must be in (0, 1)");
  dictionary.validate();
  grid.validate();
}

namespace {

FeatureMatrix features(const ContactDictionary& d, const std::vector<const GraspRecord*>& g) {
  FeatureMatrix X(static_cast<Eigen::Index>(g.size()), d.size());
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < g.size(); ++i) X.row(static_cast<Eigen::Index>(i)) = grasp_feature(d, g[i]->contacts).transpose();
  return X;
}

double since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

}  // namespace

StabilityModel train_stability_model(const std::vector<GraspRecord>& grasps, const TrainOptions& options,
                                     TrainReport& report) {
  options.validate();
  std::vector<std::string> object, family;
  for (const auto& g : grasps) {
    object.push_back(g.object);
    family.push_back(g.family);
  }
  const std::vector<bool> test = options.use_all ? std::vector<bool>(grasps.size(), false)
                                                 : make_split(options.split, object, family, options.test_fraction,
                                                              options.seed);
  std::vector<const GraspRecord*> train_set, test_set;
  std::set<std::string> train_objects, test_objects;
  for (std::size_t i = 0; i < grasps.size(); ++i) {
    (test[i] ? test_set : train_set).push_back(&grasps[i]);
    (test[i] ? test_objects : train_objects).insert(grasps[i].object);
  }
  report = {};
  report.train_objects = train_objects.size();
  report.test_objects = test_objects.size();
  std::vector<int> y_train, y_test;
  for (const auto* g : train_set) {
    y_train.push_back(g->label);
    report.train_stable += g->label > 0;
  }
  for (const auto* g : test_set) {
    y_test.push_back(g->label);
    report.test_stable += g->label > 0;
  }
  report.train_grasps = train_set.size();
  report.test_grasps = test_set.size();

  auto t = std::chrono::steady_clock::now();
  std::vector<Vec3> points;
  for (const auto* g : train_set)
    for (const auto& c : g->contacts) points.push_back(c.position);
  report.dictionary_points = points.size();
  report.kmeans = kmeans_pp(points, options.dictionary);
  report.seconds_dictionary = since(t);

  StabilityModel model;
  model.dictionary = report.kmeans.dictionary;
  const FeatureMatrix X = features(model.dictionary, train_set);
  t = std::chrono::steady_clock::now();
  report.grid = grid_search(X, y_train, options.grid);
  report.seconds_grid = since(t);
  t = std::chrono::steady_clock::now();
  model.svm = SvmClassifier::train(X, y_train, report.grid.best);
  report.seconds_train = since(t);
  report.support_vectors = model.svm.num_support_vectors();

  auto metrics = [&](const std::vector<const GraspRecord*>& set, const FeatureMatrix& F) {
    std::vector<int> truth, pred;
    std::vector<std::string> fam;
    for (std::size_t i = 0; i < set.size(); ++i) {
      truth.push_back(set[i]->label);
      pred.push_back(model.svm.predict(F.row(static_cast<Eigen::Index>(i)).transpose()));
      fam.push_back(set[i]->family);
    }
    return compute_metrics(truth, pred, fam);
  };
  report.train_metrics = metrics(train_set, X);
  if (!test_set.empty()) report.test_metrics = metrics(test_set, features(model.dictionary, test_set));
  return model;
}

Metrics evaluate_model(const StabilityModel& model, const std::vector<GraspRecord>& grasps,
                       std::vector<double>* decision_values) {
  std::vector<int> truth(grasps.size()), pred(grasps.size());
  std::vector<std::string> fam(grasps.size());
  std::vector<double> dv(grasps.size());
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < grasps.size(); ++i) {
    const StabilityPrediction p = model.predict(grasps[i].contacts);
    truth[i] = grasps[i].label;
    pred[i] = p.stable ? 1 : -1;
    fam[i] = grasps[i].family;
    dv[i] = p.decision_value;
  }
  if (decision_values) *decision_values = std::move(dv);
  return compute_metrics(truth, pred, fam);
}

}  // namespace tg::learning
