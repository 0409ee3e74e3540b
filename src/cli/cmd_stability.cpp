// Placeholder until the stability commands land (this session).
#include "cli/commands.hpp"

namespace tg::cli {

void add_stability_commands(CLI::App&) {}

}  // namespace tg::cli
