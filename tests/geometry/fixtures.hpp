#pragma once
// Helpers for geometry tests: a scratch folder per test and small mesh files.
#include <gtest/gtest.h>

#include <filesystem>
#include <cstdio>
#include <fstream>
#include <string>

#include "tactigrasp/geometry/trimesh.hpp"

namespace tg::test {

/// A fresh folder under the build tree for the running test.
inline std::filesystem::path scratch_dir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string name = std::string(info->test_suite_name()) + "." + info->name();
  for (char& c : name)
    if (c == '/') c = '_';
  const auto dir = std::filesystem::path(TG_BINARY_DIR) / "test-scratch" / "geometry" / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

inline std::string write_file(const std::filesystem::path& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
  return path.string();
}

inline std::string read_file(const std::filesystem::path& path) {
  std::ifstream f(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
}

/// OFF text of an arbitrary polygon list (faces given as index lists).
inline std::string off_text(const std::vector<Vec3>& v, const std::vector<std::vector<int>>& faces) {
  std::string s = "OFF\n" + std::to_string(v.size()) + " " + std::to_string(faces.size()) + " 0\n";
  char buf[128];
  for (const Vec3& p : v) {
    std::snprintf(buf, sizeof buf, "%.17g %.17g %.17g\n", p.x(), p.y(), p.z());
    s += buf;
  }
  for (const auto& f : faces) {
    std::snprintf(buf, sizeof buf, "%zu", f.size());
    s += buf;
    for (int i : f) {
      std::snprintf(buf, sizeof buf, " %d", i);
      s += buf;
    }
    s += "\n";
  }
  return s;
}

inline std::vector<std::vector<int>> as_lists(const geometry::TriMesh& m) {
  std::vector<std::vector<int>> out;
  for (const auto& f : m.faces) out.push_back({f[0], f[1], f[2]});
  return out;
}

}  // namespace tg::test
