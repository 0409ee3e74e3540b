// The experience database built by Algorithm 2 (a small real build on the box): Adj, round
// trip, resume, thread independence; the adjustment experiment; spec errors.
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <filesystem>
#include <fstream>
#include <set>

#include "experience_fixtures.hpp"
#include "test_files.hpp"
#include "test_models.hpp"
#include "tactigrasp/collision/world.hpp"
#include "tactigrasp/core/error.hpp"
#include "tactigrasp/core/units.hpp"
#include "tactigrasp/experience/database.hpp"
#include "tactigrasp/experiments/adjust.hpp"
#include "tactigrasp/experiments/experience_builder.hpp"
#include "tactigrasp/geometry/objects.hpp"

namespace tg::experiments {
namespace {

using namespace tg::experience;

namespace fs = std::filesystem;

const std::string kCatalog = std::string(TG_SOURCE_DIR) + "/models/objects/objects.yaml";

std::string temp_file(const std::string& name) { return test::temp_file("experience", name); }

// 3 x positions, 3 thetas, 3 spreads on the box: 27 perturbed grasps.
ExperienceSpec small_spec() {
  ExperienceSpec s = test::small_box_spec();
  s.batch = 10;
  return s;
}

BuildOptions quiet(int threads = 0) {
  BuildOptions o;
  o.progress = false;
  o.threads = threads;
  return o;
}

// One database for the tests that only read it.
const std::string& built() {
  static const std::string path = [] {
    const std::string p = temp_file("small.sqlite");
    build_experience(small_spec(), test::barrett(), kCatalog, p, quiet(2));
    return p;
  }();
  return path;
}

TEST(ExperienceSpace, PaperSpaceHas4563Perturbations) {
  const UncertaintySpace s;
  EXPECT_EQ(s.size(), 13u * 13u * 9u * 3u);
  // x innermost, spread outermost.
  EXPECT_NEAR(s.at(0).error.x, -0.03, 1e-15);
  EXPECT_NEAR(s.at(1).error.x, -0.025, 1e-15);
  EXPECT_NEAR(s.at(13).error.y, -0.025, 1e-15);
  EXPECT_NEAR(s.at(s.size() - 1).spread, deg_to_rad(5), 1e-12);
  EXPECT_NEAR(s.at(s.size() - 1).error.theta, deg_to_rad(20), 1e-12);
  EXPECT_THROW(s.at(s.size()), tg::Error);
  Rng rng(3);
  for (int i = 0; i < 100; ++i) {
    const auto p = s.sample(rng);
    EXPECT_LE(std::abs(p.error.x), 0.03);
    EXPECT_LE(std::abs(p.error.theta), deg_to_rad(20));
    EXPECT_EQ(p.error.z, 0.0);
  }
}

TEST(ExperienceBuild, AdjReturnsToTheStableGrasp) {
  const ExperienceStore store(built());
  const auto objects = store.objects();
  const auto stable = store.stable_grasps();
  ASSERT_EQ(objects.size(), 1u);
  ASSERT_EQ(stable.size(), 1u);
  EXPECT_GT(stable[0].epsilon, 0.0) << "the planned grasp re-executed on the table is force closure";
  EXPECT_FALSE(stable[0].contacts.empty());
  const auto rows = store.experience(stable[0].id);
  ASSERT_EQ(rows.size(), 27u);
  const ObjectRecord& o = objects[0];
  for (const auto& r : rows) {
    // Rebuild the moved object from the stored perturbation, independently of the builder.
    const Pose T_world_obj = sim::apply_pose_error(o.T_world_object, r.perturbation.error, o.T_world_object * o.center_of_mass);
    const Pose T_world_palm = T_world_obj * r.T_object_palm;
    const Pose back = T_world_palm * r.adj.motion;
    const Pose want = T_world_obj * stable[0].T_object_palm;
    EXPECT_LT((back.translation() - want.translation()).norm(), 1e-9) << "index " << r.index;
    EXPECT_LT((back.linear() - want.linear()).norm(), 1e-9) << "index " << r.index;
    EXPECT_NEAR(r.selected[0] + r.adj.selected[0], stable[0].selected[0], 1e-12);
    EXPECT_EQ(r.frame.size(), test::barrett().cells.size());
  }
}

TEST(ExperienceBuild, SixDimensionalSpace) {
  // z, roll and pitch axes too: 2 x 3 x 2 = 12 perturbations; Adj still returns exactly.
  ExperienceSpec spec = small_spec();
  spec.space.x = {0, 0, 0};
  spec.space.theta = {0, 0, 0};
  spec.space.spread = {0, 0, 0};
  spec.space.z = {0, 0.005, 0.005};
  spec.space.roll = {-deg_to_rad(4), deg_to_rad(4), deg_to_rad(4)};
  spec.space.pitch = {0, deg_to_rad(3), deg_to_rad(3)};
  ASSERT_EQ(spec.space.size(), 12u);
  const std::string p = temp_file("six.sqlite");
  EXPECT_EQ(build_experience(spec, test::barrett(), kCatalog, p, quiet()).perturbed, 12u);
  const ExperienceStore store(p);
  const auto o = store.objects()[0];
  const auto g = store.stable_grasps()[0];
  std::set<std::vector<double>> seen;
  for (const auto& r : store.experience(g.id)) {
    const auto& e = r.perturbation.error;
    seen.insert({e.z, e.roll, e.pitch});
    const Pose T_world_obj = sim::apply_pose_error(o.T_world_object, e, o.T_world_object * o.center_of_mass);
    const Pose back = T_world_obj * r.T_object_palm * r.adj.motion;
    EXPECT_LT((back.matrix() - (T_world_obj * g.T_object_palm).matrix()).norm(), 1e-9);
  }
  EXPECT_EQ(seen.size(), 12u);
}

TEST(ExperienceBuild, ExecutedAdjustmentComesBackNearTheStableGrasp) {
  const ExperienceStore store(built());
  const auto o = store.objects()[0];
  const auto g = store.stable_grasps()[0];
  const auto& hand = test::barrett();
  geometry::ResolveOptions ro;
  ro.catalog_path = kCatalog;
  const auto box = geometry::resolve_object("box", ro);
  collision::World world(hand, box.mesh);
  world.set_table(Vec3::UnitZ(), 0.0);
  const auto sel = selected_dofs(hand);
  double before = 0, after = 0;
  int n = 0;
  for (const auto& r : store.experience(g.id)) {
    if (r.status != "ok") continue;
    const Pose T_world_obj = sim::apply_pose_error(o.T_world_object, r.perturbation.error, o.T_world_object * o.center_of_mass);
    world.set_object_pose(T_world_obj);
    sim::AdjustmentOptions ao;
    ao.open_dofs = g.start_dofs;
    const auto res = apply_adjustment(hand, world, sel, T_world_obj * r.T_object_palm, r.dofs, r.adj, ao);
    ASSERT_NE(res.status, sim::AutograspStatus::in_collision_at_start);
    const Pose T_obj_palm = T_world_obj.inverse() * res.T_world_palm;
    before += (r.T_object_palm.translation() - g.T_object_palm.translation()).norm();
    after += (T_obj_palm.translation() - g.T_object_palm.translation()).norm();
    ++n;
  }
  ASSERT_GT(n, 10);
  // The executed adjustment lands much nearer the stable palm pose than the perturbed grasp
  // was (the guarded approach may stop a little short of the goal).
  EXPECT_LT(after, 0.25 * before) << "mean before " << before / n << " m, after " << after / n << " m";
}

TEST(ExperienceStore, RoundTrip) {
  const std::string p = temp_file("roundtrip.sqlite");
  ExperienceStore store(p, true);
  store.set_metadata({{"spec", "{}"}});
  ObjectRecord o{0, "thing", "src", make_pose(Vec3(0.1, 0.2, 0.3), Vec3(1, 2, 3), 0.4), Vec3(0.01, 0.02, 0.03)};
  store.insert_object(o);
  StableGrasp g;
  g.object_id = 0;
  g.grasp_index = 0;
  g.T_object_start = make_pose(Vec3(0.3, -0.1, 0.2), Vec3(0, 1, 1), 1.1);
  g.T_object_palm = make_pose(Vec3(0.25, -0.1, 0.2), Vec3(1, 0, 1), -0.7);
  g.start_dofs = Eigen::Vector4d(0.1, 0.2, 0.3, 0.4);
  g.dofs = Eigen::Vector4d(0.1, 1.2, 1.3, 1.4);
  g.joints = Eigen::VectorXd::LinSpaced(8, 0.0, 0.7);
  g.selected = Eigen::VectorXd::Constant(1, 0.1);
  g.frame = std::vector<double>(96, 0.0);
  g.frame[5] = 1.25;
  sim::TactileContact c;
  c.cell = 5, c.pad = 1, c.link = 3, c.position = Vec3(0.01, -0.02, 0.13), c.force = 1.25;
  c.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Vec3::UnitY()));
  g.contacts = {c};
  g.status = "ok";
  g.epsilon = 0.123456789012345;
  g.volume = 0.5;
  const int id = store.insert_stable({g})[0];
  ExperienceRecord r;
  r.stable_id = id;
  r.index = 42;
  r.perturbation.error = {0.01, -0.02, 0.003, 0.04, -0.05, 0.06};
  r.perturbation.spread = -0.0872665;
  r.status = "failsafe";
  r.T_object_palm = make_pose(Vec3(1, 2, 3), Vec3(3, 2, 1), 2.0);
  r.adj.motion = make_pose(Vec3(-0.01, 0.02, 0.0), Vec3(0, 0, 1), -0.2);
  r.adj.selected = Eigen::VectorXd::Constant(1, 0.0872665);
  r.dofs = g.dofs;
  r.joints = g.joints;
  r.selected = g.selected;
  r.frame = g.frame;
  r.contacts = g.contacts;
  store.insert_experience({r});

