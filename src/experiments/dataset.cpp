// Dataset generation (dataset.hpp).
#include "tactigrasp/experiments/dataset.hpp"

#include <omp.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <exception>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "tactigrasp/collision/world.hpp"
#include "tactigrasp/core/bytes.hpp"
#include "tactigrasp/core/clock.hpp"
#include "tactigrasp/core/error.hpp"
#include "tactigrasp/core/progress.hpp"
#include "tactigrasp/core/draw.hpp"
#include "tactigrasp/core/rng.hpp"
#include "tactigrasp/core/units.hpp"
#include "tactigrasp/core/schema.hpp"
#include "tactigrasp/core/yaml.hpp"
#include "tactigrasp/geometry/families.hpp"
#include "tactigrasp/geometry/surface_fit.hpp"
#include "tactigrasp/learning/store.hpp"
#include "tactigrasp/sim/grasp_quality.hpp"
#include "tactigrasp/quality/quality.hpp"
#include "tactigrasp/sim/autograsp.hpp"
#include "tactigrasp/sim/placement.hpp"
#include "experiments/wire.hpp"

namespace tg::experiments {

using namespace learning;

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
  if (!(s.aim_offset >= 0)) throw Error("sampling.aim_offset: expected >= 0");
  quality.validate();
  tactile.validate();
}

namespace {

// `[lo, hi]` of angles the struct holds in degrees, the unit of the draws (so that a
// range given in degrees is drawn exactly as written); `_deg` or radians.
using Range = std::pair<double SamplingRanges::*, double SamplingRanges::*>;
void degree_range(Schema<SamplingRanges>& d, const char* key, Range r, const char* doc) {
  const auto lo = r.first, hi = r.second;  // not a structured binding: clang 14 cannot capture one
  d.custom(
      key, "[lo, hi]", unit::deg,
      [lo, hi](SamplingRanges& s, const YamlNode& n, double k) {
        const auto v = n.as_numbers(2);
        const double f = k == unit::deg.to_si ? 1.0 : k / unit::deg.to_si;  // radians given: to degrees
        s.*lo = v[0] * f, s.*hi = v[1] * f;
      },
      [lo, hi](const SamplingRanges& s, double) { return std::vector<double>{s.*lo, s.*hi}; }, doc);
}

const Schema<SamplingRanges>& sampling_schema() {
  static const Schema<SamplingRanges> schema = [] {
    using R = SamplingRanges;
    Schema<R> d("sampling", "Where grasps are sampled around each object.");
    degree_range(d, "elevation_deg", {&R::elevation_min, &R::elevation_max},
                 "elevation of the direction from the object's centre to the palm");
    degree_range(d, "roll_deg", {&R::roll_min, &R::roll_max}, "palm roll about the approach");
    degree_range(d, "spread_deg", {&R::spread_min, &R::spread_max}, "the DOF of role spread, if the hand has one");
    d.field("aim_offset", &R::aim_offset, unit::m, "the approach aims at the centre of mass +- this on each axis");
    d.renamed("aim_offset_m", "aim_offset", "metres");
    return d;
  }();
  return schema;
}

const Schema<QualitySettings>& labels_schema() {
  static const Schema<QualitySettings> schema = [] {
    using Q = QualitySettings;
    Schema<Q> d("quality", "The labels (Eq. 9), from soft-contact quality (Eq. 12).");
    d.field("mu", &Q::mu, unit::none, "Coulomb friction coefficient (Sec. 5.1: rubber on wood)");
    d.choice("gws", &Q::gws, {{"l1", quality::GwsType::l1}, {"linf", quality::GwsType::linf}},
             "grasp wrench space: sum (l1) or max (linf) of contact forces");
    d.field("epsilon_threshold", &Q::epsilon_threshold, unit::none, "stable iff epsilon exceeds it (Eq. 9)");
    d.field("volume_threshold", &Q::volume_threshold, unit::none, "and the volume exceeds this (Eq. 9)");
    return d;
  }();
  return schema;
}

const Schema<sim::TactileOptions>& tactile_schema() {
  static const Schema<sim::TactileOptions> schema = [] {
    using T = sim::TactileOptions;
    std::vector<std::pair<std::string, sim::NormalForceModel>> models;
    for (auto m : {sim::NormalForceModel::joint_torque, sim::NormalForceModel::fixed})
      models.emplace_back(sim::to_string(m), m);
    Schema<T> d("tactile", "The simulated pads' readings (Algorithm 4).");
    d.choice("force_model", [](auto& t) -> auto& { return t.soft.force_model; }, models,
             "normal force of each contact: from the joint torques, or fixed");
    d.field("grid", &T::grid, "sub-regions per ellipse axis (Algorithm 4: 10 x 10)");
    d.field("activation_threshold", &T::activation_threshold, unit::N, "cells reading at most this are inactive");
    return d;
  }();
  return schema;
}

}  // namespace

