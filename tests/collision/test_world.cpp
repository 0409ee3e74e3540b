// collision::World against analytic cases: a sphere link over a box mesh (exact flat
// faces), a box link over a sphere mesh, a table half-space; shape distances.
#include <gtest/gtest.h>

#include <cmath>

#include "tactigrasp/collision/shape_distance.hpp"
#include "tactigrasp/collision/world.hpp"
#include "tactigrasp/core/error.hpp"
#include "tactigrasp/core/rng.hpp"
#include "tactigrasp/geometry/primitives.hpp"
#include "test_models.hpp"

using namespace tg;
using tg::collision::Body;
using tg::collision::World;

namespace {

using tg::test::one_link_hand;

hand::Shape sphere_shape(double r) {
  hand::Shape s;
  s.type = hand::Shape::Type::sphere;
  s.radius = r;
  return s;
}

hand::Shape box_shape(const Vec3& size) {
  hand::Shape s;
  s.type = hand::Shape::Type::box;
  s.box_size = size;
  return s;
}

constexpr double kHalf = 0.05;  // the box object is 10 cm, centred
constexpr double kR = 0.01;     // the sphere link

Pose at(double x, double y, double z) { return Pose(Eigen::Translation3d(x, y, z)); }

}  // namespace

TEST(CollisionWorld, SphereOverBoxSeparated) {
  World w(one_link_hand(sphere_shape(kR)), geometry::make_box(Vec3::Constant(2 * kHalf)));
  const double gap = 0.005;
  w.set_link_pose(0, at(0.01, -0.02, kHalf + kR + gap));
  EXPECT_FALSE(w.link_collides(0));
  EXPECT_FALSE(w.any_collision());
  EXPECT_TRUE(w.contacts(0).empty());
  EXPECT_TRUE(w.contacts(0, true).empty());
  const auto d = w.distance(0);
  EXPECT_FALSE(d.in_collision);
  EXPECT_NEAR(d.distance, gap, 1e-6);
  EXPECT_NEAR(d.point_object.z(), kHalf, 1e-6);
  EXPECT_NEAR(d.point_object.x(), 0.01, 1e-5);
  EXPECT_NEAR(d.point_object.y(), -0.02, 1e-5);
  EXPECT_NEAR(d.point_link.z(), kHalf + gap, 1e-6);
  // 5 mm clear: link_collides, any_collision and both contacts are answered by the
  // clearance bound, FCL sees distance's guard and the distance.
  EXPECT_EQ(w.counts().certified, 4u);
  EXPECT_EQ(w.counts().collide, 1u);
  EXPECT_EQ(w.counts().distance, 1u);
  EXPECT_EQ(w.counts().contacts, 0u);
}

TEST(CollisionWorld, SphereIntoBoxFaceContacts) {
  World w(one_link_hand(sphere_shape(kR)), geometry::make_box(Vec3::Constant(2 * kHalf)));
  const double depth = 0.002;
  w.set_link_pose(0, at(0.01, 0.015, kHalf + kR - depth));
  EXPECT_TRUE(w.link_collides(0));
  EXPECT_EQ(*w.link_collision(0), Body::object);
  EXPECT_TRUE(w.distance(0).in_collision);
  const auto cs = w.contacts(0);
  ASSERT_FALSE(cs.empty());
  double deepest = 0;
  for (const auto& c : cs) deepest = std::max(deepest, c.depth);
  EXPECT_NEAR(deepest, depth, 1e-6);
  for (const auto& c : cs) {
    EXPECT_EQ(c.body, Body::object);
    EXPECT_NEAR(c.point.z(), kHalf, 1e-9);                 // on the top face
    EXPECT_NEAR((c.normal - Vec3::UnitZ()).norm(), 0, 1e-9);  // the object's outward normal
    EXPECT_GT(c.depth, 0);
    EXPECT_LE(c.depth, depth + 1e-9);
    // inside the sphere's footprint on the face: radius sqrt(r^2 - (r - depth)^2)
    const double foot = std::sqrt(kR * kR - (kR - depth) * (kR - depth));
    EXPECT_LE(std::hypot(c.point.x() - 0.01, c.point.y() - 0.015), foot + 1e-6);
  }
}