  const ExperienceStore again(p);
  EXPECT_EQ(again.metadata().at("spec"), "{}");
  const auto os = again.objects();
  ASSERT_EQ(os.size(), 1u);
  EXPECT_EQ(os[0].name, "thing");
  EXPECT_TRUE(os[0].T_world_object.isApprox(o.T_world_object, 1e-14));
  EXPECT_EQ(os[0].center_of_mass, o.center_of_mass);
  const auto gs = again.stable_grasps();
  ASSERT_EQ(gs.size(), 1u);
  EXPECT_TRUE(gs[0].T_object_palm.isApprox(g.T_object_palm, 1e-14));
  EXPECT_TRUE(gs[0].T_object_start.isApprox(g.T_object_start, 1e-14));
  EXPECT_EQ(gs[0].dofs, g.dofs);
  EXPECT_EQ(gs[0].start_dofs, g.start_dofs);
  EXPECT_EQ(gs[0].joints, g.joints);
  EXPECT_EQ(gs[0].frame, g.frame);
  EXPECT_EQ(gs[0].epsilon, g.epsilon);
  ASSERT_EQ(gs[0].contacts.size(), 1u);
  EXPECT_EQ(gs[0].contacts[0].position, c.position);
  EXPECT_EQ(gs[0].contacts[0].pad, 1);
  EXPECT_TRUE(gs[0].contacts[0].orientation.isApprox(c.orientation, 1e-15));
  const auto rs = again.experience(id);
  ASSERT_EQ(rs.size(), 1u);
  EXPECT_EQ(rs[0].index, 42);
  EXPECT_EQ(rs[0].status, "failsafe");
  EXPECT_EQ(rs[0].perturbation.error.pitch, -0.05);
  EXPECT_EQ(rs[0].perturbation.spread, -0.0872665);
  EXPECT_TRUE(rs[0].adj.motion.isApprox(r.adj.motion, 1e-14));
  EXPECT_EQ(rs[0].adj.selected, r.adj.selected);
  EXPECT_EQ(rs[0].frame, r.frame);
  EXPECT_EQ(again.experience_indices(id), std::vector<int>{42});
  EXPECT_EQ(again.count_experience(), 1u);
  // Duplicates are refused (the key is (stable grasp, space index)).
  ExperienceStore w(p);
  EXPECT_THROW(w.insert_experience({r}), tg::Error);
  EXPECT_EQ(w.count_experience(), 1u);
}