const Schema<DatasetSpec>& dataset_spec_schema() {
  static const Schema<DatasetSpec> schema = [] {
    using S = DatasetSpec;
    Schema<S> d("Stability dataset spec",
                "The spec of a grasp-stability dataset (`experiments::DatasetSpec`, Sec. 5.1): procedural objects, "
                "grasps sampled around each, executed, read by the pads and labelled by Eq. 9. `tactigrasp "
                "dataset generate --spec FILE`. Every key is optional.");
    d.field("seed", &S::seed, "every object's and grasp's draws derive from it");
    d.custom(
        "families", "all, or a list of names", unit::none,
        [](S& s, const YamlNode& n, double) {
          if (n.is_sequence()) s.families = n.as<std::vector<std::string>>("a list of family names");
          else if (n.as<std::string>() == "all") s.families.clear();
          else n.fail("expected 'all' or a list of family names");
        },
        // Written out in full, so that a record names the families it holds.
        [](const S& s, double) { return s.families.empty() ? geometry::family_names() : s.families; },
        "procedural object families (geometry::family_names())");
    d.field("objects_per_family", &S::objects_per_family, "objects drawn per family");
    d.field("grasps_per_object", &S::grasps_per_object, "accepted grasps per object");
    d.field("max_attempts_per_object", &S::max_attempts_per_object, "sampled grasps per object at most");
    d.field("min_pads", &S::min_pads, "grasps with fewer pads in contact are rejected (Sec. 5.1.1)");
    d.block("sampling", &S::sampling, sampling_schema(), "where grasps are sampled");
    d.block("quality", &S::quality, labels_schema(), "the labels (Eq. 9)");
    d.block("tactile", &S::tactile, tactile_schema(), "the pads' readings");
    return d;
  }();
  return schema;
}

std::string DatasetSpec::to_json() const { return dataset_spec_schema().to_json(*this).dump(); }

DatasetSpec load_dataset_spec(const std::string& path, const std::vector<std::string>& overrides) {
  return load_problem_file(dataset_spec_schema(), path, overrides);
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

namespace {

// Opens the dataset file (rank 0), checking that it holds this spec's dataset, and returns
// the ids of the objects it does not hold yet.
std::vector<int> open_dataset(GraspStore& store, const DatasetSpec& spec, const GenerateOptions& options,
                              const std::vector<DatasetObject>& objects) {
  const std::string spec_json = spec.to_json();
  const auto meta = store.metadata();
  const auto it = meta.find("spec");
  if (it != meta.end() && it->second != spec_json)
    throw Error(options.out + ": holds a dataset of another spec (or seed); write to a new file");
  const auto h = meta.find("hand");
  if (h != meta.end() && h->second != options.hand_name)
    throw Error(options.out + ": was generated with hand '" + h->second + "', not '" + options.hand_name + "'");
  if (it == meta.end()) {
    // One transaction: a file killed here holds all of them or none.
    store.set_metadata({{"schema_version", "1"}, {"spec", spec_json}, {"hand", options.hand_name}, {"created_utc", utc_now()}});
  }
  const std::set<int> done = store.finished_objects();
  std::vector<int> pending;
  for (const auto& o : objects)
    if (!done.count(o.id)) pending.push_back(o.id);
  return pending;
}

// One work unit: an object's row, its accepted grasps, and the time spent in attempts.
struct ObjectResult {
  ObjectRow row;
  std::vector<GraspRecord> records;
  double grasp_seconds = 0;
};

template <class A>
void visit(A& a, ObjectResult& r) {
  a(r.row, r.records, r.grasp_seconds);
}

ObjectResult generate_object(const DatasetSpec& spec, const hand::HandModel& hand, const sim::TactileSensor& sensor,
                             const DatasetObject& o, Progress& progress) {
  const std::optional<int> spread = hand.dof_with_role(hand::DofRole::spread);  // none: not sampled
  const auto start = std::chrono::steady_clock::now();
  const std::string index = o.family == "file" ? "" : o.source.substr(o.source.rfind(':') + 1);
  const LoadedObject obj = load_object(o, spec.seed, index);
  collision::World world(hand, obj.mesh);
  const geometry::SurfaceIndex surface(obj.mesh, spec.tactile.soft.fit.radius);
  quality::WrenchOptions wo = sim::object_wrench_options(obj.mesh, obj.com);
  wo.type = spec.quality.gws;
  ObjectResult out;
  ObjectRow& row = out.row;
  row.id = o.id;
  row.name = o.name;
  row.family = o.family;
  row.source = o.source;
  row.mass_kg = obj.mass;
  row.size = obj.mesh.bounding_box().sizes();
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
    const Vec3 aim = obj.com + draw3<Vec3>([&] { return rng.uniform(-1, 1); }) * sr.aim_offset;
    Eigen::VectorXd dofs = hand.default_dofs();
    if (spread) dofs[*spread] = std::clamp(spread_value, hand.dofs[*spread].lower, hand.dofs[*spread].upper);
    const hand::HandState st = hand.state_from_dofs(dofs);
    const Pose T = sim::palm_pose_from_direction(hand, st, obj.mesh, aim, dir, roll);
    const auto ga = std::chrono::steady_clock::now();
    const sim::AutograspResult g = sim::autograsp(hand, world, T, st);
    if (g.status != sim::AutograspStatus::ok) {
      ++row.rejected_failed;
      out.grasp_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - ga).count();
      continue;
    }
    sim::TactileReading reading = sim::read_tactile(sensor, surface, world.object_pose(), g);
    if (reading.pads_in_contact < spec.min_pads) {  // Sec. 5.1.1
      ++row.rejected_pads;
      out.grasp_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - ga).count();
      continue;
    }
    const auto qc = sim::quality_contacts(reading.soft_contacts, world.object_pose(), spec.quality.mu);
    const quality::QualityResult q = quality::evaluate(qc, wo);
    out.grasp_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - ga).count();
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
    out.records.push_back(std::move(r));
    progress.advance();
  }
  progress.advance(spec.grasps_per_object - row.grasps);
  row.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

}  // namespace

