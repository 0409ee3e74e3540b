// sim::TactileSensor (Algorithm 4), tactile contacts (Eq. 1) and read_tactile. Truth:
// the cells' own frames from the hand model, brute-force integration of the Hertzian
// pressure, and the mirror symmetry of the Barrett hand about the palm's y-z plane.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "tactigrasp/collision/world.hpp"
#include "tactigrasp/core/error.hpp"
#include "tactigrasp/core/rng.hpp"
#include "tactigrasp/core/units.hpp"
#include "tactigrasp/geometry/primitives.hpp"
#include "tactigrasp/hand/hand_model.hpp"
#include "tactigrasp/sim/autograsp.hpp"
#include "tactigrasp/sim/tactile.hpp"
#include "test_models.hpp"

using namespace tg;

namespace {

using ::tg::test::barrett;

Eigen::VectorXd some_joints() {
  Eigen::VectorXd d(4);
  d << 0.4, 1.1, 0.9, 1.3;
  return barrett().joint_values(barrett().state_from_dofs(d));
}

// A palm pose away from the identity, so frames are not accidentally aligned.
Pose some_palm() { return make_pose_rpy(Vec3(0.1, -0.2, 0.3), 0.3, -0.5, 1.1); }

// A soft contact at a point of a cell's face (cell coordinates x, y), pressing along
// the cell's normal, with an ellipse a x b whose major axis makes angle `theta` with the
// cell's x axis.
sim::SoftContact contact_on_cell(int cell, double x, double y, double force, double a, double b, double theta) {
  const auto& h = barrett();
  const hand::TactileCell& c = h.cells[cell];
  const Pose T_world_cell = some_palm() * h.forward_kinematics(some_joints()).T_palm_link[c.link] * c.T_link_cell;
  sim::SoftContact s;
  s.contact.link = c.link;
  s.contact.point = T_world_cell * Vec3(x, y, 0);
  s.contact.object_normal = -T_world_cell.linear().col(2);  // the object faces the pad
  s.contact.link_normal = T_world_cell.linear().col(2);
  s.normal_force = force;
  s.a = a;
  s.b = b;
  s.major_axis = T_world_cell.linear() * Vec3(std::cos(theta), std::sin(theta), 0);
  return s;
}

// Half-extents of a cell's face, measured independently of the sensor: the row's
// u-range and column's v-range, read back from the cell's face corners in the link
// frame (the top face is the cell box's face farthest along its normal).
std::pair<double, double> face_half_extents(int cell) {
  const auto& c = barrett().cells[cell];
  // Probe along the cell's x and y axes from its centre until the point leaves the box.
  auto extent = [&](const Vec3& dir) {
    double lo = 0, hi = 0.05;
    for (int i = 0; i < 60; ++i) {
      const double mid = 0.5 * (lo + hi);
      const Vec3 p = c.T_link_cell * (mid * dir + Vec3(0, 0, -1e-6));
      (c.box.exteriorDistance(p) == 0 ? lo : hi) = mid;
    }
    return lo;
  };
  return {extent(Vec3::UnitX()), extent(Vec3::UnitY())};
}

}  // namespace

TEST(Tactile, CentredContactPutsItsForceInThatCell) {
  const auto& h = barrett();
  const sim::TactileSensor sensor(h);
  const auto k = h.forward_kinematics(some_joints());
  for (const auto& cell : h.cells) {
    const auto [hu, hv] = face_half_extents(cell.index);
    const double r = 0.8 * std::min(hu, hv);  // the ellipse lies inside the cell
    const auto frame = sensor.simulate(k, some_palm(), {contact_on_cell(cell.index, 0, 0, 7.5, r, 0.6 * r, 0.7)});
    ASSERT_EQ(frame.forces.size(), h.cells.size());
    for (std::size_t i = 0; i < frame.forces.size(); ++i)
      EXPECT_NEAR(frame.forces[i], static_cast<int>(i) == cell.index ? 7.5 : 0.0, 1e-9) << "cell " << cell.index;
  }
}

