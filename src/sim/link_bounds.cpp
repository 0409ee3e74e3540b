#include "sim/link_bounds.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace tg::sim {
namespace {

// A sphere around one shape, in the shape frame.
Sphere shape_sphere(const hand::Shape& s) {
  switch (s.type) {
    case hand::Shape::Type::box:
      return {Vec3::Zero(), 0.5 * s.box_size.norm()};
    case hand::Shape::Type::sphere:
      return {Vec3::Zero(), s.radius};
    case hand::Shape::Type::cylinder:
      return {Vec3::Zero(), std::hypot(s.radius, 0.5 * s.length)};
    case hand::Shape::Type::mesh: {
      const auto bb = s.mesh.bounding_box();
      return {bb.center(), 0.5 * bb.sizes().norm()};
    }
  }
  return {};
}

}  // namespace

Sphere bounding_sphere(const hand::Link& link) {
  Sphere out;
  if (link.collision.empty()) return out;
  std::vector<Sphere> parts;
  for (const auto& s : link.collision) {
    const Sphere sp = shape_sphere(s);
    parts.push_back({s.T_link_shape * sp.centre, sp.radius});
  }
  for (const auto& p : parts) out.centre += p.centre;
  out.centre /= static_cast<double>(parts.size());
  for (const auto& p : parts) out.radius = std::max(out.radius, (p.centre - out.centre).norm() + p.radius);
  return out;
}

}  // namespace tg::sim