GenerateSummary generate_dataset(const DatasetSpec& spec, const hand::HandModel& hand, const GenerateOptions& options) {
  spec.validate();
  const auto t0 = std::chrono::steady_clock::now();
  const Ranks& ranks = options.ranks;
  const std::vector<DatasetObject> objects = dataset_objects(spec, options.extra_files);
  std::optional<GraspStore> store;  // rank 0's
  std::vector<int> pending;
  if (ranks.root()) {
    store.emplace(options.out);
    pending = open_dataset(*store, spec, options, objects);
  }
  {
    ByteWriter w;
    w(pending);
    ByteReader(ranks.broadcast(w.take()))(pending);
  }

  GenerateSummary sum;
  sum.objects = objects.size();
  sum.objects_resumed = objects.size() - pending.size();

  const sim::TactileSensor sensor(hand, spec.tactile);
  ProgressOptions po;
  po.enabled = options.progress && ranks.root();
  Progress progress("grasps", pending.size() * static_cast<std::uint64_t>(spec.grasps_per_object), po);
  const std::vector<std::size_t> mine = ranks.own_items(pending.size());  // positions in `pending`
  // Rank 0: one object into the file (its own, or one received), and into the summary.
  const ResultStream::Sink commit = [&](std::uint64_t, const std::string& bytes) {
    ObjectResult r;
    ByteReader{bytes}(r);
    store->insert_object(r.row, r.records);
    sum.attempts += r.row.attempts;
    sum.rejected_pads += r.row.rejected_pads;
    sum.rejected_failed += r.row.rejected_failed;
    sum.grasp_seconds += r.grasp_seconds;
  };
  // A file that cannot be written (a full disk) stops the job once the threads are done;
  // the objects committed resume.
  ResultCommitter results(ranks, ranks.root() ? pending.size() - mine.size() : 0, commit,
                          [&](std::uint64_t k, const std::string& bytes) {
                            commit(k, bytes);
                            progress.advance(spec.grasps_per_object);
                          });
  const int threads = options.threads > 0 ? options.threads : omp_get_max_threads();

#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
  for (std::size_t k = 0; k < mine.size(); ++k) {
    if (results.stopped()) continue;
    try {
      ObjectResult r = generate_object(spec, hand, sensor, objects[pending[mine[k]]], progress);
      ByteWriter w;
      w(r);
      results.deliver(mine[k], w.take());
    } catch (...) {
      results.fail(std::current_exception());
    }
  }
  results.finish();
  progress.finish();
  if (!ranks.root()) return {};
  sum.objects_generated = pending.size();
  sum.grasps = store->count_grasps();
  sum.stable = store->count_stable();
  sum.seconds = seconds_since(t0);
  return sum;
}

}  // namespace tg::experiments
