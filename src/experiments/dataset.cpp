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
#include "tactigrasp/planning/scene_plan.hpp"
#include "tactigrasp/sim/grasp_quality.hpp"
#include "tactigrasp/quality/quality.hpp"
#include "tactigrasp/sim/autograsp.hpp"
#include "tactigrasp/sim/placement.hpp"
#include "tactigrasp/sim/pose_error.hpp"
#include "tactigrasp/sim/scene.hpp"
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
  if (!(planned_fraction >= 0 && planned_fraction <= 1)) throw Error("planned_fraction: expected a share in [0, 1]");
  planned.validate();
  const SamplingRanges& s = sampling;
  if (!(s.elevation_min >= -90 && s.elevation_min <= s.elevation_max && s.elevation_max <= 90))
    throw Error("sampling.elevation_deg: expected [lo, hi] within [-90, 90]");
  if (!(s.roll_min <= s.roll_max)) throw Error("sampling.roll_deg: expected [lo, hi] with lo <= hi");
  if (!(s.spread_min <= s.spread_max)) throw Error("sampling.spread_deg: expected [lo, hi] with lo <= hi");
  if (!(s.aim_offset >= 0)) throw Error("sampling.aim_offset: expected >= 0");
  quality.validate();
  tactile.validate();
}

void PlannedSampling::validate() const {
  if (grasps < 1) throw Error("planned.grasps: expected >= 1");
  if (candidates < grasps) throw Error("planned.candidates: expected >= planned.grasps");
  planning::PlannerRegistry::builtin().get(algorithm, "planned.algorithm");  // names the registered ones
  if (max_evaluations < 1) throw Error("planned.evaluations: expected >= 1");
  if (directions < 1) throw Error("planned.directions: expected >= 1");
  if (rolls < 1) throw Error("planned.rolls: expected >= 1");
  try {
    pose_error.validate();
  } catch (const Error& e) {
    throw Error(std::string("planned: ") + e.what());
  }
}

int DatasetSpec::planned_per_object() const {
  return static_cast<int>(std::lround(planned_fraction * grasps_per_object));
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

const Schema<PlannedSampling>& planned_schema() {
  static const Schema<PlannedSampling> schema = [] {
    using P = PlannedSampling;
    Schema<P> d("planned", "The planned sampler: the planner's grasps on each object, executed at pose errors.");
    d.field("grasps", &P::grasps, "distinct planned grasps per object, each executed at pose errors");
    d.field("candidates", &P::candidates,
            "the planner's best distinct grasps, executed on the unmoved object; the best in force closure with "
            "min_pads pads are kept");
    d.field("algorithm", &P::algorithm, "planner algorithm (planning::PlannerRegistry)");
    d.field("evaluations", &P::max_evaluations, "planner evaluations per object, over all starts");
    d.field("directions", &P::directions, "approach directions of the global search, one start each");
    d.field("rolls", &P::rolls, "palm rolls per approach direction");
    d.field("approach", &P::approach,
            "each perturbed execution approaches the moved object from the planned start pose (true), or closes "
            "where the planned grasp ended on the unmoved object (false: open-loop at the planned pose)");
    sim::pose_error_distribution_key(d, &P::distribution);
    sim::pose_error_range_keys(d, &P::pose_error);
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
                "grasps around each (drawn at random, or planned and executed at pose errors), executed, read by "
                "the pads and labelled by Eq. 9. `tactigrasp dataset generate --spec FILE`. Every key is "
                "optional.");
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
    d.field("max_attempts_per_object", &S::max_attempts_per_object, "attempts per object and sampler at most");
    d.field("min_pads", &S::min_pads, "grasps with fewer pads in contact are rejected (Sec. 5.1.1)");
    d.field("planned_fraction", &S::planned_fraction, unit::none,
            "share of each object's grasps made by the planned sampler, round(planned_fraction x "
            "grasps_per_object); the rest are random");
    d.block("sampling", &S::sampling, sampling_schema(), "where the random sampler draws grasps");
    d.block("planned", &S::planned, planned_schema(), "the planned sampler");
    d.block("quality", &S::quality, labels_schema(), "the labels (Eq. 9)");
    d.block("tactile", &S::tactile, tactile_schema(), "the pads' readings");
    return d;
  }();
  return schema;
}

std::string DatasetSpec::to_json() const {
  nlohmann::json j = dataset_spec_schema().to_json(*this);
  if (planned_per_object() == 0) j.erase("planned_fraction"), j.erase("planned");
  return j.dump();
}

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

