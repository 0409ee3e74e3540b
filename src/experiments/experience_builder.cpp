// Building the experience database (Algorithm 2; schema in experience/database.hpp).
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <memory>
#include <optional>
#include <set>

#include "tactigrasp/experiments/experience_builder.hpp"

#include "tactigrasp/core/bytes.hpp"
#include "tactigrasp/core/clock.hpp"
#include "tactigrasp/core/error.hpp"
#include "tactigrasp/core/progress.hpp"
#include "tactigrasp/planning/planner.hpp"
#include "tactigrasp/sim/grasp_quality.hpp"
#include "tactigrasp/sim/placement.hpp"
#include "tactigrasp/sim/pose_error.hpp"
#include "tactigrasp/sim/scene.hpp"
#include "tactigrasp/sim/tactile.hpp"
#include "experiments/wire.hpp"

namespace tg::experiments {

using namespace experience;
namespace fs = std::filesystem;

namespace {

using json = nlohmann::json;


// Plans the object's candidate stable grasps (table feasible, side approach), re-executes
// each on the table, reads the pads, and keeps the best seen by at least min_pads pads.
std::vector<StableGrasp> plan_stable_grasps(const ExperienceSpec& spec, const sim::Scene& scene, int object_id,
                                            const sim::TactileSensor& sensor, int threads) {
  const hand::HandModel& hand = scene.hand();
  const auto& obj = scene.object();
  const sim::GraspQuality quality = spec_quality(spec, obj);
  planning::ObjectiveOptions oo;
  oo.measure = spec.measure;
  oo.robustness = spec.robustness;
  oo.T_world_object = scene.nominal_object_pose();
  oo.mu = spec.mu;
  oo.cone_edges = spec.cone_edges;
  oo.use_table = true;
  oo.table_normal = Vec3::UnitZ();
  oo.table_offset = obj.mesh.bounding_box().min().z();  // table top z = 0 in the object frame
  const planning::Objective objective(hand, obj.mesh, obj.mass.center_of_mass, oo);
  const Eigen::VectorXd dofs = hand.default_dofs();
  const Pose T_side = sim::palm_pose_from_direction(hand, hand.state_from_dofs(dofs), obj.mesh,
                                                    obj.mass.center_of_mass, spec.approach_dir, spec.roll);
  const planning::SearchSpace space = planning::make_search_space(hand, T_side, dofs, obj.mass.center_of_mass);
  planning::PlannerOptions po;
  po.algorithm = spec.algorithm;
  po.max_evaluations = spec.max_evaluations;
  po.starts = spec.starts;
  po.seed = spec.seed + static_cast<std::uint64_t>(object_id);
  po.num_best = spec.candidates;
  po.threads = threads;
  const planning::PlanResult plan = planning::plan(objective, std::span(&space, 1), po);
  if (plan.best.empty())
    throw Error("experience build: the planner found no force-closure grasp on the table for '" + obj.info.name +
                "' in " + std::to_string(plan.evaluations) + " evaluations (raise planner.evaluations)");
  const auto sel = selected_dofs(hand);
  struct Candidate {
    StableGrasp grasp;
    int pads = 0;
    double score = 0;  ///< epsilon on the table, or the planner's robust value
  };
  std::vector<Candidate> candidates;
  for (const auto& planned : plan.best) {
    const sim::GraspSpec& gs = planned.grasp;
    sim::Scene trial = scene;  // a fresh world, as the database's grasps get
    const Pose& T_world_object = scene.nominal_object_pose();
    const sim::AutograspResult r = sim::execute_grasp(trial, gs);
    const sim::TactileReading reading = sim::read_tactile(sensor, scene.surface(), T_world_object, r);
    const quality::QualityResult q = quality(r.contacts, T_world_object, false);
    Candidate c;
    StableGrasp& s = c.grasp;
    s.object_id = object_id;
    s.T_object_start = gs.T_object_palm;
    s.start_dofs = gs.dofs;
    s.T_object_palm = T_world_object.inverse() * r.T_world_palm;
    s.dofs = r.state.dofs;
    s.joints = r.joints;
    s.selected = selected_values(sel, s.dofs);
    s.frame = reading.frame.forces;
    s.contacts = reading.contacts;
    s.status = sim::status_name(r.status);
    s.epsilon = q.epsilon;
    s.volume = q.volume;
    c.pads = reading.pads_in_contact;
    c.score = planned.evaluation.robust.value_or(q.epsilon);
    candidates.push_back(std::move(c));
  }
  // Seen by enough pads first, then by epsilon on the table, or by the robust value for a
  // robust measure (stable: planner order on ties).
  std::stable_sort(candidates.begin(), candidates.end(), [&](const Candidate& a, const Candidate& b) {
    const bool sa = a.pads >= spec.min_pads, sb = b.pads >= spec.min_pads;
    if (sa != sb) return sa;
    if (!sa && a.pads != b.pads) return a.pads > b.pads;
    return a.score > b.score;
  });
  const int kept = std::min<int>(spec.stable_grasps_per_object, static_cast<int>(candidates.size()));
  if (kept < spec.stable_grasps_per_object)
    std::fprintf(stderr, "warning: %s: only %zu distinct stable grasps planned (asked for %d)\n", obj.info.name.c_str(),
                 candidates.size(), spec.stable_grasps_per_object);
  std::vector<StableGrasp> out;
  for (int g = 0; g < kept; ++g) {
    if (candidates[g].pads < spec.min_pads)
      std::fprintf(stderr,
                   "warning: %s: stable grasp %d touches %d pads (planner.min_pads %d): no candidate of %zu does "
                   "better (raise planner.candidates)\n",
                   obj.info.name.c_str(), g, candidates[g].pads, spec.min_pads, candidates.size());
    candidates[g].grasp.grasp_index = g;
    out.push_back(std::move(candidates[g].grasp));
  }
  return out;
}

// Algorithm 2 lines 6-7 for one perturbation: move the object, execute the stable grasp's
// start pose and pre-shape (selected DOFs changed), read the pads, store Adj.
ExperienceRecord perturbed_grasp(const std::vector<int>& sel, sim::Scene& scene, const sim::TactileSensor& sensor,
                                 const StableGrasp& stable, int index, const Perturbation& p) {
  const Pose T_world_obj = sim::apply_pose_error(scene.nominal_object_pose(), p.error, scene.nominal_com());
  scene.set_object_pose(T_world_obj);
  Eigen::VectorXd dofs = stable.start_dofs;
  for (int d : sel) dofs[d] += p.spread;  // clamped to the limits by state_from_dofs
  const sim::AutograspResult r = sim::execute_grasp(scene, {stable.T_object_start, dofs});
  const sim::TactileReading reading = sim::read_tactile(sensor, scene.surface(), T_world_obj, r);
  ExperienceRecord e;
  e.stable_id = stable.id;
  e.index = index;
  e.perturbation = p;
  e.status = sim::status_name(r.status);
  e.T_object_palm = T_world_obj.inverse() * r.T_world_palm;
  e.dofs = r.state.dofs;
  e.joints = r.joints;
  e.selected = selected_values(sel, e.dofs);
  e.frame = reading.frame.forces;
  e.contacts = reading.contacts;
  // Adj: from the current palm to the stable grasp's palm relative to the moved object.
  e.adj.motion = r.T_world_palm.inverse() * T_world_obj * stable.T_object_palm;
  e.adj.selected = stable.selected - e.selected;
  return e;
}

bool complete(const ExperienceStore& store) {
  const auto meta = store.metadata();
  if (!meta.count("space_size")) return false;
  const auto stable = store.stable_grasps();
  return !stable.empty() && store.count_experience() == stable.size() * std::stoul(meta.at("space_size"));
}

}  // namespace

namespace {

// One perturbed grasp to build: stable grasp (position in the list) and space index.
struct Work {
  int stable = 0, index = 0;
};

template <class A>
void visit(A& a, Work& w) {
  a(w.stable, w.index);
}

// Rank 0's file: checked against this spec and hand, its metadata written when new.
void open_database(ExperienceStore& store, const ExperienceSpec& spec, const hand::HandModel& hand,
                   const std::string& out) {
  const auto meta = store.metadata();
  const std::string spec_text = spec.to_json();
  if (meta.count("spec") && meta.at("spec") != spec_text)
    throw Error(out + ": holds an experience database of another spec (metadata 'spec'); use another --out");
  if (meta.count("hand") && meta.at("hand") != hand.name)
    throw Error(out + ": built for hand '" + meta.at("hand") + "', not '" + hand.name + "'");
  if (!meta.count("spec")) {
    json names = json::array();
    for (int d : selected_dofs(hand)) names.push_back(hand.dofs[d].name);
    // One transaction: a file killed here holds all of them or none, and a resume that
    // finds no spec writes them all.
    store.set_metadata({{"schema_version", "2"},
                        {"spec", spec_text},
                        {"hand", hand.name},
                        {"selected_dofs", names.dump()},
                        {"space_size", std::to_string(spec.space.size())},
                        {"created_utc", utc_now()}});
  }
}

}  // namespace

BuildSummary build_experience(const ExperienceSpec& spec, const hand::HandModel& hand, const std::string& catalog,
                              const std::string& out, const BuildOptions& options) {
  spec.validate();
  // Throws naming the field and the registered algorithms.
  planning::PlannerRegistry::builtin().get(spec.algorithm, "experience spec: planner.algorithm");
  if (options.threads < 0) throw Error("experiments::BuildOptions.threads: expected >= 0");
  const auto t0 = std::chrono::steady_clock::now();
  const int threads = options.threads > 0 ? options.threads : omp_get_max_threads();
  const Ranks& ranks = options.ranks;
  const bool progress_shown = options.progress && ranks.root();
  // The objects load before the file is made: an object that does not load leaves no
  // database behind whose spec a corrected spec would not match.
  std::vector<sim::Scene> scenes;
  for (const std::string& object : spec.objects) {
    geometry::ResolveOptions ro;
    ro.catalog_path = catalog;
    scenes.push_back(sim::Scene::on_table(hand, sim::load_object(object, ro)));
  }
  std::optional<ExperienceStore> store;  // rank 0's
  if (ranks.root()) {
    store.emplace(out, true);
    open_database(*store, spec, hand, out);
  }
  const auto sel = selected_dofs(hand);
  const sim::TactileSensor sensor(hand);
  BuildSummary sum;
  std::vector<int> planned;  // objects whose stable grasps an earlier run stored (one transaction)
  if (ranks.root())
    for (const auto& g : store->stable_grasps())
      if (g.grasp_index == 0) planned.push_back(g.object_id);
  share(ranks, planned);
  std::vector<int> to_plan;
  for (std::size_t o = 0; o < spec.objects.size(); ++o) {
    const sim::Scene& sc = scenes[o];
    if (ranks.root())
      store->insert_object({static_cast<int>(o), spec.objects[o], catalog, sc.nominal_object_pose(),
                            sc.object().mass.center_of_mass});
    if (std::find(planned.begin(), planned.end(), static_cast<int>(o)) == planned.end())
      to_plan.push_back(static_cast<int>(o));
  }
  // In rounds of one object per rank, each round committed by rank 0 in object order.
  const auto round = static_cast<std::size_t>(ranks.size());
  for (std::size_t r0 = 0; r0 < to_plan.size(); r0 += round) {
    ByteWriter mine;
    const std::size_t k = r0 + static_cast<std::size_t>(ranks.rank());
    if (k < to_plan.size()) {
      const auto tp = std::chrono::steady_clock::now();
      const std::vector<StableGrasp> grasps = plan_stable_grasps(spec, scenes[to_plan[k]], to_plan[k], sensor, threads);
      mine(grasps, seconds_since(tp));
    }
    const std::vector<std::string> results = ranks.gather(mine.take());
    for (std::size_t j = 0; j < results.size() && r0 + j < to_plan.size(); ++j) {
      std::vector<StableGrasp> grasps;
      double seconds = 0;
      ByteReader{results[j]}(grasps, seconds);
      store->insert_stable(grasps);
      sum.plan_seconds += seconds;
      if (progress_shown)
        std::fprintf(stderr, "experience build: %s: stable grasps planned in %.1f s\n",
                     scenes[to_plan[r0 + j]].object().info.name.c_str(), seconds);
    }
  }
  std::vector<StableGrasp> stable;
  std::vector<Work> todo;  // every (stable grasp, space index) not yet in the file
  const std::size_t n = spec.space.size();
  if (ranks.root()) {
    stable = store->stable_grasps();
    for (std::size_t s = 0; s < stable.size(); ++s) {
      const auto done = store->experience_indices(stable[s].id);
      const std::set<int> done_set(done.begin(), done.end());
      for (std::size_t i = 0; i < n; ++i)
        if (!done_set.count(static_cast<int>(i))) todo.push_back({static_cast<int>(s), static_cast<int>(i)});
    }
  }
  share(ranks, stable);
  share(ranks, todo);
  const auto te = std::chrono::steady_clock::now();
  {
    Progress progress("experience", todo.size(), {progress_shown, ProgressOptions{}.interval_seconds,
                                                   options.progress_sink});
    std::vector<ExperienceRecord> batch;
    for (std::size_t b0 = 0; b0 < todo.size(); b0 += static_cast<std::size_t>(spec.batch)) {
      const std::size_t b1 = std::min(todo.size(), b0 + static_cast<std::size_t>(spec.batch));
      std::vector<std::size_t> own_items;  // this rank's part of the batch
      for (std::size_t j = b0; j < b1; ++j)
        if (ranks.owns(j)) own_items.push_back(j);
      std::vector<ExperienceRecord> built(own_items.size());
#pragma omp parallel num_threads(threads)
      {
        // Each thread owns a copy of each object's scene (made on first use).
        std::vector<std::optional<sim::Scene>> own(scenes.size());
#pragma omp for schedule(dynamic)
        for (std::size_t m = 0; m < own_items.size(); ++m) {
          const Work& w = todo[own_items[m]];
          const StableGrasp& g = stable[w.stable];
          auto& sc = own[g.object_id];
          if (!sc) sc.emplace(scenes[g.object_id]);
          built[m] = perturbed_grasp(sel, *sc, sensor, g, w.index, spec.space.at(w.index));
          progress.advance();
        }
      }
      ByteWriter w;
      if (!ranks.root()) w(built);
      const std::vector<std::string> results = ranks.gather(w.take());
      if (!ranks.root()) continue;
      // Rank r built items b0 + r, b0 + r + N, ... of the batch (Ranks::owns), in that order.
      batch.assign(b1 - b0, {});
      for (std::size_t r = 0; r < results.size(); ++r) {
        std::vector<ExperienceRecord> part;
        if (r == 0) part = std::move(built);
        else ByteReader{results[r]}(part), progress.advance(part.size());
        std::size_t j = b0 + (r + results.size() - b0 % results.size()) % results.size();
        for (auto& e : part) batch[j - b0] = std::move(e), j += results.size();
      }
      store->insert_experience(batch);
      for (const auto& r : batch) ++sum.statuses[r.status];
      sum.perturbed_built += batch.size();
    }
  }
  if (!ranks.root()) return {};
  sum.experience_seconds = seconds_since(te);
  sum.objects = static_cast<int>(spec.objects.size());
  sum.stable_grasps = static_cast<int>(stable.size());
  sum.perturbed = store->count_experience();
  sum.seconds = seconds_since(t0);
  return sum;
}

std::string ensure_experience_db(const DatabaseRequest& r, const ExperienceSpec& spec, const hand::HandModel& hand,
                                 const ProgressSink& progress_sink) {
  const bool given = !r.db.empty();
  const std::string db = given ? r.db : (fs::path(r.out) / "experience.sqlite").string();
  const char* what = "does not exist";
  bool other_spec = false;
  if (fs::exists(db)) {
    const ExperienceStore store(db);
    const auto meta = store.metadata();
    const auto stored = meta.find("spec");
    other_spec = !r.experience_spec.empty() && stored != meta.end() && stored->second != spec.to_json();
    if (complete(store) && (given || !other_spec)) return db;
    what = other_spec ? "was built from another experience spec" : "is incomplete";
  }
  if (r.experience_spec.empty())
    throw Error(db + ": " + what + " and no experience_spec says how to build it");
  std::fprintf(stderr, "%s: %s %s; building it from %s (about a minute on 2 cores)\n", r.command.c_str(), db.c_str(), what,
               r.experience_spec.c_str());
  if (!given && other_spec) fs::remove(db);  // OUT's own file: resume only a build of this spec
  BuildOptions bo;
  bo.threads = r.jobs;
  bo.progress = !r.quiet;
  bo.progress_sink = progress_sink;
  const auto s = build_experience(spec, hand, r.catalog, db, bo);
  std::fprintf(stderr, "%s: database built in %.1f s (%zu perturbed grasps)\n", r.command.c_str(), s.seconds, s.perturbed);
  return db;
}

}  // namespace tg::experiments
