#include "cli/commands.hpp"

#include "cli/shipped.hpp"

namespace tg::cli {

void add_all_commands(CLI::App& app) {
  app.require_subcommand(1);
  app.set_help_all_flag("--help-all", "Print help for every subcommand");
  app.footer(kDataHelp);
  add_hand_commands(app);
  add_objects_commands(app);
  add_grasp_commands(app);
  add_quality_commands(app);
  add_lift_commands(app);
  add_experiment_commands(app);
  add_plan_commands(app);
  add_stability_commands(app);
  add_experience_commands(app);
  add_explore_commands(app);
  add_run_commands(app);
  add_schema_commands(app);
  add_view_commands(app);
}

}  // namespace tg::cli
