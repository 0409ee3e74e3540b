// Soft contacts (sim/soft_contact.hpp) and the local surface fit (geometry/surface_fit.hpp).
// Truth: analytic curvatures of spheres, cylinders and planes; the Winkler mattress
// integral for a sphere on a flat pad; numerical quadrature of the Hertzian pressure;
// torque balance of the joint-torque force model.
#include <gtest/gtest.h>

#include <cmath>

#include "tactigrasp/collision/world.hpp"
#include "tactigrasp/core/error.hpp"
#include "tactigrasp/core/rng.hpp"
#include "tactigrasp/core/units.hpp"
#include "tactigrasp/geometry/primitives.hpp"
#include "tactigrasp/geometry/surface_fit.hpp"
#include "tactigrasp/hand/hand_model.hpp"
#include "tactigrasp/sim/grasp_quality.hpp"
#include "tactigrasp/sim/autograsp.hpp"
#include "tactigrasp/sim/soft_contact.hpp"
#include "test_models.hpp"

using namespace tg;

namespace {

using ::tg::test::barrett;

// Points on a sphere of radius R centred at c within angle `spread` of direction n.
std::vector<Vec3> sphere_cap(const Vec3& c, double R, const Vec3& n, double spread, int count, Rng& rng) {
  std::vector<Vec3> pts;
  while (static_cast<int>(pts.size()) < count) {
    const Vec3 d = Vec3(rng.normal(), rng.normal(), rng.normal()).normalized();
    if (d.dot(n) >= std::cos(spread)) pts.push_back(c + R * d);
  }
  return pts;
}

}  // namespace

TEST(SurfaceFit, SphereCylinderAndPlaneCurvatures) {
  Rng rng(1);
  const double R = 0.03;
  const Vec3 n = Vec3(0.2, -0.5, 0.8).normalized();
  const auto sphere = sphere_cap(Vec3(0.1, 0.2, 0.3), R, n, 0.2, 40, rng);
  const auto s = geometry::fit_local_quadric(sphere, Vec3(0.1, 0.2, 0.3) + R * n, n);
  ASSERT_EQ(s.status, geometry::LocalCurvature::Status::ok);
  // A quadric matches a sphere to second order only: within 3 % over a 0.2 rad cap.
  EXPECT_NEAR(s.k1, 1 / R, 0.03 / R);
  EXPECT_NEAR(s.k2, 1 / R, 0.03 / R);

  // Cylinder of radius r about the z axis, touched at (r, 0, 0) with normal +x: k1 = 1/r
  // around the axis (direction y), k2 = 0 along it.
  const double r = 0.02;
  std::vector<Vec3> cyl;
  for (int i = 0; i < 50; ++i) {
    const double t = rng.uniform(-0.25, 0.25), z = rng.uniform(-0.006, 0.006);
    cyl.emplace_back(r * std::cos(t), r * std::sin(t), z);
  }
  const auto c = geometry::fit_local_quadric(cyl, Vec3(r, 0, 0), Vec3::UnitX());
  EXPECT_NEAR(c.k1, 1 / r, 0.03 / r);
  EXPECT_NEAR(c.k2, 0, 0.01 / r);
  EXPECT_NEAR(std::abs(c.dir1.dot(Vec3::UnitY())), 1, 1e-6);

  // A concave cylinder (the inside of a pipe) has negative curvature.
  for (auto& p : cyl) p.x() = 2 * r - p.x();
  const auto concave = geometry::fit_local_quadric(cyl, Vec3(r, 0, 0), Vec3::UnitX());
  EXPECT_NEAR(concave.k2, -1 / r, 0.03 / r);

  std::vector<Vec3> plane;
  for (int i = 0; i < 20; ++i) plane.emplace_back(rng.uniform(-0.01, 0.01), rng.uniform(-0.01, 0.01), 0.0);
  const auto p = geometry::fit_local_quadric(plane, Vec3::Zero(), Vec3::UnitZ());
  EXPECT_NEAR(p.k1, 0, 1e-9);
  EXPECT_NEAR(p.k2, 0, 1e-9);
  EXPECT_EQ(geometry::fit_local_quadric(std::vector<Vec3>{Vec3::Zero()}, Vec3::Zero(), Vec3::UnitZ()).status,
            geometry::LocalCurvature::Status::too_few_points);
}

