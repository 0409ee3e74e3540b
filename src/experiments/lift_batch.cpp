// Many lift tests from a spec (lift_batch.hpp).
#include "tactigrasp/experiments/lift_batch.hpp"

#include <omp.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "experiments/spec_yaml.hpp"
#include "tactigrasp/core/error.hpp"
#include "tactigrasp/core/json.hpp"
#include "tactigrasp/core/progress.hpp"
#include "tactigrasp/core/yaml.hpp"
#include "tactigrasp/physics/lift_json.hpp"
#include "tactigrasp/physics/lift_yaml.hpp"

namespace tg::experiments {

using json = nlohmann::json;

LiftBatchSpec load_lift_batch_spec(const std::string& path, const std::string& default_catalog) {
  const YamlNode spec = load_yaml_file(path);
  spec.check_keys({"hand", "catalog", "seed", "options", "runs"});
  LiftBatchSpec s;
  s.hand = spec_relative_path(spec["hand"], path);
  s.catalog = spec.has("catalog") ? spec_relative_path(spec["catalog"], path) : default_catalog;
  physics::LiftOptions base;
  bool base_mu = false;
  if (spec.has("options")) {
    const YamlNode opts = spec["options"];
    physics::lift_options_schema().read(opts, base);
    base_mu = opts.has("mu");
  }
  s.seed = spec.get<std::uint64_t>("seed", 1);
  const YamlNode runs = spec["runs"];
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const YamlNode r = runs[i];
    LiftBatchRun b;
    r.check_keys({"object", "grasp", "approach_dir", "roll", "spread", "scale_to", "no_approach", "seed", "mu",
                  "squeeze_torque", "squeeze_force", "lift_height", "shake_deg"});
    b.grasp.on_table = true;
    b.grasp.catalog = s.catalog;
    b.grasp.object = r["object"].as<std::string>("a catalog name or mesh file");
    if (r.has("grasp")) b.grasp.grasp = spec_relative_path(r["grasp"], path);
    if (r.has("approach_dir")) {
      const auto d = r["approach_dir"].as_numbers(3);
      b.grasp.approach_dir = Vec3(d[0], d[1], d[2]);
    }
    if (r.has("roll")) b.grasp.roll = r["roll"].as_finite();
    if (r.has("spread")) b.grasp.spread = r["spread"].as_finite();
    if (r.has("scale_to")) b.grasp.scale_to = r["scale_to"].as_finite();
    b.grasp.approach = !r.get<bool>("no_approach", false);
    b.options = base;
    b.options.seed = r.has("seed") ? r["seed"].as<std::uint64_t>("an integer") : s.seed + i;
    b.mu_given = base_mu;
    for (const char* k : {"mu", "squeeze_torque", "squeeze_force", "lift_height", "shake_deg"}) {
      if (!r.has(k)) continue;
      physics::lift_options_schema().read_key(k, r[k], b.options);
      if (std::string(k) == "mu") b.mu_given = true;
    }
    try {
      b.grasp.validate();
      b.options.validate();
    } catch (const Error& e) {
      r.fail(e.what());
    }
    s.runs.push_back(std::move(b));
  }
  return s;
}

bool liftable(const sim::AutograspResult& g) {
  const auto s = g.status;
  return s == sim::AutograspStatus::ok || s == sim::AutograspStatus::no_contact || s == sim::AutograspStatus::failsafe;
}