TEST(CollisionWorld, GrownContactsSeeSmallGapsOnly) {
  World w(one_link_hand(sphere_shape(kR)), geometry::make_box(Vec3::Constant(2 * kHalf)));
  w.set_link_pose(0, at(0, 0, kHalf + kR + 1e-4));  // 0.1 mm gap, margin 0.2 mm
  EXPECT_FALSE(w.link_collides(0));
  EXPECT_TRUE(w.contacts(0).empty());
  const auto cs = w.contacts(0, true);
  ASSERT_FALSE(cs.empty());
  for (const auto& c : cs) EXPECT_NEAR(c.point.z(), kHalf, 1e-9);
  w.set_link_pose(0, at(0, 0, kHalf + kR + 3e-4));
  EXPECT_TRUE(w.contacts(0, true).empty());
}

TEST(CollisionWorld, BoxOverSphereMesh) {
  const double R = 0.05;
  World w(one_link_hand(box_shape(Vec3(0.02, 0.07, 0.02))), geometry::make_sphere(R, 4));
  // Box face (normal x), 3 mm from the sphere's pole (1,0,0)*R.
  const double gap = 0.003;
  w.set_link_pose(0, at(R + 0.01 + gap, 0, 0));
  EXPECT_FALSE(w.link_collides(0));
  const auto d = w.distance(0);
  EXPECT_NEAR(d.distance, gap, 1e-6);  // the pole is a mesh vertex
  EXPECT_NEAR(d.point_object.norm(), R, 1e-6);
  EXPECT_NEAR(d.point_link.x(), R + gap, 1e-6);

  // Push 1 mm in: contacts on the sphere surface with radial outward normals.
  w.set_link_pose(0, at(R + 0.01 - 0.001, 0, 0));
  EXPECT_TRUE(w.link_collides(0));
  const auto cs = w.contacts(0);
  ASSERT_FALSE(cs.empty());
  for (const auto& c : cs) {
    EXPECT_LE(c.point.norm(), R + 1e-9);
    EXPECT_GE(c.point.norm(), R * std::cos(0.1));        // within the facet's sag
    EXPECT_GT(c.normal.dot(c.point.normalized()), 0.99);  // outward
    EXPECT_GE(c.point.x(), R - 0.001 - 1e-9);             // inside the box's reach
    EXPECT_GT(c.depth, 0);
    EXPECT_LT(c.depth, 0.0011);
  }
}

TEST(CollisionWorld, ObjectPoseMovesTheObject) {
  World w(one_link_hand(sphere_shape(kR)), geometry::make_box(Vec3::Constant(2 * kHalf)));
  w.set_link_pose(0, at(0.3, 0, 0.2));
  EXPECT_FALSE(w.link_collides(0));
  const Pose T = at(0.3, 0, 0.2 - kHalf - kR - 0.002) * Pose(Eigen::AngleAxisd(0.3, Vec3::UnitZ()));
  w.set_object_pose(T);
  const auto d = w.distance(0);
  EXPECT_NEAR(d.distance, 0.002, 1e-6);
  EXPECT_NEAR((d.point_object - Vec3(0.3, 0, 0.2 - kR - 0.002)).norm(), 0, 1e-6);
  EXPECT_NEAR((d.point_link - Vec3(0.3, 0, 0.2 - kR)).norm(), 0, 1e-6);
  w.set_object_pose(at(0.3, 0, 0.2 - kHalf));
  EXPECT_TRUE(w.link_collides(0));
  for (const auto& c : w.contacts(0)) {
    EXPECT_NEAR(c.point.z(), 0.2, 1e-9);
    EXPECT_NEAR(c.normal.z(), 1.0, 1e-9);
  }
}

TEST(CollisionWorld, TableHalfSpace) {
  World w(one_link_hand(sphere_shape(kR)), geometry::make_box(Vec3::Constant(2 * kHalf)));
  w.set_table(Vec3::UnitZ(), -0.3);  // table top at z = -0.3, far below the box
  w.set_link_pose(0, at(0.3, 0, -0.3 + kR - 0.001));
  EXPECT_TRUE(w.link_collides(0));
  EXPECT_EQ(*w.link_collision(0), Body::table);
  const auto cs = w.contacts(0);
  ASSERT_EQ(cs.size(), 1u);
  EXPECT_EQ(cs[0].body, Body::table);
  EXPECT_NEAR(cs[0].point.z(), -0.3, 1e-9);
  EXPECT_NEAR(cs[0].point.x(), 0.3, 1e-6);
  EXPECT_NEAR(cs[0].normal.z(), 1.0, 1e-12);
  EXPECT_NEAR(cs[0].depth, 0.001, 1e-6);
  w.clear_table();
  EXPECT_FALSE(w.link_collides(0));
}

