#pragma once
// tg::Error: the one exception type thrown at boundaries (files, YAML, CLI arguments,
// meshes). Its message names the file, the field or line, and what was expected.
// Hot paths never throw; they return a result struct with a status.
#include <stdexcept>
#include <string>

namespace tg {

class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& what) : std::runtime_error(what) {}
};

}  // namespace tg
