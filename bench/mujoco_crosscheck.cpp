// The ODE lift test cross-checked in MuJoCo (docs/results/lift-crosscheck.md). Every run of
// a lift-batch spec is executed once (as `tactigrasp lift-batch` executes it), lifted in ODE
// (physics::run_lift_test, forked) and, from the same executed grasp (palm pose and joint
// values after the close), in MuJoCo with the same protocol (bench/mujoco_scene.hpp).
//
//   bench_mujoco_crosscheck --spec problems/physics/lift_crosscheck.yaml [--jobs 2] [--out DIR]
//                           [--pieces 64] [--contact-time 0.005]
// stdout: the summary JSON: the analytic pinch's critical force in both simulators; per
// object grasps, fell-vs-held agreement, Cohen's kappa, score agreement; the convex pieces'
// volumes; the disagreements' classes. Each disagreement is lifted again in both simulators
// with mu x 0.8 and x 1.25: a verdict that changes within that range is a grasp at its
// friction margin (class friction_margin), else robust. DIR/crosscheck.csv: one line per
// lifted grasp; DIR/disagreements.csv: the re-lifts. Progress on stderr.
#include <omp.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <nlohmann/json.hpp>
#include <string>

#include "mujoco_scene.hpp"
#include "tactigrasp/core/error.hpp"
#include "tactigrasp/core/file.hpp"
#include "tactigrasp/core/progress.hpp"
#include "tactigrasp/experiments/lift_batch.hpp"
#include "tactigrasp/physics/pinch.hpp"
#include "tactigrasp/sim/grasp_request.hpp"

