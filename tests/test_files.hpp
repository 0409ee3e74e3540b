#pragma once
// Scratch files for tests. ctest runs every test as its own process, in parallel, so each
// test gets its own folder: build/test_files/<suite>/<Suite.Test>/NAME (a file or folder of
// that name from an earlier run is removed).
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

namespace tg::test {

inline std::string temp_file(const std::string& suite, const std::string& name) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::filesystem::path p = std::filesystem::path(TG_BINARY_DIR) / "test_files" / suite /
                                  (std::string(info->test_suite_name()) + "." + info->name()) / name;
  std::filesystem::create_directories(p.parent_path());
  std::filesystem::remove_all(p);
  return p.string();
}

}  // namespace tg::test
