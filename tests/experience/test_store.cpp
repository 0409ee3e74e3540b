// The experience database read back from a damaged file: every malformed column is a
// tg::Error naming the file and the row, never another exception or a wild cast.
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <string>

#include "tactigrasp/core/error.hpp"
#include "tactigrasp/experience/database.hpp"
#include "test_files.hpp"

namespace tg {
namespace {

using experience::ExperienceStore;

void sql(const std::string& path, const std::string& statement) {
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(path.c_str(), &db), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(db, statement.c_str(), nullptr, nullptr, nullptr), SQLITE_OK) << sqlite3_errmsg(db);
  sqlite3_close(db);
}

// One object, one stable grasp with one contact, one experience record.
std::string small_database(const std::string& name) {
  const std::string path = test::temp_file("experience", name);
  ExperienceStore store(path, true);
  experience::ObjectRecord o;
  o.name = "box";
  store.insert_object(o);
  experience::StableGrasp g;
  g.object_id = 1;
  g.grasp_index = 0;
  g.start_dofs = g.dofs = g.joints = g.selected = Eigen::VectorXd::Zero(4);
  g.frame = {0.0, 1.5};
  g.contacts.resize(1);
  g.status = "ok";
  const int id = store.insert_stable({g}).at(0);
  experience::ExperienceRecord r;
  r.stable_id = id;
  r.index = 0;
  r.status = "ok";
  r.dofs = r.joints = r.selected = r.adj.selected = Eigen::VectorXd::Zero(4);
  store.insert_experience({r});
  return path;
}

template <typename F>
void expect_error_naming(F&& f, const std::string& path, const std::string& what) {
  try {
    f();
    ADD_FAILURE() << "no error for " << what;
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
  }
}

TEST(ExperienceStore, MalformedColumnsAreErrorsNamingTheRow) {
  {
    const std::string path = small_database("frame.sqlite");
    ExperienceStore(path).stable_grasps();  // intact: reads
    sql(path, "UPDATE stable_grasps SET frame = '{\"a\": 1}'");  // JSON, but not an array
    expect_error_naming([&] { ExperienceStore(path).stable_grasps(); }, path, "stable grasp 1: malformed column");
  }
  {
    const std::string path = small_database("cell.sqlite");
    sql(path, "UPDATE stable_grasps SET contacts = '[[1e300, 0, 0, 0, 0, 0, 0, 0, 0, 1, 0]]'");
    expect_error_naming([&] { ExperienceStore(path).stable_grasps(); }, path, "contacts: cell: expected an integer");
  }
  {
    const std::string path = small_database("perturbation.sqlite");
    sql(path, "UPDATE experience SET perturbation = '\"x\"'");
    expect_error_naming([&] { ExperienceStore(path).experience(1); }, path, "experience (1, 0): malformed column");
  }
  {
    const std::string path = small_database("frame_full.sqlite");
    sql(path, "UPDATE experience SET frame = '[1, \"x\"]'");
    ExperienceStore(path).experience(1, false);  // the short form skips the frame
    expect_error_naming([&] { ExperienceStore(path).experience(1); }, path, "experience (1, 0): malformed column");
  }
}

TEST(ExperienceStore, Version1SpecWithAnOutOfRangeCountIsAnError) {
  const std::string path = small_database("spec.sqlite");
  const std::string spec =
      R"({"seed": 1, "objects": ["box"], "stable_grasps_per_object": 1e300, "planner": {"approach_dir": [1, 0, 0],)"
      R"( "roll": 0, "algorithm": "LN_BOBYQA", "evaluations": 10, "starts": 1}})";
  sql(path, "INSERT OR REPLACE INTO metadata VALUES ('schema_version', '1'), ('spec', '" + spec + "')");
  expect_error_naming([&] { experience::load_experience(path); }, path, "stable_grasps_per_object: expected an integer");
}

}  // namespace
}  // namespace tg
