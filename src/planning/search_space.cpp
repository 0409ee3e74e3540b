#include "tactigrasp/planning/search_space.hpp"

#include <cmath>
#include <limits>
#include <string>

#include "tactigrasp/core/error.hpp"
#include "tactigrasp/core/units.hpp"

namespace tg::planning {

void SearchBounds::validate() const {
  if (!(position >= 0 && std::isfinite(position))) throw Error("SearchBounds.position: expected a length >= 0");
  if (!(angle >= 0 && angle <= kPi)) throw Error("SearchBounds.angle: expected an angle in [0, pi]");
  if (!(amplitude >= 0 && std::isfinite(amplitude))) throw Error("SearchBounds.amplitude: expected a value >= 0");
}

SearchBounds warm_bounds() { return SearchBounds{0.01, deg_to_rad(7.0), 0.3}; }

namespace {

/// The amplitudes of eigengrasp e that keep its DOFs within their limits with the others
/// at zero amplitude, within the hand's amplitude range.
std::pair<double, double> amplitude_range(const hand::Eigengrasps& eg, int e) {
  double lo = eg.amplitude_min, hi = eg.amplitude_max;
  if (eg.dof_lower.size() != eg.origin.size()) return {lo, hi};
  for (int d = 0; d < eg.origin.size(); ++d) {
    const double c = eg.directions(e, d);
    if (std::abs(c) < 1e-12) continue;
    double a = (eg.dof_lower[d] - eg.origin[d]) / c, b = (eg.dof_upper[d] - eg.origin[d]) / c;
    if (a > b) std::swap(a, b);
    lo = std::max(lo, a);
    hi = std::min(hi, b);
  }
  if (lo > hi) lo = hi = 0.5 * (lo + hi);
  return {lo, hi};
}

}  // namespace

sim::GraspSpec SearchSpace::grasp(const Eigen::VectorXd& x, const hand::Eigengrasps& eg) const {
  const int n = eg.num_eigengrasps();
  sim::GraspSpec g;
  g.dofs = eg.dofs_from_amplitudes(x.head(n));
  if (kind == SpaceKind::approach_sphere) {
    const double c = std::clamp(x[n + 1], -1.0, 1.0), s = std::sqrt(1.0 - c * c);
    const Vec3 direction(s * std::cos(x[n]), s * std::sin(x[n]), c);
    g.T_object_palm = T_object_sphere * sim::palm_pose_facing(hand_approach, Vec3::Zero(), direction, x[n + 2],
                                                              standoff + x[n + 5], Vec3(x[n + 3], x[n + 4], 0.0));
    return g;
  }
  const Vec3 t(x[n + 3], x[n + 4], x[n + 5]);
  const Pose R = make_pose_rpy(Vec3::Zero(), x[n], x[n + 1], x[n + 2]);
  g.T_object_palm = T_reference * Eigen::Translation3d(t + pivot) * R * Eigen::Translation3d(-pivot);
  return g;
}

Eigen::VectorXd SearchSpace::from_unit(const Eigen::VectorXd& u) const {
  return lower + (upper - lower).cwiseProduct(u);
}

Eigen::VectorXd SearchSpace::to_unit(const Eigen::VectorXd& x) const {
  Eigen::VectorXd u(x.size());
  for (int i = 0; i < x.size(); ++i) u[i] = upper[i] > lower[i] ? (x[i] - lower[i]) / (upper[i] - lower[i]) : 0.5;
  return u;
}

std::vector<std::string> dimension_names(const hand::HandModel& hand, SpaceKind kind) {
  std::vector<std::string> names;
  for (int e = 0; e < hand.eigengrasps.num_eigengrasps(); ++e) names.push_back(std::string("a").append(std::to_string(e + 1)));
  if (kind == SpaceKind::approach_sphere)
    for (const char* s : {"azimuth", "cos_polar", "roll", "x", "y", "z"}) names.emplace_back(s);
  else
    for (const char* s : {"roll", "pitch", "yaw", "x", "y", "z"}) names.emplace_back(s);
  return names;
}

Eigen::VectorXd amplitudes_from_dofs(const hand::Eigengrasps& eg, const Eigen::VectorXd& dofs) {
  if (dofs.size() != eg.origin.size())
    throw Error("amplitudes_from_dofs: " + std::to_string(dofs.size()) + " DOF values for a hand with " +
                std::to_string(eg.origin.size()));
  // dofs - origin = E^T a in the least-squares sense.
  return eg.directions.transpose().colPivHouseholderQr().solve(dofs - eg.origin);
}

SearchSpace make_search_space(const hand::HandModel& hand, const Pose& T_object_palm, const Eigen::VectorXd& dofs,
                              const Vec3& object_centre, const SearchBounds& bounds) {
  bounds.validate();
  const auto& eg = hand.eigengrasps;
  const int n = eg.num_eigengrasps();
  if (n == 0) throw Error("hand '" + hand.name + "' has no eigengrasps: the planner searches their amplitudes");
  const Eigen::VectorXd a = amplitudes_from_dofs(eg, dofs);
  SearchSpace s;
  s.T_reference = T_object_palm;
  const Vec3 centre_palm = T_object_palm.inverse() * object_centre;
  const Vec3 axis = hand.approach_direction.normalized();
  s.pivot = axis * centre_palm.dot(axis);
  s.lower.resize(n + 6);
  s.upper.resize(n + 6);
  s.start = Eigen::VectorXd::Zero(n + 6);
  for (int e = 0; e < n; ++e) {
    auto [lo, hi] = amplitude_range(eg, e);
    const double ae = std::clamp(a[e], lo, hi);
    if (bounds.amplitude > 0) {
      lo = std::max(lo, ae - bounds.amplitude);
      hi = std::min(hi, ae + bounds.amplitude);
    }
    s.lower[e] = lo;
    s.upper[e] = hi;
    s.start[e] = ae;
  }
  for (int i = 0; i < 3; ++i) {
    s.lower[n + i] = -bounds.angle;
    s.upper[n + i] = bounds.angle;
    s.lower[n + 3 + i] = -bounds.position;
    s.upper[n + 3 + i] = bounds.position;
  }
  return s;
}

SearchSpace approach_sphere_space(const hand::HandModel& hand, const geometry::TriMesh& object,
                                  const Vec3& object_centre, const Eigen::VectorXd& dofs,
                                  const Vec3& start_direction, double start_roll, const SearchBounds& bounds,
                                  const Mat3& sphere_axes) {
  if (!start_direction.allFinite() || start_direction.norm() < 1e-12)
    throw Error("approach sphere: the start direction must be a non-zero finite vector");
  if (!((sphere_axes.transpose() * sphere_axes - Mat3::Identity()).norm() < 1e-9 && sphere_axes.determinant() > 0))
    throw Error("approach sphere: the sphere's axes must be a rotation");
  if (!std::isfinite(start_roll)) throw Error("approach sphere: the start roll must be a finite number");
  // The amplitude bounds and start are those of an offsets space; only the pose dimensions differ.
  SearchSpace s = make_search_space(hand, Pose::Identity(), dofs, object_centre, bounds);
  const int n = hand.eigengrasps.num_eigengrasps();
  s.kind = SpaceKind::approach_sphere;
  s.pivot = Vec3::Zero();
  s.T_object_sphere.linear() = sphere_axes;
  s.T_object_sphere.translation() = object_centre;
  s.hand_approach = hand.approach_direction;
  s.standoff = sim::palm_standoff(hand, hand.state_from_dofs(dofs), object, object_centre);
  const Vec3 d = sphere_axes.transpose() * start_direction.normalized();
  s.lower.segment<3>(n) = Vec3(-kPi, -1.0, -kPi);
  s.upper.segment<3>(n) = Vec3(kPi, 1.0, kPi);
  s.start.segment<3>(n) = Vec3(std::atan2(d.y(), d.x()), d.z(), std::remainder(start_roll, 2 * kPi));
  return s;
}

std::vector<SearchSpace> warm_start_spaces(const hand::HandModel& hand, std::span<const sim::GraspSpec> seeds,
                                           const Vec3& object_centre, const SearchBounds& bounds) {
  std::vector<SearchSpace> spaces;
  for (const auto& g : seeds) spaces.push_back(make_search_space(hand, g.T_object_palm, g.dofs, object_centre, bounds));
  return spaces;
}

std::vector<SearchSpace> global_search_spaces(const hand::HandModel& hand, const geometry::TriMesh& object,
                                              const Vec3& object_centre, const Eigen::VectorXd& dofs,
                                              int directions, int rolls, const SearchBounds& bounds) {
  if (directions < 1) throw Error("global search: directions must be >= 1, got " + std::to_string(directions));
  if (rolls < 1) throw Error("global search: rolls must be >= 1, got " + std::to_string(rolls));
  const hand::HandState state = hand.state_from_dofs(dofs);
  std::vector<SearchSpace> spaces;
  const double golden = kPi * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < directions; ++i) {
    // Fibonacci sphere: z uniform in (-1, 1), azimuth by the golden angle.
    const double z = 1.0 - (2.0 * i + 1.0) / directions;
    const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
    const Vec3 dir(r * std::cos(golden * i), r * std::sin(golden * i), z);
    for (int k = 0; k < rolls; ++k) {
      const Pose T = sim::palm_pose_from_direction(hand, state, object, object_centre, dir, kPi * k / rolls);
      spaces.push_back(make_search_space(hand, T, dofs, object_centre, bounds));
    }
  }
  return spaces;
}

}  // namespace tg::planning
