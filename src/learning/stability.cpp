#include "tactigrasp/learning/stability.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>

#include "tactigrasp/core/error.hpp"

namespace tg::learning {

namespace fs = std::filesystem;

StabilityPrediction StabilityModel::predict(std::span<const sim::TactileContact> contacts,
                                            const Eigen::VectorXd& joints) const {
  StabilityPrediction p;
  p.feature = stability_feature(dictionary, layout, contacts, joints);
  p.decision_value = svm.decision_value(standardized(p.feature));
  p.stable = p.decision_value > 0;
  return p;
}

Eigen::VectorXd StabilityModel::standardized(const Eigen::VectorXd& raw) const {
  if (feature_mean.size() != raw.size()) return raw;
  return ((raw - feature_mean).array() / feature_scale.array()).matrix();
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
  nlohmann::json fj;
  if (!hand.empty()) fj["hand"] = hand;
  fj["kind"] = to_string(layout.kind);
  fj["joints"] = layout.joints;
  fj["pads"] = layout.pads;
  fj["mean"] = std::vector<double>(feature_mean.data(), feature_mean.data() + feature_mean.size());
  fj["scale"] = std::vector<double>(feature_scale.data(), feature_scale.data() + feature_scale.size());
  const std::string fpath = (fs::path(dir) / "features.json").string();
  std::ofstream ff(fpath);
  ff.precision(17);
  ff << fj.dump(1) << "\n";
  if (!ff) throw Error(fpath + ": cannot write");
  svm.save((fs::path(dir) / "svm_model.txt").string());
}

void StabilityModel::check_hand(const hand::HandModel& h) const {
  if (!hand.empty() && hand != h.name)
    throw Error("the stability model was trained for hand '" + hand + "', not '" + h.name +
                "' (train one on a dataset of this hand: dataset generate, stability train)");
  if (layout.kind == FeatureKind::bag_of_words_hand && layout.joints != h.num_joints())
    throw Error("the stability model's features hold " + std::to_string(layout.joints) + " joint values; hand '" +
                h.name + "' has " + std::to_string(h.num_joints()));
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
  const std::string fpath = (fs::path(dir) / "features.json").string();
  std::ifstream ff(fpath);
  if (!ff) throw Error(fpath + ": cannot read the feature layout");
  try {
    const nlohmann::json j = nlohmann::json::parse(ff);
    m.hand = j.value("hand", std::string());
    m.layout.kind = feature_kind_from_string(j.at("kind").get<std::string>());
    m.layout.joints = j.at("joints").get<int>();
    m.layout.pads = j.at("pads").get<int>();
    if (m.layout.joints < 0 || m.layout.pads < 0) throw Error("'joints' and 'pads' must be >= 0");
    const auto mean = j.at("mean").get<std::vector<double>>();
    const auto scale = j.at("scale").get<std::vector<double>>();
    const auto dim = static_cast<std::size_t>(m.layout.dimension(m.dictionary));
    if (mean.size() != scale.size() || (!mean.empty() && mean.size() != dim))
      throw Error("'mean' and 'scale' need " + std::to_string(dim) + " values each (or none), got " +
                  std::to_string(mean.size()) + " and " + std::to_string(scale.size()));
    for (std::size_t i = 0; i < scale.size(); ++i)
      if (!(scale[i] > 0 && std::isfinite(scale[i]) && std::isfinite(mean[i])))
        throw Error("'scale' must be positive and finite, 'mean' finite (index " + std::to_string(i) + ")");
    m.feature_mean = Eigen::Map<const Eigen::VectorXd>(mean.data(), static_cast<Eigen::Index>(mean.size()));
    m.feature_scale = Eigen::Map<const Eigen::VectorXd>(scale.data(), static_cast<Eigen::Index>(scale.size()));
  } catch (const std::exception& e) {
    throw Error(fpath + ": " + e.what());
  }
  m.svm = SvmClassifier::load((fs::path(dir) / "svm_model.txt").string(), m.layout.dimension(m.dictionary));
  return m;
}

void TrainOptions::validate() const {
  if (!use_all && !(test_fraction > 0 && test_fraction < 1)) throw Error("test fraction must be in (0, 1)");
  dictionary.validate();
  grid.validate();
}

namespace {

// Raw features (before standardisation), one row per grasp.
FeatureMatrix features(const ContactDictionary& d, const FeatureLayout& layout, const std::vector<const GraspRecord*>& g) {
  FeatureMatrix X(static_cast<Eigen::Index>(g.size()), layout.dimension(d));
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < g.size(); ++i)
    X.row(static_cast<Eigen::Index>(i)) = stability_feature(d, layout, g[i]->contacts, g[i]->joints).transpose();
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
  model.layout.kind = options.feature;
  if (options.feature == FeatureKind::bag_of_words_hand) {
    // The hand's sizes from the data: every grasp has the same joints; pads as seen.
    model.layout.joints = static_cast<int>(train_set.front()->joints.size());
    for (const auto* g : train_set) {
      if (g->joints.size() != model.layout.joints)
        throw Error("training data: grasp " + std::to_string(g->grasp_index) + " of " + g->object + " has " +
                    std::to_string(g->joints.size()) + " joint values, others " + std::to_string(model.layout.joints));
      for (const auto& c : g->contacts) model.layout.pads = std::max(model.layout.pads, c.pad + 1);
    }
  }
  FeatureMatrix X = features(model.dictionary, model.layout, train_set);
  if (options.standardize) {
    model.feature_mean = X.colwise().mean().transpose();
    const Eigen::VectorXd sd =
        ((X.rowwise() - model.feature_mean.transpose()).colwise().squaredNorm() / static_cast<double>(X.rows()))
            .cwiseSqrt()
            .transpose();
    // A constant dimension keeps scale 1 (it carries nothing; dividing by ~0 would blow up noise).
    model.feature_scale = sd.unaryExpr([](double v) { return v > 1e-12 ? v : 1.0; });
  }
  auto standardized = [&model](FeatureMatrix F) {
    if (model.feature_mean.size() == F.cols())
      F = (F.rowwise() - model.feature_mean.transpose()).array().rowwise() / model.feature_scale.transpose().array();
    return F;
  };
  X = standardized(std::move(X));
  t = std::chrono::steady_clock::now();
  report.grid = grid_search(X, y_train, options.grid);
  report.seconds_grid = since(t);
  t = std::chrono::steady_clock::now();
  if (options.max_train_samples > 0 && options.max_train_samples < train_set.size()) {
    const auto rows = stratified_subsample(y_train, options.max_train_samples, options.seed + 1);
    FeatureMatrix Xs(static_cast<Eigen::Index>(rows.size()), X.cols());
    std::vector<int> ys;
    for (std::size_t i = 0; i < rows.size(); ++i) {
      Xs.row(static_cast<Eigen::Index>(i)) = X.row(static_cast<Eigen::Index>(rows[i]));
      ys.push_back(y_train[rows[i]]);
    }
    model.svm = SvmClassifier::train(Xs, ys, report.grid.best);
    report.final_samples = rows.size();
  } else {
    model.svm = SvmClassifier::train(X, y_train, report.grid.best);
    report.final_samples = train_set.size();
  }
  report.seconds_train = since(t);
  report.support_vectors = model.svm.num_support_vectors();

