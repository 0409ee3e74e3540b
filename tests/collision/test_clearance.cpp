// Clearance bounds and the certified queries built on them. Truth: brute-force point-to-
// mesh distances from points sampled on the box, corner enumeration, and a World that puts
// every query to FCL (WorldOptions::certify = false), which the certified World must match
// answer for answer.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <fcl/fcl.h>

#include "collision/clearance.hpp"
#include "tactigrasp/collision/shape_distance.hpp"
#include "tactigrasp/collision/world.hpp"
#include "tactigrasp/core/rng.hpp"
#include "tactigrasp/geometry/primitives.hpp"
#include "test_models.hpp"

using namespace tg;
using tg::collision::OrientedBox;

namespace {

using tg::test::one_link_hand;

std::shared_ptr<fcl::BVHModel<fcl::OBBRSSd>> bvh_of(const geometry::TriMesh& m) {
  auto bvh = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
  std::vector<fcl::Triangle> tris;
  for (const auto& f : m.faces) tris.emplace_back(f[0], f[1], f[2]);
  bvh->beginModel(static_cast<int>(m.faces.size()), static_cast<int>(m.vertices.size()));
  bvh->addSubModel(m.vertices, tris);
  bvh->endModel();
  return bvh;
}

double point_mesh_distance(const geometry::TriMesh& m, const Vec3& p) {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& f : m.faces)
    best = std::min(best, (p - collision::closest_point_on_triangle(p, m.vertices[f[0]], m.vertices[f[1]],
                                                                    m.vertices[f[2]])).norm());
  return best;
}

// Smallest point-to-mesh distance over a grid on the box's faces: at least the
// box-to-mesh distance (a bound must never exceed it, nor, the grid being fine, this).
double sampled_distance(const geometry::TriMesh& m, const OrientedBox& b, int n = 10) {
  double best = std::numeric_limits<double>::infinity();
  for (int axis = 0; axis < 3; ++axis)
    for (double side : {-1.0, 1.0})
      for (int i = 0; i <= n; ++i)
        for (int j = 0; j <= n; ++j) {
          Vec3 p;
          p[axis] = side * b.half[axis];
          p[(axis + 1) % 3] = b.half[(axis + 1) % 3] * (2.0 * i / n - 1);
          p[(axis + 2) % 3] = b.half[(axis + 2) % 3] * (2.0 * j / n - 1);
          best = std::min(best, point_mesh_distance(m, b.centre + b.R * p));
        }
  return best;
}

Mat3 random_rotation(Rng& rng) {
  const Vec3 axis(rng.normal(), rng.normal(), rng.normal());
  return Eigen::AngleAxisd(rng.uniform(0, M_PI), axis.normalized()).toRotationMatrix();
}

std::vector<geometry::TriMesh> objects() {
  return {geometry::make_box(Vec3(0.08, 0.05, 0.12)), geometry::make_sphere(0.045, 2),
          geometry::make_ellipsoid(Vec3(0.06, 0.03, 0.04), 2), geometry::make_cylinder(0.03, 0.1, 24)};
}

std::vector<hand::Shape> link_shapes() {
  std::vector<hand::Shape> out(4);
  out[0].type = hand::Shape::Type::box;
  out[0].box_size = Vec3(0.081, 0.0255, 0.021);
  out[1].type = hand::Shape::Type::cylinder;
  out[1].radius = 0.01025;
  out[1].length = 0.023;
  out[1].T_link_shape = Pose(Eigen::AngleAxisd(0.3, Vec3::UnitX()));
  out[2].type = hand::Shape::Type::sphere;
  out[2].radius = 0.012;
  out[3].type = hand::Shape::Type::mesh;
  out[3].mesh = geometry::make_ellipsoid(Vec3(0.02, 0.01, 0.015), 1);
  out[3].mesh.transform(Pose(Eigen::Translation3d(0.004, 0, 0)));
  return out;
}

}  // namespace

