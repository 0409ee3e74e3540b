#include "experiments/spec_yaml.hpp"

#include <filesystem>

namespace tg::experiments {

void read_adjust_block(const YamlNode& a, experience::AdjustOptions& o) {
  a.check_keys({"k", "local", "t1", "t2"});
  o.k = a.get<int>("k", o.k);
  o.local = a.get<int>("local", o.local);
  if (a.has("t1")) o.t1 = a["t1"].as_finite();
  if (a.has("t2")) o.t2 = a["t2"].as_finite();
}

void read_execution_block(const YamlNode& e, sim::AdjustmentOptions& o) {
  e.check_keys({"standoff", "max_backoff"});
  if (e.has("standoff")) o.standoff = e["standoff"].as_finite();
  if (e.has("max_backoff")) o.max_backoff = e["max_backoff"].as_finite();
}

std::string spec_relative_path(const YamlNode& node, const std::string& spec_path) {
  const std::filesystem::path p = node.as<std::string>();
  return p.is_absolute() ? p.string() : (std::filesystem::path(spec_path).parent_path() / p).lexically_normal().string();
}

}  // namespace tg::experiments
