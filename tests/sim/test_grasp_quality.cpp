#include <gtest/gtest.h>

#include <vector>

#include "tactigrasp/core/units.hpp"
#include "tactigrasp/geometry/primitives.hpp"
#include "tactigrasp/sim/grasp_quality.hpp"
#include "tactigrasp/quality/quality.hpp"

using namespace tg;

TEST(GraspContacts, MapsObjectContactsToTheObjectFrameAndDropsTheTable) {
  const Pose T_world_object = make_pose(Vec3(0.1, -0.2, 0.3), Vec3(1, 2, 3), 0.8);
  const Vec3 p_object(0.02, 0.0, 0.01), n_object = Vec3(1, 1, 0).normalized();
  std::vector<sim::Contact> raw(2);
  raw[0].body = collision::Body::table;
  raw[1].point = T_world_object * p_object;
  raw[1].object_normal = T_world_object.linear() * n_object;
  quality::Contact prototype;
  prototype.mu = 0.7;
  const auto c = sim::quality_contacts(raw, T_world_object, prototype);
  ASSERT_EQ(c.size(), 1u);
  EXPECT_TRUE(c[0].position.isApprox(p_object, 1e-12));
  EXPECT_TRUE(c[0].normal.isApprox(n_object, 1e-12));
  EXPECT_EQ(c[0].mu, 0.7);
}

TEST(GraspContacts, ThreeEquatorialContactsOnASphereAreForceClosure) {
  // The sphere's own vertices as contact points, centre at the origin: rho = radius.
  const double r = 0.02;
  const geometry::TriMesh sphere = geometry::make_sphere(r, 3);
  const quality::WrenchOptions w = sim::object_wrench_options(sphere, Vec3::Zero());
  EXPECT_NEAR(w.torque_scale, r, 1e-9);
  std::vector<sim::Contact> raw(3);
  for (int i = 0; i < 3; ++i) {
    const double a = 2.0 * kPi * i / 3.0;
    raw[i].object_normal = Vec3(std::cos(a), std::sin(a), 0.0);
    raw[i].point = r * raw[i].object_normal;
  }
  quality::Contact prototype;
  prototype.mu = 1.0;
  const auto q = quality::evaluate(sim::quality_contacts(raw, Pose::Identity(), prototype), w);
  EXPECT_EQ(q.status, quality::QualityStatus::ok);
  EXPECT_GT(q.epsilon, 0.5);  // GraspIt!'s sanity figure is about 0.56
  EXPECT_LT(q.epsilon, 0.6);
}
