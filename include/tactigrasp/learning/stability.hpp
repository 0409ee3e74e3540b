#pragma once
// The grasp-stability classifier (paper Sec. 3.3): the contact dictionary, the bag-of-words
// feature and an RBF C-SVC, trained on a dataset, saved to and loaded from a folder:
//   DIR/dictionary.json   {"k", "sigma", "centres": [[x, y, z], ...]}  (palm frame, m)
//   DIR/svm_model.txt     libsvm's model file
//   DIR/report.json       training report (written by train; not needed to load)
#include <Eigen/Core>
#include <span>
#include <string>
#include <vector>

#include "tactigrasp/learning/dataset.hpp"
#include "tactigrasp/learning/features.hpp"
#include "tactigrasp/learning/metrics.hpp"
#include "tactigrasp/learning/svm.hpp"

namespace tg::learning {

struct StabilityPrediction {
  bool stable = false;
  double decision_value = 0;  ///< > 0: stable
  Eigen::VectorXd feature;
};

class StabilityModel {
 public:
  ContactDictionary dictionary;
  SvmClassifier svm;

  /// Never throws once trained or loaded.
  StabilityPrediction predict(std::span<const sim::TactileContact> contacts) const;
  void save(const std::string& dir) const;  ///< creates DIR; tg::Error names the file
  static StabilityModel load(const std::string& dir);
};

struct TrainOptions {
  SplitKind split = SplitKind::object;
  double test_fraction = 1.0 / 3.0;  ///< paper: 2/3 train, 1/3 test
  std::uint64_t seed = 1;
  DictionaryOptions dictionary;
  GridSearchOptions grid;
  bool use_all = false;  ///< train on every grasp (no held-out test set)
  void validate() const;
};

struct TrainReport {
  std::size_t train_grasps = 0, train_stable = 0, test_grasps = 0, test_stable = 0;
  std::size_t train_objects = 0, test_objects = 0, dictionary_points = 0;
  KMeansResult kmeans;  ///< its dictionary is the model's
  GridSearchResult grid;
  int support_vectors = 0;
  Metrics train_metrics, test_metrics;
  double seconds_dictionary = 0, seconds_grid = 0, seconds_train = 0;
};

/// Dictionary from the training grasps' contact locations, features, grid search on the
/// training split, final SVM on the whole training split, metrics on both splits.
StabilityModel train_stability_model(const std::vector<GraspRecord>& grasps, const TrainOptions& options,
                                     TrainReport& report);

/// Labels and predictions for `grasps`.
Metrics evaluate_model(const StabilityModel& model, const std::vector<GraspRecord>& grasps,
                       std::vector<double>* decision_values = nullptr);

}  // namespace tg::learning
