#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "tactigrasp/core/error.hpp"
#include "tactigrasp/core/units.hpp"
#include "tactigrasp/geometry/mass_properties.hpp"
#include "tactigrasp/geometry/primitives.hpp"
#include "tactigrasp/geometry/solid_ops.hpp"
#include "tactigrasp/geometry/topology.hpp"

using namespace tg;
using namespace tg::geometry;

namespace {
void expect_mat_near(const Mat3& a, const Mat3& b, double tol) {
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) EXPECT_NEAR(a(i, j), b(i, j), tol) << "(" << i << "," << j << ")";
}
}  // namespace

TEST(MassProperties, BoxMatchesAnalytic) {
  const double a = 0.1, b = 0.2, c = 0.3, rho = 700;
  const MassProperties p = compute_mass_properties(make_box({a, b, c}), {.density = rho});
  ASSERT_EQ(p.status, MassStatus::kSolid);
  const double m = rho * a * b * c;
  EXPECT_NEAR(p.volume, a * b * c, 1e-15);
  EXPECT_NEAR(p.mass, m, 1e-12);
  EXPECT_TRUE(p.center_of_mass.isZero(1e-15));
  const Mat3 I = Vec3(m / 12 * (b * b + c * c), m / 12 * (a * a + c * c), m / 12 * (a * a + b * b)).asDiagonal();
  expect_mat_near(p.inertia, I, 1e-13);
  EXPECT_NEAR(p.surface_area, 2 * (a * b + b * c + a * c), 1e-15);
}

TEST(MassProperties, CylinderMatchesAnalytic) {
  const double r = 0.04, h = 0.15;
  const MassProperties p = compute_mass_properties(make_cylinder(r, h, 512), {.mass = 2.0});
  ASSERT_EQ(p.status, MassStatus::kSolid);
  EXPECT_NEAR(p.volume, kPi * r * r * h, 1e-4 * p.volume);
  EXPECT_DOUBLE_EQ(p.mass, 2.0);
  const double ixx = 2.0 / 12 * (3 * r * r + h * h), izz = 2.0 / 2 * r * r;
  expect_mat_near(p.inertia, Vec3(ixx, ixx, izz).asDiagonal(), 1e-4 * ixx);
}

TEST(MassProperties, SphereMatchesAnalytic) {
  const double r = 0.05;
  const MassProperties p = compute_mass_properties(make_sphere(r, 6), {.density = 1000});
  ASSERT_EQ(p.status, MassStatus::kSolid);
  EXPECT_NEAR(p.volume, 4.0 / 3 * kPi * r * r * r, 2e-4 * p.volume);
  const double i = 2.0 / 5 * p.mass * r * r;
  expect_mat_near(p.inertia, i * Mat3::Identity(), 5e-4 * i);
}

TEST(MassProperties, InvariantUnderRigidMotion) {
  TriMesh m = make_lathe({{0, 0}, {0.03, 0}, {0.03, 0.05}, {0.01, 0.09}, {0, 0.09}}, 24);
  const MassProperties p0 = compute_mass_properties(m);
  const Pose T = make_pose_rpy({0.3, -1.2, 2.5}, 0.4, -0.7, 1.9);
  m.transform(T);
  const MassProperties p1 = compute_mass_properties(m);
  EXPECT_NEAR(p1.volume, p0.volume, 1e-12 * p0.volume);
  EXPECT_TRUE(p1.center_of_mass.isApprox(T * p0.center_of_mass, 1e-10));
  const Mat3 R = T.linear();
  expect_mat_near(p1.inertia, R * p0.inertia * R.transpose(), 1e-9 * p0.inertia.norm());
  EXPECT_TRUE(p1.principal_moments.isApprox(p0.principal_moments, 1e-9));
}

TEST(MassProperties, OpenMeshFallbacks) {
  // A box without its top: the convex hull is the whole box again.
  TriMesh open = make_box({0.1, 0.1, 0.1});
  TriMesh topless = open;
  topless.faces.clear();
  for (const auto& f : open.faces) {
    bool top = true;
    for (int v : f) top &= open.vertices[v].z() > 0;
    if (!top) topless.faces.push_back(f);
  }
  ASSERT_EQ(topless.faces.size(), 10u);
  const MassProperties hull = compute_mass_properties(topless);
  EXPECT_EQ(hull.status, MassStatus::kConvexHull);
  EXPECT_NEAR(hull.volume, 1e-3, 1e-15);
  EXPECT_TRUE(hull.center_of_mass.isZero(1e-12));

  // Thin shell of an uncapped tube: all mass at radius r, Izz = m r^2.
  const double r = 0.05, h = 0.2;
  std::vector<std::vector<Vec3>> rings;
  for (int k = 0; k <= 1; ++k) {
    std::vector<Vec3> ring;
    for (int j = 0; j < 720; ++j) ring.emplace_back(r * std::cos(2 * kPi * j / 720), r * std::sin(2 * kPi * j / 720), h * k);
    rings.push_back(ring);
  }
  const TriMesh tube = make_ring_surface(rings);
  const MassProperties shell =
      compute_mass_properties(tube, {.mass = 1.0, .open_fallback = OpenMeshFallback::kThinShell});
  EXPECT_EQ(shell.status, MassStatus::kThinShell);
  EXPECT_NEAR(shell.mass, 1.0, 1e-12);
  EXPECT_NEAR(shell.inertia(2, 2), r * r, 1e-4 * r * r);
  EXPECT_NEAR(shell.inertia(0, 0), r * r / 2 + h * h / 12, 1e-4 * r * r);
  EXPECT_NEAR(shell.center_of_mass.z(), h / 2, 1e-12);

  // A flat square has no hull volume: the convex-hull fallback becomes a thin shell.
  TriMesh square;
  square.vertices = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  square.faces = {{0, 1, 2}, {0, 2, 3}};
  const MassProperties flat = compute_mass_properties(square, {.density = 1000});
  EXPECT_EQ(flat.status, MassStatus::kThinShell);
  EXPECT_NEAR(flat.mass, 1000 * 1.0 * 0.002, 1e-12);
  EXPECT_NE(flat.message.find("no convex hull"), std::string::npos) << flat.message;
}