TEST(ExperienceBuild, ResumesWithoutDuplicatesAndIndependentOfThreads) {
  const std::string p = temp_file("resume.sqlite");
  fs::copy_file(built(), p);
  const auto original = ExperienceStore(p).experience(1);
  {  // Forget the last 12 rows, as if interrupted.
    sqlite3* db = nullptr;
    ASSERT_EQ(sqlite3_open(p.c_str(), &db), SQLITE_OK);
    ASSERT_EQ(sqlite3_exec(db, "DELETE FROM experience WHERE idx >= 15", nullptr, nullptr, nullptr), SQLITE_OK);
    sqlite3_close(db);
  }
  const BuildSummary s = build_experience(small_spec(), test::barrett(), kCatalog, p, quiet(1));
  EXPECT_EQ(s.perturbed_built, 12u);
  EXPECT_EQ(s.perturbed, 27u);
  const auto resumed = ExperienceStore(p).experience(1);
  ASSERT_EQ(resumed.size(), original.size());
  for (std::size_t i = 0; i < resumed.size(); ++i) {
    EXPECT_EQ(resumed[i].index, original[i].index);
    EXPECT_EQ(resumed[i].frame, original[i].frame) << "index " << i;
    EXPECT_TRUE(resumed[i].adj.motion.isApprox(original[i].adj.motion, 0)) << "index " << i;
  }
  // Nothing left: a rerun builds nothing.
  EXPECT_EQ(build_experience(small_spec(), test::barrett(), kCatalog, p, quiet()).perturbed_built, 0u);
  // Another spec on the same file is refused.
  ExperienceSpec other = small_spec();
  other.seed = 2;
  EXPECT_THROW(build_experience(other, test::barrett(), kCatalog, p, quiet()), tg::Error);
}

