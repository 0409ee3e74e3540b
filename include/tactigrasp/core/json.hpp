#pragma once
// The JSON forms of vectors and poses that every result file, database column and
// checkpoint uses.
#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <string>

#include "tactigrasp/core/pose.hpp"

namespace tg {

nlohmann::json vector_json(const Eigen::VectorXd& v);
/// tg::Error naming `what` unless `j` is an array of numbers.
Eigen::VectorXd json_vector(const nlohmann::json& j, const std::string& what = "vector");
/// A number with an integral value that fits an int; tg::Error naming `what` otherwise
/// (a plain get<int>() of 1e300 or 0.5 would be undefined or silently truncated).
int json_int(const nlohmann::json& j, const std::string& what);
nlohmann::json vec3_json(const Vec3& v);

/// Results: {"position": [x, y, z], "orientation_xyzw": [qx, qy, qz, qw]}.
nlohmann::json pose_json(const Pose& T);

/// Storage (database columns): [x, y, z, qx, qy, qz, qw]; reading checks the count and
/// names `what` in errors.
nlohmann::json pose_array_json(const Pose& T);
Pose json_pose_array(const nlohmann::json& j, const std::string& what = "pose");

}  // namespace tg
