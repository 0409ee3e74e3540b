#pragma once
// Writing result files so that a crash, a kill or a full disk never leaves a file that
// looks complete but is not: whole files are written beside their destination and renamed
// over it once complete; every failure is a tg::Error naming the file and the system's
// reason ("No space left on device", "File too large").
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

namespace tg {

/// Writes `text` to `path`: into PATH.partial, flushed and closed, then renamed over PATH
/// (atomic on POSIX file systems). On failure PATH is left as it was and the partial
/// file is removed.
void write_file(const std::string& path, std::string_view text);

/// A file that grows by whole lines (a checkpoint): each line is written and flushed
/// before append() returns, and a failed write throws, so a line that was acknowledged is
/// on disk and a crash leaves at most one partial last line (which readers drop).
class LineLog {
 public:
  LineLog() = default;
  /// Opens `path` for appending (created if absent). tg::Error if it cannot be opened.
  explicit LineLog(const std::string& path);
  bool is_open() const { return out_.is_open(); }
  void append(std::string_view line);  ///< `line` and a newline; tg::Error on failure

 private:
  std::string path_;
  std::ofstream out_;
};

/// A checkpoint of JSON lines: the first, {"settings": ...}, says what work it holds; each
/// later line is one committed unit. Opening it hands every committed unit to `unit` in
/// file order, cuts off a partial last line (a kill mid-write: that unit is redone), writes
/// the settings line into a new or empty file and returns the log to append units to.
/// tg::Error naming the file and line for other settings, a complete line that is not
/// JSON, or a unit that `unit` cannot read (a nlohmann::json::exception it throws).
/// Before open_checkpoint: units are only reused by the build of the program that computed
/// them. Removes `checkpoint` with `fresh`, or when `build_file` records a build other than
/// `build_id` (saying so on stderr if the checkpoint exists); then records `build_id` there.
void claim_checkpoint(const std::string& checkpoint, const std::string& build_file, const std::string& build_id,
                      bool fresh);

LineLog open_checkpoint(const std::string& path, const nlohmann::json& settings,
                        const std::function<void(const nlohmann::json& unit)>& unit);

}  // namespace tg