TEST(ExperienceBuild, LoadedIndexFindsTheStableGraspItself) {
  const ExperienceData d = load_experience(built());
  ASSERT_EQ(d.local.size(), 1u);
  EXPECT_EQ(d.local[0].signatures.size(), 27u);
  const ExperienceIndex index = make_index(d);
  const auto r = compute_adjustment(index, signature(d.stable[0]));
  EXPECT_EQ(r.decision, Decision::close_enough);
  EXPECT_EQ(r.stable.front().distance, 0.0);
  EXPECT_THROW(make_index(d, 7), tg::Error);
}

int pads_touched(const StableGrasp& g) {
  std::set<int> pads;
  for (const auto& c : g.contacts) pads.insert(c.pad);
  return static_cast<int>(pads.size());
}

TEST(ExperienceBuild, KeepsTheBestCandidateTheTactilePadsSee) {
  const ExperienceData d = load_experience(built());
  ASSERT_EQ(d.stable.size(), 1u);
  EXPECT_EQ(d.spec.candidates, small_spec().candidates);
  EXPECT_GE(pads_touched(d.stable[0]), small_spec().min_pads);
  EXPECT_GT(d.stable[0].epsilon, 0.07);
  // The planner's own best box grasp, kept without the rule, touches a single fingertip
  // pad (the others touch links without pads): the rule is what changes the choice.
  ExperienceSpec plain = small_spec();
  plain.candidates = 1;
  plain.min_pads = 0;
  plain.space.x = plain.space.theta = plain.space.spread = {0, 0, 0};
  const std::string p = temp_file("plain.sqlite");
  build_experience(plain, test::barrett(), kCatalog, p, quiet(2));
  const ExperienceData dp = load_experience(p);
  EXPECT_LT(pads_touched(dp.stable.at(0)), small_spec().min_pads);
}

TEST(ExperienceBuild, TheRecordedSpecReadsBackAsItself) {
  const ExperienceData d = load_experience(built());
  EXPECT_EQ(d.spec.to_json(), small_spec().to_json());
  EXPECT_EQ(d.metadata.at("schema_version"), "2");
  // A database of schema version 1 recorded the spec in SI values under other keys.
  const std::string old = temp_file("version1.sqlite");
  std::filesystem::copy_file(built(), old, std::filesystem::copy_options::overwrite_existing);
  {
    ExperienceStore store(old, true);
    const ExperienceSpec& s = small_spec();
    auto axis = [](const SpaceAxis& a) { return nlohmann::json({a.min, a.max, a.step}); };
    const nlohmann::json v1 = {
        {"seed", s.seed},
        {"objects", s.objects},
        {"stable_grasps_per_object", s.stable_grasps_per_object},
        {"planner",
         {{"approach_dir", {s.approach_dir.x(), s.approach_dir.y(), s.approach_dir.z()}},
          {"roll", s.roll},
          {"algorithm", s.algorithm},
          {"evaluations", s.max_evaluations},
          {"starts", s.starts},
          {"candidates", s.candidates},
          {"min_pads", s.min_pads}}},
        {"space",
         {{"x", axis(s.space.x)}, {"y", axis(s.space.y)}, {"z", axis(s.space.z)}, {"roll", axis(s.space.roll)},
          {"pitch", axis(s.space.pitch)}, {"theta", axis(s.space.theta)}, {"spread", axis(s.space.spread)}}},
        {"quality", {{"mu", s.mu}, {"gws", "l1"}, {"cone_edges", s.cone_edges}}},
        {"distance", {{"alpha", s.distance.alpha}, {"empty_distance", s.distance.empty_distance}}}};
    store.set_metadata({{"schema_version", "1"}, {"spec", v1.dump()}});
  }
  EXPECT_EQ(load_experience(old).spec.to_json(), small_spec().to_json());
}