TEST(SurfaceFit, MeshNeighbourhoodsOfASphereAndACylinder) {
  const double R = 0.04;
  const geometry::TriMesh sphere = geometry::make_sphere(R, 4);
  const geometry::SurfaceIndex index(sphere);
  Rng rng(2);
  for (int i = 0; i < 10; ++i) {
    const Vec3 n = Vec3(rng.normal(), rng.normal(), rng.normal()).normalized();
    const auto c = index.curvature(R * n, n);
    ASSERT_EQ(c.status, geometry::LocalCurvature::Status::ok);
    EXPECT_NEAR(c.k1, 1 / R, 0.05 / R);
    EXPECT_NEAR(c.k2, 1 / R, 0.05 / R);
  }
  // A short cylinder (its side vertices are the two rims, 8 mm apart) near mid-height.
  const double r = 0.03;
  const geometry::TriMesh cyl = geometry::make_cylinder(r, 0.008, 96);
  const auto c = geometry::SurfaceIndex(cyl).curvature(Vec3(0, r, 0.001), Vec3::UnitY());
  EXPECT_NEAR(c.k1, 1 / r, 0.05 / r);
  EXPECT_NEAR(c.k2, 0, 0.05 / r);
  EXPECT_NEAR(std::abs(c.dir1.x()), 1, 1e-3);
  // Normals filter the far side of a thin wall: a 2 mm plate reads flat, not folded.
  const geometry::TriMesh plate = geometry::make_box(Vec3(0.01, 0.01, 0.002));
  const auto f = geometry::SurfaceIndex(plate).curvature(Vec3(0, 0, 0.001), Vec3::UnitZ());
  EXPECT_NEAR(f.k1, 0, 1e-6);
  EXPECT_NEAR(f.k2, 0, 1e-6);
}

TEST(SoftContact, HertzianPressureIntegratesToTheForce) {
  const double F = 7, a = 0.004, b = 0.0015;
  double sum = 0;
  const int n = 1000;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      sum += sim::hertz_pressure(F, a, b, -a + (i + 0.5) * 2 * a / n, -b + (j + 0.5) * 2 * b / n);
  EXPECT_NEAR(sum * (2 * a / n) * (2 * b / n), F, 1e-3 * F);
  EXPECT_EQ(sim::hertz_pressure(F, a, b, a, 0.0), 0.0);
}

TEST(SoftContact, SphereOnAFlatPadMatchesTheMattressModel) {
  // A sphere of radius R pressed with force F into a mattress of modulus E and height h:
  // p(r) = (E/h)(delta - r^2 / 2R) over r < a, a^2 = 2 R delta, so F = (E/h) pi R delta^2.
  // The ellipse of the code must be that circle, for a sphere mesh touching the palm.
  const auto& h = barrett();
  const double R = 0.035;
  const geometry::TriMesh sphere = geometry::make_sphere(R, 4);
  const geometry::SurfaceIndex index(sphere);
  sim::SoftContactOptions o;
  o.force_model = sim::NormalForceModel::fixed;
  const Eigen::VectorXd q = h.joint_values(h.state_from_dofs(h.default_dofs()));
  for (double F : {1.0, 10.0, 25.0}) {
    o.fixed_force = F;
    // The palm at the identity; the sphere rests on it at the palm centre.
    const Pose T_world_object = make_pose(Vec3(0, 0, R));
    sim::Contact c;
    c.link = h.palm_link;
    c.point = Vec3(0, 0, 0);
    c.object_normal = -Vec3::UnitZ();
    c.link_normal = Vec3::UnitZ();
    const auto s = sim::soft_contacts(h, q, Pose::Identity(), {c}, index, T_world_object, o);
    ASSERT_EQ(s.size(), 1u);
    // delta from the force balance by bisection (independent of the closed form).
    double lo = 0, hi = 0.01;
    for (int i = 0; i < 100; ++i) {
      const double d = 0.5 * (lo + hi);
      ((o.youngs_modulus / o.mattress_height) * kPi * R * d * d < F ? lo : hi) = d;
    }
    const double a = std::sqrt(2 * R * lo);
    EXPECT_NEAR(s[0].a, a, 0.03 * a) << F;
    EXPECT_NEAR(s[0].b, a, 0.03 * a) << F;
    EXPECT_NEAR(s[0].R1, R, 0.05 * R);
    EXPECT_NEAR(s[0].torsion, 3 * kPi / 16 * std::sqrt(s[0].a * s[0].b), 1e-15);
    EXPECT_EQ(s[0].normal_force, F);
  }
}

