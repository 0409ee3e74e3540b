// The closed-loop commands end to end: the shipped classifier, an experience database
// built and queried, exploration to a patch file and planning on it, and their input
// errors (exit code 2, the file named).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <string>

#include "cli/run_command.hpp"

namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

tg::test::CommandResult run_cli(const std::string& args, bool keep_stderr = false) {
  return tg::test::run_command(std::string(TG_BINARY_DIR) + "/bin/tactigrasp " + args +
                               (keep_stderr ? " 2>&1" : " 2>/dev/null"));
}

fs::path scratch(const std::string& name) {
  const fs::path d = fs::path(TG_BINARY_DIR) / "cli_loop" / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

TEST(LoopCli, ShippedClassifierPredictsByDefault) {
  const auto r = run_cli("stability predict --object cylinder --approach-dir 1,0,0 --json");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  const json j = json::parse(r.out);
  EXPECT_EQ(j["stable"].get<bool>(), j["decision_value"].get<double>() > 0);
  EXPECT_EQ(j["tactile_frame"].size(), 96u);
}

TEST(LoopCli, ExperienceBuildInfoQuery) {
  const fs::path d = scratch("experience");
  std::ofstream(d / "spec.yaml") << "seed: 2\nobjects: [box]\nstable_grasps_per_object: 1\n"
                                    "planner: {max_evaluations: 200, starts: 1}\n"
                                    "space: {x_mm: [-10, 10, 10], y_mm: [0, 0, 5], theta_deg: [-5, 5, 5], "
                                    "spread_deg: [0, 0, 5]}\n";
  const std::string db = (d / "e.sqlite").string();
  const auto b = run_cli("experience build --spec " + (d / "spec.yaml").string() + " --out " + db);
  ASSERT_EQ(b.exit_code, 0) << b.out;
  const auto i = run_cli("experience info " + db);
  ASSERT_EQ(i.exit_code, 0) << i.out;
  EXPECT_NE(i.out.find("box"), std::string::npos);
  const auto q = run_cli("experience query --db " + db + " --object box --approach-dir 1,0.1,0 --json");
  ASSERT_EQ(q.exit_code, 0) << q.out;
  const std::string decision = json::parse(q.out)["decision"].get<std::string>();
  EXPECT_TRUE((std::set<std::string>{"close_enough", "adjust", "explore"}.count(decision))) << decision;
  // A file that is not a database is named in the error.
  std::ofstream(d / "junk.sqlite") << "not a database";
  const auto bad = run_cli("experience info " + (d / "junk.sqlite").string(), true);
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.out.find("junk.sqlite"), std::string::npos);
}

TEST(LoopCli, ExploreThenPlanOnThePatches) {
  const fs::path d = scratch("explore");
  const std::string patches = (d / "p.json").string();
  const auto e = run_cli("explore --object cylinder --out " + patches + " --mesh-out " + (d / "p.obj").string());
  ASSERT_EQ(e.exit_code, 0) << e.out;
  std::ifstream f(patches);
  const json p = json::parse(f);
  ASSERT_FALSE(p["patches"].empty());
  EXPECT_TRUE(fs::exists(d / "p.obj"));
  const auto pl = run_cli("plan --patches " + patches + " --max-evaluations 60 --json");
  ASSERT_EQ(pl.exit_code, 0) << pl.out;
  EXPECT_FALSE(json::parse(pl.out).empty());
  std::ofstream(d / "bad.json") << R"({"format": "tactigrasp-patches"})";
  const auto bad = run_cli("plan --patches " + (d / "bad.json").string(), true);
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.out.find("bad.json"), std::string::npos);
}

