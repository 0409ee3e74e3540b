// Placeholder until the module lands (replaced in this session).
#include "cli/commands.hpp"
namespace tg::cli {
void add_quality_commands(CLI::App&) {}
}  // namespace tg::cli