LoadedObject load_object(const DatasetObject& o, std::uint64_t seed) {
  LoadedObject l;
  if (o.family == "file") {
    geometry::ResolveOptions ro;
    const geometry::ResolvedObject r = geometry::resolve_object(o.source, ro);
    l.mesh = r.mesh;
    l.mass = r.mass.mass;
    l.com = r.mass.center_of_mass;
  } else {
    const int index = std::stoi(o.source.substr(o.source.rfind(':') + 1));  // "family:<name>:<index>"
    const geometry::GeneratedObject g = geometry::make_family_object(o.family, seed, index);
    l.mesh = g.mesh;
    l.mass = g.info.mass_kg;
    l.com = geometry::compute_mass_properties(g.mesh).center_of_mass;
  }
  return l;
}

}  // namespace

// Found by argument-dependent lookup when an object's result travels between ranks.
template <class A>
void visit(A& a, SamplerSummary& s) {
  a(s.attempts, s.grasps, s.stable, s.seconds);
}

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
    store.set_metadata({{"schema_version", "2"}, {"spec", spec_json}, {"hand", options.hand_name}, {"created_utc", utc_now()}});
  }
  const std::set<int> done = store.finished_objects();
  std::vector<int> pending;
  for (const auto& o : objects)
    if (!done.count(o.id)) pending.push_back(o.id);
  return pending;
}

void add(SamplerSummary& sum, const SamplerSummary& s) {
  sum.attempts += s.attempts;
  sum.grasps += s.grasps;
  sum.stable += s.stable;
  sum.seconds += s.seconds;
}

// Executes grasps on one object in free space (the world is the object frame, as the
// paper's simulated grasps) and labels them by Eq. 9; both samplers' attempts.
class ObjectGrasper {
 public:
  enum class Outcome { accepted, failed, few_pads };
  struct Attempt {
    Outcome outcome = Outcome::failed;
    learning::GraspRecord record;  ///< accepted: the execution's fields, label included
  };

  ObjectGrasper(const DatasetSpec& spec, const hand::HandModel& hand, const sim::TactileSensor& sensor,
                const LoadedObject& obj)
      : spec_(spec), hand_(hand), sensor_(sensor), world_(hand, obj.mesh),
        surface_(obj.mesh, spec.tactile.soft.fit.radius), wrench_(sim::object_wrench_options(obj.mesh, obj.com)) {
    wrench_.type = spec.quality.gws;
  }

  /// `start` (palm start pose in the object's nominal frame, the world; pre-shape)
  /// executed on the object at T_world_object, with or without the guarded approach.
  Attempt execute(const sim::GraspSpec& start, const Pose& T_world_object, bool approach = true) {
    // Moved only when it moves: the random attempts' world stays as built.
    if (T_world_object.matrix() != world_.object_pose().matrix()) world_.set_object_pose(T_world_object);
    Attempt out;
    sim::AutograspOptions ao;
    ao.approach = approach;
    const sim::AutograspResult g =
        sim::autograsp(hand_, world_, start.T_object_palm, hand_.state_from_dofs(start.dofs), ao);
    if (g.status != sim::AutograspStatus::ok) return out;
    sim::TactileReading reading = sim::read_tactile(sensor_, surface_, world_.object_pose(), g);
    if (reading.pads_in_contact < spec_.min_pads) {  // Sec. 5.1.1
      out.outcome = Outcome::few_pads;
      return out;
    }
    const auto qc = sim::quality_contacts(reading.soft_contacts, world_.object_pose(), spec_.quality.mu);
    const quality::QualityResult q = quality::evaluate(qc, wrench_);
    out.outcome = Outcome::accepted;
    GraspRecord& r = out.record;
    r.start = start;
    r.T_object_palm = world_.object_pose().inverse() * g.T_world_palm;
    r.dofs = g.state.dofs;
    r.joints = g.joints;
    r.frame = std::move(reading.frame.forces);
    r.contacts = std::move(reading.contacts);
    r.pads = reading.pads_in_contact;
    r.epsilon = q.epsilon;
    r.volume = q.volume;
    r.label = stability_label(q.epsilon, q.volume, spec_.quality);
    return out;
  }

 private:
  const DatasetSpec& spec_;
  const hand::HandModel& hand_;
  const sim::TactileSensor& sensor_;
  collision::World world_;
  geometry::SurfaceIndex surface_;
  quality::WrenchOptions wrench_;
};

