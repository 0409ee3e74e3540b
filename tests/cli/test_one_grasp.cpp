// One grasp everywhere: `tactigrasp grasp --table --json` executes exactly the grasp that
// `tactigrasp lift` lifts (same DOFs, palm pose and contacts), for several objects,
// approaches, rolls, spreads and pose errors; without the table the grasp differs.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cli/run_command.hpp"

namespace {

using nlohmann::json;

json run_json(const std::string& args) {
  const auto r = tg::test::run_command(std::string(TG_BINARY_DIR) + "/bin/tactigrasp " + args + " 2>/dev/null");
  EXPECT_EQ(r.exit_code, 0) << args << "\n" << r.out;
  return r.exit_code == 0 ? json::parse(r.out) : json();
}

// A lift protocol of ten steps: only its executed grasp is compared here.
const char* kShortLift =
    " --set settle_time=0 --set squeeze_time=0 --set lift_time=0.01 --set lift_height=0.001 --set shake_time=0"
    " --set hold_time=0";

struct Case {
  std::string grasp_args;
  bool table_matters;  ///< the table blocks the hand (catalog objects already stand on z = 0)
};

// The grasp command's executed grasp equals the lift's, field for field.
void expect_same_grasp(const json& g, const json& lift) {
  const json& a = lift["autograsp"];
  EXPECT_EQ(g["status"], a["status"]);
  EXPECT_EQ(g["dof_values"], a["dofs"]);
  EXPECT_EQ(g["palm_pose"]["position"], a["palm_pose"]["position"]);
  EXPECT_EQ(g["palm_pose"]["orientation_xyzw"], a["palm_pose"]["orientation_xyzw"]);
  EXPECT_EQ(g["links_in_contact"].size(), a["links_in_contact"].size());
  ASSERT_EQ(g["contacts"].size(), a["contact_points"].size());
  for (std::size_t i = 0; i < g["contacts"].size(); ++i)
    EXPECT_EQ(g["contacts"][i]["point"], a["contact_points"][i]["point"]) << "contact " << i;
}

TEST(OneGrasp, GraspOnTheTableIsTheGraspTheLiftLifts) {
  const std::vector<Case> cases = {
      {"--object snapple_bottle --approach-dir 1,0,0", false},
      {"--object box --approach-dir 1,1,0 --roll 0.2", false},
      {"--object cylinder --approach-dir 1,0,0 --pose-error 0.01 -0.01 5", false},
      {"--object cup --approach-dir 0,1,0.3 --spread 0.5", true},   // a finger starts in the table
      {"--object sphere --approach-dir 1,0,0.5 --roll -0.3", true},  // the table stops a finger
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.grasp_args);
    const json g = run_json("grasp --table --json " + c.grasp_args);
    const json lift = run_json("lift --json " + c.grasp_args + kShortLift);
    ASSERT_FALSE(g.is_null() || lift.is_null());
    EXPECT_TRUE(g["table"].get<bool>());
    expect_same_grasp(g, lift);
    // Without --table the grasp command executes another grasp where the table blocks the
    // hand (so the comparison above tells grasps apart), the same one where it does not.
    const json free = run_json("grasp --json " + c.grasp_args);
    ASSERT_FALSE(free.is_null());
    EXPECT_FALSE(free["table"].get<bool>());
    const bool differs = free["palm_pose"]["position"] != g["palm_pose"]["position"] ||
                         free["dof_values"] != g["dof_values"] || free["status"] != g["status"];
    EXPECT_EQ(differs, c.table_matters);
  }
}

// A lift-batch run takes the same scene options (its lift options' `table`, `pose_error`).
TEST(OneGrasp, LiftBatchRunsLiftTheGraspOfTheSameOptions) {
  const auto spec = std::filesystem::temp_directory_path() / "tg_test_one_grasp_batch.yaml";
  {
    std::ofstream f(spec);
    f << "hand: " << TG_SOURCE_DIR << "/models/hands/barrett_bh8_280\n"
      << "options: {settle_time: 0, squeeze_time: 0, lift_time: 0.01, lift_height: 0.001, shake_time: 0, hold_time: 0}\n"
      << "runs:\n"
      << "  - {object: sphere, approach_dir: [1, 0, 0.5], roll: -0.3}\n"
      << "  - {object: sphere, approach_dir: [1, 0, 0.5], roll: -0.3, table: false}\n"
      << "  - {object: cylinder, approach_dir: [1, 0, 0], pose_error: [0.01, -0.01, 5]}\n";
  }
  const json batch = run_json("lift-batch --jobs 1 --spec " + spec.string());
  std::filesystem::remove(spec);
  ASSERT_FALSE(batch.is_null());
  ASSERT_EQ(batch["runs"].size(), 3u);
  const json on_table = run_json("grasp --table --json --object sphere --approach-dir 1,0,0.5 --roll -0.3");
  const json free = run_json("grasp --json --object sphere --approach-dir 1,0,0.5 --roll -0.3");
  const json moved = run_json("grasp --table --json --object cylinder --approach-dir 1,0,0 --pose-error 0.01 -0.01 5");
  ASSERT_FALSE(on_table.is_null() || free.is_null() || moved.is_null());
  expect_same_grasp(on_table, batch["runs"][0]);
  expect_same_grasp(free, batch["runs"][1]);
  expect_same_grasp(moved, batch["runs"][2]);
  EXPECT_EQ(batch["lift_tally"]["tests"].get<int>(), batch["lifted"].get<int>());
}

TEST(OneGrasp, LiftWithoutTableLiftsTheFreeSpaceGrasp) {
  const std::string args = "--object sphere --approach-dir 1,0,0";
  const json g = run_json("grasp --json " + args);
  const json lift = run_json("lift --no-table --json " + args + kShortLift);
  ASSERT_FALSE(g.is_null() || lift.is_null());
  expect_same_grasp(g, lift);
  EXPECT_FALSE(lift["options"]["table"].get<bool>());
  // The table is the scene's: a lift option cannot put another under the grasp.
  const auto r = tg::test::run_command(std::string(TG_BINARY_DIR) + "/bin/tactigrasp lift " + args +
                                       " --set table=false 2>&1");
  EXPECT_EQ(r.exit_code, 2) << r.out;
  EXPECT_NE(r.out.find("--no-table"), std::string::npos) << r.out;
}

}  // namespace
