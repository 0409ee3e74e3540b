// Placeholder until the module lands (replaced in this session).
#include "cli/commands.hpp"
namespace tg::cli {
void add_objects_commands(CLI::App&) {}
}  // namespace tg::cli