TEST(Tactile, ReadingsSumToTheContactForcesWhenEllipsesLieInsideCells) {
  const auto& h = barrett();
  const sim::TactileSensor sensor(h);
  Rng rng(5);
  std::vector<sim::SoftContact> contacts;
  double total = 0;
  std::vector<double> expected(h.cells.size(), 0.0);
  for (int n = 0; n < 12; ++n) {
    const int cell = static_cast<int>(rng.below(h.cells.size()));
    const auto [hu, hv] = face_half_extents(cell);
    // A random ellipse whose bounding circle fits inside the face around a random centre.
    const double x = rng.uniform(-0.5, 0.5) * hu, y = rng.uniform(-0.5, 0.5) * hv;
    const double room = std::min(hu - std::abs(x), hv - std::abs(y)) * 0.95;
    const double a = room * rng.uniform(0.3, 1.0), b = a * rng.uniform(0.2, 1.0);
    const double f = rng.uniform(0.5, 20);
    contacts.push_back(contact_on_cell(cell, x, y, f, a, b, rng.uniform(0, kPi)));
    total += f;
    expected[cell] += f;
  }
  const auto frame = sensor.simulate(some_joints(), some_palm(), contacts);
  EXPECT_NEAR(frame.total(), total, 1e-9);
  for (std::size_t i = 0; i < expected.size(); ++i) EXPECT_NEAR(frame.forces[i], expected[i], 1e-9);
}

TEST(Tactile, EllipseAcrossACellEdgeSplitsAsTheIntegratedPressure) {
  // A circle centred at distance d inside the +x edge of a palm cell: the cell keeps the
  // Hertzian load over {x' < d}, by brute-force quadrature of p(x, y).
  const auto& h = barrett();
  sim::TactileOptions opt;
  opt.grid = 200;
  const sim::TactileSensor sensor(h, opt);
  const int cell = 9;  // palm row 1
  const auto [hu, hv] = face_half_extents(cell);
  const double a = 0.003, d = 0.001, F = 10;
  const auto frame = sensor.simulate(some_joints(), some_palm(), {contact_on_cell(cell, hu - d, 0, F, a, a, 0)});
  double inside = 0, all = 0;
  const int n = 2000;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const double x = -a + (i + 0.5) * 2 * a / n, y = -a + (j + 0.5) * 2 * a / n;
      const double p = sim::hertz_pressure(F, a, a, x, y);
      all += p;
      if (x < d) inside += p;
    }
  EXPECT_NEAR(frame.forces[cell], F * inside / all, 0.01 * F);
  EXPECT_LT(frame.forces[cell], F * 0.95);
  // The rest falls in the 1 mm gap to the next cell and beyond it, inside the neighbour.
  EXPECT_LE(frame.total(), F + 1e-9);
}

TEST(Tactile, ContactsOffThePadOrOnUnsensedLinksReadNothing) {
  const auto& h = barrett();
  const sim::TactileSensor sensor(h);
  sim::SoftContact s = contact_on_cell(30, 0, 0, 5, 0.001, 0.001, 0);
  s.contact.link = h.link_index("f1_proximal");  // no cells there
  EXPECT_EQ(sensor.simulate(some_joints(), some_palm(), {s}).total(), 0.0);
  // 2 cm above the pad: outside the normal tolerance.
  sim::SoftContact lifted = contact_on_cell(30, 0, 0, 5, 0.001, 0.001, 0);
  lifted.contact.point -= 0.02 * lifted.contact.object_normal;
  EXPECT_EQ(sensor.simulate(some_joints(), some_palm(), {lifted}).total(), 0.0);
}

TEST(Tactile, TactileContactsAreTheActivatedCellsInThePalmFrame) {
  const auto& h = barrett();
  const auto q = some_joints();
  sim::TactileFrame frame;
  frame.forces.assign(h.cells.size(), 0.0);
  frame.forces[3] = 2.0;
  frame.forces[50] = 1e-6;  // below the threshold
  frame.forces[90] = 0.5;
  const auto contacts = sim::tactile_contacts(h, q, frame);
  ASSERT_EQ(contacts.size(), 2u);
  const auto k = h.forward_kinematics(q);
  for (const auto& c : contacts) {
    const Pose T = k.T_palm_link[h.cells[c.cell].link] * h.cells[c.cell].T_link_cell;  // Eq. 1
    EXPECT_LT((c.position - T.translation()).norm(), 1e-12);
    EXPECT_LT(c.orientation.angularDistance(Eigen::Quaterniond(T.linear())), 1e-9);
    EXPECT_EQ(c.pad, h.cells[c.cell].pad);
    EXPECT_EQ(c.force, frame.forces[c.cell]);
  }
  EXPECT_EQ(sim::pads_in_contact(h, frame), 2);
  EXPECT_EQ(frame.pad_total(h, 0), 2.0);
}

