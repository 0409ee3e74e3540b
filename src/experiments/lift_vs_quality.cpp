// Lift score against static quality (lift_vs_quality.hpp).
#include "tactigrasp/experiments/lift_vs_quality.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <optional>
#include <sstream>

#include "tactigrasp/core/error.hpp"
#include "tactigrasp/core/file.hpp"
#include "tactigrasp/core/progress.hpp"
#include "tactigrasp/core/rng.hpp"
#include "tactigrasp/physics/lift_json.hpp"
#include "tactigrasp/sim/grasp_quality.hpp"
#include "tactigrasp/sim/placement.hpp"
#include "tactigrasp/sim/scene.hpp"
#include "experiments/wire.hpp"

namespace tg::experiments {

namespace {

using json = nlohmann::json;

// Candidate `candidate` of object `object`: its own random stream, so the sample set depends
// only on the seed.
LiftVsQualitySample draw(const hand::Dof* spread, int object, std::uint64_t candidate, std::uint64_t seed) {
  Rng rng = Rng::for_item(seed, (static_cast<std::uint64_t>(object) << 32) | candidate);
  LiftVsQualitySample s;
  s.object = object;
  // Uniform on the upper hemisphere: z uniform in [0, 1) (Archimedes), azimuth uniform.
  const double z = rng.uniform(), phi = rng.uniform(0, 2 * M_PI), r = std::sqrt(1 - z * z);
  s.direction = Vec3(r * std::cos(phi), r * std::sin(phi), z);
  s.roll = rng.uniform(0, 2 * M_PI);
  if (spread) s.spread = rng.uniform(spread->lower, spread->upper);  // a hand without one: no draw
  return s;
}

}  // namespace

void LiftVsQualitySpec::validate() const {
  if (objects.empty()) throw Error("experiments::LiftVsQualitySpec.objects: expected at least one object");
  if (grasps < 1) throw Error("experiments::LiftVsQualitySpec.grasps: expected at least 1");
}

LiftVsQualityResult run_lift_vs_quality(const LiftVsQualitySpec& spec, const hand::HandModel& hand,
                                        const std::string& catalog, const ExperimentOptions& options) {
  spec.validate();
  if (options.threads < 0) throw Error("experiments::ExperimentOptions.threads: expected >= 0");
  const int jobs = options.threads > 0 ? options.threads : std::max(1, omp_get_num_procs());
  const std::optional<int> spread = hand.dof_with_role(hand::DofRole::spread);
  std::vector<sim::Scene> scenes;
  for (const auto& name : spec.objects) {
    geometry::ResolveOptions ro;
    ro.catalog_path = catalog;
    scenes.push_back(sim::Scene::on_table(hand, sim::load_object(name, ro)));
  }

  // Grasps round-robin over the objects; per object, candidates are drawn in order and
  // those that cannot be executed (hand in collision with the table or object at the start,
  // approach missed) or end without touching the object are skipped and counted.
  LiftVsQualityResult res;
  auto& samples = res.samples;
  samples.resize(spec.grasps);
  std::vector<std::uint64_t> next_candidate(scenes.size(), 0);
  const std::uint64_t max_candidates = 50;  // per kept grasp
  const Ranks& ranks = options.ranks;
  ProgressOptions popt;
  popt.enabled = options.progress && ranks.root();
  {
    Progress progress("autograsp + quality", samples.size(), popt);
    for (int k = 0; k < spec.grasps; ++k) {
      const int o = k % static_cast<int>(scenes.size());
      sim::Scene sc = scenes[o];  // a fresh world per grasp
      const auto& obj = sc.object();
      for (std::uint64_t tries = 0;; ++tries) {
        if (tries == max_candidates)
          throw Error(spec.objects[o] + ": no executable grasp in " + std::to_string(max_candidates) + " candidates");
        LiftVsQualitySample s = draw(spread ? &hand.dofs[*spread] : nullptr, o, next_candidate[o]++, spec.seed);
        sim::GraspSpec g;
        g.dofs = hand.default_dofs();
        if (spread) g.dofs[*spread] = s.spread;
        g.T_object_palm = sim::palm_pose_from_direction(hand, hand.state_from_dofs(g.dofs), obj.mesh,
                                                        obj.mass.center_of_mass, s.direction, s.roll);
        s.grasp = sim::execute_grasp(sc, g);
        quality::Contact proto;
        proto.mu = 1.0;
        const auto contacts = sim::quality_contacts(s.grasp.contacts, sc.object_pose(), proto);
        const auto st = s.grasp.status;
        if (st == sim::AutograspStatus::in_collision_at_start || st == sim::AutograspStatus::approach_missed) {
          ++res.skipped[sim::status_name(st)];
          continue;
        }
        if (contacts.empty()) {
          ++res.skipped["no_object_contact"];
          continue;
        }
        s.contacts = contacts.size();
        s.grasp_quality = quality::evaluate(contacts, sim::object_wrench_options(obj.mesh, obj.mass.center_of_mass));
        samples[k] = std::move(s);
        break;
      }
      progress.advance();
    }
  }
  // Every rank draws and executes the grasps (cheap, and each draw depends on the skips
  // before it); the lift tests are shared round robin.
  {
    const std::vector<std::size_t> own = ranks.own_items(samples.size());
    Progress progress("lift", own.size(), popt);
#pragma omp parallel for schedule(dynamic) num_threads(jobs)
    for (std::size_t m = 0; m < own.size(); ++m) {
      const std::size_t k = own[m];
      const sim::Scene& sc = scenes[samples[k].object];
      physics::LiftOptions lo;
      lo.mu = 1.0;
      lo.seed = spec.seed + k;  // independent of the job and rank counts
      samples[k].lift = physics::run_lift_test_isolated(
          hand, {sc.mesh(), sc.object().mass, sc.nominal_object_pose()}, samples[k].grasp.T_world_palm,
          samples[k].grasp.state, lo);
      progress.advance();
    }
  }
  gather_items(ranks, samples, [](auto& archive, LiftVsQualitySample& s) { archive(s.lift); });
  if (!ranks.root()) return {};
  for (const auto& s : samples) {
    const bool predicted = s.grasp_quality.epsilon > spec.epsilon_threshold && s.grasp_quality.volume > spec.volume_threshold;
    const bool lifted = s.lift.score >= 0.5;
    (predicted ? (lifted ? res.predicted_and_lifted : res.predicted_not_lifted)
               : (lifted ? res.not_predicted_lifted : res.not_predicted_not_lifted))++;
  }
  res.agreement = static_cast<double>(res.predicted_and_lifted + res.not_predicted_not_lifted) / spec.grasps;
  return res;
}

json write_lift_vs_quality_files(const std::string& out, const LiftVsQualitySpec& spec, const hand::HandModel& hand,
                                 const LiftVsQualityResult& r, int threads) {
  std::filesystem::create_directories(out);
  const std::string csv_path = (std::filesystem::path(out) / "lift_vs_quality.csv").string();
  std::ostringstream csv;
  csv.precision(10);
  csv << "index,object,direction_x,direction_y,direction_z,roll,spread,autograsp,contacts,epsilon,volume,"
         "quality_status,lift_status,score,slip_mm,slip_deg\n";
  std::map<double, std::array<double, 3>> by_score;  // score -> {count, sum epsilon, sum volume}
  for (std::size_t k = 0; k < r.samples.size(); ++k) {
    const LiftVsQualitySample& s = r.samples[k];
    const auto& q = s.grasp_quality;
    const auto& l = s.lift;
    csv << k << ',' << spec.objects[s.object] << ',' << s.direction.x() << ',' << s.direction.y() << ','
        << s.direction.z() << ',' << s.roll << ',' << s.spread << ',' << sim::status_name(s.grasp.status) << ','
        << s.contacts << ',' << q.epsilon << ',' << q.volume << ',' << quality::to_string(q.status) << ','
        << physics::status_name(l.status) << ',' << l.score << ',' << l.peak_slip_distance * 1e3 << ','
        << l.peak_slip_angle * 180.0 / M_PI << '\n';
    auto& b = by_score[l.score];
    b[0] += 1;
    b[1] += q.epsilon;
    b[2] += q.volume;
  }
  if (!csv) throw Error(csv_path + ": write failed");
  write_file(csv_path, csv.str());
  physics::LiftTally tally;
  for (const auto& s : r.samples) tally.add(s.lift);
  json per_score = json::array();
  for (const auto& [score, b] : by_score)
    per_score.push_back({{"score", score}, {"grasps", b[0]}, {"mean_epsilon", b[1] / b[0]},
                         {"mean_volume", b[2] / b[0]}});
  json per_object = json::array();
  for (std::size_t o = 0; o < spec.objects.size(); ++o) {
    int n = 0;
    double score = 0;
    for (const auto& s : r.samples)
      if (s.object == static_cast<int>(o)) ++n, score += s.lift.score;
    per_object.push_back({{"object", spec.objects[o]}, {"grasps", n}, {"mean_score", n ? score / n : 0.0}});
  }
  return {{"experiment", "lift-vs-quality"},
          {"hand", hand.name},
          {"grasps", spec.grasps},
          {"seed", spec.seed},
          {"jobs", threads},
          {"csv", csv_path},
          {"skipped_candidates", r.skipped},
          {"quality", "point contacts, mu 1.0, L1 GWS, 8 cone edges, torque centre COM, rho max COM-vertex distance"},
          {"lift_mu", 1.0},
          {"prediction", "epsilon > " + std::to_string(spec.epsilon_threshold) + " and volume > " +
                             std::to_string(spec.volume_threshold)},
          {"truth", "lift score >= 0.5"},
          {"confusion", {{"predicted_and_lifted", r.predicted_and_lifted}, {"predicted_not_lifted", r.predicted_not_lifted},
                         {"not_predicted_lifted", r.not_predicted_lifted},
                         {"not_predicted_not_lifted", r.not_predicted_not_lifted}}},
          {"agreement", r.agreement},
          {"by_score", per_score},
          {"by_object", per_object},
          {"lift_tally", physics::to_json(tally)}};
}

}  // namespace tg::experiments
