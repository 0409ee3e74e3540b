#pragma once
// The data directory: the shipped hands (models/hands), objects (models/objects), the
// stability classifier (models/stability), plot scripts (scripts/) and problem files
// (problems/). An install puts it in <prefix>/share/tactigrasp next to <prefix>/bin, and
// the build tree mirrors that layout in <build>/share/tactigrasp (links into the source
// tree), so a program finds its data relative to itself however the prefix is moved.
#include <filesystem>
#include <string>
#include <vector>

namespace tg {

/// The environment variable that overrides every other place.
inline constexpr const char* kDataDirVariable = "TACTIGRASP_DATA_DIR";

/// The first of:
///  1. $TACTIGRASP_DATA_DIR, if set and not empty (tg::Error if it is not a directory);
///  2. `hint`, if not empty and a directory: for programs outside the install's bin/,
///     e.g. tactigrasp_DATA_DIR, which find_package(tactigrasp) sets;
///  3. <directory of the running executable>/../share/tactigrasp.
/// Throws tg::Error naming every place tried when none is a directory.
std::filesystem::path data_dir(const std::filesystem::path& hint = {});

/// data_dir(hint) / relative, e.g. data_path("models/hands/barrett_bh8_280"). Throws
/// tg::Error if it does not exist.
std::filesystem::path data_path(const std::filesystem::path& relative, const std::filesystem::path& hint = {});

/// A plot script run: whether it exited with 0, and its command line (or why it could not
/// start) for the caller's warning.
struct ScriptRun {
  bool ok = false;
  std::string command;
};

/// Runs the shipped scripts/`name` with /usr/bin/python3 (Debian's, which has matplotlib
/// and numpy; a python3 earlier on PATH may not) and `args`, each quoted for the shell.
/// Never throws: a missing data directory or script is a failed run.
ScriptRun run_plot_script(const std::string& name, const std::vector<std::string>& args);

}  // namespace tg
