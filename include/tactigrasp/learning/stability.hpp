#pragma once
// The grasp-stability classifier (paper Sec. 3.3): the contact dictionary, the bag-of-words
// feature and an RBF C-SVC, trained on a dataset, saved to and loaded from a folder:
//   DIR/dictionary.json   {"k", "sigma", "centres": [[x, y, z], ...]}  (palm frame, m)
//   DIR/features.json     {"kind", "joints", "pads", "mean": [...], "scale": [...]}: the
//                         feature layout and its standardisation (x - mean) / scale
//   DIR/svm_model.txt     libsvm's model file (on the standardised features)
//   DIR/report.json       training report (written by train; not needed to load)
#include <Eigen/Core>
#include <span>
#include <string>
#include <vector>

#include "tactigrasp/hand/hand_model.hpp"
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
  FeatureLayout layout;
  /// Standardisation of the raw feature, one value per dimension (scale > 0); empty: none.
  Eigen::VectorXd feature_mean, feature_scale;
  SvmClassifier svm;
  /// The hand the model was trained for (its pads' contacts and joints are the features);
  /// empty: not recorded.
  std::string hand;

  /// Throws tg::Error when the model was trained for another hand than `hand` (a model
  /// of one hand reads another's contacts in the wrong frame: no error, wrong answers).
  void check_hand(const hand::HandModel& hand) const;

  /// `joints`: the grasp's joint values (used by FeatureKind::bag_of_words_hand). The
  /// returned feature is the raw one, before standardisation. Never throws once trained or
  /// loaded.
  StabilityPrediction predict(std::span<const sim::TactileContact> contacts, const Eigen::VectorXd& joints) const;
  /// A raw feature standardised as the SVM was trained ((x - mean) / scale; unchanged when
  /// the model has no standardisation).
  Eigen::VectorXd standardized(const Eigen::VectorXd& raw) const;
  void save(const std::string& dir) const;  ///< creates DIR; tg::Error names the file
  static StabilityModel load(const std::string& dir);
};

struct TrainOptions {
  SplitKind split = SplitKind::object;
  double test_fraction = 1.0 / 3.0;  ///< paper: 2/3 train, 1/3 test
  std::uint64_t seed = 1;
  DictionaryOptions dictionary;
  FeatureKind feature = FeatureKind::bag_of_words;  ///< the paper's by default
  /// Standardise each feature dimension to zero mean and unit variance on the training
  /// split, so one gamma suits every dimension (joints in rad next to BoW values in [0, 1]).
  bool standardize = true;
  GridSearchOptions grid;
  /// The final SVM learns from a stratified subsample of this many training grasps (0: all
  /// of them). Support vectors grow with the data, and the prediction time and the model
  /// file with them: 4,000 grasps give about 2,500 (100 us, 3 MB) for 1-2 points of
  /// accuracy.
  std::size_t max_train_samples = 0;
  bool use_all = false;  ///< train on every grasp (no held-out test set)
  void validate() const;
};

struct TrainReport {
  std::size_t train_grasps = 0, train_stable = 0, test_grasps = 0, test_stable = 0;
  std::size_t train_objects = 0, test_objects = 0, dictionary_points = 0;
  KMeansResult kmeans;  ///< its dictionary is the model's
  GridSearchResult grid;
  int support_vectors = 0;
  std::size_t final_samples = 0;  ///< training grasps the final SVM learnt from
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
