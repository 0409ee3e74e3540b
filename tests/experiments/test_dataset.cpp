// Dataset generation: deterministic whatever the thread count, resumable without
// duplicates or losses, labels by Eq. 9 from the stored quality, spec errors named.
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <filesystem>
#include <fstream>

#include <map>

#include "tactigrasp/collision/world.hpp"
#include "tactigrasp/core/error.hpp"
#include "tactigrasp/experiments/dataset.hpp"
#include "tactigrasp/geometry/families.hpp"
#include "tactigrasp/geometry/mass_properties.hpp"
#include "tactigrasp/geometry/surface_fit.hpp"
#include "tactigrasp/hand/hand_model.hpp"
#include "tactigrasp/learning/store.hpp"
#include "tactigrasp/quality/quality.hpp"
#include "tactigrasp/sim/autograsp.hpp"
#include "tactigrasp/sim/grasp_quality.hpp"
#include "tactigrasp/sim/pose_error.hpp"
#include "test_files.hpp"
#include "test_models.hpp"

using namespace tg;
using namespace tg::learning;
using namespace tg::experiments;
namespace fs = std::filesystem;

namespace {

std::string temp_file(const std::string& name) { return test::temp_file("dataset", name); }

DatasetSpec tiny_spec() {
  DatasetSpec s;
  s.seed = 11;
  s.families = {"cylinder", "box"};
  s.objects_per_family = 2;
  s.grasps_per_object = 3;
  s.max_attempts_per_object = 12;
  return s;
}

using ::tg::test::barrett;

GenerateOptions opts(const std::string& out, int threads) {
  GenerateOptions o;
  o.out = out;
  o.hand_name = barrett().name;
  o.threads = threads;
  o.progress = false;
  return o;
}

}  // namespace

TEST(Dataset, DeterministicAcrossThreadCountsAndResumable) {
  const DatasetSpec spec = tiny_spec();
  const std::string a = temp_file("tiny_a.sqlite"), b = temp_file("tiny_b.sqlite");
  const GenerateSummary sa = generate_dataset(spec, barrett(), opts(a, 1));
  EXPECT_EQ(sa.objects, 4u);
  EXPECT_GT(sa.grasps, 0u);
  // b: first only the cylinders (an "interrupted" run holds whole objects only), then the rest.
  {
    DatasetSpec part = spec;
    GraspStore sa_store(a, false);
    GraspStore sb(b);
    sb.set_metadata({{"spec", spec.to_json()}, {"hand", barrett().name}});
    const auto grasps = sa_store.grasps();
    for (const ObjectRow& o : sa_store.objects()) {
      if (o.family != "cylinder") continue;
      std::vector<GraspRecord> mine;
      for (const auto& g : grasps)
        if (g.object_id == o.id) mine.push_back(g);
      sb.insert_object(o, mine);
    }
  }
  const GenerateSummary sb = generate_dataset(spec, barrett(), opts(b, 2));
  EXPECT_EQ(sb.objects_resumed, 2u);
  EXPECT_EQ(sb.objects_generated, 2u);
  // A rerun of a finished file does nothing.
  EXPECT_EQ(generate_dataset(spec, barrett(), opts(b, 2)).objects_generated, 0u);

  const auto ga = GraspStore(a, false).grasps(), gb = GraspStore(b, false).grasps();
  ASSERT_EQ(ga.size(), gb.size());
  for (std::size_t i = 0; i < ga.size(); ++i) {
    SCOPED_TRACE(ga[i].object + " #" + std::to_string(ga[i].grasp_index));
    EXPECT_EQ(ga[i].object, gb[i].object);
    EXPECT_EQ(ga[i].attempt, gb[i].attempt);
    EXPECT_EQ(ga[i].epsilon, gb[i].epsilon);
    EXPECT_EQ(ga[i].volume, gb[i].volume);
    EXPECT_EQ(ga[i].frame, gb[i].frame);
    EXPECT_EQ(ga[i].contacts.size(), gb[i].contacts.size());
    EXPECT_LT((ga[i].T_object_palm.matrix() - gb[i].T_object_palm.matrix()).norm(), 1e-12);
  }
  // Every stored grasp: >= min_pads pads, label by Eq. 9, frame of 96 cells, contacts
  // that are the activated cells with their forces.
  for (const auto& g : ga) {
    EXPECT_GE(g.pads, spec.min_pads);
    EXPECT_EQ(g.label, stability_label(g.epsilon, g.volume, spec.quality));
    EXPECT_EQ(g.frame.size(), barrett().cells.size());
    for (const auto& c : g.contacts) EXPECT_DOUBLE_EQ(g.frame[c.cell], c.force);
  }
}

