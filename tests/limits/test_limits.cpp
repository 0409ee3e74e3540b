// Inputs at the limits of what the toolkit accepts: each works (checked against an
// analytic answer or an invariant) or is refused with an error naming the field. The
// figures for the full-size cases (a 2-million-triangle mesh file, the worst-case
// 100,000-wrench set) are in docs/results/limits.md.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <random>

#include "tactigrasp/core/error.hpp"
#include "tactigrasp/geometry/mass_properties.hpp"
#include "tactigrasp/geometry/primitives.hpp"
#include "tactigrasp/geometry/topology.hpp"
#include "tactigrasp/physics/lift_test.hpp"
#include "tactigrasp/physics/pinch.hpp"
#include "tactigrasp/planning/scene_plan.hpp"
#include "tactigrasp/quality/quality.hpp"
#include "tactigrasp/sim/grasp_quality.hpp"
#include "tactigrasp/sim/grasp_request.hpp"
#include "tactigrasp/sim/scene.hpp"
#include "test_lift_options.hpp"
#include "test_models.hpp"

namespace tg {
namespace {

using test::quick_lift;

bool finite(const physics::LiftResult& r) {
  return std::isfinite(r.peak_slip_distance) && std::isfinite(r.peak_slip_angle) && std::isfinite(r.rise) &&
         std::isfinite(r.normal_force_end) && r.peak_joint_effort.allFinite();
}

// An object given as a mesh in memory, resolved as a mesh file would be (density 1000).
std::shared_ptr<const geometry::ResolvedObject> mesh_object(geometry::TriMesh mesh) {
  auto o = std::make_shared<geometry::ResolvedObject>();
  o->mass = geometry::compute_mass_properties(mesh);
  o->report = geometry::analyze_mesh(mesh);
  o->mesh = std::move(mesh);
  return o;
}

// Executes a request's grasp on the table and lifts it: the `lift` command's path.
struct Lifted {
  sim::AutograspResult grasp;
  physics::LiftResult lift;
};
Lifted grasp_and_lift(const hand::HandModel& hand, sim::Scene scene, const sim::GraspSpec& start,
                      const physics::LiftOptions& options) {
  Lifted out;
  out.grasp = sim::execute_grasp(scene, start);
  if (out.grasp.status != sim::AutograspStatus::ok) return out;
  const geometry::ResolvedObject& obj = scene.object();
  out.lift = physics::run_lift_test(hand, {obj.mesh, obj.mass, scene.object_pose()}, out.grasp.T_world_palm,
                                    out.grasp.state, options);
  return out;
}

sim::GraspRequest catalog_request(const std::string& name) {
  sim::GraspRequest r;
  r.object = name;
  r.catalog = std::string(TG_SOURCE_DIR) + "/models/objects/objects.yaml";
  r.on_table = true;
  return r;
}

TEST(Limits, TwoMillionTriangleMeshIsGraspedAndScored) {
  // A sphere of radius 5 cm as 1,001 profile points turned in 1,000 segments: 1,998,000
  // triangles. Its volume is known; the side grasp must wrap it with force closure.
  const double R = 0.05;
  std::vector<geometry::ProfilePoint> profile;
  const int n = 1000;
  for (int i = 0; i <= n; ++i) {
    const double t = M_PI * (1.0 - static_cast<double>(i) / n);  // bottom pole to top pole
    profile.push_back({i == 0 || i == n ? 0.0 : R * std::sin(t), R * std::cos(t)});
  }
  const auto object = mesh_object(geometry::make_lathe(profile, 1000));
  ASSERT_EQ(object->mesh.num_faces(), 1998000u);
  EXPECT_TRUE(object->report.closed);
  EXPECT_NEAR(object->mass.volume, 4.0 / 3.0 * M_PI * R * R * R, 1e-5 * 4.0 / 3.0 * M_PI * R * R * R);

  sim::Scene scene = sim::Scene::on_table(test::barrett(), object);
  const hand::HandModel& hand = test::barrett();
  sim::GraspSpec start{Pose::Identity(), hand.default_dofs()};
  start.T_object_palm = sim::palm_pose_from_direction(hand, hand.state_from_dofs(start.dofs), object->mesh,
                                                      object->mass.center_of_mass, Vec3::UnitX(), 0.0);
  const sim::AutograspResult grasp = sim::execute_grasp(scene, start);
  ASSERT_EQ(grasp.status, sim::AutograspStatus::ok) << grasp.message;
  const sim::GraspQualityReport q = sim::evaluate_grasp(scene, grasp);
  EXPECT_EQ(q.quality.status, quality::QualityStatus::ok) << q.quality.message;
  EXPECT_GT(q.quality.epsilon, 0.0);
}

TEST(Limits, HundredThousandWrenchesAtTheLimitAndOneMoreIsRefused) {
  // The 12 wrenches +-e_i span the cross-polytope; every other wrench lies strictly inside
  // it (|w|_1 <= 0.9). Its facets are at 1/sqrt(6) from the origin, its volume 2^6 / 6!.
  const std::size_t limit = quality::QualityOptions{}.max_points;
  ASSERT_EQ(limit, 100000u);
  quality::WrenchSet w(6, limit);
  for (int i = 0; i < 6; ++i) {
    w.col(2 * i) = Eigen::Matrix<double, 6, 1>::Unit(i);
    w.col(2 * i + 1) = -Eigen::Matrix<double, 6, 1>::Unit(i);
  }
  std::mt19937_64 rng(1);
  std::normal_distribution<double> normal;
  std::uniform_real_distribution<double> radius(0.0, 0.9);
  for (std::size_t c = 12; c < limit; ++c) {
    Eigen::Matrix<double, 6, 1> v;
    for (int i = 0; i < 6; ++i) v[i] = normal(rng);
    w.col(static_cast<Eigen::Index>(c)) = v / v.lpNorm<1>() * radius(rng);
  }
  for (bool epsilon_only : {true, false}) {
    quality::QualityOptions o;
    o.epsilon_only = epsilon_only;
    const quality::QualityResult r = quality::evaluate(w, o);
    ASSERT_EQ(r.status, quality::QualityStatus::ok) << r.message;
    EXPECT_NEAR(r.epsilon, 1.0 / std::sqrt(6.0), 1e-12);
    if (!epsilon_only) {
      EXPECT_NEAR(r.volume, 64.0 / 720.0, 1e-12);
    }
  }
  quality::WrenchSet more(6, limit + 1);
  more << w, Eigen::Matrix<double, 6, 1>::Zero();
  const quality::QualityResult refused = quality::evaluate(more);
  EXPECT_EQ(refused.status, quality::QualityStatus::too_large);
  EXPECT_NE(refused.message.find("100000"), std::string::npos) << refused.message;
}

TEST(Limits, HandWithTwentyDofsGraspsLiftsAndPlans) {
  // Five fingers of four links around a 10 cm palm, each joint its own closing DOF.
  const auto dir = std::filesystem::temp_directory_path() / ("tg_limits_hand20_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  std::ofstream urdf(dir / "hand20.urdf"), yaml(dir / "hand.yaml");
  const char* inertia = "<inertia ixx=\"2e-6\" ixy=\"0\" ixz=\"0\" iyy=\"2e-6\" iyz=\"0\" izz=\"5e-7\"/>";
  urdf << "<?xml version=\"1.0\"?>\n<robot name=\"hand20\">\n"
       << "<link name=\"palm\"><inertial><mass value=\"0.5\"/><inertia ixx=\"2e-4\" ixy=\"0\" ixz=\"0\" iyy=\"2e-4\" "
          "iyz=\"0\" izz=\"2e-4\"/></inertial><collision><origin xyz=\"0 0 -0.02\"/><geometry><box size=\"0.1 0.1 "
          "0.04\"/></geometry></collision></link>\n";
  yaml << "name: hand20\nurdf: hand20.urdf\npalm_link: palm\napproach_direction: [0, 0, 1]\ndofs:\n";
  for (int f = 0; f < 5; ++f) {
    const double a = 2 * M_PI * f / 5;
    std::string parent = "palm";
    for (int k = 0; k < 4; ++k) {
      const std::string name = "f" + std::to_string(f) + "_l" + std::to_string(k);
      const std::string origin = k == 0 ? std::to_string(0.04 * std::cos(a)) + " " + std::to_string(0.04 * std::sin(a)) + " 0\" rpy=\"0 0 " + std::to_string(a)
                                        : std::string("0 0 0.025\" rpy=\"0 0 0");
      urdf << "<link name=\"" << name << "\"><inertial><origin xyz=\"0 0 0.0125\"/><mass value=\"0.02\"/>" << inertia
           << "</inertial><collision><origin xyz=\"0 0 0.0125\"/><geometry><box size=\"0.012 0.012 0.025\"/>"
              "</geometry></collision></link>\n"
           << "<joint name=\"j_" << name << "\" type=\"revolute\"><parent link=\"" << parent << "\"/><child link=\""
           << name << "\"/><origin xyz=\"" << origin << "\"/><axis xyz=\"0 -1 0\"/><limit lower=\"0\" upper=\"1.5\" "
           << "effort=\"2\" velocity=\"1\"/></joint>\n";
      yaml << "  - {name: d_" << name << ", joint: j_" << name << ", role: close, default: 0.0}\n";
      parent = name;
    }
  }
  urdf << "</robot>\n";
  urdf.close();
  yaml.close();
  const hand::HandModel hand = hand::HandModel::load(dir.string());
  std::filesystem::remove_all(dir);
  ASSERT_EQ(hand.num_dofs(), 20);

  sim::GraspRequest request = catalog_request("sphere");
  request.approach_dir = Vec3::UnitZ();
  const sim::Scene scene = sim::request_scene(hand, request);
  const sim::GraspSpec start = sim::request_start(request, scene);
  const Lifted l = grasp_and_lift(hand, scene, start, quick_lift());
  ASSERT_EQ(l.grasp.status, sim::AutograspStatus::ok) << l.grasp.message;
  EXPECT_GE(l.grasp.links_in_contact.size(), 5u);  // every finger reaches the sphere
  EXPECT_EQ(sim::evaluate_grasp(scene, l.grasp).quality.status, quality::QualityStatus::ok);
  EXPECT_EQ(l.lift.status, physics::LiftStatus::ok) << l.lift.message;
  EXPECT_TRUE(finite(l.lift));
  ASSERT_EQ(l.lift.peak_joint_effort.size(), 20);

  planning::ScenePlanOptions po;
  po.planner.max_evaluations = 60;
  po.planner.threads = 1;
  const planning::ScenePlan plan = planning::plan_in_scene(scene, start, po);
  EXPECT_EQ(plan.result.evaluations, 60);
  ASSERT_FALSE(plan.spaces.empty());
  EXPECT_EQ(plan.spaces.front().dimension(), 26);  // 20 amplitudes (one eigengrasp per DOF) + 6 pose
}

TEST(Limits, FrictionZeroDropsAndTenHolds) {
  // The Barrett wrap around the upright catalog cylinder: without friction nothing holds it
  // up (every contact normal is horizontal on its side), with mu = 10 it holds.
  sim::GraspRequest request = catalog_request("cylinder");
  const sim::Scene scene = sim::request_scene(test::barrett(), request);
  const sim::GraspSpec start = sim::request_start(request, scene);
  physics::LiftOptions o = quick_lift();
  o.mu = 0.0;
  const Lifted frictionless = grasp_and_lift(test::barrett(), scene, start, o);
  ASSERT_EQ(frictionless.grasp.status, sim::AutograspStatus::ok) << frictionless.grasp.message;
  EXPECT_EQ(frictionless.lift.status, physics::LiftStatus::ok) << frictionless.lift.message;
  EXPECT_EQ(frictionless.lift.score, 0.0) << frictionless.lift.message;
  o.mu = 10.0;
  const Lifted sticky = grasp_and_lift(test::barrett(), scene, start, o);
  EXPECT_EQ(sticky.lift.status, physics::LiftStatus::ok) << sticky.lift.message;
  EXPECT_GT(sticky.lift.score, 0.0) << sticky.lift.message;
  EXPECT_TRUE(finite(frictionless.lift) && finite(sticky.lift));

  // The same contacts scored: frictionless point contacts give no force closure, and more
  // friction only widens the cones.
  sim::GraspQualityOptions q;
  q.mu = 0.0;
  EXPECT_NE(sim::evaluate_grasp(scene, sticky.grasp, q).quality.status, quality::QualityStatus::ok);
  q.mu = 1.0;
  const double eps1 = sim::evaluate_grasp(scene, sticky.grasp, q).quality.epsilon;
  q.mu = 10.0;
  EXPECT_GE(sim::evaluate_grasp(scene, sticky.grasp, q).quality.epsilon, eps1);
}

TEST(Limits, ObjectsOfOneMillimetreAndTwoMetres) {
  // Scaled catalog objects far outside the hand's size: every grasp ends with a status, and
  // every lift that runs stays finite and in physical bounds.
  for (double size : {0.001, 2.0}) {
    for (const Vec3& dir : {Vec3(Vec3::UnitX()), Vec3(Vec3::UnitZ())}) {
      sim::GraspRequest request = catalog_request("cylinder");
      request.scale_to = size;
      request.approach_dir = dir;
      const sim::Scene scene = sim::request_scene(test::barrett(), request);
      const Lifted l = grasp_and_lift(test::barrett(), scene, sim::request_start(request, scene), quick_lift());
      SCOPED_TRACE("size " + std::to_string(size) + " m, approach " + std::to_string(dir.z()));
      if (l.grasp.status != sim::AutograspStatus::ok) continue;
      EXPECT_EQ(l.lift.status, physics::LiftStatus::ok) << l.lift.message;
      EXPECT_TRUE(finite(l.lift));
    }
  }
  // 1 mm from the side: the hand reaches the table before the object.
  sim::GraspRequest side = catalog_request("cylinder");
  side.scale_to = 0.001;
  sim::Scene scene = sim::request_scene(test::barrett(), side);
  EXPECT_EQ(sim::execute_grasp(scene, sim::request_start(side, scene)).status,
            sim::AutograspStatus::in_collision_at_start);
}

TEST(Limits, TableAboveTheObjectIsRefused) {
  const hand::HandModel gripper = hand::HandModel::load(std::string(TG_SOURCE_DIR) + "/models/hands/parallel_jaw");
  const physics::PinchSetup s = physics::make_pinch(gripper, physics::pinch_cube(), physics::kPinchMass);
  physics::LiftOptions o = quick_lift();
  o.table_height = 0.03;  // through the 6 cm cube standing on z = 0
  try {
    physics::run_lift_test(gripper, s.object, s.T_world_palm, s.state, o);
    ADD_FAILURE() << "a table through the object was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("table_height"), std::string::npos) << e.what();
  }
  EXPECT_THROW(physics::run_lift_test_isolated(gripper, s.object, s.T_world_palm, s.state, o), Error);
  o.table_height = 0.0;
  EXPECT_EQ(physics::run_lift_test(gripper, s.object, s.T_world_palm, s.state, o).status, physics::LiftStatus::ok);
}

}  // namespace
}  // namespace tg
