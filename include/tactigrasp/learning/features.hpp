#pragma once
// The bag-of-words grasp feature (paper Sec. 3.2): a dictionary of contact locations
// learnt by k-means++ from training grasps, and the soft-assignment histogram of a
// grasp's tactile contacts over it (Eqs. 2-4).
#include <Eigen/Core>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "tactigrasp/core/pose.hpp"
#include "tactigrasp/sim/tactile.hpp"

namespace tg::learning {

/// Sec. 3.2: sigma = 36.45 mm, spreading H over [0, 1].
constexpr double kPaperSigma = 0.03645;

struct DictionaryOptions {
  int k = 64;                  ///< words (paper: p = 64)
  double sigma = kPaperSigma;  ///< kernel width of Eq. 3, m
  int max_iterations = 100;    ///< Lloyd iterations after the k-means++ seeding
  double tolerance = 1e-9;     ///< stop when no centre moves more than this (m)
  std::uint64_t seed = 1;
  void validate() const;       ///< throws tg::Error naming the field
};

/// Contact-location words in the palm frame.
struct ContactDictionary {
  std::vector<Vec3> centres;
  double sigma = kPaperSigma;
  int size() const { return static_cast<int>(centres.size()); }
};

struct KMeansResult {
  ContactDictionary dictionary;
  int iterations = 0;
  double inertia = 0;  ///< sum of squared distances to the nearest centre (m^2)
  bool converged = false;
};

/// k-means++ seeding (Arthur & Vassilvitskii 2007: each next centre drawn with probability
/// proportional to the squared distance to the nearest chosen one) followed by Lloyd
/// iterations; an emptied cluster is re-seeded at the point farthest from its centre.
/// Deterministic for a seed. Throws tg::Error if there are fewer distinct points than k.
KMeansResult kmeans_pp(std::span<const Vec3> points, const DictionaryOptions& options);

/// Eqs. 2-4: D = sum_i (f_i / S_i) H(c_i), H_j = exp(-|c_i - w_j|^2 / sigma^2), with f_i the
/// contact's force and S_i the total force of the contacts on its pad; then D / |P_G|, the
/// number of pads with contact. So each pad contributes a force-weighted mean of H and the
/// feature is the mean over pads: every component lies in [0, 1]. No contacts: zeros.
Eigen::VectorXd grasp_feature(const ContactDictionary& dictionary, std::span<const sim::TactileContact> contacts);

/// What the classifier's feature vector holds.
enum class FeatureKind {
  bag_of_words,       ///< Eqs. 2-4 only (the paper)
  bag_of_words_hand,  ///< Eqs. 2-4, then the joint values (rad) and, per pad, its share of
                      ///< the grasp's total tactile force and its activated cells / 24.
                      ///< Beyond the paper: the joints say how far each finger closed (the
                      ///< object's size), which contact locations alone blur.
};
const char* to_string(FeatureKind k);
/// "bag_of_words" or "bag_of_words_hand"; throws tg::Error otherwise.
FeatureKind feature_kind_from_string(const std::string& name);

/// The layout of a feature vector: its kind and the hand's sizes it depends on.
struct FeatureLayout {
  FeatureKind kind = FeatureKind::bag_of_words;
  int joints = 0;  ///< bag_of_words_hand: joint values per grasp (Barrett: 8)
  int pads = 0;    ///< bag_of_words_hand: tactile pads of the hand (Barrett: 4)
  int dimension(const ContactDictionary& d) const {
    return d.size() + (kind == FeatureKind::bag_of_words_hand ? joints + 2 * pads : 0);
  }
};

/// The feature of `layout`: grasp_feature, then (bag_of_words_hand) `joints` and the
/// per-pad force shares and activated-cell counts. A joint vector of another size than
/// layout.joints contributes zeros (callers validate at their boundary); contacts on pads
/// >= layout.pads are left out of the pad part.
Eigen::VectorXd stability_feature(const ContactDictionary& dictionary, const FeatureLayout& layout,
                                  std::span<const sim::TactileContact> contacts, const Eigen::VectorXd& joints);

/// The palm-frame positions of the contacts.
std::vector<Vec3> contact_positions(std::span<const sim::TactileContact> contacts);

}  // namespace tg::learning