TEST(Dataset, OtherSpecRefused) {
  const std::string a = temp_file("tiny_c.sqlite");
  DatasetSpec spec = tiny_spec();
  spec.objects_per_family = 0;  // fast: no objects
  generate_dataset(spec, barrett(), opts(a, 1));
  spec.seed = 12;
  EXPECT_THROW(generate_dataset(spec, barrett(), opts(a, 1)), Error);
}

TEST(DatasetSpec, ShippedSpecLoadsAndErrorsNameTheField) {
  const DatasetSpec s = load_dataset_spec(std::string(TG_SOURCE_DIR) + "/problems/stability/dataset.yaml");
  EXPECT_GE(dataset_objects(s, {}).size(), 300u);
  EXPECT_GE(dataset_objects(s, {}).size() * s.grasps_per_object, 30000u);
  EXPECT_DOUBLE_EQ(s.quality.mu, 1.0);
  EXPECT_DOUBLE_EQ(s.quality.epsilon_threshold, 0.07);
  EXPECT_DOUBLE_EQ(s.quality.volume_threshold, 0.1);
  const std::string bad = temp_file("bad_spec.yaml");
  std::ofstream(bad) << "seed: 1\nsampling:\n  rol_deg: [0, 1]\n";
  try {
    load_dataset_spec(bad);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("rol_deg"), std::string::npos) << e.what();
  }
  // Angles in either unit (drawn in degrees); renamed keys name their new key; the record
  // reads back as itself.
  std::ofstream(bad) << "sampling: {roll: [-1.5707963267948966, 0], elevation_deg: [-30, 30], aim_offset_mm: 5}\n";
  const DatasetSpec r = load_dataset_spec(bad);
  EXPECT_NEAR(r.sampling.roll_min, -90, 1e-12);
  EXPECT_EQ(r.sampling.elevation_min, -30);
  EXPECT_DOUBLE_EQ(r.sampling.aim_offset, 0.005);
  DatasetSpec back;
  dataset_spec_schema().from_json(nlohmann::json::parse(r.to_json()), back);
  EXPECT_EQ(back.to_json(), r.to_json());
  EXPECT_EQ(back.sampling.elevation_min, -30);
  std::ofstream(bad) << "sampling:\n  aim_offset_m: 0.02\n";
  try {
    load_dataset_spec(bad);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("'aim_offset_m' is now 'aim_offset' (metres)"), std::string::npos) << e.what();
  }
  std::ofstream(bad) << "families: [bottle, teapot]\n";
  try {
    load_dataset_spec(bad);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("teapot"), std::string::npos) << e.what();
  }
}

