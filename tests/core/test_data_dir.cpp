#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <optional>
#include <sstream>
#include <string>

#include "tactigrasp/core/data_dir.hpp"
#include "tactigrasp/core/error.hpp"

namespace fs = std::filesystem;

namespace {

// Sets (or unsets) TACTIGRASP_DATA_DIR for one test and restores it afterwards.
class DataDirVariable {
 public:
  explicit DataDirVariable(const std::optional<std::string>& value) {
    if (const char* v = std::getenv(tg::kDataDirVariable)) saved_ = v;
    if (value)
      setenv(tg::kDataDirVariable, value->c_str(), 1);
    else
      unsetenv(tg::kDataDirVariable);
  }
  ~DataDirVariable() {
    if (saved_)
      setenv(tg::kDataDirVariable, saved_->c_str(), 1);
    else
      unsetenv(tg::kDataDirVariable);
  }

 private:
  std::optional<std::string> saved_;
};

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::path(TG_BINARY_DIR) / "test_data_dir" / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const tg::Error& e) {
    return e.what();
  }
  return "";
}

}  // namespace

// The test binary lives in <build>/bin, so without the variable it finds the build tree's
// mirror of an install, whose entries lead to the source tree's files.
TEST(DataDir, BuildTreeMirrorsAnInstall) {
  const DataDirVariable unset(std::nullopt);
  EXPECT_TRUE(fs::equivalent(tg::data_dir(), fs::path(TG_BINARY_DIR) / "share" / "tactigrasp"));
  EXPECT_TRUE(fs::equivalent(tg::data_path("models/hands/barrett_bh8_280"),
                             fs::path(TG_SOURCE_DIR) / "models" / "hands" / "barrett_bh8_280"));
  EXPECT_TRUE(fs::equivalent(tg::data_path("models/objects/objects.yaml"),
                             fs::path(TG_SOURCE_DIR) / "models" / "objects" / "objects.yaml"));
  EXPECT_TRUE(fs::equivalent(tg::data_path("models/stability"), fs::path(TG_SOURCE_DIR) / "models" / "stability"));
  EXPECT_TRUE(fs::equivalent(tg::data_path("problems/paper/pipeline.yaml"),
                             fs::path(TG_SOURCE_DIR) / "problems" / "paper" / "pipeline.yaml"));
  EXPECT_TRUE(fs::equivalent(tg::data_path("scripts/plot_pipeline.py"),
                             fs::path(TG_SOURCE_DIR) / "bench" / "plot_pipeline.py"));
}

TEST(DataDir, VariableComesFirst) {
  const fs::path d = fresh_dir("variable"), hint = fresh_dir("hint");
  const DataDirVariable set(d.string());
  EXPECT_TRUE(fs::equivalent(tg::data_dir(), d));
  EXPECT_TRUE(fs::equivalent(tg::data_dir(hint), d));
}

TEST(DataDir, VariableThatIsNoDirectoryIsAnErrorNamingIt) {
  const fs::path missing = fs::path(TG_BINARY_DIR) / "test_data_dir" / "no_such_dir";
  fs::remove_all(missing);
  const DataDirVariable set(missing.string());
  const std::string m = message_of([] { tg::data_dir(); });
  EXPECT_NE(m.find("TACTIGRASP_DATA_DIR"), std::string::npos) << m;
  EXPECT_NE(m.find(missing.string()), std::string::npos) << m;
}

TEST(DataDir, HintComesBeforeTheExecutablesDirectory) {
  const DataDirVariable unset(std::nullopt);
  const fs::path hint = fresh_dir("hint");
  EXPECT_TRUE(fs::equivalent(tg::data_dir(hint), hint));
  // A hint that does not exist is passed over.
  EXPECT_TRUE(fs::equivalent(tg::data_dir(hint / "missing"), fs::path(TG_BINARY_DIR) / "share" / "tactigrasp"));
}

TEST(DataDir, MissingEntryNamesItAndTheDirectory) {
  const DataDirVariable unset(std::nullopt);
  const std::string m = message_of([] { tg::data_path("models/hands/no_such_hand"); });
  EXPECT_NE(m.find("models/hands/no_such_hand"), std::string::npos) << m;
  EXPECT_NE(m.find("not found in the data directory"), std::string::npos) << m;
}

// The script gets its arguments verbatim, quotes and spaces included, from /usr/bin/python3.
TEST(DataDir, RunsPlotScriptsFromTheDataDirectory) {
  const fs::path d = fresh_dir("scripts");
  fs::create_directories(d / "scripts");
  std::ofstream(d / "scripts" / "echo.py") << "import sys\n"
                                              "open(sys.argv[1], 'w').write(sys.executable + '|' + sys.argv[2])\n";
  const DataDirVariable set(d.string());
  const fs::path out = d / "out file.txt";
  const std::string arg = "it's a \"plot\" $HOME";
  const tg::ScriptRun r = tg::run_plot_script("echo.py", {out.string(), arg});
  ASSERT_TRUE(r.ok) << r.command;
  std::stringstream text;
  text << std::ifstream(out).rdbuf();
  EXPECT_EQ(text.str(), "/usr/bin/python3|" + arg);

  const tg::ScriptRun missing = tg::run_plot_script("no_such_script.py", {});
  EXPECT_FALSE(missing.ok);
  EXPECT_NE(missing.command.find("no_such_script.py"), std::string::npos) << missing.command;
}
