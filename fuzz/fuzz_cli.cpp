// The command line: each input is one command line, its arguments separated by newlines,
// parsed by the real `tactigrasp` app with every command's handler detached. So option
// parsing, validation, conversion and the options' own checks run, and no command does.
// Parsing either succeeds or fails with CLI11's ParseError (help included) or tg::Error.
#include <functional>
#include <string>
#include <vector>

#include "cli/commands.hpp"
#include "fuzz_util.hpp"

namespace {

// CLI11 keeps a command's handler in a protected member. Moving it out, instead of
// replacing it, keeps alive the argument structs it owns, which the options write into.
struct Handlers : CLI::App {
  static void detach(CLI::App& app, std::vector<std::function<void()>>& kept) {
    for (auto member : {&Handlers::final_callback_, &Handlers::parse_complete_callback_}) {
      kept.emplace_back();
      std::swap(app.*member, kept.back());
    }
    for (CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; })) detach(*sub, kept);
  }
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::vector<std::string> args{"tactigrasp"};
  std::string arg;
  for (char c : tg::fuzz::as_view(data, size)) {
    if (c == '\n') {
      args.push_back(arg);
      arg.clear();
    } else {
      arg += c;
    }
  }
  if (!arg.empty()) args.push_back(arg);
  std::vector<const char*> argv;
  for (const std::string& a : args) argv.push_back(a.c_str());

  CLI::App app;
  std::vector<std::function<void()>> kept;
  tg::fuzz::expect_ok_or_error([&] {
    tg::cli::add_all_commands(app);
    Handlers::detach(app, kept);
    try {
      app.parse(static_cast<int>(argv.size()), argv.data());
    } catch (const CLI::ParseError&) {
    }
  });
  return 0;
}
