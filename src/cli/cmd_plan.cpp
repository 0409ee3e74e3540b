// Placeholder until the plan commands land (this session).
#include "cli/commands.hpp"

namespace tg::cli {

void add_plan_commands(CLI::App&) {}

}  // namespace tg::cli