TEST(ClearanceBound, NeverExceedsTheDistanceAndAgreesWithFcl) {
  Rng rng(7);
  int separated = 0, tight = 0, overlapping = 0;
  for (const auto& mesh : objects()) {
    const auto bvh = bvh_of(mesh);
    for (int i = 0; i < 60; ++i) {
      OrientedBox b;
      b.R = random_rotation(rng);
      b.half = Vec3(rng.uniform(0.002, 0.04), rng.uniform(0.002, 0.02), rng.uniform(0.002, 0.015));
      // Centres from inside the object to a few centimetres out.
      const Vec3 dir = Vec3(rng.normal(), rng.normal(), rng.normal()).normalized();
      b.centre = rng.uniform(0.0, 0.12) * dir;
      const double truth = sampled_distance(mesh, b);
      const double bound = collision::box_mesh_clearance(*bvh, mesh, b, 0.04, -1.0);
      EXPECT_LE(bound, truth + 1e-12) << "case " << i;
      EXPECT_LE(bound, 0.04);
      // A box clear by more than 2 mm is separated by the bound, mostly not by a sliver
      // (separating-axis gaps are loosest at corners facing curved surfaces).
      if (truth > 2e-3) {
        ++separated;
        EXPECT_GT(bound, 0.0) << "case " << i << " distance " << truth;
        tight += bound > std::min(0.04, truth) / 4 ? 1 : 0;
      }
      // FCL's answer for the box itself: apart wherever the bound is positive.
      fcl::CollisionObjectd object(bvh), probe(std::make_shared<fcl::Boxd>(2 * b.half));
      Pose T = Pose::Identity();
      T.linear() = b.R;
      T.translation() = b.centre;
      probe.setTransform(T);
      fcl::CollisionRequestd req;
      fcl::CollisionResultd res;
      const bool fcl_overlap = fcl::collide(&object, &probe, req, res) > 0;
      if (bound > 0) {
        EXPECT_FALSE(fcl_overlap) << "case " << i;
      }
      overlapping += fcl_overlap ? 1 : 0;
      // With a floor the search stops early, but only below the floor.
      const double stopped = collision::box_mesh_clearance(*bvh, mesh, b, 0.04, 0.01);
      EXPECT_LE(stopped, truth + 1e-12);
      EXPECT_EQ(stopped > 0.01, bound > 0.01);
      if (stopped > 0.01) {
        EXPECT_EQ(stopped, bound);
      }
    }
  }
  EXPECT_GT(separated, 100);
  EXPECT_GT(tight, separated * 8 / 10);
  EXPECT_GT(overlapping, 20);  // the cases span both sides
}

TEST(ClearanceBound, HalfSpaceAndDisplacementByCorners) {
  Rng rng(11);
  for (int i = 0; i < 200; ++i) {
    OrientedBox b{random_rotation(rng), Vec3(rng.normal(), rng.normal(), rng.normal()) * 0.05,
                  Vec3(rng.uniform(0, 0.03), rng.uniform(0, 0.03), rng.uniform(0, 0.03))};
    const Vec3 n = Vec3(rng.normal(), rng.normal(), rng.normal()).normalized();
    const double d = rng.uniform(-0.05, 0.05);
    const Mat3 R2 = random_rotation(rng);
    const Vec3 c2 = b.centre + Vec3(rng.normal(), rng.normal(), rng.normal()) * 0.01;
    double lowest = std::numeric_limits<double>::infinity(), moved = 0;
    for (int s = 0; s < 8; ++s) {
      const Vec3 corner(s & 1 ? b.half.x() : -b.half.x(), s & 2 ? b.half.y() : -b.half.y(),
                        s & 4 ? b.half.z() : -b.half.z());
      lowest = std::min(lowest, n.dot(b.centre + b.R * corner) - d);
      moved = std::max(moved, (c2 + R2 * corner - b.centre - b.R * corner).norm());
    }
    EXPECT_NEAR(collision::box_halfspace_clearance(n, d, b), lowest, 1e-15);
    const double disp = collision::box_displacement(b.half, b.R, b.centre, R2, c2);
    EXPECT_NEAR(disp, moved, 1e-15);
    // No point inside the box moves farther than its corners.
    for (int k = 0; k < 10; ++k) {
      const Vec3 p(b.half.x() * rng.uniform(-1, 1), b.half.y() * rng.uniform(-1, 1), b.half.z() * rng.uniform(-1, 1));
      EXPECT_LE((c2 + R2 * p - b.centre - b.R * p).norm(), disp + 1e-15);
    }
  }
}

