// Wrench sets from contacts and evaluate(): conventions, statuses, and the GraspIt!
// sanity figure.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "tactigrasp/core/rng.hpp"
#include "tactigrasp/quality/quality.hpp"
#include "tactigrasp/quality/wrench_set.hpp"

using namespace tg::quality;
using tg::Vec3;

namespace {

// Three equatorial fingertip contacts 120 degrees apart on a sphere of radius r.
std::vector<Contact> tripod(double r, double mu, ContactModel model = ContactModel::point) {
  std::vector<Contact> c;
  for (int i = 0; i < 3; ++i) {
    const double a = 2.0 * std::numbers::pi * i / 3.0;
    Contact k;
    k.normal = Vec3(std::cos(a), std::sin(a), 0.0);
    k.position = r * k.normal;
    k.mu = mu;
    k.model = model;
    k.tangent = Vec3::UnitZ();
    if (model == ContactModel::soft) k.torsion = 0.002;
    c.push_back(k);
  }
  return c;
}

std::vector<Contact> random_contacts(tg::Rng& rng, int count, ContactModel model) {
  std::vector<Contact> c;
  for (int i = 0; i < count; ++i) {
    Contact k;
    Vec3 n(rng.normal(), rng.normal(), rng.normal());
    k.normal = n.normalized();
    // An ellipsoid-ish body: position along the normal with some anisotropy.
    k.position = Vec3(0.05 * k.normal.x(), 0.03 * k.normal.y(), 0.02 * k.normal.z());
    k.mu = rng.uniform(0.3, 1.5);
    k.model = model;
    k.torsion = 0.004;
    c.push_back(k);
  }
  return c;
}

}  // namespace

TEST(WrenchSet, PointContactConventions) {
  Contact c;
  c.position = Vec3(0.1, 0.0, 0.0);
  c.normal = Vec3(1.0, 0.0, 0.0);
  c.mu = 0.5;
  WrenchOptions o;
  o.torque_scale = 0.2;
  const WrenchSet w = contact_wrenches(c, o);
  ASSERT_EQ(w.cols(), 8);
  for (int k = 0; k < 8; ++k) {
    const Vec3 f = w.col(k).head<3>();
    EXPECT_NEAR(f.x(), -1.0, 1e-15);  // unit force into the object
    EXPECT_NEAR(f.tail<2>().norm(), 0.5, 1e-15);
    const Vec3 tau = c.position.cross(f) / 0.2;
    EXPECT_LT((w.col(k).tail<3>() - tau).norm(), 1e-15);
  }
  c.model = ContactModel::frictionless;
  const WrenchSet w0 = contact_wrenches(c, o);
  ASSERT_EQ(w0.cols(), 1);
  EXPECT_LT((w0.col(0) - (Wrench() << -1, 0, 0, 0, 0, 0).finished()).norm(), 1e-15);
}

TEST(WrenchSet, SoftContactHasTwentyEdgesWithTorsion) {
  Contact c;
  c.position = Vec3(0.0, 0.0, 0.02);
  c.normal = Vec3::UnitZ();
  c.model = ContactModel::soft;
  c.ellipse = std::make_pair(0.004, 0.001);
  WrenchOptions o;
  o.torque_scale = 0.02;
  const WrenchSet w = contact_wrenches(c, o);
  ASSERT_EQ(w.cols(), 20);
  const double e_tau = 3.0 * std::numbers::pi / 16.0 * std::sqrt(0.004 * 0.001);
  EXPECT_DOUBLE_EQ(torsion_from_ellipse(0.004, 0.001), e_tau);
  // Poles: pure normal force with torsion +- mu e_tau / rho about the normal.
  EXPECT_LT((w.col(0).head<3>() - Vec3(0, 0, -1)).norm(), 1e-15);
  EXPECT_NEAR(std::abs(w(5, 0)), e_tau / 0.02, 1e-15);
  EXPECT_NEAR(w(5, 0), -w(5, 19), 1e-15);
  // The equator ring (edges 6..13) has no torsion and full tangential friction.
  for (int k = 6; k < 14; ++k) {
    EXPECT_NEAR(w(5, k), 0.0, 1e-15);
    EXPECT_NEAR(w.col(k).head<2>().norm(), 1.0, 1e-15);
  }
}

