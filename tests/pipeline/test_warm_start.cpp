// Re-planning warm-started from experience: the starts against brute force (Eq. 6 to every
// stable grasp and every local entry, Algorithm 3's inverse-distance mean written out
// here), a failed grasp that is a stored stable grasp, bad options.
#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>

#include "experience_fixtures.hpp"
#include "test_models.hpp"
#include "tactigrasp/core/error.hpp"
#include "tactigrasp/core/rng.hpp"
#include "tactigrasp/pipeline/pipeline.hpp"
#include "tactigrasp/pipeline/warm_start.hpp"
#include "tactigrasp/sim/pose_error.hpp"

namespace tg::pipeline {
namespace {

namespace ex = tg::experience;

// Contacts on 3 pads around `centre`, spread in [0.4, 0.6] rad.
ex::GraspSignature random_signature(Rng& rng, const Vec3& centre) {
  ex::GraspSignature s;
  for (int p = 0; p < 3; ++p)
    for (int j = 0; j < 1 + static_cast<int>(rng.below(3)); ++j) {
      s.points.push_back(centre + Vec3(0.03 * p, rng.uniform(-0.01, 0.01), rng.uniform(-0.01, 0.01)));
      s.pads.push_back(p);
    }
  s.selected = Eigen::VectorXd::Constant(1, rng.uniform(0.4, 0.6));
  return s;
}

// Indices of `entries` by ascending (Eq. 6 to q, index).
std::vector<std::pair<double, int>> ranked(const std::vector<ex::GraspSignature>& entries, const ex::GraspSignature& q) {
  std::vector<std::pair<double, int>> r;
  for (int i = 0; i < static_cast<int>(entries.size()); ++i) r.emplace_back(ex::grasp_distance(entries[i], q), i);
  std::sort(r.begin(), r.end());
  return r;
}

TEST(ExperienceGoals, EqualBruteForceNeighboursMovedByTheirAlgorithm3Mean) {
  const hand::HandModel& hand = test::barrett();
  const int kStable = 12, kLocal = 40, k = 5, local = 4;
  Rng rng(31);
  std::vector<ex::GraspSignature> stable;
  std::vector<ex::LocalExperience> experience(kStable);
  for (int s = 0; s < kStable; ++s) {
    // Stable grasps 2-8 cm from the query's region; half the neighbourhoods' entries in that
    // region (closer to the query than their stable grasp: Algorithm 3 averages them), half
    // beyond their stable grasp (M = 0: identity).
    stable.push_back(random_signature(rng, Vec3(0, 0, 0.02 + 0.005 * s)));
    for (int e = 0; e < kLocal; ++e) {
      experience[s].signatures.push_back(random_signature(rng, Vec3(0, 0, s % 2 ? 0.2 : 0.0)));
      ex::Adjustment a;
      a.motion = make_pose(Vec3(rng.uniform(-0.02, 0.02), rng.uniform(-0.02, 0.02), rng.uniform(-0.01, 0.01)),
                           Vec3(rng.uniform(-1, 1), rng.uniform(-1, 1), 1).normalized(), rng.uniform(-0.3, 0.3));
      a.selected = Eigen::VectorXd::Constant(1, rng.uniform(-0.1, 0.1));
      experience[s].adjustments.push_back(a);
    }
  }
  const ex::ExperienceIndex index(stable, [&](std::size_t i) { return experience[i]; });
  const Pose T_frame_palm = make_pose(Vec3(0.1, -0.2, 0.3), Vec3(0, 1, 1).normalized(), 0.7);
  const Eigen::VectorXd dofs = hand.state_from_dofs(Eigen::VectorXd::Zero(hand.num_dofs())).dofs;
  const std::vector<int> sel = ex::selected_dofs(hand);
  ASSERT_EQ(sel.size(), 1u);  // the Barrett's spread
  int averaged = 0, identities = 0;
  for (int trial = 0; trial < 10; ++trial) {
    const ex::GraspSignature gx = random_signature(rng, Vec3::Zero());
    const auto goals = experience_goals(hand, index, gx, T_frame_palm, dofs, k, local);
    const auto truth = ranked(stable, gx);
    ASSERT_EQ(goals.size(), static_cast<std::size_t>(k));
    for (int i = 0; i < k; ++i) {
      const auto [stable_distance, s] = truth[i];
      EXPECT_EQ(goals[i].neighbour.stable.index, s);
      EXPECT_DOUBLE_EQ(goals[i].neighbour.stable.distance, stable_distance);
      // Algorithm 3 (Eq. 7) on the `local` nearest entries of neighbour s.
      const auto entries = ranked(experience[s].signatures, gx);
      int M = 0;
      for (int j = 0; j < local; ++j)
        if (entries[j].first <= stable_distance) M = j + 1;
      Pose motion = Pose::Identity();
      double spread_change = 0;
      if (M > 0) {
        double weights = 0;
        for (int j = 0; j < M; ++j) weights += 1 / entries[j].first;
        Vec3 p = Vec3::Zero();
        Eigen::Vector4d q = Eigen::Vector4d::Zero();
        const Eigen::Quaterniond q0(experience[s].adjustments[entries[0].second].motion.rotation());
        for (int j = 0; j < M; ++j) {
          const ex::Adjustment& a = experience[s].adjustments[entries[j].second];
          const double w = 1 / entries[j].first / weights;
          Eigen::Quaterniond qj(a.motion.rotation());
          if (qj.coeffs().dot(q0.coeffs()) < 0) qj.coeffs() *= -1;
          p += w * a.motion.translation();
          q += w * qj.coeffs();
          spread_change += w * a.selected[0];
        }
        Eigen::Quaterniond mean;
        mean.coeffs() = q.normalized();
        motion.linear() = mean.toRotationMatrix();
        motion.translation() = p;
        ++averaged;
      } else {
        ++identities;
      }
      EXPECT_EQ(goals[i].neighbour.used, M);
      EXPECT_TRUE(goals[i].goal.T_object_palm.isApprox(T_frame_palm * motion, 1e-12)) << "trial " << trial << " rank " << i;
      Eigen::VectorXd want = dofs;
      const auto& spread = hand.dofs[sel[0]];
      want[sel[0]] = std::clamp(dofs[sel[0]] + spread_change, spread.lower, spread.upper);
      EXPECT_NEAR((goals[i].goal.dofs - want).cwiseAbs().maxCoeff(), 0.0, 1e-12);
    }
  }
  // Both branches of Algorithm 3 were exercised.
  EXPECT_GT(averaged, 10);
  EXPECT_GT(identities, 10);
  // No contact: nothing locates the grasp, so no goal.
  ex::GraspSignature blind;
  blind.selected = Eigen::VectorXd::Constant(1, 0.5);
  EXPECT_TRUE(experience_goals(hand, index, blind, T_frame_palm, dofs, k, local).empty());
}

const ex::ExperienceData& data() { return test::small_box_data("warm_start"); }

sim::Scene box_scene() {
  geometry::ResolveOptions ro;
  ro.catalog_path = test::catalog();
  return sim::Scene::on_table(test::barrett(), sim::load_object("box", ro));
}

ExperiencePlanOptions small_plan() {
  ExperiencePlanOptions o;
  o.k_starts = 2;
  o.plan.planner.max_evaluations = 12;
  o.plan.planner.threads = 1;
  return o;
}

TEST(PlanFromExperience, AStoredStableGraspIsItsOwnFirstStart) {
  const hand::HandModel& hand = test::barrett();
  const ex::StableGrasp& g = data().stable.at(0);
  const ex::ExperienceIndex index = replanning_index(data(), "box.sqlite", hand, "box");
  sim::Scene scene = box_scene();
  const ExperiencePlan p = plan_from_experience(scene, index, {g.T_object_start, g.start_dofs}, small_plan());
  ASSERT_EQ(p.goals.size(), 1u);  // the database holds one stable grasp
  // The executed grasp reads what the database stored: Eq. 6 is 0 to its stable grasp, no
  // local entry is closer, and the first start is the failed grasp's own.
  EXPECT_EQ(p.goals[0].neighbour.stable.distance, 0.0);
  EXPECT_TRUE(p.goals[0].neighbour.adjustment.motion.isApprox(Pose::Identity(), 1e-9));
  ASSERT_EQ(p.starts.size(), 2u);  // the neighbour's, then the failed grasp's
  EXPECT_TRUE(p.starts[0].T_object_palm.isApprox(g.T_object_start, 1e-9));
  EXPECT_NEAR((p.starts[0].dofs - g.start_dofs).cwiseAbs().maxCoeff(), 0.0, 1e-9);
  EXPECT_TRUE(p.starts[1].T_object_palm.isApprox(g.T_object_start, 1e-12));
  // One warm space per start, each starting at its seed.
  ASSERT_EQ(p.plan.spaces.size(), 2u);
  EXPECT_TRUE(p.plan.spaces[0].T_reference.isApprox(p.starts[0].T_object_palm, 1e-12));
  EXPECT_EQ(p.plan.starts, 2);
  EXPECT_EQ(p.plan.result.evaluations, 12);
}

TEST(PlanFromExperience, ADisplacedGraspStartsWhereTheExperienceSendsIt) {
  const hand::HandModel& hand = test::barrett();
  const ex::StableGrasp& g = data().stable.at(0);
  const ex::ExperienceIndex index = replanning_index(data(), "box.sqlite", hand, "box");
  sim::Scene scene = box_scene();
  sim::PoseError e;
  e.x = 0.01;  // on the database's grid
  scene.set_object_pose(sim::apply_pose_error(scene.nominal_object_pose(), e, scene.nominal_com()));
  const ExperiencePlan p = plan_from_experience(scene, index, {g.T_object_start, g.start_dofs}, small_plan());
  ASSERT_EQ(p.goals.size(), 1u);
  ASSERT_GT(p.goals[0].neighbour.used, 0);
  // The goal is the executed palm moved by the adjustment, in the true object's frame...
  const Pose T_object_palm = scene.object_pose().inverse() * p.failed.T_world_palm;
  EXPECT_TRUE(p.goals[0].goal.T_object_palm.isApprox(T_object_palm * p.goals[0].neighbour.adjustment.motion, 1e-12));
  // ...and the start is backed off from it as the failed grasp's start was from its palm.
  const Pose T_object_start = scene.object_pose().inverse() * scene.nominal_object_pose() * g.T_object_start;
  EXPECT_TRUE(p.starts[0].T_object_palm.isApprox(
      p.goals[0].goal.T_object_palm * T_object_palm.inverse() * T_object_start, 1e-12));
  EXPECT_TRUE(p.starts.back().T_object_palm.isApprox(T_object_start, 1e-12));
  // The stored perturbation nearest this one brings the hand back near the stable grasp.
  EXPECT_LT((p.goals[0].goal.T_object_palm.translation() - g.T_object_palm.translation()).norm(),
            (T_object_palm.translation() - g.T_object_palm.translation()).norm());
}

TEST(PlanFromExperience, BadOptionsNameTheField) {
  const hand::HandModel& hand = test::barrett();
  auto message = [](const auto& f) {
    try {
      f();
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  ExperiencePlanOptions o;
  o.k_starts = 0;
  EXPECT_NE(message([&] { o.validate(); }).find("k_starts"), std::string::npos);
  o = {};
  o.local = 0;
  EXPECT_NE(message([&] { o.validate(); }).find("local"), std::string::npos);
  o = {};
  o.plan.mode = planning::PlanMode::global;
  EXPECT_NE(message([&] { o.validate(); }).find("plan.mode"), std::string::npos);
  PipelineOptions loop;
  loop.experience_starts = -1;
  EXPECT_NE(message([&] { loop.validate(); }).find("experience_starts"), std::string::npos);
  // A database built for another hand.
  ex::ExperienceData other = data();
  other.metadata["hand"] = "schunk_sdh";
  const std::string m = message([&] { replanning_index(other, "other.sqlite", hand, "box"); });
  EXPECT_NE(m.find("other.sqlite"), std::string::npos) << m;
  EXPECT_NE(m.find("metadata hand"), std::string::npos) << m;
  const ex::ExperienceIndex index = replanning_index(data(), "box.sqlite", hand, "box");
  EXPECT_NE(message([&] { experience_goals(hand, index, {}, Pose::Identity(), Eigen::VectorXd::Zero(4), 0, 5); })
                .find("k_starts"),
            std::string::npos);
}

}  // namespace
}  // namespace tg::pipeline
