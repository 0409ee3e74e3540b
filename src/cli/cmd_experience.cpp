// experience build / info / query, experiment adjust (issue 6).
#include "cli/commands.hpp"

namespace tg::cli {

void add_experience_commands(CLI::App& /*app*/) {}

}  // namespace tg::cli
