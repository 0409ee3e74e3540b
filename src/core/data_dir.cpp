#include "tactigrasp/core/data_dir.hpp"

#include <cstdlib>
#include <system_error>

#include "tactigrasp/core/error.hpp"

namespace tg {

namespace fs = std::filesystem;

namespace {

// Single quotes keep every character but the quote itself, which becomes '\''.
std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (const char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

}  // namespace

fs::path data_dir(const fs::path& hint) {
  const char* env = std::getenv(kDataDirVariable);
  if (env && *env) {
    if (!fs::is_directory(env))
      throw Error(std::string(kDataDirVariable) + "=" + env + ": not a directory (expected the share/tactigrasp "
                  "folder of an install, holding models/ and problems/)");
    return fs::absolute(env);
  }
  std::string tried = std::string(kDataDirVariable) + " (not set)";
  if (!hint.empty()) {
    if (fs::is_directory(hint)) return fs::absolute(hint);
    tried += ", " + hint.string();
  }
  // The kernel's path of this executable: symlinks to it and the working directory do not matter.
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec) {
    tried += ", the executable's directory (/proc/self/exe: " + ec.message() + ")";
  } else {
    const fs::path installed = exe.parent_path().parent_path() / "share" / "tactigrasp";
    if (fs::is_directory(installed)) return installed;
    tried += ", " + installed.string();
  }
  throw Error("no tactigrasp data directory: tried " + tried + "; set " + kDataDirVariable +
              " to the share/tactigrasp folder of an install");
}

fs::path data_path(const fs::path& relative, const fs::path& hint) {
  const fs::path dir = data_dir(hint);
  const fs::path p = dir / relative;
  if (!fs::exists(p)) throw Error(p.string() + ": not found in the data directory " + dir.string());
  return p;
}

ScriptRun run_plot_script(const std::string& name, const std::vector<std::string>& args) {
  ScriptRun r;
  try {
    r.command = "/usr/bin/python3 " + shell_quote(data_path(fs::path("scripts") / name).string());
  } catch (const Error& e) {
    r.command = e.what();
    return r;
  }
  for (const auto& a : args) r.command.append(" ").append(shell_quote(a));
  r.ok = std::system(r.command.c_str()) == 0;
  return r;
}

}  // namespace tg
