// sim::autograsp with the Barrett BH8-280 and the parallel-jaw gripper on analytic
// objects. Truth is independent of the code under test: contacts are checked by brute
// point-to-mesh distance, penetration by sampling the link surfaces against the convex
// object's face planes, limits against the hand's URDF values.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <thread>
#include <vector>

#include "tactigrasp/collision/shape_distance.hpp"
#include "tactigrasp/collision/world.hpp"
#include "tactigrasp/core/error.hpp"
#include "tactigrasp/core/rng.hpp"
#include "tactigrasp/geometry/primitives.hpp"
#include "tactigrasp/hand/hand_model.hpp"
#include "tactigrasp/sim/autograsp.hpp"
#include "test_models.hpp"

using namespace tg;

namespace {

using ::tg::test::barrett;

// Palm z (approach) along -x of the world, palm x along world z: the fingers close across
// a vertical object's axis. The palm starts at `distance` from the origin on +x.
Pose side_grasp(double distance) {
  Mat3 R;
  R.col(0) = Vec3::UnitZ();
  R.col(1) = Vec3::UnitY();
  R.col(2) = -Vec3::UnitX();
  Pose T = Pose::Identity();
  T.linear() = R;
  T.translation() = Vec3(distance, 0, 0);
  return T;
}

double point_mesh_distance(const geometry::TriMesh& m, const Vec3& p) {
  // Brute force over faces: plane distance when the projection falls inside the
  // triangle (barycentric test), else the distance to the three edges.
  double best = std::numeric_limits<double>::infinity();
  auto seg = [](const Vec3& p, const Vec3& a, const Vec3& b) {
    const double t = std::clamp((p - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
    return (p - (a + t * (b - a))).norm();
  };
  for (const auto& f : m.faces) {
    const Vec3 &a = m.vertices[f[0]], &b = m.vertices[f[1]], &c = m.vertices[f[2]];
    const Vec3 n = (b - a).cross(c - a).normalized();
    const Vec3 q = p - n.dot(p - a) * n;
    const bool inside = (b - a).cross(q - a).dot(n) >= 0 && (c - b).cross(q - b).dot(n) >= 0 &&
                        (a - c).cross(q - c).dot(n) >= 0;
    best = std::min(best, inside ? std::abs(n.dot(p - a))
                                 : std::min({seg(p, a, b), seg(p, b, c), seg(p, c, a)}));
  }
  return best;
}

// Depth of p inside a convex mesh (<= 0 outside): min over faces of the plane distance.
double convex_depth(const geometry::TriMesh& m, const Vec3& p) {
  double depth = std::numeric_limits<double>::infinity();
  for (std::size_t f = 0; f < m.faces.size(); ++f) {
    if (m.face_area(f) <= 0) continue;
    depth = std::min(depth, -m.face_normal(f).dot(p - m.vertices[m.faces[f][0]]));
  }
  return depth;
}

// Points on the surface of a box or cylinder shape (shape frame), on a grid.
std::vector<Vec3> surface_samples(const hand::Shape& s, int n = 8) {
  std::vector<Vec3> out;
  if (s.type == hand::Shape::Type::box) {
    const Vec3 h = 0.5 * s.box_size;
    for (int axis = 0; axis < 3; ++axis)
      for (double side : {-1.0, 1.0})
        for (int i = 0; i <= n; ++i)
          for (int j = 0; j <= n; ++j) {
            Vec3 p;
            p[axis] = side * h[axis];
            p[(axis + 1) % 3] = h[(axis + 1) % 3] * (2.0 * i / n - 1);
            p[(axis + 2) % 3] = h[(axis + 2) % 3] * (2.0 * j / n - 1);
            out.push_back(p);
          }
  } else if (s.type == hand::Shape::Type::cylinder) {
    for (int i = 0; i < 4 * n; ++i)
      for (int j = 0; j <= n; ++j) {
        const double a = 2 * M_PI * i / (4 * n);
        out.emplace_back(s.radius * std::cos(a), s.radius * std::sin(a), s.length * (j / double(n) - 0.5));
      }
  }
  return out;
}

struct Checked {
  sim::AutograspResult r;
  double worst_surface = 0;  // contact point to object surface
  double worst_gap = 0;      // |gap| of contacts
  double worst_depth = 0;    // link surface samples inside the object
};

Checked grasp_and_check(const hand::HandModel& h, const geometry::TriMesh& obj, const Pose& T_palm,
                        const sim::AutograspOptions& opt = {}) {
  collision::World w(h, obj);
  Checked c;
  c.r = sim::autograsp(h, w, T_palm, h.state_from_dofs(Eigen::VectorXd::Zero(h.num_dofs())), opt);
  for (const auto& k : c.r.contacts) {
    c.worst_surface = std::max(c.worst_surface, point_mesh_distance(obj, k.point));
    c.worst_gap = std::max(c.worst_gap, std::abs(k.gap));
  }
  const auto kin = h.forward_kinematics(c.r.joints);
  for (std::size_t l = 0; l < h.links.size(); ++l)
    for (const auto& s : h.links[l].collision)
      for (const Vec3& p : surface_samples(s)) {
        const Vec3 pw = c.r.T_world_palm * kin.T_palm_link[l] * s.T_link_shape * p;
        c.worst_depth = std::max(c.worst_depth, convex_depth(obj, pw));
      }
  return c;
}

bool finger_touches(const hand::HandModel& h, const sim::AutograspResult& r, const std::string& f) {
  for (int l : r.links_in_contact)
    if (h.links[l].name.rfind(f + "_", 0) == 0) return true;
  return false;
}

void expect_limits(const hand::HandModel& h, const sim::AutograspResult& r) {
  for (int j = 0; j < h.num_joints(); ++j) {
    EXPECT_GE(r.joints[j], h.joints[j].lower - 1e-12) << h.joints[j].name;
    EXPECT_LE(r.joints[j], h.joints[j].upper + 1e-12) << h.joints[j].name;
  }
  for (int d = 0; d < h.num_dofs(); ++d) {
    EXPECT_GE(r.state.dofs[d], h.dofs[d].lower - 1e-12);
    EXPECT_LE(r.state.dofs[d], h.dofs[d].upper + 1e-12);
  }
}

void expect_good_barrett_grasp(const Checked& c) {
  const auto& h = barrett();
  ASSERT_EQ(c.r.status, sim::AutograspStatus::ok) << c.r.message;
  for (const char* f : {"f1", "f2", "f3"}) EXPECT_TRUE(finger_touches(h, c.r, f)) << f;
  EXPECT_LE(c.worst_surface, 2e-4);
  EXPECT_LE(c.worst_gap, 2e-4);
  EXPECT_LE(c.worst_depth, 2e-4);
  expect_limits(h, c.r);
  EXPECT_GT(c.r.approach_travel, 0.0);
  EXPECT_NEAR(c.r.state.dofs[0], 0.0, 0.0);  // spread does not move
}

}  // namespace

TEST(Autograsp, BarrettOnCylinder) {
  const auto obj = geometry::make_cylinder(0.035, 0.2, 96);
  const auto c = grasp_and_check(barrett(), obj, side_grasp(0.25));
  expect_good_barrett_grasp(c);
  // The palm stopped on the cylinder: its face is within the gap tolerance of r = 35 mm.
  EXPECT_NEAR(c.r.T_world_palm.translation().x(), 0.035, 2e-4);
}

TEST(Autograsp, BarrettOnBox) {
  const auto obj = geometry::make_box(Vec3(0.05, 0.06, 0.15));
  expect_good_barrett_grasp(grasp_and_check(barrett(), obj, side_grasp(0.25)));
}

TEST(Autograsp, BarrettOnSphere) {
  const auto obj = geometry::make_sphere(0.045, 3);
  expect_good_barrett_grasp(grasp_and_check(barrett(), obj, side_grasp(0.25)));
}

TEST(Autograsp, Deterministic) {
  const auto obj = geometry::make_cylinder(0.035, 0.2, 96);
  const auto a = grasp_and_check(barrett(), obj, side_grasp(0.25)).r;
  const auto b = grasp_and_check(barrett(), obj, side_grasp(0.25)).r;
  ASSERT_EQ(a.joints.size(), b.joints.size());
  for (int j = 0; j < a.joints.size(); ++j) EXPECT_EQ(a.joints[j], b.joints[j]);
  ASSERT_EQ(a.contacts.size(), b.contacts.size());
  for (std::size_t i = 0; i < a.contacts.size(); ++i) {
    EXPECT_EQ(a.contacts[i].link, b.contacts[i].link);
    EXPECT_EQ(a.contacts[i].point, b.contacts[i].point);
    EXPECT_EQ(a.contacts[i].object_normal, b.contacts[i].object_normal);
  }
  EXPECT_EQ(a.queries.collide, b.queries.collide);
}

TEST(Autograsp, BreakawayWhenProximalIsBlocked) {
  const auto& h = barrett();
  const int prox = h.joint_index("f3_proximal_joint"), dist = h.joint_index("f3_distal_joint");
  // A thin bar (6 mm square) along the thumb's flexion axis, where the middle of the
  // proximal link will be at flexion 0.8 rad.
  Eigen::VectorXd dofs = Eigen::VectorXd::Zero(4);
  dofs[3] = 0.8;
  const auto k = h.forward_kinematics(h.joint_values(h.state_from_dofs(dofs)));
  const Vec3 mid = 0.5 * (k.T_palm_joint[prox].translation() + k.T_palm_joint[dist].translation());
  const Vec3 axis = k.T_palm_joint[prox].linear() * h.joints[prox].axis;
  auto bar = geometry::make_box(Vec3(0.006, 0.006, 0.022));
  Pose T_palm_bar = Pose::Identity();
  T_palm_bar.linear() = Eigen::Quaterniond::FromTwoVectors(Vec3::UnitZ(), axis).toRotationMatrix();
  T_palm_bar.translation() = mid;
  bar.transform(T_palm_bar);

  sim::AutograspOptions opt;
  opt.approach = false;
  collision::World w(h, bar);
  const auto r = sim::autograsp(h, w, Pose::Identity(), h.state_from_dofs(Eigen::VectorXd::Zero(4)), opt);
  ASSERT_EQ(r.status, sim::AutograspStatus::ok) << r.message;
  EXPECT_TRUE(std::find(r.links_in_contact.begin(), r.links_in_contact.end(),
                        h.link_index("f3_proximal")) != r.links_in_contact.end());
  // The proximal joint stopped before 0.8 rad; the DOF and the distal joint went on.
  EXPECT_FALSE(std::isnan(r.state.frozen_joints[prox]));
  EXPECT_LT(r.joints[prox], 0.8);
  EXPECT_GT(r.state.dofs[3], r.joints[prox] + 0.3);
  const double coupled_at_stop = h.joints[dist].ratio * r.joints[prox] + h.joints[dist].offset;
  EXPECT_GT(r.joints[dist], coupled_at_stop + 0.1);
  EXPECT_NE(std::find(r.breakaway_joints.begin(), r.breakaway_joints.end(), dist), r.breakaway_joints.end());
  expect_limits(h, r);
}

TEST(Autograsp, ParallelJawClosesOnBox) {
  const auto h = hand::HandModel::load(TG_SOURCE_DIR "/models/hands/parallel_jaw");
  const auto obj = geometry::make_box(Vec3(0.04, 0.03, 0.03));
  // Palm below the box, approach +z of the world; the jaws close along x.
  const auto c = grasp_and_check(h, obj, Pose(Eigen::Translation3d(0, 0, -0.12)));
  ASSERT_EQ(c.r.status, sim::AutograspStatus::ok) << c.r.message;
  EXPECT_TRUE(std::find(c.r.links_in_contact.begin(), c.r.links_in_contact.end(),
                        h.link_index("left_jaw")) != c.r.links_in_contact.end());
  EXPECT_TRUE(std::find(c.r.links_in_contact.begin(), c.r.links_in_contact.end(),
                        h.link_index("right_jaw")) != c.r.links_in_contact.end());
  // Jaw inner faces at +-20 mm: the jaw travel is 60 - 5 - 20 = 35 mm.
  EXPECT_NEAR(c.r.state.dofs[0], 0.035, 2e-4);
  EXPECT_LE(c.worst_depth, 2e-4);
  EXPECT_LE(c.worst_surface, 2e-4);
  expect_limits(h, c.r);
}

TEST(Autograsp, Statuses) {
  const auto& h = barrett();
  const auto obj = geometry::make_cylinder(0.035, 0.2, 48);
  const auto open = h.state_from_dofs(Eigen::VectorXd::Zero(4));
  collision::World w(h, obj);
  // Palm inside the object.
  EXPECT_EQ(sim::autograsp(h, w, side_grasp(0.0), open).status, sim::AutograspStatus::in_collision_at_start);
  // Approach pointing away from the object.
  Pose away = side_grasp(0.25);
  away.linear() = -away.linear();
  away.linear().col(1) = -away.linear().col(1);  // keep it a rotation
  EXPECT_EQ(sim::autograsp(h, w, away, open).status, sim::AutograspStatus::approach_missed);
  // Without approach and far away, the fingers close on nothing.
  sim::AutograspOptions no_approach;
  no_approach.approach = false;
  const auto far = sim::autograsp(h, w, side_grasp(0.5), open, no_approach);
  EXPECT_EQ(far.status, sim::AutograspStatus::no_contact);
  for (int d = 1; d < 4; ++d) EXPECT_DOUBLE_EQ(far.state.dofs[d], h.dofs[d].upper);
  // One closing step is not enough.
  no_approach.max_steps = 1;
  EXPECT_EQ(sim::autograsp(h, w, side_grasp(0.5), open, no_approach).status, sim::AutograspStatus::failsafe);
  sim::AutograspOptions bad;
  bad.gap_tolerance = 0;
  EXPECT_THROW(sim::autograsp(h, w, side_grasp(0.25), open, bad), Error);
}

TEST(Autograsp, StopsAtTheTable) {
  // The object is far to the side; the palm approaches the table top (z = 0) from above.
  const auto& h = barrett();
  collision::World w(h, geometry::make_box(Vec3::Constant(0.05)));
  w.set_object_pose(Pose(Eigen::Translation3d(1.0, 0, 0.025)));
  w.set_table(Vec3::UnitZ(), 0.0);
  Pose T = Pose::Identity();
  T.linear() = Eigen::AngleAxisd(M_PI, Vec3::UnitX()).toRotationMatrix();  // approach -z
  T.translation() = Vec3(0, 0, 0.3);
  const auto r = sim::autograsp(h, w, T, h.state_from_dofs(Eigen::VectorXd::Zero(4)));
  ASSERT_EQ(r.status, sim::AutograspStatus::ok) << r.message;
  ASSERT_FALSE(r.contacts.empty());
  for (const auto& c : r.contacts) {
    EXPECT_EQ(c.body, collision::Body::table);
    EXPECT_NEAR(c.point.z(), 0.0, 1e-9);
    EXPECT_NEAR(c.object_normal.z(), 1.0, 1e-12);
    EXPECT_NE(c.link, h.link_index("palm"));  // the open fingers reach below the palm
  }
  EXPECT_GT(r.T_world_palm.translation().z(), 0.02);
  EXPECT_FALSE(w.any_collision());
}

TEST(Autograsp, SameResultInParallelWorlds) {
  // Each thread owns its World; results equal the sequential ones bit for bit.
  const auto& h = barrett();
  const auto obj = geometry::make_sphere(0.045, 3);
  const auto open = h.state_from_dofs(Eigen::VectorXd::Zero(4));
  std::vector<Pose> poses;
  for (int i = 0; i < 4; ++i) {
    Pose T = side_grasp(0.25);
    T = Pose(Eigen::AngleAxisd(0.4 * i, Vec3::UnitZ())) * T;
    poses.push_back(T);
  }
  std::vector<Eigen::VectorXd> seq(poses.size()), par(poses.size());
  {
    collision::World w(h, obj);
    for (std::size_t i = 0; i < poses.size(); ++i) seq[i] = sim::autograsp(h, w, poses[i], open).joints;
  }
  std::vector<std::thread> threads;
  for (std::size_t i = 0; i < poses.size(); ++i)
    threads.emplace_back([&, i] {
      collision::World w(h, obj);
      par[i] = sim::autograsp(h, w, poses[i], open).joints;
    });
  for (auto& t : threads) t.join();
  for (std::size_t i = 0; i < poses.size(); ++i) EXPECT_EQ(seq[i], par[i]);
}

TEST(Autograsp, CertifiedQueriesChangeNothing) {
  // The oracle: a World that puts every query to FCL (WorldOptions::certify = false) steps
  // through the same configurations one by one. Random palm poses around several objects,
  // some with a table, random spreads and start flexions, default and 1 mm steps: every
  // field of the outcome equals the reference bit for bit, with far fewer FCL queries.
  const auto& h = barrett();
  collision::WorldOptions plain;
  plain.certify = false;
  const std::vector<geometry::TriMesh> objects = {
      geometry::make_box(Vec3(0.06, 0.08, 0.12)), geometry::make_sphere(0.045, 3),
      geometry::make_cylinder(0.033, 0.12, 48), geometry::make_ellipsoid(Vec3(0.05, 0.03, 0.06), 3)};
  Rng rng(5);
  std::uint64_t fcl_fast = 0, fcl_ref = 0;
  int grasps = 0, touching = 0;
  for (const auto& obj : objects) {
    collision::World fast(h, obj), ref(h, obj, plain);
    for (int i = 0; i < 30; ++i) {
      const bool table = i % 3 == 0;
      for (auto* w : {&fast, &ref}) {
        if (table) w->set_table(Vec3::UnitZ(), -0.06);
        else w->clear_table();
      }
      // Palm 25 cm out along a random direction, approaching the object's centre, rolled.
      const Vec3 dir = Vec3(rng.normal(), rng.normal(), table ? std::abs(rng.normal()) : rng.normal()).normalized();
      const Vec3 z = -dir;
      const Vec3 x = z.unitOrthogonal();
      Pose T = Pose::Identity();
      T.linear().col(0) = x;
      T.linear().col(1) = z.cross(x);
      T.linear().col(2) = z;
      T.linear() = T.linear() * Eigen::AngleAxisd(rng.uniform(-M_PI, M_PI), Vec3::UnitZ()).toRotationMatrix();
      T.translation() = 0.25 * dir + Vec3(rng.normal(), rng.normal(), rng.normal()) * 0.01;
      Eigen::VectorXd dofs(4);
      dofs << rng.uniform(0, M_PI), rng.uniform(0, 0.5), rng.uniform(0, 0.5), rng.uniform(0, 0.5);
      sim::AutograspOptions opt;
      if (i % 5 == 4) opt.max_sweep = 0.001;
      const auto a = sim::autograsp(h, fast, T, h.state_from_dofs(dofs), opt);
      const auto b = sim::autograsp(h, ref, T, h.state_from_dofs(dofs), opt);
      ++grasps;
      touching += a.contacts.empty() ? 0 : 1;
      ASSERT_EQ(a.status, b.status) << "grasp " << grasps;
      EXPECT_EQ(a.message, b.message);
      EXPECT_TRUE(a.T_world_palm.matrix() == b.T_world_palm.matrix());
      EXPECT_EQ(a.approach_travel, b.approach_travel);
      EXPECT_EQ(a.state.dofs, b.state.dofs);
      for (int j = 0; j < h.num_joints(); ++j)
        EXPECT_TRUE(a.state.frozen_joints[j] == b.state.frozen_joints[j] ||
                    (std::isnan(a.state.frozen_joints[j]) && std::isnan(b.state.frozen_joints[j])));
      EXPECT_EQ(a.joints, b.joints);
      EXPECT_EQ(a.breakaway_joints, b.breakaway_joints);
      EXPECT_EQ(a.links_in_contact, b.links_in_contact);
      EXPECT_EQ(a.steps, b.steps);
      EXPECT_EQ(a.collision_checks, b.collision_checks);
      ASSERT_EQ(a.contacts.size(), b.contacts.size()) << "grasp " << grasps;
      for (std::size_t k = 0; k < a.contacts.size(); ++k) {
        EXPECT_EQ(a.contacts[k].link, b.contacts[k].link);
        EXPECT_EQ(a.contacts[k].body, b.contacts[k].body);
        EXPECT_EQ(a.contacts[k].triangle, b.contacts[k].triangle);
        EXPECT_EQ(a.contacts[k].point, b.contacts[k].point);
        EXPECT_EQ(a.contacts[k].object_normal, b.contacts[k].object_normal);
        EXPECT_EQ(a.contacts[k].link_normal, b.contacts[k].link_normal);
        EXPECT_EQ(a.contacts[k].gap, b.contacts[k].gap);
      }
      EXPECT_EQ(b.queries.certified, 0u);
      fcl_fast += a.queries.total();
      fcl_ref += b.queries.total();
    }
  }
  EXPECT_GT(touching, grasps * 3 / 4);
  EXPECT_LT(4 * fcl_fast, fcl_ref);
}