LiftBatchResult run_lift_batch(const LiftBatchSpec& spec, const hand::HandModel& hand, const std::string& spec_path,
                               const ExperimentOptions& options) {
  if (options.threads < 0) throw Error("experiments::ExperimentOptions.threads: expected >= 0");
  const int jobs = options.threads > 0 ? options.threads : omp_get_max_threads();
  LiftBatchResult res;
  res.items.resize(spec.runs.size());
  std::vector<physics::LiftObject> lift_objects;
  std::vector<sim::Scene> scenes;
  scenes.reserve(spec.runs.size());
  ProgressOptions popt;
  popt.enabled = options.progress;
  {
    Progress progress("autograsp", spec.runs.size(), popt);
    for (std::size_t i = 0; i < spec.runs.size(); ++i) {
      const LiftBatchRun& run = spec.runs[i];
      LiftBatchItem& item = res.items[i];
      try {
        scenes.push_back(sim::request_scene(hand, run.grasp));
        sim::AutograspOptions ao;
        ao.approach = run.grasp.approach;
        item.grasp = sim::execute_grasp(scenes.back(), sim::request_start(run.grasp, scenes.back()), ao);
      } catch (const Error& e) {
        throw Error(spec_path + ": runs[" + std::to_string(i) + "]: " + e.what());
      }
      const auto& obj = scenes.back().object();
      item.object = obj.info.name;
      item.file = obj.info.file;
      item.mass = obj.mass.mass;
      item.friction = obj.info.friction;
      item.triangles = obj.mesh.num_faces();
      item.options = run.options;
      if (!run.mu_given) item.options.mu = obj.info.friction;
      item.executed = liftable(item.grasp);
      progress.advance();
    }
  }
  {
    Progress progress("lift", spec.runs.size(), popt);
#pragma omp parallel for schedule(dynamic) num_threads(jobs)
    for (std::size_t i = 0; i < spec.runs.size(); ++i) {
      LiftBatchItem& item = res.items[i];
      const sim::Scene& sc = scenes[i];
      if (item.executed)
        item.lift = physics::run_lift_test_isolated(hand, {sc.mesh(), sc.object().mass, sc.object_pose()},
                                                    item.grasp.T_world_palm, item.grasp.state, item.options);
      progress.advance();
    }
  }
  double score_sum = 0;
  for (const auto& item : res.items)
    if (item.executed) score_sum += item.lift.score, ++res.lifted;
  res.mean_score = res.lifted ? score_sum / res.lifted : 0.0;
  return res;
}

json lift_grasp_json(const LiftBatchItem& item) {
  const auto& ag = item.grasp;
  json j = {{"object", {{"name", item.object}, {"file", item.file}, {"mass_kg", item.mass},
                        {"triangles", item.triangles}, {"friction", item.friction}}},
            {"autograsp", {{"status", sim::status_name(ag.status)}, {"message", ag.message},
                           {"links_in_contact", ag.links_in_contact}, {"contacts", ag.contacts.size()},
                           {"palm_position", vec3_json(ag.T_world_palm.translation())}, {"seconds", ag.seconds}}}};
  j["autograsp"]["dofs"] = vector_json(ag.state.dofs);
  return j;
}

json lift_batch_json(const LiftBatchResult& r, const std::string& hand, const std::string& spec_path, int threads) {
  json out = {{"hand", r.items.empty() ? std::string() : hand}, {"spec", spec_path}, {"jobs", threads},
              {"runs", json::array()}};
  for (std::size_t i = 0; i < r.items.size(); ++i) {
    const auto& item = r.items[i];
    json j = lift_grasp_json(item);
    j["index"] = i;
    j["options"] = physics::to_json(item.options);
    j["lift"] = item.executed ? physics::to_json(item.lift) : json(nullptr);
    out["runs"].push_back(j);
  }
  out["lifted"] = r.lifted;
  out["mean_score"] = r.mean_score;
  return out;
}

void write_lift_batch_csv(const std::string& path, const LiftBatchResult& res) {
  std::ofstream csv(path);
  if (!csv) throw Error(path + ": cannot open for writing");
  csv << "index,object,autograsp,status,score,peak_slip_mm,peak_slip_deg,rise_m,normal_force_end,seed,wall_time\n";
  for (std::size_t i = 0; i < res.items.size(); ++i) {
    const auto& item = res.items[i];
    const auto& r = item.lift;
    csv << i << ',' << item.object << ',' << sim::status_name(item.grasp.status) << ','
        << (item.executed ? physics::status_name(r.status) : "not_lifted") << ',' << r.score << ','
        << r.peak_slip_distance * 1e3 << ',' << r.peak_slip_angle * 180.0 / M_PI << ',' << r.rise << ','
        << r.normal_force_end << ',' << item.options.seed << ',' << r.wall_time << '\n';
  }
  if (!csv) throw Error(path + ": write failed");
}

}  // namespace tg::experiments