TEST(CollisionWorld, RejectsBadInput) {
  EXPECT_THROW(World(one_link_hand(sphere_shape(kR)), geometry::TriMesh{}), Error);
  collision::WorldOptions o;
  o.contact_margin = -1;
  EXPECT_THROW(o.validate(), Error);
  World w(one_link_hand(sphere_shape(kR)), geometry::make_box(Vec3::Constant(0.1)));
  EXPECT_THROW(w.set_table(Vec3::Zero(), 0), Error);
}

TEST(ShapeDistance, BoxCylinderSphereAnalytic) {
  const auto box = box_shape(Vec3(0.02, 0.04, 0.06));
  Vec3 n;
  EXPECT_NEAR(collision::shape_signed_distance(box, Vec3(0.03, 0, 0), &n), 0.02, 1e-12);
  EXPECT_NEAR((n - Vec3::UnitX()).norm(), 0, 1e-12);
  EXPECT_NEAR(collision::shape_signed_distance(box, Vec3(0.013, 0.024, 0), &n), 0.005, 1e-12);
  EXPECT_NEAR((n - Vec3(0.6, 0.8, 0)).norm(), 0, 1e-12);
  EXPECT_NEAR(collision::shape_signed_distance(box, Vec3(0, 0.015, 0), &n), -0.005, 1e-12);
  EXPECT_NEAR((n - Vec3::UnitY()).norm(), 0, 1e-12);

  hand::Shape cyl;
  cyl.type = hand::Shape::Type::cylinder;
  cyl.radius = 0.01;
  cyl.length = 0.04;
  EXPECT_NEAR(collision::shape_signed_distance(cyl, Vec3(0, 0.02, 0), &n), 0.01, 1e-12);
  EXPECT_NEAR(collision::shape_signed_distance(cyl, Vec3(0, 0, -0.03), &n), 0.01, 1e-12);
  EXPECT_NEAR(n.z(), -1, 1e-12);
  EXPECT_NEAR(collision::shape_signed_distance(cyl, Vec3(0.013, 0, 0.024), &n), 0.005, 1e-12);
  EXPECT_NEAR(collision::shape_signed_distance(cyl, Vec3(0.008, 0, 0), &n), -0.002, 1e-12);

  EXPECT_NEAR(collision::shape_signed_distance(sphere_shape(0.01), Vec3(0, 0.03, 0.04), &n),
              0.04, 1e-12);
  EXPECT_NEAR(collision::shape_thickness(box), 0.02, 1e-15);
  EXPECT_NEAR(collision::shape_thickness(cyl), 0.02, 1e-15);
}

TEST(ShapeDistance, MeshShapeMatchesBoxShape) {
  hand::Shape mesh;
  mesh.type = hand::Shape::Type::mesh;
  mesh.mesh = geometry::make_box(Vec3(0.02, 0.04, 0.06));
  const auto box = box_shape(Vec3(0.02, 0.04, 0.06));
  Rng rng(7);
  for (int i = 0; i < 200; ++i) {
    const Vec3 p(rng.uniform(-0.05, 0.05), rng.uniform(-0.05, 0.05), rng.uniform(-0.05, 0.05));
    EXPECT_NEAR(collision::shape_signed_distance(mesh, p), collision::shape_signed_distance(box, p),
                1e-12);
  }
}

TEST(ShapeDistance, ClosestPointOnTriangleIsClosest) {
  const Vec3 a(0, 0, 0), b(0.1, 0, 0), c(0.02, 0.07, 0.01);
  Rng rng(3);
  for (int i = 0; i < 100; ++i) {
    const Vec3 p(rng.uniform(-0.1, 0.2), rng.uniform(-0.1, 0.2), rng.uniform(-0.1, 0.1));
    const double d = (p - collision::closest_point_on_triangle(p, a, b, c)).norm();
    double brute = 1e9;
    for (int u = 0; u <= 100; ++u)
      for (int v = 0; u + v <= 100; ++v)
        brute = std::min(brute, (p - (a + (b - a) * (u / 100.0) + (c - a) * (v / 100.0))).norm());
    EXPECT_LE(d, brute + 1e-12);
    EXPECT_GT(d, brute - 2e-3);
  }
}