namespace {

// A spec whose planner is cheap: one object per family, a short global search.
DatasetSpec planned_spec(double planned_fraction) {
  DatasetSpec s = tiny_spec();
  s.objects_per_family = 1;
  s.grasps_per_object = 6;
  s.max_attempts_per_object = 30;
  s.planned_fraction = planned_fraction;
  s.planned.grasps = 2;
  s.planned.candidates = 4;
  s.planned.max_evaluations = 240;
  s.planned.directions = 6;
  s.planned.rolls = 1;
  return s;
}

// A procedural object of the dataset and its centre of mass.
std::pair<geometry::TriMesh, Vec3> family_object(const DatasetSpec& spec, const DatasetObject& o) {
  const int index = std::stoi(o.source.substr(o.source.rfind(':') + 1));
  const geometry::GeneratedObject g = geometry::make_family_object(o.family, spec.seed, index);
  return {g.mesh, geometry::compute_mass_properties(g.mesh).center_of_mass};
}

// The grasp `start`, planned on the object at its nominal pose (the world frame), executed
// on the object moved by `error` and labelled as the generator labels: the pads' soft
// contacts, quality::evaluate on them.
quality::QualityResult replay(const DatasetSpec& spec, const DatasetObject& o, const sim::GraspSpec& start,
                              const sim::PoseError& error) {
  const auto [mesh, com] = family_object(spec, o);
  collision::World world(barrett(), mesh);
  world.set_object_pose(sim::apply_pose_error(Pose::Identity(), error, com));
  const sim::AutograspResult r =
      sim::autograsp(barrett(), world, start.T_object_palm, barrett().state_from_dofs(start.dofs));
  EXPECT_EQ(r.status, sim::AutograspStatus::ok);
  const sim::TactileSensor sensor(barrett(), spec.tactile);
  const sim::TactileReading reading =
      sim::read_tactile(sensor, geometry::SurfaceIndex(mesh, spec.tactile.soft.fit.radius), world.object_pose(), r);
  quality::WrenchOptions wo = sim::object_wrench_options(mesh, com);
  wo.type = spec.quality.gws;
  return quality::evaluate(sim::quality_contacts(reading.soft_contacts, world.object_pose(), spec.quality.mu), wo);
}

}  // namespace

TEST(Dataset, PlannedSamplerRowsArePlannedGraspsAtPoseErrors) {
  const DatasetSpec spec = planned_spec(1.0);
  const std::string file = temp_file("planned.sqlite");
  const GenerateSummary sum = generate_dataset(spec, barrett(), opts(file, 2));
  const auto rows = GraspStore(file, false).grasps();
  const auto objects = dataset_objects(spec, {});
  ASSERT_EQ(rows.size(), objects.size() * 6);
  EXPECT_EQ(sum.planned.grasps, rows.size());
  EXPECT_EQ(sum.random.attempts, 0u);
  const sim::PoseErrorRange range;
  for (const DatasetObject& o : objects) {
    const PlannedGrasps planned = plan_dataset_grasps(spec, barrett(), o);
    ASSERT_FALSE(planned.grasps.empty()) << o.name;
    ASSERT_LE(planned.grasps.size(), 2u);
    // Independent of the generator's choice: each planned grasp, executed again on the
    // unmoved object, is in force closure.
    for (const auto& g : planned.grasps) EXPECT_GT(replay(spec, o, g, {}).epsilon, 0) << o.name;
    const Vec3 com = family_object(spec, o).second;
    for (const GraspRecord& r : rows) {
      if (r.object_id != o.id) continue;
      SCOPED_TRACE(r.object + " #" + std::to_string(r.grasp_index));
      EXPECT_EQ(r.sampler, GraspSampler::planned);
      ASSERT_GE(r.planned_grasp, 0);
      ASSERT_LT(r.planned_grasp, static_cast<int>(planned.grasps.size()));
      const sim::GraspSpec& g = planned.grasps[r.planned_grasp];
      EXPECT_EQ(r.start.dofs, g.dofs);
      EXPECT_LT((r.start.T_object_palm.matrix() - g.T_object_palm.matrix()).norm(), 1e-12);  // as a quaternion
      // A pose error of the paper's space, and the row is that execution.
      EXPECT_LE(std::abs(r.pose_error.x), range.upper.x);
      EXPECT_LE(std::abs(r.pose_error.y), range.upper.y);
      EXPECT_LE(std::abs(r.pose_error.theta), range.upper.theta);
      EXPECT_GT(std::abs(r.pose_error.x) + std::abs(r.pose_error.theta), 0);
      EXPECT_EQ(r.pose_error.z, 0);
      // The hand kept its planned orientation in the world (the approach only translates
      // it) while the object turned under it.
      const Pose T_world_object = sim::apply_pose_error(Pose::Identity(), r.pose_error, com);
      EXPECT_LT(((T_world_object * r.T_object_palm).linear() - g.T_object_palm.linear()).norm(), 1e-9);
      const quality::QualityResult q = replay(spec, o, g, r.pose_error);
      EXPECT_DOUBLE_EQ(r.epsilon, q.epsilon);
      EXPECT_DOUBLE_EQ(r.volume, q.volume);
      EXPECT_EQ(r.label, stability_label(q.epsilon, q.volume, spec.quality));
    }
  }
}