TEST(WrenchSet, L1AndLinfSizesAndLimits) {
  const auto contacts = tripod(0.02, 1.0);
  WrenchOptions o;
  o.torque_scale = 0.02;
  const auto l1 = build_wrench_set(contacts, o);
  ASSERT_EQ(l1.status, WrenchStatus::ok);
  EXPECT_EQ(l1.wrenches.cols(), 24);
  EXPECT_EQ(l1.contact_of[23], 2);
  o.type = GwsType::linf;
  const auto linf = build_wrench_set(contacts, o);
  ASSERT_EQ(linf.status, WrenchStatus::ok);
  ASSERT_EQ(linf.wrenches.cols(), 512);
  EXPECT_LT((linf.wrenches.col(8 * 8 * 1 + 8 * 2 + 3) -
             (l1.wrenches.col(1) + l1.wrenches.col(8 + 2) + l1.wrenches.col(16 + 3)))
                .norm(),
            1e-15);
  o.max_wrenches = 500;
  const auto refused = build_wrench_set(contacts, o);
  EXPECT_EQ(refused.status, WrenchStatus::too_large);
  EXPECT_NE(refused.message.find("max_wrenches"), std::string::npos);
  EXPECT_EQ(evaluate(contacts, o).status, QualityStatus::too_large);
}

TEST(WrenchSet, BadContactsAreReported) {
  auto contacts = tripod(0.02, 1.0);
  contacts[1].normal = Vec3(0.0, 0.0, 0.0);
  WrenchOptions o;
  auto r = build_wrench_set(contacts, o);
  EXPECT_EQ(r.status, WrenchStatus::invalid_input);
  EXPECT_NE(r.message.find("contact 1"), std::string::npos) << r.message;
  contacts = tripod(0.02, 1.0, ContactModel::soft);
  contacts[2].torsion.reset();
  r = build_wrench_set(contacts, o);
  EXPECT_EQ(r.status, WrenchStatus::invalid_input);
  EXPECT_NE(r.message.find("contact 2"), std::string::npos) << r.message;
  o.torque_scale = 0.0;
  EXPECT_EQ(build_wrench_set(tripod(0.02, 1.0), o).status, WrenchStatus::invalid_input);
  EXPECT_EQ(build_wrench_set({}, WrenchOptions{}).status, WrenchStatus::invalid_input);
}

TEST(WrenchSet, TorqueScaleFromVertices) {
  const std::vector<Vec3> v = {{1, 0, 0}, {0, 2, 0}, {0, 0, -3}};
  EXPECT_DOUBLE_EQ(torque_scale_from_vertices(v, Vec3::Zero()), 3.0);
  EXPECT_DOUBLE_EQ(torque_scale_from_vertices(v, Vec3(0, 0, -3)), std::sqrt(13.0));
}

// GraspIt!'s sanity figure: a 40 mm sphere, three equatorial fingertip contacts 120
// degrees apart, mu = 1, 8-edge cones, torques about the centre over rho = the radius.
TEST(Quality, GraspItSphereTripod) {
  for (double radius : {0.02, 0.04, 20.0}) {  // unit-free: the figure cannot depend on it
    WrenchOptions o;
    o.torque_scale = radius;
    const auto r = evaluate(tripod(radius, 1.0), o);
    ASSERT_EQ(r.status, QualityStatus::ok) << r.message;
    EXPECT_NEAR(r.epsilon, 0.56, 0.01) << "radius " << radius;
    EXPECT_NEAR(r.volume, 2.2, 0.1) << "radius " << radius;
    QualityOptions eo;
    eo.epsilon_only = true;
    const auto e = evaluate(tripod(radius, 1.0), o, eo);
    EXPECT_LT(std::abs(e.epsilon - r.epsilon), 1e-12);
    RecordProperty("epsilon", std::to_string(r.epsilon));
    RecordProperty("volume", std::to_string(r.volume));
  }
}

