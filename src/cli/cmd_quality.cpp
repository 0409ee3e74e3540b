// `tactigrasp wrench-quality FILE... [--epsilon-only] [--json]`: epsilon and volume of
// wrench sets read from files (format in tactigrasp/quality/wrench_io.hpp).
// `tactigrasp quality --object ... [grasp options] --json`: execute a grasp (as
// `tactigrasp grasp`) and evaluate its contacts.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <optional>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "cli/commands.hpp"
#include "cli/grasp_options.hpp"
#include "tactigrasp/core/error.hpp"
#include "tactigrasp/sim/grasp_quality.hpp"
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
      if (r.status != quality::QualityStatus::ok && !r.message.empty())
        std::printf("%s: %s\n", a.files[i].c_str(), r.message.c_str());
    }
  }
  if (a.json) std::cout << all.dump(2) << '\n';
}

struct GraspQualityArgs {
  GraspArgs grasp;
  std::string model = "point";
  std::optional<double> mu;  // unset: the object's catalog friction
  int cone_edges = quality::WrenchOptions{}.cone_edges;
  std::string dump;
  bool json = false;
};

nlohmann::json vec_json(const Vec3& v) { return nlohmann::json::array({v.x(), v.y(), v.z()}); }

void run_grasp_quality(const GraspQualityArgs& a) {
  sim::GraspQualityOptions qo;
  qo.model = a.model == "soft" ? quality::ContactModel::soft : quality::ContactModel::point;
  qo.mu = a.mu;
  qo.cone_edges = a.cone_edges;
  qo.validate();
  const GraspRun e = execute_grasp(a.grasp);
  const auto& obj = e.scene.object();
  const sim::GraspQualityReport report = sim::evaluate_grasp(e.scene, e.result, qo);
  const auto& q = report.quality;
  const auto& contacts = report.contacts;
  const auto& wo = report.wrench;
  const auto& ws = report.wrenches;
  if (!a.dump.empty() && !contacts.empty() && ws.status == quality::WrenchStatus::ok)
    quality::write_wrench_file(a.dump, ws.wrenches);

  nlohmann::json j = quality_json(q);
  if (contacts.empty()) j["status"] = "no_contacts";
  j["object"] = obj.info.name;
  j["hand"] = e.scene.hand().name;
  j["grasp_status"] = sim::status_name(e.result.status);
  j["contact_model"] = quality::to_string(qo.model);
  j["mu"] = report.mu;
  j["cone_edges"] = wo.cone_edges;
  j["gws"] = quality::to_string(wo.type);
  j["torque_center"] = vec_json(wo.torque_center);
  j["torque_scale"] = wo.torque_scale;
  j["wrenches"] = ws.wrenches.cols();
  if (!a.dump.empty() && ws.status == quality::WrenchStatus::ok && !contacts.empty()) j["wrench_file"] = a.dump;
  j["frame"] = "object";
  nlohmann::json cs = nlohmann::json::array();
  for (const auto& c : contacts) {
    nlohmann::json cj = {{"position", vec_json(c.position)}, {"normal", vec_json(c.normal)}};
    if (c.ellipse) {
      cj["ellipse"] = {c.ellipse->first, c.ellipse->second};
      cj["torsion"] = *c.torsion;
    }
    cs.push_back(cj);
  }
  j["contacts"] = cs;
  if (a.json) {
    std::cout << j.dump(2) << '\n';
    return;
  }
  std::printf("%s on %s: grasp %s, %zu contacts, epsilon %.6g, volume %.6g, %s\n", e.scene.hand().name.c_str(),
              obj.info.name.c_str(), sim::status_name(e.result.status), contacts.size(), q.epsilon, q.volume,
              j["status"].get<std::string>().c_str());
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

  auto ga = std::make_shared<GraspQualityArgs>();
  CLI::App* gq = app.add_subcommand(
      "quality", "Execute a grasp (options as in 'grasp') and compute the epsilon and volume of its L1 wrench space");
  add_grasp_options(*gq, ga->grasp);
  gq->add_option("--contact-model", ga->model,
                 "point: 'cone-edges' friction-cone edges per contact; soft: GraspIt!'s 20 friction-ellipsoid "
                 "directions, each contact with its own ellipse and torsion from the soft-contact model "
                 "(local curvature fits, joint-torque normal forces)")
      ->check(CLI::IsMember({"point", "soft"}))
      ->capture_default_str();
  gq->add_option_function<double>(
      "--mu", [a = ga.get()](double v) { a->mu = v; },
      "Friction coefficient (default: the object's catalog friction, 1.0 for a mesh file)");
  gq->add_option("--cone-edges", ga->cone_edges, "Friction-cone edges for point contacts")->capture_default_str();
  gq->add_option("--dump-wrenches", ga->dump, "Write the wrench set (wrench-quality format)");
  gq->add_flag("--json", ga->json, "JSON on stdout (default: one summary line)");
  gq->callback([ga] { run_grasp_quality(*ga); });
}

}  // namespace tg::cli