// The planner's measure and robustness are recorded only when they change what is built, so
// a database built before the planner had them still matches its spec; a robust build
// records them and reads them back.
TEST(ExperienceBuild, ARobustPlannerIsRecordedAndOlderSpecsKeepMatching) {
  const nlohmann::json plain = nlohmann::json::parse(small_spec().to_json());
  EXPECT_FALSE(plain.at("planner").contains("measure"));
  EXPECT_FALSE(plain.at("planner").contains("robustness"));
  ExperienceSpec robust = small_spec();
  robust.measure = "robust_epsilon";
  robust.robustness.samples = 4;
  robust.max_evaluations = 80;
  robust.candidates = 2;
  robust.space.x = robust.space.theta = robust.space.spread = {0, 0, 0};
  const nlohmann::json r = nlohmann::json::parse(robust.to_json());
  EXPECT_EQ(r.at("planner").at("measure"), "robust_epsilon");
  EXPECT_EQ(r.at("planner").at("robustness").at("samples"), 4);
  ExperienceSpec other = robust;
  other.measure = "graspit";  // not robust: its robustness is not read, not recorded
  EXPECT_FALSE(nlohmann::json::parse(other.to_json()).at("planner").contains("robustness"));

  const std::string p = temp_file("robust.sqlite");
  std::filesystem::remove(p);
  build_experience(robust, test::barrett(), kCatalog, p, quiet(2));
  const ExperienceData d = load_experience(p);
  EXPECT_EQ(d.spec.to_json(), robust.to_json());
  EXPECT_EQ(d.spec.robustness.samples, 4);
  ASSERT_EQ(d.stable.size(), 1u);
  EXPECT_GT(d.stable[0].epsilon, 0);
  // The same file under the plain spec is another spec's.
  EXPECT_THROW(build_experience(small_spec(), test::barrett(), kCatalog, p, quiet(2)), tg::Error);
}

TEST(ExperienceSpecFile, LengthsAndAnglesInEitherUnitAndRenamedKeys) {
  const std::string mm = temp_file("mm.yaml"), si = temp_file("si.yaml"), old = temp_file("old.yaml");
  std::ofstream(mm) << "space: {x_mm: [-10, 10, 5], theta_deg: [-20, 20, 10]}\nplanner: {roll_deg: 90}\n";
  std::ofstream(si) << "space: {x: [-0.01, 0.01, 0.005], theta: [-0.3490658503988659, 0.3490658503988659, "
                       "0.17453292519943295]}\nplanner: {roll: 1.5707963267948966}\n";
  const ExperienceSpec a = load_experience_spec(mm), b = load_experience_spec(si);
  EXPECT_EQ(a.space.size(), 5u * 13 * 5 * 3);  // x, y (default), theta, spread (default)
  EXPECT_EQ(b.space.size(), a.space.size());
  EXPECT_NEAR(b.space.x.min, a.space.x.min, 1e-15);
  EXPECT_NEAR(b.space.theta.step, a.space.theta.step, 1e-15);
  EXPECT_NEAR(b.roll, a.roll, 1e-15);
  std::ofstream(old) << "planner:\n  evaluations: 50\n";
  try {
    load_experience_spec(old);
    ADD_FAILURE() << "an old key was read";
  } catch (const tg::Error& e) {
    EXPECT_NE(std::string(e.what()).find("old.yaml:2: field 'planner.evaluations': 'evaluations' is now 'max_evaluations'"),
              std::string::npos)
        << e.what();
  }
}

