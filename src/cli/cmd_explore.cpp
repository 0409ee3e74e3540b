// explore, explore-and-plan, experiment patches (issue 8).
#include "cli/commands.hpp"

namespace tg::cli {

void add_explore_commands(CLI::App& /*app*/) {}

}  // namespace tg::cli