TEST(LoopCli, RunRejectsABadProblemFile) {
  const fs::path d = scratch("run");
  std::ofstream(d / "p.yaml") << "seed: 1\nmode: sometimes\n";
  const auto r = run_cli("run " + (d / "p.yaml").string() + " --out " + (d / "out").string(), true);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.out.find("p.yaml"), std::string::npos);
  EXPECT_EQ(run_cli("run " + (d / "absent.yaml").string()).exit_code, 2);
  // --set overrides any key of the problem; an unknown one is named with the valid keys.
  std::ofstream(d / "ok.yaml") << "seed: 1\n";
  const auto unknown = run_cli("run --set trials=1 --set lift.worm_locks=true " + (d / "ok.yaml").string() +
                                   " --out " + (d / "out").string(),
                               true);
  EXPECT_EQ(unknown.exit_code, 2);
  EXPECT_NE(unknown.out.find("unknown key 'lift.worm_locks'"), std::string::npos) << unknown.out;
  EXPECT_NE(unknown.out.find("lift.worm_lock,"), std::string::npos) << unknown.out;
  const auto type = run_cli("run " + (d / "ok.yaml").string() + " --set trials=many", true);
  EXPECT_EQ(type.exit_code, 2);
  EXPECT_NE(type.out.find("field 'trials': expected an integer, got 'many'"), std::string::npos) << type.out;
}

// OUT's own experience database is derived: a change of the experience spec rebuilds it;
// a --db file is used as it is.
TEST(LoopCli, RunRebuildsItsDatabaseWhenTheSpecChanges) {
  const fs::path d = scratch("run_db");
  auto experience = [&](int evaluations) {
    std::ofstream(d / "e.yaml") << "objects: [box]\nplanner: {max_evaluations: " << evaluations
                                << ", starts: 1}\nspace: {x_mm: [0, 0, 0], y_mm: [0, 0, 0], theta_deg: [0, 0, 0], "
                                   "spread_deg: [0, 0, 0]}\n";
  };
  std::ofstream(d / "p.yaml") << "experience_spec: e.yaml\nstability_model: " << TG_SOURCE_DIR
                              << "/models/stability\ntrials: 1\n";
  const std::string cmd = "run " + (d / "p.yaml").string() + " --out " + (d / "out").string() + " --json --no-plot";
  experience(100);
  const auto first = run_cli(cmd, false);
  ASSERT_EQ(first.exit_code, 0) << first.out;
  const auto again = run_cli(cmd, true);
  EXPECT_EQ(again.out.find("another experience spec"), std::string::npos) << again.out;
  experience(120);
  const auto changed = run_cli(cmd, true);
  EXPECT_EQ(changed.exit_code, 0) << changed.out;
  EXPECT_NE(changed.out.find("was built from another experience spec"), std::string::npos) << changed.out;
  // A --db file of the old spec is used as it is.
  fs::copy_file(d / "out" / "experience.sqlite", d / "mine.sqlite");
  experience(100);
  const auto given = run_cli(cmd + " --db " + (d / "mine.sqlite").string(), true);
  EXPECT_EQ(given.exit_code, 0) << given.out;
  EXPECT_EQ(given.out.find("another experience spec"), std::string::npos) << given.out;
}

}  // namespace

namespace {

// The optional drive and solver fidelity of the lift test (off by default): worm-drive
// fingers, torsional friction and the exact solver together cut the cup's creep in the hand.
TEST(LoopCli, LiftFidelityOptionsCutTheCreep) {
  auto slip = [](const std::string& extra) {
    const auto r = run_cli("lift --object cup --approach-dir 1,0,0 --json " + extra);
    EXPECT_EQ(r.exit_code, 0) << r.out;
    const json l = json::parse(r.out)["lift"];
    EXPECT_EQ(l["status"], "ok");
    return l["peak_slip_distance"].get<double>();
  };
  const double plain = slip(""), faithful = slip("--non-backdrivable --torsion 0.003 --exact-solver");
  EXPECT_LT(faithful, 0.5 * plain) << plain << " m against " << faithful << " m";
  EXPECT_EQ(run_cli("lift --object cup --torsion -1").exit_code, 2);
  // --set reaches every option by its problem-file key: the same options, the same run.
  EXPECT_EQ(slip("--set non_backdrivable=true --set torsion=0.003 --set exact_solver=true"), faithful);
  const auto bad = run_cli("lift --object cup --set torsio=0.003", true);
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.out.find("unknown key 'torsio'"), std::string::npos) << bad.out;
}

}  // namespace