TEST(Dataset, MixGivesTheRequestedCountsAndKeepsTheRandomGrasps) {
  const DatasetSpec mix = planned_spec(0.5);  // 3 planned + 3 random per object
  DatasetSpec random_only = mix;
  random_only.planned_fraction = 0;
  random_only.grasps_per_object = 3;
  const std::string a = temp_file("mix.sqlite"), b = temp_file("mix_random.sqlite"), c = temp_file("mix_2.sqlite");
  const GenerateSummary sa = generate_dataset(mix, barrett(), opts(a, 1));
  generate_dataset(random_only, barrett(), opts(b, 1));
  generate_dataset(mix, barrett(), opts(c, 2));
  const auto mixed = GraspStore(a, false).grasps(), random = GraspStore(b, false).grasps();
  // The planned grasps, too, whatever the thread count.
  const auto mixed_2 = GraspStore(c, false).grasps();
  ASSERT_EQ(mixed_2.size(), mixed.size());
  for (std::size_t i = 0; i < mixed.size(); ++i) {
    EXPECT_EQ(mixed[i].sampler, mixed_2[i].sampler);
    EXPECT_EQ(mixed[i].planned_grasp, mixed_2[i].planned_grasp);
    EXPECT_EQ(mixed[i].pose_error.theta, mixed_2[i].pose_error.theta);
    EXPECT_EQ(mixed[i].epsilon, mixed_2[i].epsilon);
    EXPECT_EQ(mixed[i].frame, mixed_2[i].frame);
  }
  std::map<std::pair<int, GraspSampler>, int> counts;
  std::size_t planned_stable = 0;
  for (const auto& g : mixed) {
    ++counts[{g.object_id, g.sampler}];
    if (g.sampler == GraspSampler::planned && g.label == 1) ++planned_stable;
  }
  for (const auto& o : dataset_objects(mix, {})) {
    EXPECT_EQ((counts[{o.id, GraspSampler::random}]), 3) << o.name;
    EXPECT_EQ((counts[{o.id, GraspSampler::planned}]), 3) << o.name;
  }
  EXPECT_EQ(sa.random.grasps + sa.planned.grasps, mixed.size());
  EXPECT_EQ(sa.planned.stable, planned_stable);
  // The random sampler's grasps are those of a spec without planned ones: same attempts,
  // same draws, stored first.
  ASSERT_EQ(random.size(), mixed.size() / 2);
  std::size_t r = 0;
  for (const auto& g : mixed) {
    if (g.sampler != GraspSampler::random) continue;
    SCOPED_TRACE(g.object + " #" + std::to_string(g.grasp_index));
    EXPECT_EQ(g.planned_grasp, -1);
    EXPECT_EQ(g.object_id, random[r].object_id);
    EXPECT_EQ(g.grasp_index, random[r].grasp_index);
    EXPECT_EQ(g.attempt, random[r].attempt);
    EXPECT_EQ(g.epsilon, random[r].epsilon);
    EXPECT_EQ(g.frame, random[r].frame);
    ++r;
  }
  EXPECT_EQ(r, random.size());
  // The record of a spec without planned grasps leaves the planned sampler out (files of
  // such specs resume as before); with them, it holds its settings.
  EXPECT_EQ(random_only.to_json().find("planned"), std::string::npos);
  EXPECT_NE(mix.to_json().find("\"planned_fraction\":0.5"), std::string::npos);
}

