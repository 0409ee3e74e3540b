#include "tactigrasp/sim/contacts.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <map>

#include "tactigrasp/core/error.hpp"

namespace tg::sim {

void ReduceOptions::validate() const {
  if (!(merge_distance >= 0) || !std::isfinite(merge_distance))
    throw Error("sim::ReduceOptions: merge_distance must be a finite number >= 0");
}

namespace {

std::vector<Contact> reduce_patch(const std::vector<Contact>& patch, double merge) {
  // The smallest-gap point first, so a patch smaller than `merge` keeps that one.
  std::vector<std::size_t> picks{0};
  for (std::size_t i = 1; i < patch.size(); ++i)
    if (patch[i].gap < patch[picks[0]].gap) picks[0] = i;

  Vec3 mean = Vec3::Zero();
  for (const auto& c : patch) mean += c.point;
  mean /= static_cast<double>(patch.size());
  Mat3 cov = Mat3::Zero();
  for (const auto& c : patch) cov += (c.point - mean) * (c.point - mean).transpose();
  const Eigen::SelfAdjointEigenSolver<Mat3> eig(cov);  // ascending eigenvalues
  for (int axis : {2, 1}) {
    const Vec3 dir = eig.eigenvectors().col(axis);
    std::size_t lo = 0, hi = 0;
    for (std::size_t i = 1; i < patch.size(); ++i) {
      const double s = (patch[i].point - mean).dot(dir);
      if (s < (patch[lo].point - mean).dot(dir)) lo = i;
      if (s > (patch[hi].point - mean).dot(dir)) hi = i;
    }
    picks.push_back(lo);
    picks.push_back(hi);
  }

  std::vector<Contact> out;
  for (std::size_t i : picks) {
    const bool dup = std::any_of(out.begin(), out.end(), [&](const Contact& k) {
      return (k.point - patch[i].point).norm() <= merge;
    });
    if (!dup) out.push_back(patch[i]);
  }
  return out;
}

}  // namespace

std::vector<Contact> reduce_contacts(const std::vector<Contact>& raw, const ReduceOptions& options) {
  options.validate();
  std::map<std::pair<int, int>, std::vector<Contact>> patches;
  for (const auto& c : raw) patches[{c.link, static_cast<int>(c.body)}].push_back(c);
  std::vector<Contact> out;
  for (const auto& [key, patch] : patches) {
    const auto reduced = reduce_patch(patch, options.merge_distance);
    out.insert(out.end(), reduced.begin(), reduced.end());
  }
  return out;
}

}  // namespace tg::sim
