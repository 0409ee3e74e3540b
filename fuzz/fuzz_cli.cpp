// The command line's option parsing: the whole CLI11 app with every command's callback
// replaced by nothing, fed the input split at NUL bytes as argv. Only tg::Error (a
// command's own check) and CLI11's parse errors, which main() reports, may escape.
#include <CLI/CLI.hpp>
#include <vector>

#include "cli/commands.hpp"
#include "fuzz_util.hpp"

namespace {

void silence(CLI::App& app) {
  app.callback([] {});
  for (CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; })) silence(*sub);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view in = tg::fuzz::as_view(data, size);
  std::vector<std::string> args{"tactigrasp"};
  for (std::size_t start = 0; start <= in.size() && args.size() < 64;) {
    const std::size_t end = std::min(in.find('\0', start), in.size());
    args.emplace_back(in.substr(start, end - start));
    start = end + 1;
  }
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  CLI::App app{"tactigrasp"};
  try {
    tg::cli::add_all_commands(app);
    silence(app);
    app.parse(static_cast<int>(argv.size()), argv.data());
  } catch (const CLI::Error&) {
  } catch (const tg::Error&) {
  }
  return 0;
}