TEST(DatasetSpec, BadPlannedSettingsNameTheField) {
  const std::string bad = temp_file("bad_planned.yaml");
  for (const auto& [text, field] : std::vector<std::pair<std::string, std::string>>{
           {"planned_fraction: 1.5\n", "planned_fraction"},
           {"planned_fraction: -0.1\n", "planned_fraction"},
           {"planned_fraction: .nan\n", "planned_fraction"},
           {"planned: {grasps: 0}\n", "planned.grasps"},
           {"planned: {grasps: 4, candidates: 3}\n", "planned.candidates"},
           {"planned: {algorithm: LN_NOPE}\n", "planned.algorithm"},
           {"planned: {x_mm: [5, -5]}\n", "x_mm"}}) {
    std::ofstream(bad) << text;
    try {
      load_dataset_spec(bad);
      ADD_FAILURE() << text << " accepted";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(bad), std::string::npos) << e.what();
    }
  }
  // Read in either unit, as every pose-error range.
  std::ofstream(bad) << "planned_fraction: 0.25\nplanned: {x_mm: [-10, 10], theta: [-0.1, 0.1]}\n";
  const DatasetSpec s = load_dataset_spec(bad);
  EXPECT_EQ(s.planned_per_object(), 25);
  EXPECT_DOUBLE_EQ(s.planned.pose_error.upper.x, 0.01);
  EXPECT_DOUBLE_EQ(s.planned.pose_error.lower.theta, -0.1);
}

TEST(GraspStore, VersionOneFileReadsAsRandomGrasps) {
  const std::string file = temp_file("version1.sqlite");
  {
    sqlite3* db = nullptr;
    ASSERT_EQ(sqlite3_open(file.c_str(), &db), SQLITE_OK);
    // The version 1 tables, as a file written before the samplers holds them.
    ASSERT_EQ(sqlite3_exec(db,
                           "CREATE TABLE metadata(key TEXT PRIMARY KEY, value TEXT);"
                           "CREATE TABLE objects(id INTEGER PRIMARY KEY, name TEXT UNIQUE, family TEXT, source TEXT,"
                           " mass_kg REAL, size_x REAL, size_y REAL, size_z REAL, attempts INTEGER, grasps INTEGER,"
                           " rejected_pads INTEGER, rejected_failed INTEGER, seconds REAL);"
                           "CREATE TABLE grasps(object_id INTEGER, grasp_index INTEGER, attempt INTEGER, palm TEXT,"
                           " dofs TEXT, joints TEXT, frame TEXT, contacts TEXT, pads INTEGER, epsilon REAL,"
                           " volume REAL, label INTEGER, PRIMARY KEY (object_id, grasp_index));"
                           "INSERT INTO objects VALUES (0, 'box_000', 'box', 'family:box:0', 0.2, 0.1, 0.1, 0.1, 3,"
                           " 1, 2, 0, 0.5);"
                           "INSERT INTO grasps VALUES (0, 0, 2, '[0,0,0.2,0,0,0,1]', '[0,0,0,0]', '[0]', '[0.5]', '[]',"
                           " 2, 0.11, 0.3, 1);",
                           nullptr, nullptr, nullptr),
              SQLITE_OK);
    sqlite3_close(db);
  }
  GraspStore store(file, false);
  const auto grasps = store.grasps();
  ASSERT_EQ(grasps.size(), 1u);
  EXPECT_EQ(grasps[0].sampler, GraspSampler::random);
  EXPECT_EQ(grasps[0].planned_grasp, -1);
  EXPECT_EQ(grasps[0].start.dofs.size(), 0);
  EXPECT_EQ(grasps[0].attempt, 2);
  EXPECT_DOUBLE_EQ(grasps[0].epsilon, 0.11);
  // The migrated file takes grasps of either sampler.
  GraspRecord planned = grasps[0];
  planned.grasp_index = 0;
  planned.sampler = GraspSampler::planned;
  planned.planned_grasp = 1;
  planned.start = {Pose::Identity(), Eigen::VectorXd::Zero(4)};
  planned.pose_error.theta = 0.1;
  ObjectRow row = store.objects()[0];
  row.id = 1;
  row.name = "box_001";
  store.insert_object(row, {planned});
  const auto back = store.grasps();
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back[1].sampler, GraspSampler::planned);
  EXPECT_EQ(back[1].planned_grasp, 1);
  EXPECT_EQ(back[1].pose_error.theta, 0.1);
  EXPECT_EQ(back[1].start.dofs.size(), 4);
}
