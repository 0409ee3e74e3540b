// run PROBLEM.yaml: the closed loop of the paper's Fig. 2 (issue 9).
#include "cli/commands.hpp"

namespace tg::cli {

void add_run_commands(CLI::App& /*app*/) {}

}  // namespace tg::cli
