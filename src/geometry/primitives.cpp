#include "tactigrasp/geometry/primitives.hpp"

#include <cmath>
#include <map>
#include <string>
#include <utility>

#include "tactigrasp/core/error.hpp"
#include "tactigrasp/core/units.hpp"

namespace tg::geometry {

TriMesh make_box(const Vec3& size) {
  if (!(size.minCoeff() > 0)) throw Error("make_box: sizes must be positive");
  const Vec3 h = size / 2;
  TriMesh m;
  for (int i = 0; i < 8; ++i)
    m.vertices.emplace_back((i & 1) ? h.x() : -h.x(), (i & 2) ? h.y() : -h.y(),
                            (i & 4) ? h.z() : -h.z());
  // Vertex bit 0 = +x, bit 1 = +y, bit 2 = +z; each side's quad listed counter-clockwise
  // seen from outside.
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                           {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& q : quads) {
    m.faces.push_back({q[0], q[1], q[2]});
    m.faces.push_back({q[0], q[2], q[3]});
  }
  return m;
}

TriMesh make_ring_surface(const std::vector<std::vector<Vec3>>& rings) {
  if (rings.size() < 2) throw Error("make_ring_surface: need at least two rings");
  std::size_t n = 0;
  for (std::size_t i = 0; i < rings.size(); ++i) {
    const bool end = i == 0 || i + 1 == rings.size();
    if (rings[i].size() == 1 && end) continue;
    if (rings[i].size() < 3 || (n != 0 && rings[i].size() != n))
      throw Error("make_ring_surface: ring " + std::to_string(i) + " has " +
                  std::to_string(rings[i].size()) +
                  " points; rings need the same count >= 3 (a single point only at the ends)");
    n = rings[i].size();
  }
  if (n == 0) throw Error("make_ring_surface: no ring with three or more points");
  TriMesh m;
  std::vector<int> start(rings.size());
  for (std::size_t i = 0; i < rings.size(); ++i) {
    start[i] = static_cast<int>(m.vertices.size());
    m.vertices.insert(m.vertices.end(), rings[i].begin(), rings[i].end());
  }
  // Index of point j of ring i; a pole ring repeats its single point.
  auto at = [&](std::size_t i, std::size_t j) {
    return start[i] + static_cast<int>(rings[i].size() == 1 ? 0 : j % n);
  };
  for (std::size_t i = 0; i + 1 < rings.size(); ++i) {
    for (std::size_t j = 0; j < n; ++j) {
      const int a = at(i, j), b = at(i, j + 1), c = at(i + 1, j + 1), d = at(i + 1, j);
      if (a != b) m.faces.push_back({a, b, c});
      if (c != d) m.faces.push_back({a, c, d});
    }
  }
  return m;
}

TriMesh make_lathe(const std::vector<ProfilePoint>& profile, int segments) {
  if (segments < 3) throw Error("make_lathe: segments must be >= 3");
  if (profile.size() < 3 || profile.front().r != 0 || profile.back().r != 0)
    throw Error("make_lathe: the profile needs >= 3 points, starting and ending on the axis");
  std::vector<std::vector<Vec3>> rings;
  for (std::size_t i = 0; i < profile.size(); ++i) {
    const ProfilePoint& p = profile[i];
    const bool end = i == 0 || i + 1 == profile.size();
    if (end) {
      rings.push_back({Vec3(0, 0, p.z)});
      continue;
    }
    if (!(p.r > 0)) throw Error("make_lathe: profile point " + std::to_string(i) + " has r <= 0");
    std::vector<Vec3> ring;
    for (int j = 0; j < segments; ++j) {
      const double t = 2 * kPi * j / segments;
      ring.emplace_back(p.r * std::cos(t), p.r * std::sin(t), p.z);
    }
    rings.push_back(std::move(ring));
  }
  return make_ring_surface(rings);
}

TriMesh make_cylinder(double radius, double height, int segments) {
  if (!(radius > 0 && height > 0)) throw Error("make_cylinder: radius and height must be positive");
  const double h = height / 2;
  return make_lathe({{0, -h}, {radius, -h}, {radius, h}, {0, h}}, segments);
}

TriMesh make_sphere(double radius, int subdivisions) {
  return make_ellipsoid(Vec3::Constant(radius), subdivisions);
}

TriMesh make_ellipsoid(const Vec3& radii, int subdivisions) {
  if (!(radii.minCoeff() > 0)) throw Error("make_ellipsoid: radii must be positive");
  if (subdivisions < 0 || subdivisions > 7) throw Error("make_ellipsoid: subdivisions must be in [0, 7]");
  const double t = (1 + std::sqrt(5.0)) / 2;
  TriMesh m;
  m.vertices = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
                {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  m.faces = {{0, 11, 5}, {0, 5, 1}, {0, 1, 7}, {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
             {11, 10, 2}, {10, 7, 6}, {7, 1, 8}, {3, 9, 4}, {3, 4, 2}, {3, 2, 6}, {3, 6, 8},
             {3, 8, 9}, {4, 9, 5}, {2, 4, 11}, {6, 2, 10}, {8, 6, 7}, {9, 8, 1}};
  for (Vec3& v : m.vertices) v.normalize();
  for (int s = 0; s < subdivisions; ++s) {
    std::map<std::pair<int, int>, int> midpoint;
    auto mid = [&](int a, int b) {
      const auto key = std::minmax(a, b);
      auto [it, inserted] = midpoint.try_emplace(key, static_cast<int>(m.vertices.size()));
      if (inserted) m.vertices.push_back((m.vertices[a] + m.vertices[b]).normalized());
      return it->second;
    };
    std::vector<std::array<int, 3>> faces;
    faces.reserve(m.faces.size() * 4);
    for (const auto& f : m.faces) {
      const int ab = mid(f[0], f[1]), bc = mid(f[1], f[2]), ca = mid(f[2], f[0]);
      faces.push_back({f[0], ab, ca});
      faces.push_back({f[1], bc, ab});
      faces.push_back({f[2], ca, bc});
      faces.push_back({ab, bc, ca});
    }
    m.faces = std::move(faces);
  }
  for (Vec3& v : m.vertices) v = v.cwiseProduct(radii);
  return m;
}

TriMesh make_tube(const std::vector<Vec3>& path, const Vec3& binormal, double a, double b,
                  int segments) {
  if (path.size() < 2) throw Error("make_tube: the path needs at least two points");
  if (!(a > 0 && b > 0) || segments < 3) throw Error("make_tube: bad cross-section");
  const Vec3 B = binormal.normalized();
  std::vector<std::vector<Vec3>> rings{{path.front()}};
  for (std::size_t i = 0; i < path.size(); ++i) {
    // Central differences keep the cross-sections symmetric about each path point.
    const Vec3 T = (path[std::min(i + 1, path.size() - 1)] - path[i == 0 ? 0 : i - 1]).normalized();
    const Vec3 N = B.cross(T).normalized();
    std::vector<Vec3> ring;
    for (int j = 0; j < segments; ++j) {
      const double phi = 2 * kPi * j / segments;
      ring.push_back(path[i] + a * std::cos(phi) * N + b * std::sin(phi) * B);
    }
    rings.push_back(std::move(ring));
  }
  rings.push_back({path.back()});
  return make_ring_surface(rings);
}

}  // namespace tg::geometry