TEST(CertifiedWorld, AnswersAsEveryQueryToFcl) {
  // Random walks of one link (box, cylinder, sphere, mesh) around objects with a table,
  // in steps from 10 um to 1 cm, so that certificates are both re-used and renewed and
  // many configurations graze the surface. Every answer must equal FCL's.
  Rng rng(3);
  collision::WorldOptions plain;
  plain.certify = false;
  std::uint64_t certified = 0, fcl_certified = 0, fcl_plain = 0;
  int hits = 0, queries = 0;
  for (const auto& shape : link_shapes()) {
    const auto hand = one_link_hand(shape);
    for (const auto& mesh : objects()) {
      collision::World fast(hand, mesh), ref(hand, mesh, plain);
      const Pose T_object(Eigen::AngleAxisd(0.5, Vec3(1, 2, 3).normalized()) * Eigen::Translation3d(0.01, 0, 0.02));
      for (auto* w : {&fast, &ref}) {
        w->set_object_pose(T_object);
        w->set_table(Vec3::UnitZ(), -0.045);
      }
      Pose T = T_object * Pose(Eigen::Translation3d(0.09, 0, 0));
      for (int step = 0; step < 300; ++step) {
        // Drift toward the object and away again, with a random turn.
        const double size = std::pow(10.0, rng.uniform(-5, -2));
        const Vec3 towards = (T_object.translation() - T.translation()).normalized();
        const Vec3 dir = (Vec3(rng.normal(), rng.normal(), rng.normal()) + (step % 60 < 40 ? 1.0 : -1.0) * towards).normalized();
        T.translation() += size * dir;
        T.linear() = Eigen::AngleAxisd(size * 10, Vec3(rng.normal(), rng.normal(), rng.normal()).normalized()) * T.linear();
        fast.set_link_pose(0, T);
        ref.set_link_pose(0, T);
        const auto a = fast.link_collision(0), b = ref.link_collision(0);
        ASSERT_EQ(a.has_value(), b.has_value()) << "step " << step;
        if (a) {
          EXPECT_EQ(*a, *b);
        }
        hits += a ? 1 : 0;
        ++queries;
        if (step % 3 == 0)
          for (bool grown : {true, false}) {
            const auto ca = fast.contacts(0, grown), cb = ref.contacts(0, grown);
            ASSERT_EQ(ca.size(), cb.size()) << "step " << step;
            for (std::size_t i = 0; i < ca.size(); ++i) {
              EXPECT_EQ(ca[i].point, cb[i].point);
              EXPECT_EQ(ca[i].triangle, cb[i].triangle);
              EXPECT_EQ(ca[i].body, cb[i].body);
              EXPECT_EQ(ca[i].depth, cb[i].depth);
            }
          }
      }
      certified += fast.counts().certified;
      fcl_certified += fast.counts().total();
      fcl_plain += ref.counts().total();
      EXPECT_EQ(ref.counts().certified, 0u);
    }
  }
  // The walks touched and missed; the bounds answered most queries.
  EXPECT_GT(hits, queries / 10);
  EXPECT_LT(hits, queries * 9 / 10);
  EXPECT_GT(certified, fcl_certified);
  EXPECT_LT(2 * fcl_certified, fcl_plain);
}

TEST(CertifiedWorld, GrownBoxCornerReachesBeyondOneMargin) {
  // A box grown by the contact margin m per side reaches sqrt(3) m beyond the exact box at
  // its corners. A box whose corner points at the object's face from between m and
  // sqrt(3) m away has grown contacts there, and the certified World must see them.
  const hand::HandModel hand = one_link_hand(link_shapes()[0]);
  const auto mesh = geometry::make_box(Vec3(0.08, 0.05, 0.12));  // the face x = 0.04
  collision::WorldOptions plain;
  plain.certify = false;
  const double m = collision::WorldOptions{}.contact_margin;
  const Vec3 diagonal = Vec3(1, 1, 1).normalized();
  const Mat3 R = Eigen::Quaterniond::FromTwoVectors(diagonal, -Vec3::UnitX()).toRotationMatrix();
  const Vec3 half = link_shapes()[0].box_size / 2;
  int touching = 0;
  for (double gap : {1.2 * m, 1.4 * m, 1.6 * m}) {
    collision::World fast(hand, mesh), ref(hand, mesh, plain);
    // The corner (+,+,+) of the box, turned to point along -x, sits `gap` off the face; the
    // box is small enough near that corner for no other part to come closer.
    Pose T = Pose::Identity();
    T.linear() = R;
    T.translation() = Vec3(0.04 + gap, 0, 0) - R * half;
    fast.set_link_pose(0, T);
    ref.set_link_pose(0, T);
    EXPECT_FALSE(ref.link_collision(0).has_value());
    const auto ca = fast.contacts(0, true), cb = ref.contacts(0, true);
    EXPECT_EQ(ca.size(), cb.size()) << "gap " << gap / m << " margins";
    touching += cb.empty() ? 0 : 1;
  }
  EXPECT_GT(touching, 0);  // the grown corner does reach the face
}
