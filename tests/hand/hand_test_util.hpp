#pragma once
// Shared helpers of the hand tests: the shipped models and an independent point-in-shape
// test for the URDF primitives (box, cylinder along z, sphere).
#include <string>

#include "tactigrasp/hand/hand_model.hpp"

namespace tg::hand::test {

inline std::string model_dir(const std::string& name) {
  return std::string(TG_SOURCE_DIR) + "/models/hands/" + name;
}

/// Signed distance from p (link frame) to the surface of one primitive: < 0 inside.
/// Exact outside-distance is not needed; the sign and the boundary are what we test.
inline double signed_distance(const Shape& s, const Vec3& p_link) {
  const Vec3 p = s.T_link_shape.inverse() * p_link;
  switch (s.type) {
    case Shape::Type::box: {
      const Vec3 d = p.cwiseAbs() - 0.5 * s.box_size;
      return d.maxCoeff() <= 0 ? d.maxCoeff() : d.cwiseMax(0.0).norm();
    }
    case Shape::Type::cylinder: {
      const double dr = std::hypot(p.x(), p.y()) - s.radius, dz = std::abs(p.z()) - 0.5 * s.length;
      return (dr <= 0 && dz <= 0) ? std::max(dr, dz) : std::hypot(std::max(dr, 0.0), std::max(dz, 0.0));
    }
    case Shape::Type::sphere: return p.norm() - s.radius;
    case Shape::Type::mesh: break;
  }
  return 1e9;
}

/// Signed distance to the union of a link's shapes.
inline double link_distance(const Link& l, const Vec3& p_link) {
  double d = 1e9;
  for (const auto& s : l.collision) d = std::min(d, signed_distance(s, p_link));
  return d;
}

}  // namespace tg::hand::test