namespace {

using namespace tg;
using nlohmann::json;

struct Agreement {
  int n = 0, fell_both = 0, held_both = 0, ode_only = 0, mujoco_only = 0, same_score = 0;
  void add(bool ode_fell, bool mj_fell, bool same) {
    ++n;
    same_score += same;
    if (ode_fell && mj_fell) ++fell_both;
    else if (!ode_fell && !mj_fell) ++held_both;
    else if (ode_fell) ++ode_only;
    else ++mujoco_only;
  }
  double agreement() const { return n ? double(fell_both + held_both) / n : 0.0; }
  // Cohen's kappa: agreement beyond what the two marginals give by chance.
  double kappa() const {
    if (!n) return 0.0;
    const double po = agreement();
    const double ode_fell = double(fell_both + ode_only) / n, mj_fell = double(fell_both + mujoco_only) / n;
    const double pe = ode_fell * mj_fell + (1 - ode_fell) * (1 - mj_fell);
    return pe < 1 ? (po - pe) / (1 - pe) : 1.0;
  }
  json to_json() const {
    return {{"grasps", n},           {"agree", fell_both + held_both}, {"agreement", agreement()},
            {"kappa", kappa()},      {"fell_both", fell_both},         {"held_both", held_both},
            {"ode_fell_only", ode_only}, {"mujoco_fell_only", mujoco_only}, {"same_score", same_score}};
  }
};

int run(int argc, char** argv) {
  std::string spec_path, out_dir;
  int jobs = 2;
  crosscheck::DecompositionOptions dopt;
  crosscheck::MujocoContact contact;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw Error(a + ": expected a value");
      return argv[++i];
    };
    if (a == "--spec") spec_path = value();
    else if (a == "--out") out_dir = value();
    else if (a == "--jobs") jobs = std::stoi(value());
    else if (a == "--pieces") dopt.pieces = std::stoi(value());
    else if (a == "--contact-time") contact.time_constant = std::stod(value());
    else throw Error("unknown argument '" + a + "' (expected --spec, --jobs, --out, --pieces, --contact-time)");
  }
  if (spec_path.empty()) throw Error("--spec: expected a lift-batch spec");
  if (jobs < 1) throw Error("--jobs: expected >= 1");
  dopt.validate();
  contact.validate(physics::LiftOptions{}.time_step);
  const experiments::LiftBatchSpec spec =
      experiments::load_lift_batch_spec(spec_path, std::string(TG_SOURCE_DIR) + "/models/objects/objects.yaml");
  const hand::HandModel hand = hand::HandModel::load(spec.hand);

  experiments::ExperimentOptions eo;
  eo.threads = jobs;
  const experiments::LiftBatchResult ode = experiments::run_lift_batch(spec, hand, spec_path, eo);

  // The scenes again (cheap), and each object's convex pieces once.
  std::vector<std::size_t> lifted;
  std::vector<physics::LiftObject> objects(spec.runs.size());
  std::map<std::string, crosscheck::ConvexPieces> pieces;
  for (std::size_t i = 0; i < spec.runs.size(); ++i) {
    if (!ode.items[i].executed) continue;
    sim::GraspRequest request = spec.runs[i].grasp;
    request.on_table = spec.runs[i].options.table;
    const sim::Scene scene = sim::request_scene(hand, request);
    objects[i] = {scene.mesh(), scene.object().mass, scene.object_pose()};
    const std::string& name = ode.items[i].object;
    if (!pieces.count(name)) {
      std::fprintf(stderr, "convex pieces: %s\n", name.c_str());
      pieces[name] = crosscheck::convex_pieces(scene.mesh(), dopt);
    }
    lifted.push_back(i);
  }
  std::vector<physics::LiftResult> mj(spec.runs.size());
  {
    Progress progress("mujoco lift", lifted.size());
#pragma omp parallel for schedule(dynamic) num_threads(jobs)
    for (std::size_t m = 0; m < lifted.size(); ++m) {
      const std::size_t i = lifted[m];
      const auto& item = ode.items[i];
      mj[i] = crosscheck::run_mujoco_lift_test(hand, objects[i], pieces.at(item.object), item.grasp.T_world_palm,
                                               item.grasp.state, item.options, contact);
      progress.advance();
    }
  }

  std::map<std::string, Agreement> by_object;
  Agreement all;
  std::ostringstream csv;
  csv << "index,object,approach_x,approach_y,approach_z,roll_deg,spread_deg,ode_status,ode_score,ode_end,"
         "mujoco_status,mujoco_score,mujoco_end,ode_squeeze_n,mujoco_squeeze_n,ode_peak_slip_mm,mujoco_peak_slip_mm,"
         "ode_ended_at,mujoco_ended_at,ode_wall_s,mujoco_wall_s,mujoco_message\n";
  for (std::size_t i : lifted) {
    const auto& item = ode.items[i];
    const physics::LiftResult& o = item.lift;
    const physics::LiftResult& u = mj[i];
    by_object[item.object].add(o.fell, u.fell, o.score == u.score);
    all.add(o.fell, u.fell, o.score == u.score);
    const auto& g = spec.runs[i].grasp;
    const Vec3 dir = g.approach_dir.value_or(Vec3::UnitX());
    csv << i << ',' << item.object << ',' << dir.x() << ',' << dir.y() << ',' << dir.z() << ','
        << g.roll * 180 / M_PI << ',' << (g.spread ? *g.spread * 180 / M_PI : 0.0) << ','
        << physics::status_name(o.status) << ',' << o.score << ',' << physics::end_name(o.end_reason) << ','
        << physics::status_name(u.status) << ',' << u.score << ',' << physics::end_name(u.end_reason) << ','
        << o.normal_force_squeeze << ',' << u.normal_force_squeeze << ',' << o.peak_slip_distance * 1e3 << ','
        << u.peak_slip_distance * 1e3 << ',' << o.ended_at << ',' << u.ended_at << ',' << o.wall_time << ','
        << u.wall_time << ",\"" << u.message << "\"\n";
  }
  if (!out_dir.empty()) {
    std::filesystem::create_directories(out_dir);
    write_file(out_dir + "/crosscheck.csv", csv.str());
  }
  // The disagreements again at mu x 0.8 and x 1.25, in both simulators.
  const double factors[2] = {0.8, 1.25};
  std::vector<std::size_t> disagree;
  for (std::size_t i : lifted)
    if (ode.items[i].lift.fell != mj[i].fell) disagree.push_back(i);
  std::vector<std::array<physics::LiftResult, 4>> again(disagree.size());  // ode 0.8, mj 0.8, ode 1.25, mj 1.25
  {
    Progress progress("disagreements at mu x 0.8, x 1.25", 4 * disagree.size());
#pragma omp parallel for schedule(dynamic) num_threads(jobs)
    for (std::size_t t = 0; t < 4 * disagree.size(); ++t) {
      const std::size_t i = disagree[t / 4];
      const auto& item = ode.items[i];
      physics::LiftOptions o = item.options;
      o.mu *= factors[(t % 4) / 2];
      again[t / 4][t % 4] =
          t % 2 == 0 ? physics::run_lift_test_isolated(hand, objects[i], item.grasp.T_world_palm, item.grasp.state, o)
                     : crosscheck::run_mujoco_lift_test(hand, objects[i], pieces.at(item.object), item.grasp.T_world_palm,
                                                        item.grasp.state, o, contact);
      progress.advance();
    }
  }
  std::ostringstream dcsv;
  dcsv << "index,object,ode_fell,mujoco_fell,ode_fell_mu08,mujoco_fell_mu08,ode_fell_mu125,mujoco_fell_mu125,"
          "ode_squeeze_n,mujoco_squeeze_n,class\n";
  std::map<std::string, int> classes;
  for (std::size_t k = 0; k < disagree.size(); ++k) {
    const std::size_t i = disagree[k];
    const auto& a = again[k];
    const bool ode_fell = ode.items[i].lift.fell, mj_fell = mj[i].fell;
    const bool margin = a[0].fell != ode_fell || a[2].fell != ode_fell || a[1].fell != mj_fell || a[3].fell != mj_fell;
    const std::string cls = margin ? "friction_margin" : "robust";
    ++classes[cls];
    dcsv << i << ',' << ode.items[i].object << ',' << ode_fell << ',' << mj_fell << ',' << a[0].fell << ',' << a[1].fell
         << ',' << a[2].fell << ',' << a[3].fell << ',' << ode.items[i].lift.normal_force_squeeze << ','
         << mj[i].normal_force_squeeze << ',' << cls << '\n';
  }
  if (!out_dir.empty()) write_file(out_dir + "/disagreements.csv", dcsv.str());

  // The analytic pinch (pinch.hpp): the smallest jaw force that holds, by bisection, in both.
  const hand::HandModel gripper = hand::HandModel::load(std::string(TG_SOURCE_DIR) + "/models/hands/parallel_jaw");
  const physics::PinchSetup pinch = physics::make_pinch(gripper, physics::pinch_cube(), physics::kPinchMass);
  const crosscheck::ConvexPieces pinch_pieces = crosscheck::convex_pieces(pinch.object.mesh, dopt);
  const double pinch_mu = 0.5, analytic = physics::kPinchMass * 9.81 / (2 * pinch_mu);
  double lo = 0.5 * analytic, hi = 2.0 * analytic;
  while (hi - lo > 0.01 * analytic) {
    physics::LiftOptions o;
    o.mu = pinch_mu;
    o.squeeze_force = 0.5 * (lo + hi);
    const bool held = !crosscheck::run_mujoco_lift_test(gripper, pinch.object, pinch_pieces, pinch.T_world_palm,
                                                        pinch.state, o, contact).fell;
    (held ? hi : lo) = o.squeeze_force;
  }
  const double mujoco_critical = hi;
  const double ode_critical =
      physics::critical_pinch_force(gripper, "cube", pinch_mu, 0.5 * analytic, 2.0 * analytic, 0.01 * analytic);

  json j;
  j["spec"] = spec_path;
  j["mujoco_contact"] = {{"time_constant", contact.time_constant}, {"impratio", contact.impratio},
                         {"noslip_iterations", contact.noslip_iterations}};
  j["pinch"] = {{"object", "cube"},
                {"mu", pinch_mu},
                {"analytic_n", analytic},
                {"ode_critical_n", ode_critical},
                {"mujoco_critical_n", mujoco_critical},
                {"ode_ratio", ode_critical / analytic},
                {"mujoco_ratio", mujoco_critical / analytic}};
  j["disagreements"] = disagree.size();
  for (const auto& [name, n] : classes) j["disagreement_classes"][name] = n;
  j["runs"] = spec.runs.size();
  j["lifted"] = lifted.size();
  j["all"] = all.to_json();
  for (const auto& [name, a] : by_object) j["objects"][name] = a.to_json();
  for (const auto& [name, p] : pieces)
    j["pieces"][name] = {{"convex", p.convex},         {"pieces", p.pieces.size()}, {"mesh_volume", p.mesh_volume},
                         {"hull_sum", p.hull_sum},     {"grid_cell", p.grid},       {"grid_mesh", p.grid_mesh},
                         {"grid_union", p.grid_union}, {"grid_outside", p.grid_outside}, {"grid_missed", p.grid_missed}};
  std::cout << j.dump(2) << '\n';
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const tg::Error& e) {
    std::cerr << "error: " << e.what() << '\n';
    return 2;
  }
}
