// schema [NAME]: the reference page of a problem-file format, generated from the one
// description of its keys (core/schema.hpp); docs/reference/NAME.md are its output.
#include <iostream>
#include <map>
#include <memory>
#include <string>

#include "cli/commands.hpp"
#include "tactigrasp/core/error.hpp"
#include "tactigrasp/experience/database.hpp"
#include "tactigrasp/experiments/adjust.hpp"
#include "tactigrasp/experiments/closed_loop.hpp"
#include "tactigrasp/experiments/lift_batch.hpp"
#include "tactigrasp/experiments/patches.hpp"
#include "tactigrasp/experiments/planner_benchmark.hpp"
#include "tactigrasp/experiments/dataset.hpp"
#include "tactigrasp/hand/force_limits.hpp"
#include "tactigrasp/physics/lift_yaml.hpp"
#include "tactigrasp/sim/robustness.hpp"

namespace tg::cli {

namespace {

using Page = std::string (*)();

const std::map<std::string, Page>& pages() {
  static const std::map<std::string, Page> p = {
      {"adjust-spec", [] { return experiments::adjust_experiment_spec_schema().markdown(); }},
      {"closed-loop-problem", [] { return experiments::closed_loop_spec_schema().markdown(); }},
      {"dataset-spec", [] { return experiments::dataset_spec_schema().markdown(); }},
      {"experience-spec", [] { return experience::experience_spec_schema().markdown(); }},
      {"patches-spec", [] { return experiments::patches_experiment_spec_schema().markdown(); }},
      {"planner-benchmark-spec", [] { return experiments::planner_benchmark_spec_schema().markdown(); }},
      {"lift-batch-spec", [] { return experiments::lift_batch_spec_schema().markdown(); }},
      {"lift-options", [] { return physics::lift_options_schema().markdown(); }},
      {"hand-force-limits", [] { return hand::force_limits_schema().markdown(); }},
      {"robustness", [] { return sim::robustness_schema().markdown(); }},
  };
  return p;
}

}  // namespace

void add_schema_commands(CLI::App& app) {
  auto name = std::make_shared<std::string>();
  auto* cmd = app.add_subcommand("schema", "The reference page (Markdown) of a problem-file format; without NAME "
                                           "the names");
  cmd->add_option("name", *name, "a format (without NAME: the list)");
  cmd->callback([name] {
    if (name->empty()) {
      for (const auto& [n, page] : pages()) std::cout << n << "\n";
      return;
    }
    const auto it = pages().find(*name);
    if (it == pages().end()) {
      std::string names;
      for (const auto& [n, page] : pages()) names += (names.empty() ? "" : ", ") + n;
      throw Error("schema: unknown name '" + *name + "' (expected one of: " + names + ")");
    }
    std::cout << it->second();
  });
}

}  // namespace tg::cli