TEST(SoftContact, CrossedCylindersOnTheFingertip) {
  // A cylinder of radius r across the fingertip's rounded tip (radius 10.25 mm, axis the
  // link's z): with the cylinder's axis along the tip's, the relative curvatures are
  // 1/r + 1/rt across and 0 (clamped) along; crossed at 90 deg they are 1/r and 1/rt.
  const auto& h = barrett();
  const int link = h.link_index("f1_distal");
  const double rt = 0.01025, r = 0.02;
  const Vec3 tip_axis_centre(0.04875, 0.00075, 0);  // the tip cylinder, link frame (URDF)
  const Vec3 p = tip_axis_centre + Vec3(rt, 0, 0);   // the very tip, outward +x
  const auto lc = sim::link_curvature(h.links[link], p);
  EXPECT_NEAR(lc.k1, 1 / rt, 1e-9);
  EXPECT_NEAR(lc.k2, 0, 1e-12);
  EXPECT_NEAR(std::abs(lc.dir1.y()), 1, 1e-9);  // around the z axis at the +x point

  const Eigen::VectorXd q = h.joint_values(h.state_from_dofs(h.default_dofs()));
  const Pose T_palm_link = h.forward_kinematics(q).T_palm_link[link];
  sim::SoftContactOptions o;
  o.force_model = sim::NormalForceModel::fixed;
  for (bool crossed : {false, true}) {
    // The object cylinder touching p from +x (its outward normal at the contact is -x),
    // its axis along the tip's (z) or across it (y). Short, so that its side vertices
    // (two rims) lie within the fit's neighbourhood.
    const geometry::TriMesh cyl = geometry::make_cylinder(r, 0.008, 128);
    const Pose T_link_object = make_pose(p + Vec3(r, 0, 0), Vec3::UnitX(), crossed ? kPi / 2 : 0);
    const geometry::SurfaceIndex index(cyl);
    sim::Contact c;
    c.link = link;
    c.point = T_palm_link * p;
    c.object_normal = T_palm_link.linear() * -Vec3::UnitX();
    const auto s = sim::soft_contacts(h, q, Pose::Identity(), {c}, index, T_palm_link * T_link_object, o);
    ASSERT_EQ(s.size(), 1u);
    if (!crossed) {
      // Parallel axes: 1/R' = 1/r + 1/rt across, 0 along -> clamped at max_relative_radius.
      EXPECT_NEAR(1 / s[0].R1, 1 / r + 1 / rt, 0.03 / rt);
      EXPECT_NEAR(s[0].R2, o.max_relative_radius, 1e-9);
    } else {
      // Crossed: 1/rt across the tip (y), 1/r along it (z).
      EXPECT_NEAR(s[0].R1, rt, 0.03 * rt);
      EXPECT_NEAR(s[0].R2, r, 0.03 * r);
    }
    // Either way the least curved direction, the long axis, is the tip's axis z.
    EXPECT_NEAR(std::abs((T_palm_link.linear().transpose() * s[0].major_axis).z()), 1, 1e-3) << crossed;
    EXPECT_GT(s[0].a, s[0].b);
  }
}

