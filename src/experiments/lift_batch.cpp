// Many lift tests from a spec (lift_batch.hpp).
#include "tactigrasp/experiments/lift_batch.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>

#include "tactigrasp/core/error.hpp"
#include "tactigrasp/core/file.hpp"
#include "tactigrasp/core/json.hpp"
#include "tactigrasp/core/progress.hpp"
#include "tactigrasp/core/units.hpp"
#include "tactigrasp/core/yaml.hpp"
#include "tactigrasp/physics/lift_json.hpp"
#include "tactigrasp/physics/lift_yaml.hpp"
#include "experiments/wire.hpp"

namespace tg::experiments {

using json = nlohmann::json;

namespace {

// A run's own lift options: these keys of the lift options, as the lift options read them.
// `table` also decides the scene the grasp is executed in (the lift's table blocks the approach).
constexpr const char* kRunLiftKeys[] = {"mu", "squeeze_torque", "squeeze_force", "lift_height", "shake_deg", "table"};

const Schema<LiftBatchRun>& run_schema() {
  static const Schema<LiftBatchRun> schema = [] {
    using R = LiftBatchRun;
    Schema<R> d("run", "One lift test.");
    d.field("object", [](auto& r) -> auto& { return r.grasp.object; }, "a catalog name or a mesh file (required)");
    d.path("grasp", [](auto& r) -> auto& { return r.grasp.grasp; }, "a grasp file (relative to the spec)");
    d.custom(
        "approach_dir", "3 numbers", unit::none,
        [](R& r, const YamlNode& n, double) {
          const auto v = n.as_numbers(3);
          r.grasp.approach_dir = Vec3(v[0], v[1], v[2]);
        },
        [](const R& r, double) {
          const Vec3 v = r.grasp.approach_dir.value_or(Vec3::UnitX());
          return std::vector<double>{v.x(), v.y(), v.z()};
        },
        "object frame: the palm on the ray from the centre of mass (default +x)");
    d.field("roll", [](auto& r) -> auto& { return r.grasp.roll; }, unit::rad, "palm roll about the approach");
    d.custom(
        "spread", "number", unit::rad, [](R& r, const YamlNode& n, double k) { r.grasp.spread = n.as_finite() * k; },
        [](const R& r, double k) {
          return r.grasp.spread ? nlohmann::json(*r.grasp.spread / k) : nlohmann::json(nullptr);
        },
        "the spread DOF's value (default: the hand's)");
    d.field("scale_to", [](auto& r) -> auto& { return r.grasp.scale_to; }, unit::m,
            "> 0: the largest bounding-box side scaled to this");
    d.custom(
        "no_approach", "bool", unit::none, [](R& r, const YamlNode& n, double) { r.grasp.approach = !n.as<bool>(); },
        [](const R& r, double) { return !r.grasp.approach; }, "close from the start pose without approaching");
    d.custom(
        "pose_error", "3 numbers", unit::none,
        [](R& r, const YamlNode& n, double) {
          const auto v = n.as_numbers(3);
          r.grasp.pose_error.x = v[0];
          r.grasp.pose_error.y = v[1];
          r.grasp.pose_error.theta = deg_to_rad(v[2]);
        },
        [](const R& r, double) {
          const auto& e = r.grasp.pose_error;
          return std::vector<double>{e.x, e.y, e.theta * 180.0 / kPi};
        },
        "x, y (m), theta (deg): the object moved after the start pose was placed (the paper's pose error)");
    d.field("seed", [](auto& r) -> auto& { return r.options.seed; }, "ODE's seed (default: the spec's seed + index)");
    for (const char* key : kRunLiftKeys) {
      const auto& lift = physics::lift_options_schema();
      const auto& field = *std::find_if(lift.fields().begin(), lift.fields().end(),
                                        [&](const auto& f) { return f.key == key; });
      // The spelling read is the one whose unit `k` is (a length's or angle's two differ).
      d.custom(
          key, field.type, Unit{field.unit.c_str(), field.to_si},
          [key, alias = field.alias, to_si = field.to_si](R& r, const YamlNode& n, double k) {
            physics::lift_options_schema().read_key(k == to_si ? key : alias, n, r.options);
            if (std::string(key) == "mu") r.mu_given = true;
          },
          [key](const R& r, double) { return physics::lift_options_schema().to_json(r.options).at(key); }, field.doc);
    }
    return d;
  }();
  return schema;
}

}  // namespace

const Schema<LiftBatchSpec>& lift_batch_spec_schema() {
  static const Schema<LiftBatchSpec> schema = [] {
    using S = LiftBatchSpec;
    Schema<S> d("Lift-batch spec",
                "The spec of `tactigrasp lift-batch` (`experiments::LiftBatchSpec`): many ODE lift-and-shake tests, "
                "each run's grasp executed on the table (in free space with `table: false`). `hand` and `runs` are "
                "required; paths are relative to the spec. Without `mu` (in `options` or the run), a run uses its object's catalog friction.");
    d.path("hand", &S::hand, "the hand directory");
    d.path("catalog", &S::catalog, "the object catalog; empty: the caller's default");
    d.field("seed", &S::seed, "run i's ODE seed is seed + i unless the run gives one");
    d.custom(
        "options", "block", unit::none,
        [](S& s, const YamlNode& n, double) {
          physics::lift_options_schema().read(n, s.options);
          s.mu_given = s.mu_given || n.has("mu");
        },
        [](const S& s, double) { return physics::lift_options_schema().to_json(s.options); },
        "every run's lift options: any key of docs/reference/lift-options.md");
    d.list("runs", &S::runs, run_schema(), "one block per lift test", [](const S& s, std::size_t i) {
      LiftBatchRun r;
      r.grasp.catalog = s.catalog;
      r.options = s.options;
      r.options.seed = s.seed + i;
      r.mu_given = s.mu_given;
      return r;
    });
    return d;
  }();
  return schema;
}

LiftBatchSpec load_lift_batch_spec(const std::string& path, const std::string& default_catalog,
                                  const std::vector<std::string>& overrides) {
  LiftBatchSpec s = load_problem_file(lift_batch_spec_schema(), path, overrides);
  auto fail = [&](const std::string& what) { throw Error(path + ": " + what); };
  if (s.hand.empty()) fail("hand: expected the hand directory");
  if (s.runs.empty()) fail("runs: expected at least one run");
  for (std::size_t i = 0; i < s.runs.size(); ++i) {
    LiftBatchRun& r = s.runs[i];
    if (r.grasp.catalog.empty()) r.grasp.catalog = default_catalog;
    try {
      if (r.grasp.object.empty()) throw Error("object: expected a catalog name or mesh file");
      r.grasp.validate();
      r.options.validate();
      if (r.options.table_height != 0.0) throw Error("table_height: the grasp's table is at z = 0");
    } catch (const Error& e) {
      fail("runs[" + std::to_string(i) + "]: " + e.what());
    }
  }
  if (s.catalog.empty()) s.catalog = default_catalog;
  return s;
}

bool liftable(const sim::AutograspResult& g) {
  const auto s = g.status;
  return s == sim::AutograspStatus::ok || s == sim::AutograspStatus::no_contact || s == sim::AutograspStatus::failsafe;
}

LiftBatchResult run_lift_batch(const LiftBatchSpec& spec, const hand::HandModel& hand, const std::string& spec_path,
                               const ExperimentOptions& options, const std::string& checkpoint) {
  if (options.threads < 0) throw Error("experiments::ExperimentOptions.threads: expected >= 0");
  const int jobs = options.threads > 0 ? options.threads : omp_get_max_threads();
  LiftBatchResult res;
  res.items.resize(spec.runs.size());
  std::vector<sim::Scene> scenes;
  scenes.reserve(spec.runs.size());
  ProgressOptions popt;
  popt.enabled = options.progress && options.ranks.root();
  {
    Progress progress("autograsp", spec.runs.size(), popt);
    for (std::size_t i = 0; i < spec.runs.size(); ++i) {
      const LiftBatchRun& run = spec.runs[i];
      LiftBatchItem& item = res.items[i];
      try {
        sim::GraspRequest request = run.grasp;
        request.on_table = run.options.table;  // one table for the approach and the lift
        scenes.push_back(sim::request_scene(hand, request));
        sim::AutograspOptions ao;
        ao.approach = request.approach;
        item.grasp = sim::execute_grasp(scenes.back(), sim::request_start(request, scenes.back()), ao);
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
  // The lifted runs: those in the checkpoint are reused, the others shared over the ranks.
  const Ranks& ranks = options.ranks;
  std::vector<char> done(spec.runs.size(), 0);
  LineLog log;  // rank 0's
  if (!checkpoint.empty() && ranks.root())
    log = open_checkpoint(checkpoint, lift_batch_spec_schema().to_json(spec), [&](const json& j) {
      const auto i = j.at("index").get<std::size_t>();
      if (i >= res.items.size() || !res.items[i].executed)
        throw Error(checkpoint + ": run " + std::to_string(i) + " is not a lifted run of the spec");
      res.items[i].lift = physics::lift_result_from_json(j.at("lift"));
      done[i] = 1;
    });
  std::vector<std::size_t> pending;
  for (std::size_t i = 0; i < spec.runs.size(); ++i)
    if (res.items[i].executed && !done[i]) pending.push_back(i);
  {
    ByteWriter w;
    w(pending);
    ByteReader{ranks.broadcast(w.take())}(pending);
  }
  std::vector<std::size_t> mine;
  for (std::size_t m : ranks.own_items(pending.size())) mine.push_back(pending[m]);
  const auto lifted = static_cast<std::size_t>(std::count_if(res.items.begin(), res.items.end(),
                                                             [](const auto& item) { return item.executed; }));
  Progress progress("lift", lifted, popt);
  progress.advance(lifted - pending.size());
  auto commit = [&](std::size_t i) {
    if (log.is_open()) log.append(json{{"index", i}, {"lift", physics::to_json(res.items[i].lift, true)}}.dump());
  };
  // A checkpoint that cannot be written (a full disk) stops the batch once the threads are
  // done; what was written resumes.
  ResultCommitter results(
      ranks, ranks.root() ? pending.size() - mine.size() : 0, [&](std::uint64_t i, const std::string&) { commit(i); },
      [&](std::uint64_t i, const std::string& bytes) {
        ByteReader{bytes}(res.items[i].lift);
        commit(i);
        progress.advance();
      });
#pragma omp parallel for schedule(dynamic) num_threads(jobs)
  for (std::size_t m = 0; m < mine.size(); ++m) {
    if (results.stopped()) continue;
    const std::size_t i = mine[m];
    LiftBatchItem& item = res.items[i];
    const sim::Scene& sc = scenes[i];
    item.lift = physics::run_lift_test_isolated(hand, {sc.mesh(), sc.object().mass, sc.object_pose()},
                                                item.grasp.T_world_palm, item.grasp.state, item.options);
    ByteWriter w;
    if (!ranks.root()) w(item.lift);
    results.deliver(i, w.take());
    progress.advance();
  }
  results.finish();
  if (!ranks.root()) return {};
  double score_sum = 0;
  for (const auto& item : res.items)
    if (item.executed) score_sum += item.lift.score, ++res.lifted, res.tally.add(item.lift);
  res.mean_score = res.lifted ? score_sum / res.lifted : 0.0;
  return res;
}

json lift_grasp_json(const LiftBatchItem& item) {
  const auto& ag = item.grasp;
  json j = {{"object", {{"name", item.object}, {"file", item.file}, {"mass_kg", item.mass},
                        {"triangles", item.triangles}, {"friction", item.friction}}},
            {"autograsp", {{"status", sim::status_name(ag.status)}, {"message", ag.message},
                           {"links_in_contact", ag.links_in_contact}, {"contacts", ag.contacts.size()},
                           {"palm_position", vec3_json(ag.T_world_palm.translation())},
                           {"palm_pose", pose_json(ag.T_world_palm)}, {"seconds", ag.seconds}}}};
  j["autograsp"]["dofs"] = vector_json(ag.state.dofs);
  json points = json::array();
  for (const auto& c : ag.contacts) points.push_back({{"link", c.link}, {"point", vec3_json(c.point)}});
  j["autograsp"]["contact_points"] = points;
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
  out["lift_tally"] = physics::to_json(r.tally);
  return out;
}

void write_lift_batch_csv(const std::string& path, const LiftBatchResult& res) {
  std::ostringstream csv;
  csv << "index,object,autograsp,status,score,peak_slip_mm,peak_slip_deg,rise_m,normal_force_end,seed,wall_time\n";
  for (std::size_t i = 0; i < res.items.size(); ++i) {
    const auto& item = res.items[i];
    const auto& r = item.lift;
    csv << i << ',' << item.object << ',' << sim::status_name(item.grasp.status) << ','
        << (item.executed ? physics::status_name(r.status) : "not_lifted") << ',' << r.score << ','
        << r.peak_slip_distance * 1e3 << ',' << r.peak_slip_angle * 180.0 / M_PI << ',' << r.rise << ','
        << r.normal_force_end << ',' << item.options.seed << ',' << r.wall_time << '\n';
  }
  write_file(path, csv.str());
}

}  // namespace tg::experiments