  auto metrics = [&](const std::vector<const GraspRecord*>& set, const FeatureMatrix& F) {
    std::vector<int> truth, pred;
    std::vector<std::string> fam;
    std::vector<double> dv;
    for (std::size_t i = 0; i < set.size(); ++i) {
      truth.push_back(set[i]->label);
      dv.push_back(model.svm.decision_value(F.row(static_cast<Eigen::Index>(i)).transpose()));
      pred.push_back(dv.back() > 0 ? 1 : -1);  // SvmClassifier::predict
      fam.push_back(set[i]->family);
    }
    return compute_metrics(truth, pred, fam, dv);
  };
  report.train_metrics = metrics(train_set, X);
  if (!test_set.empty())
    report.test_metrics = metrics(test_set, standardized(features(model.dictionary, model.layout, test_set)));
  return model;
}

Metrics evaluate_model(const StabilityModel& model, const std::vector<GraspRecord>& grasps,
                       std::vector<double>* decision_values) {
  std::vector<int> truth(grasps.size()), pred(grasps.size());
  std::vector<std::string> fam(grasps.size());
  std::vector<double> dv(grasps.size());
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < grasps.size(); ++i) {
    const StabilityPrediction p = model.predict(grasps[i].contacts, grasps[i].joints);
    truth[i] = grasps[i].label;
    pred[i] = p.stable ? 1 : -1;
    fam[i] = grasps[i].family;
    dv[i] = p.decision_value;
  }
  Metrics m = compute_metrics(truth, pred, fam, dv);
  if (decision_values) *decision_values = std::move(dv);
  return m;
}

}  // namespace tg::learning
