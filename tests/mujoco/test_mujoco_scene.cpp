// The lift scene in MuJoCo (bench/mujoco_scene.hpp), the independent simulator of the lift
// test's cross-check: its bodies are the project's, the analytic pinch holds iff Coulomb
// allows it, and the convex pieces cover the non-convex catalog objects.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>

#include "mujoco_scene.hpp"
#include "tactigrasp/geometry/mesh_io.hpp"
#include "tactigrasp/physics/pinch.hpp"
#include "test_models.hpp"

namespace tg::crosscheck {
namespace {

const hand::HandModel& gripper() {
  static const hand::HandModel h = hand::HandModel::load(std::string(TG_SOURCE_DIR) + "/models/hands/parallel_jaw");
  return h;
}

physics::LiftResult mujoco_pinch(double mu, double force) {
  const physics::PinchSetup s = physics::make_pinch(gripper(), physics::pinch_cube(), physics::kPinchMass);
  physics::LiftOptions o;
  o.mu = mu;
  o.squeeze_force = force;
  return run_mujoco_lift_test(gripper(), s.object, convex_pieces(s.object.mesh), s.T_world_palm, s.state, o);
}

// 2 mu N >= m g by Coulomb; the lift's acceleration raises the need by a few per cent.
TEST(MujocoPinch, HoldsAbove) {
  const double mu = 0.5, critical = physics::kPinchMass * 9.81 / (2 * mu);
  const physics::LiftResult r = mujoco_pinch(mu, 1.15 * critical);
  ASSERT_EQ(r.status, physics::LiftStatus::ok) << r.message;
  EXPECT_FALSE(r.fell) << r.message;
  // Blocked, the jaw's drive delivers its limit.
  EXPECT_NEAR(r.delivered[0], 1.15 * critical, 0.01 * critical);
}

TEST(MujocoPinch, SlipsBelow) {
  const double mu = 0.5, critical = physics::kPinchMass * 9.81 / (2 * mu);
  const physics::LiftResult r = mujoco_pinch(mu, 0.85 * critical);
  ASSERT_EQ(r.status, physics::LiftStatus::ok) << r.message;
  EXPECT_TRUE(r.fell) << r.message;
}

TEST(MujocoScene, BodiesAndJointsAreTheProjects) {
  const hand::HandModel& hand = test::barrett();
  const geometry::TriMesh mesh = geometry::load_mesh(std::string(TG_SOURCE_DIR) + "/models/objects/cylinder.off").mesh;
  const physics::LiftObject object = physics::make_lift_object(mesh, 0.323, 1000, make_pose(Vec3(0, 0, 0)));
  const Pose T_world_palm = make_pose(Vec3(0.2, 0, 0.06), Vec3::UnitY(), -M_PI / 2);
  const Eigen::VectorXd q = hand.joint_values(hand.state_from_dofs(hand.default_dofs()));
  const physics::LiftOptions o;
  const MujocoScene scene(hand, object, convex_pieces(mesh), T_world_palm, q, o);
  const mjModel* m = scene.model();
  const auto bodies = physics::lift_link_bodies(hand, o.link_density);
  const hand::Kinematics k = hand.forward_kinematics(q);
  for (int l = 0; l < static_cast<int>(hand.links.size()); ++l) {
    const int b = scene.link_body(l);
    EXPECT_NEAR(m->body_mass[b], bodies[l].mass, 1e-12) << hand.links[l].name;
    // MuJoCo keeps the principal moments: the inertia tensor's eigenvalues.
    Eigen::SelfAdjointEigenSolver<Mat3> eig(bodies[l].inertia);
    for (int a = 0; a < 3; ++a) {
      Vec3 principal(m->body_inertia[3 * b], m->body_inertia[3 * b + 1], m->body_inertia[3 * b + 2]);
      std::sort(principal.data(), principal.data() + 3);
      EXPECT_NEAR(principal[a], eig.eigenvalues()[a], 1e-9 * eig.eigenvalues().maxCoeff()) << hand.links[l].name;
    }
    // Links start where the hand's kinematics put them at the executed joint values.
    const Vec3 at = (T_world_palm * k.T_palm_link[l]).translation();
    const Vec3 mj(scene.data()->xpos[3 * b], scene.data()->xpos[3 * b + 1], scene.data()->xpos[3 * b + 2]);
    EXPECT_LT((at - mj).norm(), 1e-9) << hand.links[l].name;
  }
  EXPECT_NEAR(m->body_mass[scene.object_body()], object.mass.mass, 1e-12);
  for (int j = 0; j < hand.num_joints(); ++j) {
    const int id = scene.joint_id(j);
    EXPECT_EQ(m->jnt_range[2 * id], hand.joints[j].lower);
    EXPECT_EQ(m->jnt_range[2 * id + 1], hand.joints[j].upper);
    EXPECT_EQ(m->jnt_limited[id], 0) << "the protocol's drives keep the range, as in ODE";
    EXPECT_NEAR(scene.joint_value(j), q[j], 1e-12);
  }
}

TEST(ConvexPieces, CupIsSplitAndCovered) {
  const geometry::TriMesh cup = geometry::load_mesh(std::string(TG_SOURCE_DIR) + "/models/objects/cup.off").mesh;
  const ConvexPieces p = convex_pieces(cup);
  EXPECT_FALSE(p.convex);
  EXPECT_GT(p.pieces.size(), 8u);
  // The grid measures the mesh's volume independently of the exact integral.
  EXPECT_NEAR(p.grid_mesh, p.mesh_volume, 0.1 * p.mesh_volume);
  // The hulls cover the walls, filling little of the cavity: the cup's one hull would be about
  // seven times the walls' volume, 64 pieces add a quarter of it.
  EXPECT_LT(p.grid_missed, 0.01 * p.grid_mesh);
  EXPECT_LT(p.grid_outside, 0.3 * p.grid_mesh);
  EXPECT_NEAR(p.hull_sum, p.mesh_volume, 0.2 * p.mesh_volume);
}

TEST(ConvexPieces, ConvexMeshIsOnePiece) {
  const ConvexPieces p = convex_pieces(physics::pinch_cylinder());
  ASSERT_TRUE(p.convex);
  ASSERT_EQ(p.pieces.size(), 1u);
  EXPECT_NEAR(p.hull_sum, p.mesh_volume, 1e-6 * p.mesh_volume);
  EXPECT_LT(p.grid_missed + p.grid_outside, 0.05 * p.mesh_volume);
}

}  // namespace
}  // namespace tg::crosscheck
