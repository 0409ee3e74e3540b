#include "tactigrasp/core/json.hpp"

#include <cmath>
#include <limits>
#include <vector>

#include "tactigrasp/core/error.hpp"

namespace tg {

using json = nlohmann::json;

json vector_json(const Eigen::VectorXd& v) { return std::vector<double>(v.data(), v.data() + v.size()); }

Eigen::VectorXd json_vector(const json& j, const std::string& what) {
  if (!j.is_array()) throw Error(what + ": expected an array of numbers");
  Eigen::VectorXd v(static_cast<Eigen::Index>(j.size()));
  for (std::size_t i = 0; i < j.size(); ++i) {
    if (!j[i].is_number()) throw Error(what + "[" + std::to_string(i) + "]: expected a number");
    v[static_cast<Eigen::Index>(i)] = j[i].get<double>();
  }
  return v;
}

int json_int(const json& j, const std::string& what) {
  const double v = j.is_number() ? j.get<double>() : std::nan("");
  // Both bounds are exact doubles; NaN fails every comparison.
  if (!(v >= std::numeric_limits<int>::min() && v <= std::numeric_limits<int>::max() && v == std::floor(v)))
    throw Error(what + ": expected an integer, got " + j.dump());
  return static_cast<int>(v);
}

json vec3_json(const Vec3& v) { return {v.x(), v.y(), v.z()}; }

json pose_json(const Pose& T) {
  const Eigen::Quaterniond q(T.linear());
  return {{"position", vec3_json(T.translation())}, {"orientation_xyzw", {q.x(), q.y(), q.z(), q.w()}}};
}

// The stored form keeps rotation() (the polar factor): files written before stay
// bit-identical when rewritten.
json pose_array_json(const Pose& T) {
  const Eigen::Quaterniond q(T.rotation());
  const Vec3 t = T.translation();
  return {t.x(), t.y(), t.z(), q.x(), q.y(), q.z(), q.w()};
}

Pose json_pose_array(const json& j, const std::string& what) {
  const Eigen::VectorXd v = json_vector(j, what);
  if (v.size() != 7) throw Error(what + ": expected 7 numbers [x, y, z, qx, qy, qz, qw]");
  Pose T = Pose::Identity();
  T.linear() = Eigen::Quaterniond(v[6], v[3], v[4], v[5]).normalized().toRotationMatrix();
  T.translation() = Vec3(v[0], v[1], v[2]);
  return T;
}

}  // namespace tg