TEST(SoftContact, JointTorqueForcesBalanceTheJointsAndThePalm) {
  const auto& h = barrett();
  const geometry::TriMesh sphere = geometry::make_sphere(0.04, 4);
  collision::World world(h, sphere);
  Eigen::VectorXd d(4);
  d << 0.0, 0, 0, 0;
  const auto g = sim::autograsp(h, world, make_pose(Vec3(0, 0, -0.12)), h.state_from_dofs(d));
  ASSERT_EQ(g.status, sim::AutograspStatus::ok);
  sim::SoftContactOptions o;
  const auto N = sim::normal_forces(h, g.joints, g.T_world_palm, g.contacts, o);
  ASSERT_EQ(N.size(), g.contacts.size());
  // Each fingertip's contacts balance its distal joint's 0.5 N m exactly.
  const auto k = h.forward_kinematics(g.joints);
  Vec3 push = Vec3::Zero();
  double palm_push = 0;
  int fingertips = 0;
  for (int link : h.fingertip_links()) {
    const int j = h.links[link].parent_joint;
    const Pose T_joint = g.T_world_palm * k.T_palm_joint[j];
    const Vec3 axis = T_joint.linear() * h.joints[j].axis;
    double torque = 0;
    bool any = false;
    for (std::size_t i = 0; i < g.contacts.size(); ++i) {
      if (g.contacts[i].link != link) continue;
      any = true;
      EXPECT_GE(N[i], 0);
      torque += N[i] * axis.cross(g.contacts[i].point - T_joint.translation()).dot(-g.contacts[i].object_normal);
    }
    if (!any) continue;
    ++fingertips;
    EXPECT_NEAR(std::abs(torque), o.joint_torque, 1e-6) << h.links[link].name;
  }
  EXPECT_GE(fingertips, 2);
  for (std::size_t i = 0; i < g.contacts.size(); ++i) {
    if (g.contacts[i].link == h.palm_link) palm_push += N[i] * -g.contacts[i].object_normal.z();
    else push += N[i] * -g.contacts[i].object_normal;
  }
  // The palm (normal +z) pushes back what the fingers press toward it, when they do.
  if (push.z() < 0) {
    EXPECT_NEAR(palm_push, -push.z(), 0.02 * -push.z());
  }
  // Fixed model: 10 N on every object contact.
  o.force_model = sim::NormalForceModel::fixed;
  for (double n : sim::normal_forces(h, g.joints, g.T_world_palm, g.contacts, o)) EXPECT_EQ(n, 10.0);
}

TEST(SoftContact, QualityContactsCarryTheirEllipses) {
  sim::SoftContact s;
  s.contact.point = Vec3(0.01, 0, 0);
  s.contact.object_normal = Vec3::UnitX();
  s.a = 0.004;
  s.b = 0.002;
  s.torsion = 3 * kPi / 16 * std::sqrt(s.a * s.b);
  s.major_axis = Vec3::UnitY();
  const Pose T_world_object = make_pose(Vec3(1, 2, 3), Vec3::UnitZ(), kPi / 2);
  const auto q = sim::quality_contacts(std::vector<sim::SoftContact>{s}, T_world_object, 0.7);
  ASSERT_EQ(q.size(), 1u);
  EXPECT_EQ(q[0].model, quality::ContactModel::soft);
  EXPECT_EQ(q[0].mu, 0.7);
  EXPECT_LT((T_world_object * q[0].position - s.contact.point).norm(), 1e-12);
  EXPECT_LT((T_world_object.linear() * q[0].normal - s.contact.object_normal).norm(), 1e-12);
  EXPECT_EQ(q[0].ellipse->first, s.a);
  EXPECT_NEAR(*q[0].torsion, quality::torsion_from_ellipse(s.a, s.b), 1e-15);
}

TEST(SoftContact, OptionsAreValidated) {
  sim::SoftContactOptions o;
  o.mattress_height = -1;
  EXPECT_THROW(o.validate(), Error);
  o = {};
  o.fit.min_points = 2;
  EXPECT_THROW(o.validate(), Error);
  EXPECT_THROW(sim::normal_force_model_from_string("static"), Error);
  EXPECT_EQ(sim::normal_force_model_from_string("fixed"), sim::NormalForceModel::fixed);
}
