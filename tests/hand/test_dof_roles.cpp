// DOF roles: declared with `role:` in the shipped hands, derived from `closes:` in hand
// files that predate roles, and looked up by role with an error naming what is missing.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "hand/hand_test_util.hpp"
#include "tactigrasp/core/error.hpp"

namespace tg::hand {
namespace {

namespace fs = std::filesystem;

/// The Barrett hand with every `from` in its hand.yaml replaced by `to`, written to
/// TG_BINARY_DIR/hand_fixtures/<name>/.
std::string barrett_variant(const std::string& name, const std::vector<std::pair<std::string, std::string>>& edits) {
  const fs::path src = test::model_dir("barrett_bh8_280");
  const fs::path dir = fs::path(TG_BINARY_DIR) / "hand_fixtures" / name;
  fs::create_directories(dir);
  std::stringstream ss;
  ss << std::ifstream(src / "hand.yaml").rdbuf();
  std::string yaml = ss.str();
  for (const auto& [from, to] : edits) {
    EXPECT_NE(yaml.find(from), std::string::npos) << from;
    for (auto at = yaml.find(from); at != std::string::npos; at = yaml.find(from, at + to.size()))
      yaml.replace(at, from.size(), to);
  }
  std::ofstream(dir / "hand.yaml") << yaml;
  fs::copy_file(src / "barrett_bh8_280.urdf", dir / "barrett_bh8_280.urdf", fs::copy_options::overwrite_existing);
  return dir.string();
}

std::vector<DofRole> roles(const HandModel& h) {
  std::vector<DofRole> r;
  for (const auto& d : h.dofs) r.push_back(d.role);
  return r;
}

TEST(DofRoles, ShippedHandsDeclareThem) {
  const HandModel b = HandModel::load(test::model_dir("barrett_bh8_280"));
  EXPECT_EQ(roles(b), (std::vector<DofRole>{DofRole::spread, DofRole::close, DofRole::close, DofRole::close}));
  EXPECT_EQ(b.dof_with_role(DofRole::spread), 0);
  EXPECT_EQ(b.dof_index(DofRole::spread), b.dof_index("spread"));
  EXPECT_EQ(b.dof_index(DofRole::close), b.dof_index("f1"));
  EXPECT_EQ(b.dof_with_role(DofRole::preshape), std::nullopt);

  const HandModel g = HandModel::load(test::model_dir("parallel_jaw"));
  EXPECT_EQ(roles(g), (std::vector<DofRole>{DofRole::close}));
  EXPECT_EQ(g.dof_with_role(DofRole::spread), std::nullopt);
  try {
    g.dof_index(DofRole::spread);
    ADD_FAILURE() << "the gripper has no spread DOF";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "hand 'parallel_jaw' has no DOF with role 'spread' (its DOFs: grip: close)");
  }
}

TEST(DofRoles, HandFilesWithClosesOnlyStillLoad) {
  // The Barrett file as it was before roles: `closes: true/false` and no `role`.
  const HandModel old =
      HandModel::load(barrett_variant("closes_only", {{"role: spread,", "closes: false,"}, {"role: close, ", "closes: true,"}}));
  const HandModel now = HandModel::load(test::model_dir("barrett_bh8_280"));
  // closes: true is close; closes: false is preshape (a spread has to be declared).
  EXPECT_EQ(roles(old), (std::vector<DofRole>{DofRole::preshape, DofRole::close, DofRole::close, DofRole::close}));
  ASSERT_EQ(old.num_dofs(), now.num_dofs());
  for (int d = 0; d < now.num_dofs(); ++d) {
    EXPECT_EQ(old.dofs[d].closes(), now.dofs[d].closes());
    EXPECT_EQ(old.dofs[d].joints, now.dofs[d].joints);
    EXPECT_EQ(old.dofs[d].breakaway_torque, now.dofs[d].breakaway_torque);
  }
}

TEST(DofRoles, RoleWithAnAgreeingClosesIsAccepted) {
  const auto dir = barrett_variant("role_and_closes", {{"role: spread,", "role: spread, closes: false,"}});
  EXPECT_EQ(HandModel::load(dir).dofs[0].role, DofRole::spread);
}

}  // namespace
}  // namespace tg::hand