// The planned sampler's seeds of an object (the planner's, the pose errors'): a stream of
// their own, apart from the random sampler's items (seed, id * 2^24 + a).
std::pair<std::uint64_t, std::uint64_t> planned_seeds(std::uint64_t seed, int object_id) {
  Rng r = Rng::for_item(Rng::for_item(seed, ~std::uint64_t{0}).next_u64(), static_cast<std::uint64_t>(object_id));
  const std::uint64_t planner = r.next_u64();
  return {planner, r.next_u64()};
}

PlannedGrasps choose_planned_grasps(const DatasetSpec& spec, const hand::HandModel& hand, const DatasetObject& o,
                                    const LoadedObject& obj, ObjectGrasper& grasper) {
  const PlannedSampling& ps = spec.planned;
  // The planner's scene: the object in free space, with the labels' friction.
  auto object = std::make_shared<geometry::ResolvedObject>();
  object->info.name = o.name;
  object->info.friction = spec.quality.mu;
  object->mesh = obj.mesh;
  object->mass.mass = obj.mass;
  object->mass.center_of_mass = obj.com;
  const sim::Scene scene = sim::Scene::free_space(hand, object);
  planning::ScenePlanOptions po;
  po.mode = planning::PlanMode::global;
  po.directions = ps.directions;
  po.rolls = ps.rolls;
  po.planner.algorithm = ps.algorithm;
  po.planner.max_evaluations = ps.max_evaluations;
  po.planner.seed = planned_seeds(spec.seed, o.id).first;
  po.planner.num_best = ps.candidates;
  po.planner.threads = 1;  // the objects run in parallel
  const planning::ScenePlan plan = planning::plan_in_scene(scene, {Pose::Identity(), hand.default_dofs()}, po);
  struct Chosen {
    sim::GraspSpec grasp;
    double epsilon = 0;
  };
  std::vector<Chosen> kept;
  for (const planning::PlannedGrasp& p : plan.result.best) {
    ObjectGrasper::Attempt a = grasper.execute(p.grasp, Pose::Identity());
    sim::GraspSpec start = p.grasp;
    if (!ps.approach && a.outcome == ObjectGrasper::Outcome::accepted) {
      start.T_object_palm = a.record.T_object_palm;
      a = grasper.execute(start, Pose::Identity(), false);
    }
    if (a.outcome == ObjectGrasper::Outcome::accepted && a.record.epsilon > 0)
      kept.push_back({start, a.record.epsilon});
  }
  std::stable_sort(kept.begin(), kept.end(), [](const Chosen& a, const Chosen& b) { return a.epsilon > b.epsilon; });
  PlannedGrasps out;
  out.candidates = static_cast<int>(plan.result.best.size());
  out.evaluations = plan.result.evaluations;
  for (std::size_t k = 0; k < kept.size() && k < static_cast<std::size_t>(ps.grasps); ++k) {
    out.grasps.push_back(kept[k].grasp);
    out.epsilons.push_back(kept[k].epsilon);
  }
  return out;
}

// One work unit: an object's row, its accepted grasps, and the time spent in attempts.
struct ObjectResult {
  ObjectRow row;
  std::vector<GraspRecord> records;
  double grasp_seconds = 0;
  SamplerSummary random, planned;
  double plan_seconds = 0;
};

template <class A>
void visit(A& a, ObjectResult& r) {
  a(r.row, r.records, r.grasp_seconds, r.random, r.planned, r.plan_seconds);
}

