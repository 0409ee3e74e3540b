#pragma once
// Classifier metrics (paper Table 2, Fig. 7) and train/test splits.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace tg::learning {

/// Positive = stable (+1).
struct Confusion {
  std::size_t tp = 0, fp = 0, tn = 0, fn = 0;
  std::size_t total() const { return tp + fp + tn + fn; }
  double accuracy() const;             ///< (tp + tn) / total; 0 when empty
  double false_positive_rate() const;  ///< fp / (fp + tn): unstable grasps called stable
  double false_negative_rate() const;  ///< fn / (fn + tp)
  void add(int truth, int predicted);
};

struct Metrics {
  Confusion overall;
  std::map<std::string, Confusion> per_family;
};

/// truth, predicted: +1/-1; family: one name per item.
Metrics compute_metrics(const std::vector<int>& truth, const std::vector<int>& predicted,
                        const std::vector<std::string>& family);

enum class SplitKind {
  object,  ///< no test object has a grasp in training (each family split by objects)
  grasp,   ///< grasps assigned at random (the paper's split)
};
SplitKind split_kind_from_string(const std::string& s);  ///< "object" or "grasp"; tg::Error otherwise
const char* to_string(SplitKind k);

/// For each item, true when it is in the test set. An object split sends
/// round(test_fraction * objects) of each family's objects (seeded shuffle) to test; a
/// grasp split sends each grasp to test independently with that probability (seeded per
/// item, so the split of a grasp does not depend on the others).
std::vector<bool> make_split(SplitKind kind, const std::vector<std::string>& object,
                             const std::vector<std::string>& family, double test_fraction, std::uint64_t seed);

}  // namespace tg::learning
