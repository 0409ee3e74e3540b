#include "tactigrasp/sim/pose_error.hpp"

#include <cmath>
#include <string>

#include "tactigrasp/core/error.hpp"
#include "tactigrasp/core/rng.hpp"

namespace tg::sim {

Pose table_top_pose(const geometry::TriMesh& object) {
  return Pose(Eigen::Translation3d(0, 0, -object.bounding_box().min().z()));
}

Pose apply_pose_error(const Pose& T_world_object, const PoseError& e, const Vec3& pivot) {
  const Eigen::Matrix3d R = (Eigen::AngleAxisd(e.theta, Vec3::UnitZ()) * Eigen::AngleAxisd(e.pitch, Vec3::UnitY()) *
                             Eigen::AngleAxisd(e.roll, Vec3::UnitX()))
                                .toRotationMatrix();
  Pose T = Pose::Identity();
  T.linear() = R;
  T.translation() = pivot - R * pivot + Vec3(e.x, e.y, e.z);
  return T * T_world_object;
}

namespace {

struct Axis {
  double PoseError::*value;
  const char* name;
};
// The table-plane axes first: opening z, roll or pitch later leaves the <x, y, theta> draws
// as they were.
constexpr Axis kAxes[] = {{&PoseError::x, "x"}, {&PoseError::y, "y"},         {&PoseError::theta, "theta"},
                          {&PoseError::z, "z"}, {&PoseError::roll, "roll"}, {&PoseError::pitch, "pitch"}};

}  // namespace

void PoseErrorRange::validate() const {
  for (const Axis& a : kAxes) {
    const double lo = lower.*a.value, hi = upper.*a.value;
    if (!(std::isfinite(lo) && std::isfinite(hi) && lo <= hi))
      throw Error(std::string("pose error range ") + a.name + ": expected finite bounds with min <= max");
  }
}

const char* to_string(PoseErrorDistribution d) {
  switch (d) {
    case PoseErrorDistribution::uniform: return "uniform";
    case PoseErrorDistribution::gaussian: return "gaussian";
  }
  return "?";
}

std::vector<PoseError> sample_pose_errors(const PoseErrorRange& range, PoseErrorDistribution distribution, int count,
                                          std::uint64_t seed) {
  range.validate();
  if (count < 0) throw Error("pose error samples: expected a count >= 0");
  std::vector<PoseError> out(static_cast<std::size_t>(count));
  for (int i = 0; i < count; ++i) {
    Rng rng = Rng::for_item(seed, static_cast<std::uint64_t>(i));
    for (const Axis& a : kAxes) {
      const double lo = range.lower.*a.value, hi = range.upper.*a.value;
      double& v = out[static_cast<std::size_t>(i)].*a.value;
      if (hi == lo) v = lo;  // a fixed axis draws nothing
      else if (distribution == PoseErrorDistribution::uniform) v = rng.uniform(lo, hi);
      else v = rng.normal(0.5 * (lo + hi), 0.25 * (hi - lo));
    }
  }
  return out;
}

}  // namespace tg::sim
