// `tactigrasp wrench-quality FILE... [--epsilon-only] [--json]`: epsilon and volume of
// wrench sets read from files (format in tactigrasp/quality/wrench_io.hpp).
// The grasp-level `quality` subcommand needs the grasp simulation and is added with it.
#include <chrono>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cli/commands.hpp"
#include "tactigrasp/quality/quality.hpp"
#include "tactigrasp/quality/wrench_io.hpp"

namespace tg::cli {

namespace {

nlohmann::json quality_json(const quality::QualityResult& r) {
  nlohmann::json j;
  j["points"] = r.points;
  j["epsilon"] = r.epsilon;
  j["volume"] = r.volume_computed ? nlohmann::json(r.volume) : nlohmann::json(nullptr);
  j["status"] = quality::to_string(r.status);
  j["facets"] = r.facets;
  if (!r.message.empty()) j["message"] = r.message;
  return j;
}

struct WrenchQualityArgs {
  std::vector<std::string> files;
  bool epsilon_only = false;
  bool json = false;
};

void run_wrench_quality(const WrenchQualityArgs& a) {
  // Read every file first so a bad file fails before any output.
  std::vector<quality::WrenchSet> sets;
  for (const auto& f : a.files) sets.push_back(quality::read_wrench_file(f));
  quality::QualityOptions opt;
  opt.epsilon_only = a.epsilon_only;
  nlohmann::json all = nlohmann::json::array();
  for (std::size_t i = 0; i < sets.size(); ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    const quality::QualityResult r = quality::evaluate(sets[i], opt);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    nlohmann::json j = quality_json(r);
    j["file"] = a.files[i];
    j["seconds"] = seconds;
    if (a.json) {
      all.push_back(j);
    } else {
      char volume[32] = "-";
      if (r.volume_computed) std::snprintf(volume, sizeof volume, "%.10g", r.volume);
      std::printf("%s: points %zu  epsilon %.10g  volume %s  status %s  facets %zu  seconds %.6f\n",
                  a.files[i].c_str(), r.points, r.epsilon, volume, quality::to_string(r.status),
                  r.facets, seconds);
    }
  }
  if (a.json) std::cout << all.dump(2) << '\n';
}

}  // namespace

void add_quality_commands(CLI::App& app) {
  auto args = std::make_shared<WrenchQualityArgs>();
  CLI::App* wq = app.add_subcommand(
      "wrench-quality",
      "Epsilon and volume quality of 6-D wrench sets (one wrench per line: fx fy fz tx ty tz)");
  wq->add_option("files", args->files, "Wrench files")->required()->check(CLI::ExistingFile);
  wq->add_flag("--epsilon-only", args->epsilon_only,
               "Compute epsilon only, without the whole hull (volume is null)");
  wq->add_flag("--json", args->json, "Print a JSON array with one object per file");
  wq->callback([args] { run_wrench_quality(*args); });
}

}  // namespace tg::cli