TEST(AdjustExperiment, SameResultsWhateverTheThreadCount) {
  const ExperienceData d = load_experience(built());
  AdjustExperimentSpec spec;
  spec.trials = 4;
  spec.steps = 2;
  ExperimentOptions one, two;
  one.progress = two.progress = false;
  one.threads = 1;
  two.threads = 2;
  const auto a = run_adjust_experiment(spec, d, test::barrett(), kCatalog, one);
  const auto b = run_adjust_experiment(spec, d, test::barrett(), kCatalog, two);
  ASSERT_EQ(a.trials.size(), 4u);
  for (std::size_t t = 0; t < a.trials.size(); ++t) {
    ASSERT_EQ(a.trials[t].steps.size(), 3u);
    EXPECT_EQ(a.trials[t].error.error.x, b.trials[t].error.error.x);
    for (int k = 0; k < 3; ++k) {
      EXPECT_EQ(a.trials[t].steps[k].epsilon, b.trials[t].steps[k].epsilon);
      EXPECT_EQ(a.trials[t].steps[k].distance, b.trials[t].steps[k].distance);
      EXPECT_EQ(a.trials[t].steps[k].status, b.trials[t].steps[k].status);
    }
  }
  EXPECT_EQ(a.overall.fraction_stable, b.overall.fraction_stable);
  // The summary counts what the trials say.
  int stable0 = 0;
  for (const auto& t : a.trials) stable0 += t.steps[0].epsilon > spec.stable_epsilon;
  EXPECT_DOUBLE_EQ(a.overall.fraction_stable[0], stable0 / 4.0);
}

TEST(ExperienceErrors, AnObjectThatDoesNotLoadLeavesNoDatabase) {
  const std::string out = temp_file("unloadable.sqlite");
  fs::remove(out);
  ExperienceSpec bad = small_spec();
  bad.objects.push_back("no_such_object");
  try {
    build_experience(bad, test::barrett(), kCatalog, out, quiet(1));
    ADD_FAILURE() << "an unknown object built";
  } catch (const tg::Error& e) {
    EXPECT_NE(std::string(e.what()).find("no_such_object"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(out));
  // So the corrected spec builds in the same place, as one that never failed does.
  build_experience(small_spec(), test::barrett(), kCatalog, out, quiet(2));
  const ExperienceData rebuilt = load_experience(out), reference = load_experience(built());
  EXPECT_EQ(rebuilt.stable.size(), reference.stable.size());
  ASSERT_EQ(rebuilt.local.size(), reference.local.size());
  for (std::size_t i = 0; i < rebuilt.local.size(); ++i)
    EXPECT_EQ(rebuilt.local[i].signatures.size(), reference.local[i].signatures.size());
}

TEST(ExperienceErrors, BadFilesNameTheFileAndField) {
  auto message = [](auto&& f) {
    try {
      f();
    } catch (const tg::Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string missing = temp_file("missing.sqlite");
  EXPECT_NE(message([&] { load_experience(missing); }).find("missing.sqlite"), std::string::npos);
  const std::string text = temp_file("text.sqlite");
  std::ofstream(text) << "this is not a database\n";
  EXPECT_NE(message([&] { load_experience(text); }).find("text.sqlite"), std::string::npos);
  const std::string spec = temp_file("bad.yaml");
  std::ofstream(spec) << "seed: 1\nspace:\n  x_mm: [30, -30, 5]\n";
  const std::string m1 = message([&] { load_experience_spec(spec); });
  EXPECT_NE(m1.find("bad.yaml"), std::string::npos) << m1;
  EXPECT_NE(m1.find("x_mm"), std::string::npos) << m1;
  std::ofstream(spec) << "seed: 1\nplaner: {}\n";
  const std::string m2 = message([&] { load_experience_spec(spec); });
  EXPECT_NE(m2.find("planer"), std::string::npos) << m2;
  std::ofstream(spec) << "stable_grasps_per_object: 3\nplanner: {candidates: 2}\n";
  const std::string m4 = message([&] { load_experience_spec(spec).validate(); });
  EXPECT_NE(m4.find("candidates"), std::string::npos) << m4;
  std::ofstream(spec) << "catalog: nowhere/objects.yaml\n";
  const std::string m5 = message([&] { load_experience_spec(spec); });
  EXPECT_NE(m5.find("bad.yaml: catalog: no catalog file"), std::string::npos) << m5;
  std::ofstream(spec) << "trials: 0\n";
  const std::string m3 = message([&] { load_adjust_experiment_spec(spec); });
  EXPECT_NE(m3.find("trials"), std::string::npos) << m3;
  std::ofstream(spec) << "scope: everywhere\n";
  EXPECT_NE(message([&] { load_adjust_experiment_spec(spec); }).find("scope"), std::string::npos);
  // The shipped specs load.
  EXPECT_EQ(load_experience_spec(std::string(TG_SOURCE_DIR) + "/problems/paper/experience.yaml").space.size(), 4563u);
  EXPECT_EQ(load_adjust_experiment_spec(std::string(TG_SOURCE_DIR) + "/problems/paper/simulation.yaml").trials, 110);
}

}  // namespace
}  // namespace tg::experiments
