// The commands with the shipped parallel-jaw gripper: its DOF's role, a pinch of the
// catalog cylinder from above (contacts on the top face and on both sides of the 70 mm
// cylinder), a plan whose grasp file replays to the planned quality, a lift that holds,
// and --spread refused with the missing role named.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <string>

#include "cli/run_command.hpp"

namespace {

using CliRun = tg::test::CommandResult;

const std::string kGripper = std::string(TG_SOURCE_DIR) + "/models/hands/parallel_jaw";

CliRun run_cli(const std::string& args, bool with_stderr = false) {
  return tg::test::run_command(std::string(TG_BINARY_DIR) + "/bin/tactigrasp " + args + " --hand " + kGripper +
                               (with_stderr ? " 2>&1" : " 2>/dev/null"));
}

// The catalog cylinder: radius 35 mm, 120 mm tall, standing on z = 0.
constexpr double kRadius = 0.035, kHeight = 0.12;

}  // namespace

TEST(ParallelJaw, HandInfoGivesTheGripDofRoleClose) {
  const CliRun r = tg::test::run_command(std::string(TG_BINARY_DIR) + "/bin/tactigrasp hand info --hand " + kGripper +
                                         " --json");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  const auto dofs = nlohmann::json::parse(r.out)["dofs"];
  ASSERT_EQ(dofs.size(), 1u);
  EXPECT_EQ(dofs[0]["name"], "grip");
  EXPECT_EQ(dofs[0]["role"], "close");
  EXPECT_EQ(dofs[0]["closes"], true);
}

TEST(ParallelJaw, PinchesTheCylinderFromAbove) {
  const CliRun r = run_cli("quality --object cylinder --approach-dir 0,0,1 --json");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["status"], "ok");
  EXPECT_GT(j["epsilon"].get<double>(), 0.0);
  int top = 0, side_pos = 0, side_neg = 0;
  for (const auto& c : j["contacts"]) {
    const double x = c["position"][0], y = c["position"][1], z = c["position"][2];
    const double nz = c["normal"][2];
    if (std::abs(z - kHeight) < 1e-4 && nz > 0.999) {
      ++top;  // the palm (or a jaw's end) on the top face
    } else {
      EXPECT_NEAR(std::hypot(x, y), kRadius, 2e-4) << "a jaw contact off the side";
      EXPECT_NEAR(nz, 0.0, 1e-9);
      (y > 0 ? side_pos : side_neg)++;
    }
  }
  EXPECT_GT(top, 0);
  EXPECT_GT(side_pos, 0) << "one jaw on each side";
  EXPECT_GT(side_neg, 0) << "one jaw on each side";
}

TEST(ParallelJaw, PlannedGraspReplaysAndLiftHolds) {
  const std::string out = std::string(TG_BINARY_DIR) + "/plan_gripper_cup.yaml";
  const CliRun p = run_cli("plan --object cup --roll 1.5708 --max-evaluations 300 --out " + out + " --json");
  ASSERT_EQ(p.exit_code, 0) << p.out;
  const auto j = nlohmann::json::parse(p.out);
  ASSERT_EQ(j["status"], "ok") << j["message"];
  EXPECT_EQ(j["dimensions"].size(), 7u) << "one eigengrasp (the grip) and six pose offsets";
  const CliRun q = run_cli("quality --object cup --grasp " + out + " --json");
  ASSERT_EQ(q.exit_code, 0) << q.out;
  EXPECT_EQ(nlohmann::json::parse(q.out)["epsilon"].get<double>(), j["best"][0]["epsilon"].get<double>());

  const CliRun l = run_cli("lift --object cylinder --approach-dir 0,0,1 --json");
  ASSERT_EQ(l.exit_code, 0) << l.out;
  const auto lift = nlohmann::json::parse(l.out)["lift"];
  EXPECT_EQ(lift["score"].get<double>(), 1.0) << lift["message"];
  EXPECT_NEAR(lift["rise"].get<double>(), 0.15, 1e-3) << "lifted by the default lift height";
}

TEST(ParallelJaw, SpreadIsRefusedNamingTheMissingRole) {
  const CliRun r = run_cli("grasp --object cylinder --spread 0.3", true);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.out.find("hand 'parallel_jaw' has no DOF with role 'spread' (its DOFs: grip: close)"), std::string::npos)
      << r.out;
}

// The shipped classifier was trained on the Barrett hand's pads: the gripper is refused by
// name rather than classified with another hand's contact frames.
TEST(ParallelJaw, TheBarrettClassifierIsRefusedNamingBothHands) {
  const CliRun r = run_cli("stability predict --object cylinder --approach-dir 0,0,1", true);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.out.find("the stability model was trained for hand 'barrett_bh8_280', not 'parallel_jaw'"),
            std::string::npos)
      << r.out;
}
