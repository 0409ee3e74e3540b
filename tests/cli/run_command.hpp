#pragma once
// Runs a shell command (the tactigrasp binary, in the CLI tests) and returns its exit code
// and standard output.
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <string>

namespace tg::test {

struct CommandResult {
  int exit_code = -1;  ///< the exit status; 128 + signal if killed; -1 if it did not start
  std::string out;
};

inline CommandResult run_command(const std::string& command) {
  CommandResult r;
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return r;
  std::array<char, 4096> buf{};
  std::size_t n = 0;
  while ((n = fread(buf.data(), 1, buf.size(), pipe)) > 0) r.out.append(buf.data(), n);
  const int status = pclose(pipe);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  return r;
}

}  // namespace tg::test
