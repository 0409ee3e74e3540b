#include <gtest/gtest.h>

#include <cmath>

#include "tactigrasp/core/error.hpp"
#include "tactigrasp/core/units.hpp"
#include "tactigrasp/geometry/primitives.hpp"
#include "tactigrasp/geometry/topology.hpp"

using namespace tg;
using namespace tg::geometry;

namespace {
void expect_closed_outward(const TriMesh& m) {
  const MeshReport r = analyze_mesh(m);
  EXPECT_TRUE(r.closed) << describe(r);
  EXPECT_EQ(r.num_components, 1u);
  EXPECT_EQ(r.degenerate_faces, 0u);
  EXPECT_GT(r.signed_volume, 0);
  // Euler characteristic of a sphere: V - E + F = 2.
  EXPECT_EQ(static_cast<long>(r.num_vertices) - static_cast<long>(r.num_edges) + static_cast<long>(r.num_faces), 2);
}
}  // namespace

TEST(Primitives, Box) {
  const TriMesh m = make_box({0.1, 0.2, 0.3});
  EXPECT_EQ(m.num_faces(), 12u);
  expect_closed_outward(m);
  EXPECT_NEAR(signed_volume(m), 0.006, 1e-15);
  EXPECT_NEAR(m.surface_area(), 2 * (0.02 + 0.03 + 0.06), 1e-15);
  EXPECT_TRUE(m.bounding_box().center().isZero(1e-15));
  // Every face normal points away from the centre.
  for (std::size_t f = 0; f < m.num_faces(); ++f)
    EXPECT_GT(m.face_normal(f).dot(m.vertices[m.faces[f][0]]), 0);
}

TEST(Primitives, Cylinder) {
  const int n = 64;
  const TriMesh m = make_cylinder(0.05, 0.2, n);
  EXPECT_EQ(m.num_faces(), 4u * n);
  expect_closed_outward(m);
  // Inscribed regular n-gon prism: area (n/2) r^2 sin(2 pi / n).
  const double polygon = n / 2.0 * 0.05 * 0.05 * std::sin(2 * kPi / n);
  EXPECT_NEAR(signed_volume(m), polygon * 0.2, 1e-15);
  const auto box = m.bounding_box();
  EXPECT_NEAR(box.min().z(), -0.1, 1e-15);
  EXPECT_NEAR(box.max().z(), 0.1, 1e-15);
}

TEST(Primitives, Sphere) {
  for (int s = 0; s <= 4; ++s) {
    const TriMesh m = make_sphere(0.05, s);
    EXPECT_EQ(m.num_faces(), 20u * (1u << (2 * s)));
    expect_closed_outward(m);
    for (const Vec3& v : m.vertices) EXPECT_NEAR(v.norm(), 0.05, 1e-15);
  }
  // Inscribed, so slightly below the ball's volume, converging with subdivision.
  const double ball = 4.0 / 3 * kPi * std::pow(0.05, 3);
  const double v4 = signed_volume(make_sphere(0.05, 4));
  EXPECT_LT(v4, ball);
  EXPECT_GT(v4, 0.995 * ball);
}

TEST(Primitives, Ellipsoid) {
  const TriMesh m = make_ellipsoid({0.03, 0.04, 0.05}, 3);
  expect_closed_outward(m);
  const auto box = m.bounding_box();
  EXPECT_NEAR(box.max().x(), 0.03, 1e-3);
  EXPECT_NEAR(box.max().z(), 0.05, 1e-3);
}

TEST(Primitives, LatheCupIsClosedWithCavity) {
  // Hollow cup: outer radius 40 mm, inner 36 mm, height 80 mm, floor 5 mm.
  const TriMesh m = make_lathe({{0, 0}, {0.04, 0}, {0.04, 0.08}, {0.036, 0.08}, {0.036, 0.005}, {0, 0.005}}, 48);
  expect_closed_outward(m);
  const double n = 48, k = n / 2 * std::sin(2 * kPi / n);  // polygon area / r^2
  const double expected = k * (0.04 * 0.04 * 0.08 - 0.036 * 0.036 * 0.075);
  EXPECT_NEAR(signed_volume(m), expected, 1e-12);
}

TEST(Primitives, TubeIsClosed) {
  std::vector<Vec3> path;
  for (int i = 0; i <= 10; ++i) {
    const double t = kPi * i / 10;
    path.emplace_back(0.03 * std::sin(t), 0, -0.03 * std::cos(t));
  }
  const TriMesh m = make_tube(path, Vec3::UnitY(), 0.005, 0.007, 16);
  expect_closed_outward(m);
}

TEST(Primitives, RejectsBadInput) {
  EXPECT_THROW(make_box({0, 1, 1}), Error);
  EXPECT_THROW(make_cylinder(0.1, 0.1, 2), Error);
  EXPECT_THROW(make_lathe({{0.1, 0}, {0.1, 1}, {0, 1}}), Error);
  EXPECT_THROW(make_sphere(-1, 2), Error);
}
