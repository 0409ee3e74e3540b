// Result files are replaced whole or not at all, and a failed write names the file.
#include <gtest/gtest.h>
#include <sys/resource.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include "tactigrasp/core/error.hpp"
#include "tactigrasp/core/file.hpp"

namespace tg {
namespace {

namespace fs = std::filesystem;

std::string read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The error `write` throws while the process may write files of at most `bytes` (as a
// full disk: writes past it fail with EFBIG); "" if it throws none.
std::string error_past_size_limit(rlim_t bytes, const std::function<void()>& write) {
  rlimit old{};
  getrlimit(RLIMIT_FSIZE, &old);
  const auto previous = std::signal(SIGXFSZ, SIG_IGN);
  rlimit small = old;
  small.rlim_cur = bytes;
  setrlimit(RLIMIT_FSIZE, &small);
  std::string message;
  try {
    write();
  } catch (const Error& e) {
    message = e.what();
  }
  setrlimit(RLIMIT_FSIZE, &old);
  std::signal(SIGXFSZ, previous);
  return message;
}

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("tg_file_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

TEST(WriteFile, ReplacesTheWholeFileAndLeavesNoPartialFile) {
  const fs::path d = fresh_dir("replace");
  const std::string p = (d / "out.txt").string();
  write_file(p, "a much longer first content\n");
  write_file(p, "short\n");
  EXPECT_EQ(read(p), "short\n");
  EXPECT_FALSE(fs::exists(p + ".partial"));
}

TEST(WriteFile, FailureNamesTheFileAndKeepsTheOldContent) {
  const fs::path d = fresh_dir("fail");
  try {
    write_file((d / "absent" / "out.txt").string(), "x");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find((d / "absent" / "out.txt").string() + ": cannot write"), std::string::npos)
        << e.what();
  }
  // Past a file-size limit (as a full disk): the error gives the reason and the old file
  // stays as it was.
  const std::string p = (d / "out.txt").string();
  write_file(p, "old\n");
  const std::string message = error_past_size_limit(1024, [&] { write_file(p, std::string(64 * 1024, 'x')); });
  EXPECT_NE(message.find(p + ": cannot write (File too large)"), std::string::npos) << message;
  EXPECT_EQ(read(p), "old\n");
  EXPECT_FALSE(fs::exists(p + ".partial"));
}

TEST(LineLog, AppendsWholeLinesAndReportsAFullDisk) {
  const fs::path d = fresh_dir("log");
  const std::string p = (d / "log.jsonl").string();
  {
    LineLog log(p);
    log.append("one");
  }
  LineLog log(p);
  log.append("two");
  EXPECT_EQ(read(p), "one\ntwo\n");
  const std::string message = error_past_size_limit(16, [&] { log.append(std::string(100, 'y')); });
  EXPECT_NE(message.find(p + ": cannot write"), std::string::npos) << message;
}

TEST(Checkpoint, HandsOverCommittedUnitsCutsAPartialLineAndRefusesOtherSettings) {
  const fs::path d = fresh_dir("checkpoint");
  const std::string p = (d / "c.jsonl").string();
  const nlohmann::json settings = {{"seed", 3}};
  std::vector<int> units;
  auto collect = [&](const nlohmann::json& j) { units.push_back(j.at("k").get<int>()); };
  {
    LineLog log = open_checkpoint(p, settings, collect);  // new: the settings line only
    EXPECT_TRUE(units.empty());
    log.append(R"({"k": 1})");
    log.append(R"({"k": 2})");
  }
  EXPECT_EQ(read(p), "{\"settings\":{\"seed\":3}}\n{\"k\": 1}\n{\"k\": 2}\n");
  std::ofstream(p, std::ios::app) << R"({"k": 3})";  // a kill before the newline: redone
  {
    LineLog log = open_checkpoint(p, settings, collect);
    EXPECT_EQ(units, (std::vector<int>{1, 2}));
    log.append(R"({"k": 3})");
  }
  EXPECT_EQ(read(p), "{\"settings\":{\"seed\":3}}\n{\"k\": 1}\n{\"k\": 2}\n{\"k\": 3}\n");
  auto error_of = [&](const nlohmann::json& s) {
    try {
      open_checkpoint(p, s, collect);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(error_of({{"seed", 4}}).find(p + ":1: a checkpoint of other settings"), std::string::npos);
  std::ofstream(p, std::ios::app) << "{\"j\": 4}\n";  // a unit the reader cannot read
  EXPECT_NE(error_of(settings).find(p + ":5: "), std::string::npos) << error_of(settings);
  std::ofstream(p, std::ios::trunc) << "{\"settings\": {\"seed\": 3}}\nnot json\n";
  EXPECT_NE(error_of(settings).find(p + ":2: not JSON"), std::string::npos);
  std::ofstream(p, std::ios::trunc) << "{\"sett";  // killed while writing the settings
  units.clear();
  open_checkpoint(p, settings, collect);
  EXPECT_TRUE(units.empty());
  EXPECT_EQ(read(p), "{\"settings\":{\"seed\":3}}\n");
}

TEST(Checkpoint, IsReusedOnlyByTheBuildThatWroteIt) {
  const fs::path d = fresh_dir("claim");
  const std::string p = (d / "c.jsonl").string(), build = (d / "c.build").string();
  auto keep = [](const nlohmann::json&) {};
  open_checkpoint(p, {{"seed", 1}}, keep).append("{}");
  claim_checkpoint(p, build, "aaa", false);  // no build recorded yet: another build
  EXPECT_FALSE(fs::exists(p));
  EXPECT_EQ(read(build), "aaa\n");
  open_checkpoint(p, {{"seed", 1}}, keep).append("{}");
  claim_checkpoint(p, build, "aaa", false);  // the same build keeps it
  EXPECT_TRUE(fs::exists(p));
  claim_checkpoint(p, build, "aaa", true);  // fresh: removed
  EXPECT_FALSE(fs::exists(p));
  open_checkpoint(p, {{"seed", 1}}, keep).append("{}");
  claim_checkpoint(p, build, "bbb", false);
  EXPECT_FALSE(fs::exists(p));
  EXPECT_EQ(read(build), "bbb\n");
}

}  // namespace
}  // namespace tg