TEST(Tactile, NoiseIsSeededAndThresholded) {
  const auto& h = barrett();
  sim::TactileOptions opt;
  opt.noise_stddev = 0.05;
  opt.activation_threshold = 0.1;
  opt.noise_seed = 3;
  const std::vector<sim::SoftContact> contacts{contact_on_cell(5, 0, 0, 4, 0.002, 0.002, 0)};
  const auto a = sim::TactileSensor(h, opt).simulate(some_joints(), some_palm(), contacts);
  const auto b = sim::TactileSensor(h, opt).simulate(some_joints(), some_palm(), contacts);
  EXPECT_EQ(a.forces, b.forces);
  opt.noise_seed = 4;
  const auto c = sim::TactileSensor(h, opt).simulate(some_joints(), some_palm(), contacts);
  EXPECT_NE(a.forces, c.forces);
  for (double f : a.forces) EXPECT_TRUE(f == 0.0 || f > 0.1);
  EXPECT_NEAR(a.forces[5], 4.0, 0.3);
}

TEST(Tactile, OptionsAreValidated) {
  sim::TactileOptions o;
  o.grid = 0;
  EXPECT_THROW(o.validate(), Error);
  try {
    o.validate();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("grid"), std::string::npos);
  }
  o = {};
  o.noise_stddev = -1;
  EXPECT_THROW(sim::TactileSensor(barrett(), o), Error);
  o = {};
  o.soft.youngs_modulus = 0;
  EXPECT_THROW(o.validate(), Error);
}

namespace {

// The cell whose palm-frame centre is nearest the mirror image (x -> -x) of cell c's
// under kinematics k, if within 0.1 mm (the fingertip columns are 0.05 mm off centre in
// GraspIt!'s layout), else -1.
int mirror_cell(const hand::Kinematics& k, int c) {
  const auto& h = barrett();
  Vec3 p = h.cell_pose(k, c).translation();
  p.x() = -p.x();
  int best = -1;
  double best_d = 1e-4;
  for (const auto& other : h.cells) {
    const double d = (h.cell_pose(k, other.index).translation() - p).norm();
    if (d < best_d) best_d = d, best = other.index;
  }
  return best;
}

}  // namespace

TEST(Tactile, MirroredGraspsGiveMirroredPadImages) {
  // A sphere on the palm axis, grasped from above: the grasp is symmetric about the
  // palm's y-z plane (F1 <-> F2, the palm and thumb onto themselves).
  const auto& h = barrett();
  const geometry::TriMesh sphere = geometry::make_sphere(0.045, 4);
  collision::World world(h, sphere);
  Eigen::VectorXd d(4);
  d << 0.5, 0, 0, 0;
  Pose T = Pose::Identity();
  T.translation() = Vec3(0, 0, -0.12);  // palm below, approaching along +z
  const auto grasp = sim::autograsp(h, world, T, h.state_from_dofs(d));
  ASSERT_EQ(grasp.status, sim::AutograspStatus::ok) << grasp.message;
  for (auto model : {sim::NormalForceModel::fixed, sim::NormalForceModel::joint_torque}) {
    sim::TactileOptions opt;
    opt.soft.force_model = model;
    const auto reading = sim::read_tactile(h, world, grasp, opt);
    ASSERT_GE(reading.pads_in_contact, 2) << sim::to_string(model);
    const auto k = h.forward_kinematics(grasp.joints);
    const double total = reading.frame.total();
    for (const auto& c : h.cells) {
      const int m = mirror_cell(k, c.index);
      ASSERT_GE(m, 0) << "cell " << c.index;
      // The icosphere is mirror-symmetric, but its contacts come from FCL and the
      // reduction one by one, so the images agree to a small fraction of the load.
      EXPECT_NEAR(reading.frame.forces[c.index], reading.frame.forces[m], 0.02 * total)
          << sim::to_string(model) << " cell " << c.index << " vs " << m;
    }
    EXPECT_NEAR(reading.frame.pad_total(h, 1), reading.frame.pad_total(h, 2), 0.02 * total);
  }
}
