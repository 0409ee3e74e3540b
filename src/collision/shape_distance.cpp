#include "tactigrasp/collision/shape_distance.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace tg::collision {

Vec3 closest_point_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Vec3 bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + ab * (d1 / (d1 - d3));
  const Vec3 cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + ac * (d2 / (d2 - d6));
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0)
    return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
  const double denom = 1.0 / (va + vb + vc);
  return a + ab * (vb * denom) + ac * (vc * denom);
}

namespace {

Vec3 unit_or(const Vec3& v, const Vec3& fallback) {
  const double n = v.norm();
  return n > 0 ? Vec3(v / n) : fallback;
}

double box_sdf(const Vec3& half, const Vec3& p, Vec3* normal) {
  const Vec3 q = p.cwiseAbs() - half;
  if ((q.array() > 0).any()) {
    const Vec3 outside = q.cwiseMax(0.0);
    if (normal) {
      Vec3 n = outside.cwiseProduct(p.cwiseSign());
      *normal = unit_or(n, Vec3::UnitZ());
    }
    return outside.norm();
  }
  int axis = 0;
  q.maxCoeff(&axis);
  if (normal) {
    *normal = Vec3::Zero();
    (*normal)[axis] = p[axis] < 0 ? -1.0 : 1.0;
  }
  return q[axis];
}

double cylinder_sdf(double radius, double length, const Vec3& p, Vec3* normal) {
  const double rho = std::hypot(p.x(), p.y());
  const Vec3 radial = rho > 0 ? Vec3(p.x() / rho, p.y() / rho, 0) : Vec3::UnitX();
  const Vec3 axial(0, 0, p.z() < 0 ? -1.0 : 1.0);
  const double dr = rho - radius, dz = std::abs(p.z()) - 0.5 * length;
  if (dr > 0 || dz > 0) {
    const double er = std::max(dr, 0.0), ez = std::max(dz, 0.0);
    if (normal) *normal = unit_or(er * radial + ez * axial, axial);
    return std::hypot(er, ez);
  }
  if (normal) *normal = dr > dz ? radial : axial;
  return std::max(dr, dz);
}

double mesh_sdf(const geometry::TriMesh& mesh, const Vec3& p, Vec3* normal) {
  double best = std::numeric_limits<double>::infinity();
  Vec3 best_q = p;
  std::size_t best_f = 0;
  for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
    const auto& t = mesh.faces[f];
    const Vec3 q = closest_point_on_triangle(p, mesh.vertices[t[0]], mesh.vertices[t[1]],
                                             mesh.vertices[t[2]]);
    const double d = (p - q).squaredNorm();
    if (d < best) {
      best = d;
      best_q = q;
      best_f = f;
    }
  }
  if (mesh.faces.empty()) return std::numeric_limits<double>::infinity();
  const Vec3 fn = mesh.face_normal(best_f);
  const double dist = std::sqrt(best);
  const double sign = (p - best_q).dot(fn) < 0 ? -1.0 : 1.0;
  if (normal) *normal = dist > 0 ? Vec3(sign * (p - best_q) / dist) : fn;
  return sign * dist;
}

}  // namespace

double shape_signed_distance(const hand::Shape& shape, const Vec3& p, Vec3* normal) {
  switch (shape.type) {
    case hand::Shape::Type::box:
      return box_sdf(0.5 * shape.box_size, p, normal);
    case hand::Shape::Type::sphere: {
      if (normal) *normal = unit_or(p, Vec3::UnitZ());
      return p.norm() - shape.radius;
    }
    case hand::Shape::Type::cylinder:
      return cylinder_sdf(shape.radius, shape.length, p, normal);
    case hand::Shape::Type::mesh:
      return mesh_sdf(shape.mesh, p, normal);
  }
  return std::numeric_limits<double>::infinity();
}

double shape_thickness(const hand::Shape& shape) {
  switch (shape.type) {
    case hand::Shape::Type::box:
      return shape.box_size.minCoeff();
    case hand::Shape::Type::sphere:
      return 2 * shape.radius;
    case hand::Shape::Type::cylinder:
      return std::min(2 * shape.radius, shape.length);
    case hand::Shape::Type::mesh:
      return shape.mesh.empty() ? 0.0 : shape.mesh.bounding_box().sizes().minCoeff();
  }
  return 0.0;
}

}  // namespace tg::collision
