#include "tactigrasp/learning/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <set>

#include "tactigrasp/core/error.hpp"
#include "tactigrasp/core/rng.hpp"

namespace tg::learning {

namespace {
double ratio(std::size_t a, std::size_t b) { return b ? static_cast<double>(a) / static_cast<double>(b) : 0.0; }
}  // namespace

double Confusion::accuracy() const { return ratio(tp + tn, total()); }
double Confusion::false_positive_rate() const { return ratio(fp, fp + tn); }
double Confusion::false_negative_rate() const { return ratio(fn, fn + tp); }
void Confusion::add(int truth, int predicted) {
  if (truth > 0) (predicted > 0 ? tp : fn)++;
  else (predicted > 0 ? fp : tn)++;
}

Metrics compute_metrics(const std::vector<int>& truth, const std::vector<int>& predicted,
                        const std::vector<std::string>& family) {
  if (truth.size() != predicted.size() || truth.size() != family.size())
    throw Error("metrics: truth, predictions and families differ in number");
  Metrics m;
  for (std::size_t i = 0; i < truth.size(); ++i) {
    m.overall.add(truth[i], predicted[i]);
    m.per_family[family[i]].add(truth[i], predicted[i]);
  }
  return m;
}

SplitKind split_kind_from_string(const std::string& s) {
  if (s == "object") return SplitKind::object;
  if (s == "grasp") return SplitKind::grasp;
  throw Error("split: expected 'object' or 'grasp', got '" + s + "'");
}

const char* to_string(SplitKind k) { return k == SplitKind::object ? "object" : "grasp"; }

std::vector<bool> make_split(SplitKind kind, const std::vector<std::string>& object,
                             const std::vector<std::string>& family, double test_fraction, std::uint64_t seed) {
  if (!(test_fraction > 0 && test_fraction < 1)) throw Error("split: test fraction must be in (0, 1)");
  if (object.size() != family.size()) throw Error("split: objects and families differ in number");
  std::vector<bool> test(object.size(), false);
  if (kind == SplitKind::grasp) {
    for (std::size_t i = 0; i < test.size(); ++i) test[i] = Rng::for_item(seed, i).uniform() < test_fraction;
    return test;
  }
  std::map<std::string, std::set<std::string>> objects_of;  // sorted: independent of row order
  for (std::size_t i = 0; i < object.size(); ++i) objects_of[family[i]].insert(object[i]);
  std::set<std::string> test_objects;
  std::uint64_t f = 0;
  for (const auto& [fam, objs] : objects_of) {
    std::vector<std::string> v(objs.begin(), objs.end());
    Rng rng = Rng::for_item(seed, f++);
    for (std::size_t i = v.size(); i > 1; --i) std::swap(v[i - 1], v[rng.below(i)]);
    const auto n = static_cast<std::size_t>(std::llround(test_fraction * static_cast<double>(v.size())));
    test_objects.insert(v.begin(), v.begin() + std::min(n, v.size()));
  }
  for (std::size_t i = 0; i < object.size(); ++i) test[i] = test_objects.count(object[i]) > 0;
  return test;
}

}  // namespace tg::learning