ObjectResult generate_object(const DatasetSpec& spec, const hand::HandModel& hand, const sim::TactileSensor& sensor,
                             const DatasetObject& o, Progress& progress) {
  const std::optional<int> spread = hand.dof_with_role(hand::DofRole::spread);  // none: not sampled
  const auto start = std::chrono::steady_clock::now();
  const LoadedObject obj = load_object(o, spec.seed);
  ObjectGrasper grasper(spec, hand, sensor, obj);
  ObjectResult out;
  ObjectRow& row = out.row;
  row.id = o.id;
  row.name = o.name;
  row.family = o.family;
  row.source = o.source;
  row.mass_kg = obj.mass;
  row.size = obj.mesh.bounding_box().sizes();
  // One attempt of either sampler: counted, timed, and kept if accepted.
  const auto attempt = [&](SamplerSummary& sampler, GraspSampler kind, int a, const sim::GraspSpec& grasp,
                           const Pose& T_world_object, bool approach) -> GraspRecord* {
    ++row.attempts;
    ++sampler.attempts;
    const auto ga = std::chrono::steady_clock::now();
    ObjectGrasper::Attempt e = grasper.execute(grasp, T_world_object, approach);
    const double seconds = seconds_since(ga);
    out.grasp_seconds += seconds;
    sampler.seconds += seconds;
    if (e.outcome != ObjectGrasper::Outcome::accepted) {
      ++(e.outcome == ObjectGrasper::Outcome::failed ? row.rejected_failed : row.rejected_pads);
      return nullptr;
    }
    GraspRecord& r = out.records.emplace_back(std::move(e.record));
    r.object_id = o.id;
    r.object = o.name;
    r.family = o.family;
    r.grasp_index = row.grasps++;
    r.attempt = a;
    r.sampler = kind;
    ++sampler.grasps;
    if (r.label == 1) ++sampler.stable;
    progress.advance();
    return &r;
  };
  const SamplingRanges& sr = spec.sampling;
  const int random_wanted = spec.random_per_object();
  for (int a = 0; a < spec.max_attempts_per_object && row.grasps < random_wanted; ++a) {
    Rng rng = Rng::for_item(spec.seed, (static_cast<std::uint64_t>(o.id) << 24) + static_cast<std::uint64_t>(a));
    // Direction uniform on the sphere's band of elevations.
    const double s0 = std::sin(deg_to_rad(sr.elevation_min)), s1 = std::sin(deg_to_rad(sr.elevation_max));
    const double sz = rng.uniform(s0, s1), az = rng.uniform(0, 2 * kPi), cz = std::sqrt(std::max(0.0, 1 - sz * sz));
    const Vec3 dir(cz * std::cos(az), cz * std::sin(az), sz);
    const double roll = deg_to_rad(rng.uniform(sr.roll_min, sr.roll_max));
    const double spread_value = deg_to_rad(rng.uniform(sr.spread_min, sr.spread_max));
    const Vec3 aim = obj.com + draw3<Vec3>([&] { return rng.uniform(-1, 1); }) * sr.aim_offset;
    sim::GraspSpec grasp{Pose::Identity(), hand.default_dofs()};
    if (spread) grasp.dofs[*spread] = std::clamp(spread_value, hand.dofs[*spread].lower, hand.dofs[*spread].upper);
    grasp.T_object_palm =
        sim::palm_pose_from_direction(hand, hand.state_from_dofs(grasp.dofs), obj.mesh, aim, dir, roll);
    attempt(out.random, GraspSampler::random, a, grasp, Pose::Identity(), true);
  }
  const int planned_wanted = spec.planned_per_object();
  if (planned_wanted > 0) {
    const auto tp = std::chrono::steady_clock::now();
    const PlannedGrasps planned = choose_planned_grasps(spec, hand, o, obj, grasper);
    out.plan_seconds = seconds_since(tp);
    out.planned.seconds += out.plan_seconds;
    if (planned.grasps.empty())
      std::fprintf(stderr, "warning: %s: none of the planner's %d grasps is in force closure with %d pads; no planned "
                   "grasps (raise planned.evaluations)\n", o.name.c_str(), planned.candidates, spec.min_pads);
    const std::vector<sim::PoseError> errors =
        sim::sample_pose_errors(spec.planned.pose_error, spec.planned.distribution, spec.max_attempts_per_object,
                                planned_seeds(spec.seed, o.id).second);
    const int accepted_before = row.grasps;
    for (int a = 0; a < spec.max_attempts_per_object && row.grasps - accepted_before < planned_wanted &&
                    !planned.grasps.empty();
         ++a) {
      const int k = a % static_cast<int>(planned.grasps.size());
      const Pose T_world_object = sim::apply_pose_error(Pose::Identity(), errors[a], obj.com);
      const sim::GraspSpec& grasp = planned.grasps[k];
      GraspRecord* r = attempt(out.planned, GraspSampler::planned, a, grasp, T_world_object, spec.planned.approach);
      if (r) {
        r->planned_grasp = k;
        r->pose_error = errors[a];
      }
    }
  }
  progress.advance(spec.grasps_per_object - row.grasps);
  row.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

}  // namespace

PlannedGrasps plan_dataset_grasps(const DatasetSpec& spec, const hand::HandModel& hand, const DatasetObject& o) {
  spec.validate();
  const sim::TactileSensor sensor(hand, spec.tactile);
  const LoadedObject obj = load_object(o, spec.seed);
  ObjectGrasper grasper(spec, hand, sensor, obj);
  return choose_planned_grasps(spec, hand, o, obj, grasper);
}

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
    add(sum.random, r.random);
    add(sum.planned, r.planned);
    sum.plan_seconds += r.plan_seconds;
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
