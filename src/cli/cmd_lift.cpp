// tactigrasp lift, lift-batch, lift-pinch: execute a grasp and run the ODE lift-and-shake
// test; many from a spec (experiments/lift_batch.hpp); the analytic pinch validation.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>
#include <omp.h>

#include "cli/commands.hpp"
#include "cli/grasp_options.hpp"
#include "tactigrasp/collision/world.hpp"
#include "tactigrasp/core/error.hpp"
#include "tactigrasp/core/file.hpp"
#include "tactigrasp/core/progress.hpp"
#include "tactigrasp/core/yaml.hpp"
#include "tactigrasp/geometry/objects.hpp"
#include "tactigrasp/hand/hand_model.hpp"
#include "tactigrasp/physics/lift_json.hpp"
#include "tactigrasp/physics/lift_test.hpp"
#include "tactigrasp/physics/lift_yaml.hpp"
#include "tactigrasp/experiments/lift_batch.hpp"
#include "tactigrasp/physics/pinch.hpp"
#include "tactigrasp/sim/autograsp.hpp"
#include "tactigrasp/sim/placement.hpp"

namespace tg::cli {
namespace {

using nlohmann::json;
namespace xp = tg::experiments;

struct LiftArgs {
  GraspArgs grasp;
  std::string record;
  double mu = -1;  // < 0: the catalog's friction
  double squeeze_torque = physics::LiftOptions{}.squeeze_torque;
  double squeeze_force = physics::LiftOptions{}.squeeze_force;
  double lift_height = physics::LiftOptions{}.lift_height;
  double shake_deg = physics::LiftOptions{}.shake_angle * 180.0 / M_PI;
  double record_interval = 0.01;
  double torsion = physics::LiftOptions{}.torsion;
  double lock_stiffness = physics::LiftOptions{}.lock_stiffness;
  bool non_backdrivable = false, worm_lock = false, exact_solver = false;
  std::uint64_t seed = 1;
  bool in_process = false;
  bool as_json = false;
  std::vector<std::string> sets;  ///< --set key=value on the options, after the flags
};


void run_lift(const LiftArgs& a) {
  const GraspRun e = execute_grasp(a.grasp);
  const hand::HandModel& hand = e.scene.hand();
  const auto& ag = e.result;

  physics::LiftOptions lo;
  lo.table = e.scene.table().has_value();  // ODE's table is the scene's, which blocked the approach
  lo.mu = a.mu >= 0 ? a.mu : e.scene.object().info.friction;
  lo.squeeze_torque = a.squeeze_torque;
  lo.squeeze_force = a.squeeze_force;
  lo.lift_height = a.lift_height;
  lo.shake_angle = a.shake_deg * M_PI / 180.0;
  lo.torsion = a.torsion;
  lo.non_backdrivable = a.non_backdrivable;
  lo.worm_lock = a.worm_lock;
  lo.lock_stiffness = a.lock_stiffness;
  lo.exact_solver = a.exact_solver;
  lo.seed = a.seed;
  lo.record_interval = a.record.empty() ? 0.0 : a.record_interval;
  for (const std::string& s : a.sets) physics::lift_options_schema().set(lo, s);
  lo.validate();
  if (lo.table != e.scene.table().has_value() || lo.table_height != 0.0)
    throw Error("--set table, table_height: the lift's table is the one the grasp was executed on (z = 0); "
                "use --table or --no-table");

  const auto& obj = e.scene.object();
  xp::LiftBatchItem item{obj.info.name, obj.info.file, obj.mass.mass, obj.info.friction, obj.mesh.num_faces(),
                         ag, lo, xp::liftable(ag), {}};
  json out = xp::lift_grasp_json(item);
  out["hand"] = hand.name;
  out["options"] = physics::to_json(lo);
  physics::LiftResult r;
  if (item.executed) {
    const physics::LiftObject lift{obj.mesh, obj.mass, e.scene.object_pose()};
    r = a.in_process ? physics::run_lift_test(hand, lift, ag.T_world_palm, ag.state, lo)
                     : physics::run_lift_test_isolated(hand, lift, ag.T_world_palm, ag.state, lo);
    out["lift"] = physics::to_json(r);
    if (!a.record.empty()) {
      physics::write_trace_csv(r, a.record);
      out["record"] = a.record;
    }
  } else {
    out["lift"] = nullptr;
    std::fprintf(stderr, "warning: autograsp %s (%s): no lift test\n", sim::status_name(ag.status), ag.message.c_str());
  }

  if (a.as_json) {
    std::cout << out.dump(2) << "\n";
    return;
  }
  std::printf("%s on %s: autograsp %s, %zu links in contact\n", hand.name.c_str(), e.scene.object().info.name.c_str(),
              sim::status_name(ag.status), ag.links_in_contact.size());
  if (!item.executed) return;
  std::printf("lift: %s, score %.1f (%s)\n  peak slip %.2f mm, %.2f deg; rise %.1f mm\n"
              "  normal force %.2f N after squeeze, %.2f N at the end\n  %.2f s simulated in %.3f s wall\n",
              physics::status_name(r.status), r.score, r.message.c_str(), r.peak_slip_distance * 1e3,
              r.peak_slip_angle * 180.0 / M_PI, r.rise * 1e3, r.normal_force_squeeze, r.normal_force_end,
              r.simulated_time, r.wall_time);
}

struct BatchArgs {
  std::string spec, csv, checkpoint;
  std::vector<std::string> sets;
  int jobs = std::max(1, omp_get_num_procs());
  bool fresh = false;
};

void run_batch(const BatchArgs& a) {
  if (a.fresh && a.checkpoint.empty()) throw Error("--fresh: expected --checkpoint FILE (the file to start afresh)");
  const xp::LiftBatchSpec spec = xp::load_lift_batch_spec(a.spec, kDefaultCatalog.path(), a.sets);
  const hand::HandModel hand = hand::HandModel::load(spec.hand);
  xp::ExperimentOptions eo;
  eo.threads = a.jobs;
  eo.ranks = Ranks::of_job();
  if (!a.checkpoint.empty() && eo.ranks.root())
    claim_checkpoint(a.checkpoint, a.checkpoint + ".build", build_fingerprint(), a.fresh);
  const xp::LiftBatchResult r = xp::run_lift_batch(spec, hand, a.spec, eo, a.checkpoint);
  if (!eo.ranks.root()) return;
  json out = xp::lift_batch_json(r, hand.name, a.spec, a.jobs);
  if (!a.csv.empty()) {
    xp::write_lift_batch_csv(a.csv, r);
    out["csv"] = a.csv;
  }
  std::cout << out.dump(2) << "\n";
}

// The 24-case analytic pinch table (physics/pinch.hpp) and, optionally, the critical force per case.
void run_pinch(const std::string& hand_dir, bool critical, double tolerance) {
  const hand::HandModel hand = hand::HandModel::load(hand_dir);
  const physics::LiftOptions lo;
  const double mg = physics::kPinchMass * lo.gravity;
  json cases = json::array();
  int agree = 0, total = 0;
  for (const char* object : {"cube", "cylinder"}) {
    for (double mu : {1.0, 0.5, 0.2, 0.05}) {
      for (double force : {2.0, 5.0, 10.0}) {
        const physics::PinchCase c = physics::run_pinch_case(hand, object, mu, force, lo);
        agree += c.agrees();
        ++total;
        std::fprintf(stderr, "%-8s mu %.2f N %4.1f: 2muN/mg %.2f expect %-4s score %.1f slip %6.2f mm %s\n", object, mu,
                     force, 2 * mu * force / mg, c.expected_hold ? "hold" : "fall", c.result.score,
                     c.result.peak_slip_distance * 1e3, c.agrees() ? "agrees" : "DISAGREES");
        cases.push_back({{"object", object}, {"mu", mu}, {"force", force}, {"expected_hold", c.expected_hold},
                         {"agrees", c.agrees()}, {"lift", physics::to_json(c.result)}});
      }
    }
  }
  json out = {{"hand", hand.name}, {"mass_kg", physics::kPinchMass}, {"agree", agree}, {"cases_total", total},
              {"cases", cases}, {"options", physics::to_json(lo)}};
  if (critical) {
    json crit = json::array();
    for (const char* object : {"cube", "cylinder"}) {
      for (double mu : {1.0, 0.5, 0.2}) {
        const double analytic = mg / (2 * mu);
        const double n = physics::critical_pinch_force(hand, object, mu, 0.5 * analytic, 2.0 * analytic,
                                                       tolerance * analytic, lo);
        std::fprintf(stderr, "%-8s mu %.2f: critical N %.3f, mg/(2mu) %.3f, ratio %.3f\n", object, mu, n, analytic,
                     n / analytic);
        crit.push_back({{"object", object}, {"mu", mu}, {"critical_force", n}, {"analytic", analytic},
                        {"ratio", n / analytic}});
      }
    }
    out["critical"] = crit;
  }
  std::cout << out.dump(2) << "\n";
}

}  // namespace

void add_lift_commands(CLI::App& app) {
  auto pinch_hand = std::make_shared<std::string>(kParallelJawHand.path());
  auto critical = std::make_shared<bool>(false);
  auto tolerance = std::make_shared<double>(0.01);
  auto* pinch = app.add_subcommand("lift-pinch", "Validate the lift test on the analytic two-finger pinch (24 cases)");
  pinch->add_option("--hand", *pinch_hand, "Parallel-jaw hand folder")->default_str(kParallelJawHand.shown());
  pinch->add_flag("--critical", *critical, "Also bisect the critical squeeze force per object and mu");
  pinch->add_option("--tolerance", *tolerance, "Bisection tolerance, fraction of mg/(2 mu)")->capture_default_str();
  pinch->callback([=] { run_pinch(*pinch_hand, *critical, *tolerance); });

  auto a = std::make_shared<LiftArgs>();
  auto* cmd = app.add_subcommand("lift", "Execute a grasp and run the ODE lift-and-shake test (paper Sec. 5.2.4)");
  a->grasp.table = true;  // the paper lifts the object off the table
  add_grasp_options(*cmd, a->grasp);
  cmd->add_option("--squeeze-torque", a->squeeze_torque, "Closing torque per revolute DOF, N m")->capture_default_str();
  cmd->add_option("--squeeze-force", a->squeeze_force, "Closing force per prismatic DOF, N")->capture_default_str();
  cmd->add_option("--mu", a->mu, "Hand-object friction coefficient (default: the object's catalog friction)")
      ->check(CLI::Validator(
          [](std::string& text) {
            char* end = nullptr;
            const double v = std::strtod(text.c_str(), &end);
            return (end != text.c_str() && *end == '\0' && std::isfinite(v) && v >= 0)
                       ? std::string()
                       : "must be a finite number >= 0, got '" + text + "'";
          },
          "MU >= 0"));
  cmd->add_option("--lift-height", a->lift_height, "Lift height, m")->capture_default_str();
  cmd->add_option("--shake", a->shake_deg, "Shake amplitude about the approach axis, degrees")->capture_default_str();
  cmd->add_option("--torsion", a->torsion, "Torsional friction at finger contacts, m (torque <= torsion * N; 0: off)")
      ->capture_default_str();
  cmd->add_flag("--non-backdrivable", a->non_backdrivable,
                "Worm-drive fingers: the squeezing fingers cannot be pushed open (a ratchet with backlash)");
  cmd->add_flag("--worm-lock", a->worm_lock,
                "Worm-drive lock: from lift-off on, each stalled closing joint's motor stops and a compliant "
                "lock carrying the squeeze's preload holds it");
  cmd->add_option("--lock-stiffness", a->lock_stiffness, "Worm-drive lock spring, N m/rad (with --worm-lock)")
      ->capture_default_str();
  cmd->add_flag("--exact-solver", a->exact_solver, "ODE's dWorldStep instead of QuickStep (slower, less creep)");
  cmd->add_option("--seed", a->seed, "ODE random seed")->capture_default_str();
  cmd->add_option("--record", a->record, "Write the object pose relative to the palm over time (CSV)");
  cmd->add_option("--record-interval", a->record_interval, "Seconds between recorded samples")->capture_default_str();
  cmd->add_flag("--in-process", a->in_process, "Run ODE in this process (default: a forked child, crash-safe)");
  cmd->add_flag("--json", a->as_json, "JSON output");
  cmd->add_option("--set", a->sets,
                  "Set any lift option, e.g. --set worm_lock=true --set slip_distance_mm=1 (repeatable; after the flags; "
                  "keys: tactigrasp schema lift-options)")
      ->allow_extra_args(false);
  cmd->callback([a] { run_lift(*a); });

  auto b = std::make_shared<BatchArgs>();
  auto* batch = app.add_subcommand("lift-batch", "Run many lift tests from a YAML spec, in parallel processes");
  batch->add_option("--spec", b->spec, "Batch spec YAML (docs/reference/lift-batch-spec.md)")->required()->check(CLI::ExistingFile);
  add_set_option(*batch, b->sets, "lift-batch-spec");
  batch->add_option("--jobs", b->jobs, "Tests run at once (default: the cores)")->capture_default_str()->check(CLI::PositiveNumber);
  batch->add_option("--csv", b->csv, "Also write one summary line per run (CSV)");
  batch->add_option("--checkpoint", b->checkpoint,
                    "Commit each finished lift test to FILE (JSON lines); a rerun with the same spec resumes from it");
  batch->add_flag("--fresh", b->fresh, "Ignore and replace the --checkpoint file (the lifts of an earlier call)");
  batch->callback([b] { run_batch(*b); });
}

}  // namespace tg::cli
