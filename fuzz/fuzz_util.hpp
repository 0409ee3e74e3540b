#pragma once
// Shared by the libFuzzer targets: the fuzzed bytes as a file in a directory of this
// process, and the one rule of every target: a reader either returns or throws tg::Error.
// Any other exception escapes the target, and libFuzzer reports it as a crash, like a
// sanitizer report, a leak or a hang.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

#include "tactigrasp/core/error.hpp"

namespace tg::fuzz {

/// A directory for this process's inputs (several fuzzers may run at once).
inline const std::filesystem::path& work_dir() {
  static const std::filesystem::path dir = [] {
    std::filesystem::path d = std::filesystem::temp_directory_path() / ("tg_fuzz_" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    return d;
  }();
  return dir;
}

/// Writes `bytes` to work_dir()/name (replacing it) and returns the path.
inline std::string write_file(const std::string& name, std::string_view bytes) {
  const std::string path = (work_dir() / name).string();
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  return path;
}

/// Calls f(); a tg::Error is the documented answer to bad input.
template <typename F>
void expect_ok_or_error(F&& f) {
  try {
    f();
  } catch (const tg::Error&) {
  }
}

inline std::string_view as_view(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

}  // namespace tg::fuzz
