// tactigrasp experiment lift-vs-quality: does static grasp quality predict the dynamic lift
// test? (issue 7; the paper's Sec. 5.2.4 uses the lift score because epsilon and volume
// alone mislead.) Barrett grasps on the paper's five objects standing on a table: random
// approach directions over the upper hemisphere (sides included), rolls and spreads; each
// grasp is executed (sim::autograsp), scored statically (point contacts, mu 1, L1 GWS, 8
// cone edges, epsilon and volume) and lifted (physics::run_lift_test_isolated, ODE).
#include <omp.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>

#include "cli/commands.hpp"
#include "cli/grasp_options.hpp"
#include "tactigrasp/collision/world.hpp"
#include "tactigrasp/core/error.hpp"
#include "tactigrasp/core/progress.hpp"
#include "tactigrasp/core/rng.hpp"
#include "tactigrasp/physics/lift_test.hpp"
#include "tactigrasp/quality/grasp_contacts.hpp"
#include "tactigrasp/quality/quality.hpp"
#include "tactigrasp/sim/placement.hpp"

namespace tg::cli {
namespace {

using nlohmann::json;

const std::array<const char*, 5> kPaperObjects = {"snapple_bottle", "box", "detergent_bottle", "cup", "rock"};

struct LiftVsQualityArgs {
  std::string hand = kDefaultHand.path();
  std::string catalog = kDefaultCatalog.path();
  int grasps = 500;
  std::uint64_t seed = 1;
  std::string out = ".";
  int jobs = std::max(1, omp_get_num_procs());
  double epsilon_threshold = 0.07;
  double volume_threshold = 0.1;
};

struct Sample {
  int object = 0;
  Vec3 direction = Vec3::UnitZ();  ///< object frame, from the centre of mass toward the palm
  double roll = 0, spread = 0;
  sim::AutograspResult grasp;
  std::size_t contacts = 0;
  quality::QualityResult grasp_quality;
  physics::LiftResult lift;
};

struct PaperObject {
  geometry::ResolvedObject object;
  Pose T_world_object = Pose::Identity();  ///< standing on the table z = 0
};

// Candidate `candidate` of object `object`: its own random stream, so the sample set depends
// only on the seed.
Sample draw(const hand::HandModel& hand, int object, std::uint64_t candidate, std::uint64_t seed) {
  Rng rng = Rng::for_item(seed, (static_cast<std::uint64_t>(object) << 32) | candidate);
  Sample s;
  s.object = object;
  // Uniform on the upper hemisphere: z uniform in [0, 1) (Archimedes), azimuth uniform.
  const double z = rng.uniform(), phi = rng.uniform(0, 2 * M_PI), r = std::sqrt(1 - z * z);
  s.direction = Vec3(r * std::cos(phi), r * std::sin(phi), z);
  s.roll = rng.uniform(0, 2 * M_PI);
  const auto& d = hand.dofs[hand.dof_index("spread")];
  s.spread = rng.uniform(d.lower, d.upper);
  return s;
}

void run_lift_vs_quality(const LiftVsQualityArgs& a) {
  if (a.grasps < 1) throw Error("--grasps: expected at least 1");
  if (a.jobs < 1) throw Error("--jobs: expected at least 1");
  const hand::HandModel hand = hand::HandModel::load(a.hand);
  std::vector<PaperObject> objects;
  for (const char* name : kPaperObjects) {
    geometry::ResolveOptions ro;
    ro.catalog_path = a.catalog;
    PaperObject p{geometry::resolve_object(name, ro), Pose::Identity()};
    p.T_world_object = Pose(Eigen::Translation3d(0, 0, -p.object.mesh.bounding_box().min().z()));
    objects.push_back(std::move(p));
  }

  // Grasps round-robin over the objects; per object, candidates are drawn in order and
  // those that cannot be executed (hand in collision with the table or object at the start,
  // approach missed) or end without touching the object are skipped and counted.
  std::vector<Sample> samples(a.grasps);
  std::map<std::string, int> skipped;
  std::vector<std::uint64_t> next_candidate(objects.size(), 0);
  const std::uint64_t max_candidates = 50;  // per kept grasp
  {
    Progress progress("autograsp + quality", samples.size());
    for (int k = 0; k < a.grasps; ++k) {
      const int o = k % static_cast<int>(objects.size());
      const PaperObject& po = objects[o];
      collision::World world(hand, po.object.mesh);
      world.set_object_pose(po.T_world_object);
      world.set_table(Vec3::UnitZ(), 0.0);
      for (std::uint64_t tries = 0;; ++tries) {
        if (tries == max_candidates)
          throw Error(std::string(kPaperObjects[o]) + ": no executable grasp in " + std::to_string(max_candidates) +
                      " candidates");
        Sample s = draw(hand, o, next_candidate[o]++, a.seed);
        Eigen::VectorXd dofs = hand.default_dofs();
        dofs[hand.dof_index("spread")] = s.spread;
        const hand::HandState start = hand.state_from_dofs(dofs);
        const Pose T_object_palm = sim::palm_pose_from_direction(hand, start, po.object.mesh,
                                                                 po.object.mass.center_of_mass, s.direction, s.roll);
        s.grasp = sim::autograsp(hand, world, po.T_world_object * T_object_palm, start);
        quality::Contact proto;
        proto.mu = 1.0;
        const auto contacts = quality::contacts_from_grasp(s.grasp.contacts, po.T_world_object, proto);
        const auto st = s.grasp.status;
        if (st == sim::AutograspStatus::in_collision_at_start || st == sim::AutograspStatus::approach_missed) {
          ++skipped[sim::status_name(st)];
          continue;
        }
        if (contacts.empty()) {
          ++skipped["no_object_contact"];
          continue;
        }
        s.contacts = contacts.size();
        s.grasp_quality = quality::evaluate(contacts, quality::object_wrench_options(po.object.mesh, po.object.mass.center_of_mass));
        samples[k] = std::move(s);
        break;
      }
      progress.advance();
    }
  }

  {
    Progress progress("lift", samples.size());
#pragma omp parallel for schedule(dynamic) num_threads(a.jobs)
    for (int k = 0; k < a.grasps; ++k) {
      const PaperObject& po = objects[samples[k].object];
      physics::LiftOptions lo;
      lo.mu = 1.0;
      lo.seed = a.seed + static_cast<std::uint64_t>(k);  // independent of the job count
      samples[k].lift = physics::run_lift_test_isolated(
          hand, {po.object.mesh, po.object.mass, po.T_world_object}, samples[k].grasp.T_world_palm,
          samples[k].grasp.state, lo);
      progress.advance();
    }
  }

  std::filesystem::create_directories(a.out);
  const std::string csv_path = (std::filesystem::path(a.out) / "lift_vs_quality.csv").string();
  std::ofstream csv(csv_path);
  if (!csv) throw Error(csv_path + ": cannot open for writing");
  csv.precision(10);
  csv << "index,object,direction_x,direction_y,direction_z,roll,spread,autograsp,contacts,epsilon,volume,"
         "quality_status,lift_status,score,slip_mm,slip_deg\n";
  // Confusion of the static prediction (epsilon and volume above the thresholds) against
  // the lift (score >= 0.5).
  int tp = 0, fp = 0, fn = 0, tn = 0;
  std::map<double, std::array<double, 3>> by_score;  // score -> {count, sum epsilon, sum volume}
  for (int k = 0; k < a.grasps; ++k) {
    const Sample& s = samples[k];
    const auto& q = s.grasp_quality;
    const auto& l = s.lift;
    csv << k << ',' << kPaperObjects[s.object] << ',' << s.direction.x() << ',' << s.direction.y() << ','
        << s.direction.z() << ',' << s.roll << ',' << s.spread << ',' << sim::status_name(s.grasp.status) << ','
        << s.contacts << ',' << q.epsilon << ',' << q.volume << ',' << quality::to_string(q.status) << ','
        << physics::status_name(l.status) << ',' << l.score << ',' << l.peak_slip_distance * 1e3 << ','
        << l.peak_slip_angle * 180.0 / M_PI << '\n';
    const bool predicted = q.epsilon > a.epsilon_threshold && q.volume > a.volume_threshold;
    const bool lifted = l.score >= 0.5;
    (predicted ? (lifted ? tp : fp) : (lifted ? fn : tn))++;
    auto& b = by_score[l.score];
    b[0] += 1;
    b[1] += q.epsilon;
    b[2] += q.volume;
  }
  if (!csv) throw Error(csv_path + ": write failed");

  json per_score = json::array();
  for (const auto& [score, b] : by_score)
    per_score.push_back({{"score", score}, {"grasps", b[0]}, {"mean_epsilon", b[1] / b[0]},
                         {"mean_volume", b[2] / b[0]}});
  json per_object = json::array();
  for (std::size_t o = 0; o < objects.size(); ++o) {
    int n = 0;
    double score = 0;
    for (const auto& s : samples)
      if (s.object == static_cast<int>(o)) ++n, score += s.lift.score;
    per_object.push_back({{"object", kPaperObjects[o]}, {"grasps", n}, {"mean_score", n ? score / n : 0.0}});
  }
  const json out = {
      {"experiment", "lift-vs-quality"},
      {"hand", hand.name},
      {"grasps", a.grasps},
      {"seed", a.seed},
      {"jobs", a.jobs},
      {"csv", csv_path},
      {"skipped_candidates", skipped},
      {"quality", "point contacts, mu 1.0, L1 GWS, 8 cone edges, torque centre COM, rho max COM-vertex distance"},
      {"lift_mu", 1.0},
      {"prediction", "epsilon > " + std::to_string(a.epsilon_threshold) + " and volume > " +
                         std::to_string(a.volume_threshold)},
      {"truth", "lift score >= 0.5"},
      {"confusion", {{"predicted_and_lifted", tp}, {"predicted_not_lifted", fp}, {"not_predicted_lifted", fn},
                     {"not_predicted_not_lifted", tn}}},
      {"agreement", static_cast<double>(tp + tn) / a.grasps},
      {"by_score", per_score},
      {"by_object", per_object}};
  std::cout << out.dump(2) << '\n';
}

}  // namespace

void add_experiment_commands(CLI::App& app) {
  auto* exp = app.add_subcommand("experiment", "Reproducible experiments (figures of the paper and issues)");
  exp->require_subcommand(1);
  auto a = std::make_shared<LiftVsQualityArgs>();
  auto* lvq = exp->add_subcommand(
      "lift-vs-quality",
      "Lift score against static epsilon and volume over random Barrett grasps on the paper's five objects; writes "
      "OUT/lift_vs_quality.csv and prints a JSON summary");
  lvq->add_option("--grasps", a->grasps, "Grasps (round-robin over the objects)")->capture_default_str();
  lvq->add_option("--seed", a->seed, "Seed of the grasp sampling; lift test k uses ODE seed seed + k")
      ->capture_default_str();
  lvq->add_option("--out", a->out, "Output folder")->capture_default_str();
  lvq->add_option("--jobs", a->jobs, "Lift tests run at once (forked processes; default: the cores)")
      ->capture_default_str();
  lvq->add_option("--hand", a->hand, "Hand directory (needs a 'spread' DOF)")->default_str(kDefaultHand.shown());
  lvq->add_option("--catalog", a->catalog, "Object catalog YAML")->default_str(kDefaultCatalog.shown());
  lvq->add_option("--epsilon-threshold", a->epsilon_threshold, "Predicted good: epsilon above this")
      ->capture_default_str();
  lvq->add_option("--volume-threshold", a->volume_threshold, "... and volume above this")->capture_default_str();
  lvq->callback([a] { run_lift_vs_quality(*a); });
}

}  // namespace tg::cli
