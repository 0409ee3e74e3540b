#include "tactigrasp/learning/dataset.hpp"

#include <omp.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <ctime>
#include <exception>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "tactigrasp/collision/world.hpp"
#include "tactigrasp/core/error.hpp"
#include "tactigrasp/core/progress.hpp"
#include "tactigrasp/core/rng.hpp"
#include "tactigrasp/core/units.hpp"
#include "tactigrasp/core/yaml.hpp"
#include "tactigrasp/geometry/families.hpp"
#include "tactigrasp/geometry/surface_fit.hpp"
#include "tactigrasp/learning/store.hpp"
#include "tactigrasp/sim/grasp_quality.hpp"
#include "tactigrasp/quality/quality.hpp"
#include "tactigrasp/sim/autograsp.hpp"
#include "tactigrasp/sim/placement.hpp"

namespace tg::learning {

void QualitySettings::validate() const {
  if (!(mu >= 0) || !std::isfinite(mu)) throw Error("quality.mu: expected a friction coefficient >= 0");
  if (!std::isfinite(epsilon_threshold)) throw Error("quality.epsilon_threshold: expected a number");
  if (!std::isfinite(volume_threshold)) throw Error("quality.volume_threshold: expected a number");
}

int stability_label(double epsilon, double volume, const QualitySettings& q) {
  return epsilon > q.epsilon_threshold && volume > q.volume_threshold ? 1 : -1;  // Eq. 9
}

void DatasetSpec::validate() const {
  const auto& known = geometry::family_names();
  for (const auto& f : families)
    if (std::find(known.begin(), known.end(), f) == known.end()) geometry::make_family_object(f, 0, 0);  // names the known ones
  if (objects_per_family < 0) throw Error("objects_per_family: expected >= 0");
  if (grasps_per_object < 1) throw Error("grasps_per_object: expected >= 1");
  if (max_attempts_per_object < grasps_per_object) throw Error("max_attempts_per_object: expected >= grasps_per_object");
  if (min_pads < 0) throw Error("min_pads: expected >= 0");
  const SamplingRanges& s = sampling;
  if (!(s.elevation_min >= -90 && s.elevation_min <= s.elevation_max && s.elevation_max <= 90))
    throw Error("sampling.elevation_deg: expected [lo, hi] within [-90, 90]");
  if (!(s.roll_min <= s.roll_max)) throw Error("sampling.roll_deg: expected [lo, hi] with lo <= hi");
  if (!(s.spread_min <= s.spread_max)) throw Error("sampling.spread_deg: expected [lo, hi] with lo <= hi");
  if (!(s.aim_offset >= 0)) throw Error("sampling.aim_offset_m: expected >= 0");
  quality.validate();
  tactile.validate();
}

std::string DatasetSpec::to_json() const {
  nlohmann::json j;
  j["seed"] = seed;
  j["families"] = families.empty() ? geometry::family_names() : families;
  j["objects_per_family"] = objects_per_family;
  j["grasps_per_object"] = grasps_per_object;
  j["max_attempts_per_object"] = max_attempts_per_object;
  j["min_pads"] = min_pads;
  j["sampling"] = {{"elevation_deg", {sampling.elevation_min, sampling.elevation_max}},
                   {"roll_deg", {sampling.roll_min, sampling.roll_max}},
                   {"spread_deg", {sampling.spread_min, sampling.spread_max}},
                   {"aim_offset_m", sampling.aim_offset}};
  j["quality"] = {{"mu", quality.mu},
                  {"gws", quality::to_string(quality.gws)},
                  {"contact_model", "soft"},
                  {"epsilon_threshold", quality.epsilon_threshold},
                  {"volume_threshold", quality.volume_threshold}};
  j["tactile"] = {{"force_model", sim::to_string(tactile.soft.force_model)},
                  {"grid", tactile.grid},
                  {"activation_threshold", tactile.activation_threshold}};
  return j.dump();
}

namespace {

std::pair<double, double> range(const YamlNode& n) {
  const auto v = n.as_numbers(2);
  return {v[0], v[1]};
}

}  // namespace

DatasetSpec load_dataset_spec(const std::string& path) {
  const YamlNode root = load_yaml_file(path);
  root.check_keys({"seed", "families", "objects_per_family", "grasps_per_object", "max_attempts_per_object", "min_pads",
                   "sampling", "quality", "tactile"});
  DatasetSpec s;
  s.seed = root.get<std::uint64_t>("seed", s.seed);
  if (root.has("families")) {
    const YamlNode f = root["families"];
    if (f.is_sequence()) {
      for (std::size_t i = 0; i < f.size(); ++i) s.families.push_back(f[i].as<std::string>());
    } else if (f.as<std::string>() != "all") {
      f.fail("expected 'all' or a list of family names");
    }
  }
  s.objects_per_family = root.get<int>("objects_per_family", s.objects_per_family);
  s.grasps_per_object = root.get<int>("grasps_per_object", s.grasps_per_object);
  s.max_attempts_per_object = root.get<int>("max_attempts_per_object", s.max_attempts_per_object);
  s.min_pads = root.get<int>("min_pads", s.min_pads);
  if (root.has("sampling")) {
    const YamlNode n = root["sampling"];
    n.check_keys({"elevation_deg", "roll_deg", "spread_deg", "aim_offset_m"});
    if (n.has("elevation_deg")) std::tie(s.sampling.elevation_min, s.sampling.elevation_max) = range(n["elevation_deg"]);
    if (n.has("roll_deg")) std::tie(s.sampling.roll_min, s.sampling.roll_max) = range(n["roll_deg"]);
    if (n.has("spread_deg")) std::tie(s.sampling.spread_min, s.sampling.spread_max) = range(n["spread_deg"]);
    if (n.has("aim_offset_m")) s.sampling.aim_offset = n["aim_offset_m"].as_finite();
  }
  if (root.has("quality")) {
    const YamlNode n = root["quality"];
    n.check_keys({"mu", "gws", "epsilon_threshold", "volume_threshold"});
    if (n.has("mu")) s.quality.mu = n["mu"].as_finite();
    if (n.has("gws")) {
      const std::string g = n["gws"].as<std::string>();
      if (g == "l1") s.quality.gws = quality::GwsType::l1;
      else if (g == "linf") s.quality.gws = quality::GwsType::linf;
      else n["gws"].fail("expected l1 or linf");
    }
    if (n.has("epsilon_threshold")) s.quality.epsilon_threshold = n["epsilon_threshold"].as_finite();
    if (n.has("volume_threshold")) s.quality.volume_threshold = n["volume_threshold"].as_finite();
  }
  if (root.has("tactile")) {
    const YamlNode n = root["tactile"];
    n.check_keys({"force_model", "grid"});
    if (n.has("force_model")) {
      try {
        s.tactile.soft.force_model = sim::normal_force_model_from_string(n["force_model"].as<std::string>());
      } catch (const Error& e) {
        n["force_model"].fail(e.what());
      }
    }
    s.tactile.grid = n.get<int>("grid", s.tactile.grid);
  }
  try {
    s.validate();
  } catch (const Error& e) {
    throw Error(path + ": " + e.what());
  }
  return s;
}

std::vector<DatasetObject> dataset_objects(const DatasetSpec& spec, const std::vector<std::string>& extra_files) {
  std::vector<DatasetObject> out;
  const auto& fams = spec.families.empty() ? geometry::family_names() : spec.families;
  for (const auto& f : fams)
    for (int i = 0; i < spec.objects_per_family; ++i) {
      char name[96];
      std::snprintf(name, sizeof name, "%s_%03d", f.c_str(), i);
      out.push_back({static_cast<int>(out.size()), name, f, "family:" + f + ":" + std::to_string(i)});
    }
  for (const auto& file : extra_files)
    out.push_back({static_cast<int>(out.size()), std::filesystem::path(file).stem().string(), "file", file});
  return out;
}

namespace {

struct LoadedObject {
  geometry::TriMesh mesh;
  double mass = 0;
  Vec3 com = Vec3::Zero();
};

LoadedObject load_object(const DatasetObject& o, std::uint64_t seed, const std::string& family_index) {
  LoadedObject l;
  if (o.family == "file") {
    geometry::ResolveOptions ro;
    const geometry::ResolvedObject r = geometry::resolve_object(o.source, ro);
    l.mesh = r.mesh;
    l.mass = r.mass.mass;
    l.com = r.mass.center_of_mass;
  } else {
    const geometry::GeneratedObject g = geometry::make_family_object(o.family, seed, std::stoi(family_index));
    l.mesh = g.mesh;
    l.mass = g.info.mass_kg;
    l.com = geometry::compute_mass_properties(g.mesh).center_of_mass;
  }
  return l;
}

}  // namespace

GenerateSummary generate_dataset(const DatasetSpec& spec, const hand::HandModel& hand, const GenerateOptions& options) {
  spec.validate();
  const auto t0 = std::chrono::steady_clock::now();
  GraspStore store(options.out);
  const std::string spec_json = spec.to_json();
  {
    const auto meta = store.metadata();
    const auto it = meta.find("spec");
    if (it != meta.end() && it->second != spec_json)
      throw Error(options.out + ": holds a dataset of another spec (or seed); write to a new file");
    const auto h = meta.find("hand");
    if (h != meta.end() && h->second != options.hand_name)
      throw Error(options.out + ": was generated with hand '" + h->second + "', not '" + options.hand_name + "'");
    if (it == meta.end()) {
      store.set_metadata("schema_version", "1");
      store.set_metadata("spec", spec_json);
      store.set_metadata("hand", options.hand_name);
      const std::time_t now = std::time(nullptr);
      char buf[32];
      std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
      store.set_metadata("created_utc", buf);
    }
  }
  const std::vector<DatasetObject> objects = dataset_objects(spec, options.extra_files);
  const std::set<int> done = store.finished_objects();
  std::vector<DatasetObject> pending;
  for (const auto& o : objects)
    if (!done.count(o.id)) pending.push_back(o);

  GenerateSummary sum;
  sum.objects = objects.size();
  sum.objects_resumed = objects.size() - pending.size();

  const sim::TactileSensor sensor(hand, spec.tactile);
  const std::optional<int> spread = hand.dof_with_role(hand::DofRole::spread);  // none: not sampled
  ProgressOptions po;
  po.enabled = options.progress;
  Progress progress("grasps", pending.size() * static_cast<std::uint64_t>(spec.grasps_per_object), po);
  std::exception_ptr error;
  const int threads = options.threads > 0 ? options.threads : omp_get_max_threads();

  std::atomic<bool> stop{false};
  std::size_t attempts = 0, rejected_pads = 0, rejected_failed = 0;
  double grasp_seconds = 0;

#pragma omp parallel for schedule(dynamic, 1) num_threads(threads) reduction(+ : attempts, rejected_pads, rejected_failed, grasp_seconds)
  for (std::size_t k = 0; k < pending.size(); ++k) {
    if (stop) continue;
    try {
      const DatasetObject& o = pending[k];
      const auto start = std::chrono::steady_clock::now();
      const std::string index = o.family == "file" ? "" : o.source.substr(o.source.rfind(':') + 1);
      const LoadedObject obj = load_object(o, spec.seed, index);
      collision::World world(hand, obj.mesh);
      const geometry::SurfaceIndex surface(obj.mesh, spec.tactile.soft.fit.radius);
      quality::WrenchOptions wo = sim::object_wrench_options(obj.mesh, obj.com);
      wo.type = spec.quality.gws;
      ObjectRow row;
      row.id = o.id;
      row.name = o.name;
      row.family = o.family;
      row.source = o.source;
      row.mass_kg = obj.mass;
      row.size = obj.mesh.bounding_box().sizes();
      std::vector<GraspRecord> records;
      const SamplingRanges& sr = spec.sampling;
      for (int a = 0; a < spec.max_attempts_per_object && row.grasps < spec.grasps_per_object; ++a) {
        ++row.attempts;
        Rng rng = Rng::for_item(spec.seed, (static_cast<std::uint64_t>(o.id) << 24) + static_cast<std::uint64_t>(a));
        // Direction uniform on the sphere's band of elevations.
        const double s0 = std::sin(deg_to_rad(sr.elevation_min)), s1 = std::sin(deg_to_rad(sr.elevation_max));
        const double sz = rng.uniform(s0, s1), az = rng.uniform(0, 2 * kPi), cz = std::sqrt(std::max(0.0, 1 - sz * sz));
        const Vec3 dir(cz * std::cos(az), cz * std::sin(az), sz);
        const double roll = deg_to_rad(rng.uniform(sr.roll_min, sr.roll_max));
        const double spread_value = deg_to_rad(rng.uniform(sr.spread_min, sr.spread_max));
        const Vec3 aim = obj.com + Vec3(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)) * sr.aim_offset;
        Eigen::VectorXd dofs = hand.default_dofs();
        if (spread) dofs[*spread] = std::clamp(spread_value, hand.dofs[*spread].lower, hand.dofs[*spread].upper);
        const hand::HandState st = hand.state_from_dofs(dofs);
        const Pose T = sim::palm_pose_from_direction(hand, st, obj.mesh, aim, dir, roll);
        const auto ga = std::chrono::steady_clock::now();
        const sim::AutograspResult g = sim::autograsp(hand, world, T, st);
        if (g.status != sim::AutograspStatus::ok) {
          ++row.rejected_failed;
          grasp_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - ga).count();
          continue;
        }
        sim::TactileReading reading = sim::read_tactile(sensor, surface, world.object_pose(), g);
        if (reading.pads_in_contact < spec.min_pads) {  // Sec. 5.1.1
          ++row.rejected_pads;
          grasp_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - ga).count();
          continue;
        }
        const auto qc = sim::quality_contacts(reading.soft_contacts, world.object_pose(), spec.quality.mu);
        const quality::QualityResult q = quality::evaluate(qc, wo);
        grasp_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - ga).count();
        GraspRecord r;
        r.object_id = o.id;
        r.object = o.name;
        r.family = o.family;
        r.grasp_index = row.grasps++;
        r.attempt = a;
        r.T_object_palm = world.object_pose().inverse() * g.T_world_palm;
        r.dofs = g.state.dofs;
        r.joints = g.joints;
        r.frame = std::move(reading.frame.forces);
        r.contacts = std::move(reading.contacts);
        r.pads = reading.pads_in_contact;
        r.epsilon = q.epsilon;
        r.volume = q.volume;
        r.label = stability_label(q.epsilon, q.volume, spec.quality);
        records.push_back(std::move(r));
        progress.advance();
      }
      attempts += row.attempts;
      rejected_pads += row.rejected_pads;
      rejected_failed += row.rejected_failed;
      progress.advance(spec.grasps_per_object - row.grasps);
      row.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
#pragma omp critical(tg_dataset_store)
      {
        try {
          store.insert_object(row, records);
        } catch (...) {
          if (!error) error = std::current_exception();
          stop = true;
        }
      }
    } catch (...) {
#pragma omp critical(tg_dataset_store)
      {
        if (!error) error = std::current_exception();
        stop = true;
      }
    }
  }
  progress.finish();
  if (error) std::rethrow_exception(error);
  sum.objects_generated = pending.size();
  sum.attempts = attempts;
  sum.rejected_pads = rejected_pads;
  sum.rejected_failed = rejected_failed;
  sum.grasp_seconds = grasp_seconds;
  sum.grasps = store.count_grasps();
  sum.stable = store.count_stable();
  sum.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return sum;
}

}  // namespace tg::learning