// The hull of `points` in 5 other orders, each after other allocations (CGAL's own output
// follows its records' addresses), equals `first` to the last bit.
void expect_same_hull_in_any_order(std::vector<Vec3> points, const TriMesh& first, std::mt19937_64& rng) {
  const MassProperties m0 = compute_mass_properties(first);
  for (int round = 0; round < 5; ++round) {
    std::shuffle(points.begin(), points.end(), rng);
    std::vector<TriMesh> keep(round + 1, first);  // different heap layouts between rounds
    const TriMesh again = convex_hull(points);
    ASSERT_EQ(again.vertices, first.vertices);
    ASSERT_EQ(again.faces, first.faces);
    const MassProperties m = compute_mass_properties(again);
    EXPECT_EQ(m.volume, m0.volume);
    EXPECT_EQ(m.center_of_mass, m0.center_of_mass);
  }
}

// The convex-hull fallback gives the same hull, and so the same mass properties to the
// last bit, whatever order the points come in and however often it runs in a process.
TEST(MassProperties, ConvexHullIsCanonical) {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> normal;
  std::vector<Vec3> points;
  for (int i = 0; i < 2000; ++i) points.push_back(Vec3(normal(rng), normal(rng), normal(rng)) * 0.05);
  const TriMesh first = convex_hull(points);
  EXPECT_TRUE(std::is_sorted(first.faces.begin(), first.faces.end()));
  expect_same_hull_in_any_order(points, first, rng);
  // Still closed and outward: positive volume, every edge used twice.
  EXPECT_GT(signed_volume(first), 0);
  EXPECT_TRUE(analyze_mesh(first).closed);
}

TEST(MassProperties, ConvexHullOfCoplanarPointsIsCanonical) {
  // A 5 x 5 x 5 grid's surface points and its inner points: every facet holds 25 points and
  // every hull edge 5, which CGAL keeps or drops and cuts into triangles depending on its
  // records' addresses. The canonical hull is the cube itself.
  std::vector<Vec3> points;
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 5; ++j)
      for (int k = 0; k < 5; ++k) points.push_back(Vec3(i, j, k) * 0.25 - Vec3(0.5, 0.5, 0.5));
  std::mt19937_64 rng(5);
  const TriMesh first = convex_hull(points);
  EXPECT_EQ(first.vertices.size(), 8u);
  EXPECT_EQ(first.faces.size(), 12u);
  EXPECT_EQ(signed_volume(first), 1.0);
  EXPECT_TRUE(analyze_mesh(first).closed);
  expect_same_hull_in_any_order(points, first, rng);
  // A cylinder's rim (a flat base and top of 64 points each, 4 points down each side):
  // the same hull whatever the order, closed, and its volume the prism's.
  std::vector<Vec3> rim;
  for (int i = 0; i < 64; ++i)
    for (int h = 0; h < 4; ++h) {
      const double a = 2 * M_PI * i / 64;
      rim.push_back(Vec3(std::cos(a), std::sin(a), h / 3.0));
    }
  const TriMesh prism = convex_hull(rim);
  EXPECT_EQ(prism.vertices.size(), 128u);
  EXPECT_NEAR(signed_volume(prism), 64 / 2.0 * std::sin(2 * M_PI / 64), 1e-12);
  EXPECT_TRUE(analyze_mesh(prism).closed);
  expect_same_hull_in_any_order(rim, prism, rng);
}

TEST(MassProperties, EmptyAndInvalid) {
  EXPECT_EQ(compute_mass_properties(TriMesh{}).status, MassStatus::kFailed);
  EXPECT_THROW(compute_mass_properties(make_box({1, 1, 1}), {.density = -1}), Error);
  // An inward-facing closed mesh encloses negative volume: reported, not silently used.
  TriMesh inv = make_box({1, 1, 1});
  for (auto& f : inv.faces) std::swap(f[1], f[2]);
  EXPECT_EQ(compute_mass_properties(inv).status, MassStatus::kFailed);
}