TEST(Quality, StatusesAndNoNaN) {
  WrenchOptions o;
  o.torque_scale = 0.02;
  // Two point contacts: each cone's wrenches span a 2-D affine plane, so at most 5-D.
  auto two = tripod(0.02, 1.0);
  two.pop_back();
  auto r = evaluate(two, o);
  EXPECT_EQ(r.status, QualityStatus::lower_dimensional);
  EXPECT_LE(r.affine_dimension, 5);
  EXPECT_EQ(r.epsilon, 0.0);
  // Frictionless contacts: at most 3 wrenches span 2-D.
  auto fl = tripod(0.02, 1.0);
  for (auto& c : fl) c.model = ContactModel::frictionless;
  r = evaluate(fl, o);
  EXPECT_EQ(r.status, QualityStatus::lower_dimensional);
  EXPECT_EQ(r.affine_dimension, 2);
  // All contacts on one side: full-dimensional but not force closure.
  tg::Rng rng(3);
  auto one_side = random_contacts(rng, 6, ContactModel::point);
  for (auto& c : one_side) {
    c.normal = (c.normal + Vec3(0, 0, 3)).normalized();
    c.position = 0.02 * c.normal;
  }
  r = evaluate(one_side, o);
  EXPECT_EQ(r.status, QualityStatus::not_force_closure);
  EXPECT_EQ(r.epsilon, 0.0);
  EXPECT_GT(r.volume, 0.0);
  WrenchSet w = WrenchSet::Random(6, 30);
  w(2, 7) = std::nan("");
  r = evaluate(w);
  EXPECT_EQ(r.status, QualityStatus::invalid_input);
  QualityOptions small;
  small.max_points = 10;
  EXPECT_EQ(evaluate(WrenchSet::Random(6, 30), small).status, QualityStatus::too_large);
  EXPECT_EQ(evaluate(WrenchSet(6, 0)).status, QualityStatus::invalid_input);
}

TEST(Quality, EpsilonOnlyEqualsFullOnFrictionConeSets) {
  tg::Rng rng(2024);
  int closure = 0;
  for (int rep = 0; rep < 600; ++rep) {
    const auto model = rep % 3 == 0 ? ContactModel::soft : ContactModel::point;
    const int count = 2 + static_cast<int>(rng.below(model == ContactModel::soft ? 3 : 5));
    const auto contacts = random_contacts(rng, count, model);
    WrenchOptions o;
    o.torque_scale = 0.05;
    o.cone_edges = 4 + static_cast<int>(rng.below(6));
    const auto full = evaluate(contacts, o);
    QualityOptions eo;
    eo.epsilon_only = true;
    const auto e = evaluate(contacts, o, eo);
    ASSERT_EQ(full.status, e.status) << "rep " << rep << ": " << full.message << " / " << e.message;
    EXPECT_LE(std::abs(e.epsilon - full.epsilon), 1e-9 * full.epsilon) << "rep " << rep;
    EXPECT_FALSE(std::isnan(full.volume));
    closure += full.status == QualityStatus::ok;
  }
  EXPECT_GT(closure, 100);
}

TEST(Quality, ScalingAndPermutation) {
  tg::Rng rng(8);
  const auto contacts = random_contacts(rng, 4, ContactModel::point);
  WrenchOptions o;
  o.torque_scale = 0.05;
  const WrenchSet w = build_wrench_set(contacts, o).wrenches;
  const auto r = evaluate(w);
  ASSERT_EQ(r.status, QualityStatus::ok);
  const auto s = evaluate(WrenchSet(w * 3.0));
  EXPECT_NEAR(s.volume / r.volume, std::pow(3.0, 6), 1e-9 * std::pow(3.0, 6));
  EXPECT_NEAR(s.epsilon / r.epsilon, 3.0, 1e-12);
  for (const WrenchSet& v : {WrenchSet(w.rowwise().reverse()),    // points permuted
                             WrenchSet(w.colwise().reverse())}) {  // coordinates permuted
    const auto p = evaluate(v);
    EXPECT_NEAR(p.volume, r.volume, 1e-12 * r.volume);
    EXPECT_NEAR(p.epsilon, r.epsilon, 1e-12);
  }
}
