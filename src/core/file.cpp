#include "tactigrasp/core/file.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iterator>

#include "tactigrasp/core/error.hpp"

namespace tg {

namespace {
std::string reason() { return errno != 0 ? std::string(" (") + std::strerror(errno) + ")" : std::string(); }
}  // namespace

void write_file(const std::string& path, std::string_view text) {
  const std::string partial = path + ".partial";
  errno = 0;
  std::ofstream out(partial, std::ios::binary | std::ios::trunc);
  if (!out) throw Error(path + ": cannot write" + reason());
  out.write(text.data(), static_cast<std::streamsize>(text.size()));
  out.close();  // the last buffered bytes reach the file here; their failure counts too
  if (!out) {
    const std::string why = reason();
    std::error_code ignored;
    std::filesystem::remove(partial, ignored);
    throw Error(path + ": cannot write" + why);
  }
  std::error_code ec;
  std::filesystem::rename(partial, path, ec);
  if (ec) {
    std::error_code ignored;
    std::filesystem::remove(partial, ignored);
    throw Error(path + ": cannot write (" + ec.message() + ")");
  }
}

LineLog::LineLog(const std::string& path) : path_(path) {
  errno = 0;
  out_.open(path, std::ios::binary | std::ios::app);
  if (!out_) throw Error(path + ": cannot write" + reason());
}

void LineLog::append(std::string_view line) {
  errno = 0;
  out_.write(line.data(), static_cast<std::streamsize>(line.size()));
  out_.put('\n');
  out_.flush();
  if (!out_) throw Error(path_ + ": cannot write" + reason());
}

void claim_checkpoint(const std::string& checkpoint, const std::string& build_file, const std::string& build_id,
                      bool fresh) {
  std::string stored_build;
  std::ifstream(build_file) >> stored_build;
  if (!fresh && std::filesystem::exists(checkpoint) && stored_build != build_id)
    std::fprintf(stderr, "%s: written by another build of tactigrasp; starting afresh\n", checkpoint.c_str());
  if (fresh || stored_build != build_id) std::filesystem::remove(checkpoint);
  write_file(build_file, build_id + "\n");
}

LineLog open_checkpoint(const std::string& path, const nlohmann::json& settings,
                        const std::function<void(const nlohmann::json&)>& unit) {
  std::string text;
  if (std::ifstream in{path, std::ios::binary})
    text.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  std::size_t pos = 0, valid_end = 0;
  int lineno = 0;
  while (pos < text.size()) {
    const std::size_t nl = text.find('\n', pos);
    const bool complete = nl != std::string::npos;
    const std::string line = text.substr(pos, complete ? nl - pos : std::string::npos);
    ++lineno;
    const std::string where = path + ":" + std::to_string(lineno) + ": ";
    nlohmann::json j;
    try {
      j = nlohmann::json::parse(line);
    } catch (const nlohmann::json::exception&) {
      if (!complete) break;
      throw Error(where + "not JSON");
    }
    if (!complete) break;  // parsed, but its newline never made it: redo that unit
    try {
      if (lineno == 1) {
        if (j.at("settings") != settings)
          throw Error(where + "a checkpoint of other settings (delete it or use --fresh)");
      } else {
        unit(j);
      }
    } catch (const nlohmann::json::exception& e) {
      throw Error(where + e.what());
    }
    pos = valid_end = nl + 1;
  }
  if (valid_end < text.size()) std::filesystem::resize_file(path, valid_end);
  LineLog log(path);
  if (valid_end == 0) log.append(nlohmann::json{{"settings", settings}}.dump());
  return log;
}

}  // namespace tg
