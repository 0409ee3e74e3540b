// The viewer pages: the display decimation, the colour scale, the page's HTML and JSON, the
// lift recording reader and the replay of a closed-loop trial.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <regex>

#include "experience_fixtures.hpp"
#include "test_files.hpp"
#include "test_models.hpp"
#include "tactigrasp/core/error.hpp"
#include "tactigrasp/geometry/primitives.hpp"
#include "tactigrasp/sim/grasp_request.hpp"
#include "tactigrasp/viz/pages.hpp"

namespace tg::viz {
namespace {

using nlohmann::json;

std::string assets() { return std::string(TG_BINARY_DIR) + "/share/tactigrasp/viewer"; }

TEST(DisplayMesh, DecimatesALargeSphereCloseToItsSurface) {
  const geometry::TriMesh sphere = geometry::make_sphere(0.05, 6);  // 81920 triangles
  ASSERT_EQ(sphere.num_faces(), 81920u);
  const auto t0 = std::chrono::steady_clock::now();
  const DisplayMesh d = display_mesh(sphere, 20000);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_TRUE(d.decimated);
  EXPECT_LE(d.mesh.num_faces(), 20000u);
  EXPECT_GE(d.mesh.num_faces(), 5000u);  // the finest grid that fits, not a crude one
  EXPECT_LT(seconds, 2.0);
  // Every vertex is a mean of input vertices of one cell: within a cell diagonal of the surface.
  const double bound = d.cell_size * std::sqrt(3.0);
  for (const Vec3& v : d.mesh.vertices) EXPECT_NEAR(v.norm(), 0.05, bound);
  for (const auto& f : d.mesh.faces) {
    EXPECT_NE(f[0], f[1]);
    EXPECT_NE(f[1], f[2]);
    EXPECT_NE(f[0], f[2]);
    for (int i : f) EXPECT_LT(static_cast<std::size_t>(i), d.mesh.num_vertices());
  }
  EXPECT_NE(d.note("the object").find("81920 -> "), std::string::npos);
}

TEST(DisplayMesh, LeavesASmallMeshAsItIs) {
  const geometry::TriMesh box = geometry::make_box(Vec3(0.1, 0.2, 0.3));
  const DisplayMesh d = display_mesh(box, 20000);
  EXPECT_FALSE(d.decimated);
  EXPECT_EQ(d.mesh.num_faces(), box.num_faces());
  EXPECT_EQ(d.mesh.vertices, box.vertices);
}

TEST(Legend, InterpolatesBetweenItsStopsAndClamps) {
  Legend l;
  l.min = 0;
  l.max = 10;
  l.stops = {{0.0, "#000000"}, {0.5, "#ff0000"}, {1.0, "#ffffff"}};
  EXPECT_EQ(l.colour(0), "#000000");
  EXPECT_EQ(l.colour(-3), "#000000");
  EXPECT_EQ(l.colour(2.5), "#800000");  // halfway to red: 127.5 rounds to 128
  EXPECT_EQ(l.colour(5), "#ff0000");
  EXPECT_EQ(l.colour(7.5), "#ff8080");
  EXPECT_EQ(l.colour(10), "#ffffff");
  EXPECT_EQ(l.colour(99), "#ffffff");
}

// The JSON between <script id="tg-scene" ...> and </script>.
json embedded_scene(const std::string& html) {
  const std::string open = "<script id=\"tg-scene\" type=\"application/json\">";
  const auto a = html.find(open);
  EXPECT_NE(a, std::string::npos);
  const auto b = html.find("</script>", a);
  return json::parse(html.substr(a + open.size(), b - a - open.size()));
}

TEST(Page, HtmlInlinesTheScriptsAndCarriesTheSceneAsJson) {
  Page page;
  page.title = "a <title> & more";
  page.figures = {{"epsilon", "0.25"}};
  const geometry::TriMesh box = geometry::make_box(Vec3(0.1, 0.1, 0.1));
  // A label holding "</script>" must not end the scene's element.
  page.layers.push_back({"object </script>", "#4f78b8", true, json::array({mesh_item(box, Pose::Identity())})});
  Frame f;
  f.label = "step";
  Pose T = Pose::Identity();
  T.translation() = Vec3(0.1, 0.2, 0.3);
  f.transforms["object </script>"] = matrix_json(T);
  page.frames.push_back(f);
  const std::string html = render_html(page, {assets()});
  EXPECT_NE(html.find("<title>a &lt;title&gt; &amp; more</title>"), std::string::npos);
  EXPECT_NE(html.find("THREE.OrbitControls"), std::string::npos) << "OrbitControls are inlined";
  EXPECT_NE(html.find("REVISION=\"111\""), std::string::npos) << "Debian's three.js r111 is inlined";
  EXPECT_FALSE(std::regex_search(html, std::regex("<(script|link|img)[^>]*(src|href)=")));
  const json scene = embedded_scene(html);
  EXPECT_EQ(scene["title"], page.title);
  EXPECT_EQ(scene["layers"][0]["name"], "object </script>");
  const json& item = scene["layers"][0]["items"][0];
  EXPECT_EQ(item["type"], "mesh");
  EXPECT_EQ(item["indices"].size(), 3 * box.num_faces());
  EXPECT_EQ(item["positions"].size(), 3 * box.num_vertices());
  EXPECT_DOUBLE_EQ(item["positions"][0].get<double>(), box.vertices[0].x());
  // Row-major: the translation is the last column.
  const json& m = scene["frames"][0]["transforms"]["object </script>"];
  EXPECT_DOUBLE_EQ(m[3].get<double>(), 0.1);
  EXPECT_DOUBLE_EQ(m[7].get<double>(), 0.2);
  EXPECT_DOUBLE_EQ(m[11].get<double>(), 0.3);
  EXPECT_DOUBLE_EQ(m[15].get<double>(), 1.0);
}

TEST(Page, MissingScriptsAreAnErrorNamingTheFile) {
  try {
    render_html(Page{}, {"/nonexistent-viewer"});
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent-viewer/three.min.js"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("libjs-three"), std::string::npos) << e.what();
  }
}

TEST(Pages, GraspPageDrawsTheHandsShapesAndEveryCellWithItsForce) {
  sim::GraspRequest request;
  request.object = "snapple_bottle";
  request.catalog = test::catalog();
  request.approach_dir = Vec3::UnitX();
  sim::Scene scene = sim::request_scene(test::barrett(), request);
  const GraspState s = grasp_state(scene, sim::execute_grasp(scene, sim::request_start(request, scene)));
  ASSERT_EQ(s.grasp.status, sim::AutograspStatus::ok);
  const Page page = grasp_page(scene, s);
  std::size_t shapes = 0;
  for (const auto& l : test::barrett().links) shapes += l.collision.size();
  EXPECT_EQ(page.layers.size(), 5u);
  EXPECT_EQ(page.layer("hand").items.size(), shapes);
  const json& cells = page.layer("tactile cells").items;
  ASSERT_EQ(cells.size(), test::barrett().cells.size());
  // The most loaded cell has the scale's top colour, an unloaded one its bottom.
  const auto top = std::max_element(s.tactile.begin(), s.tactile.end()) - s.tactile.begin();
  EXPECT_EQ(cells[static_cast<std::size_t>(top)]["colour"], page.legend->stops.back().second);
  const auto idle = std::find(s.tactile.begin(), s.tactile.end(), 0.0) - s.tactile.begin();
  EXPECT_EQ(cells[static_cast<std::size_t>(idle)]["colour"], page.legend->stops.front().second);
  EXPECT_DOUBLE_EQ(page.legend->max, s.tactile[static_cast<std::size_t>(top)]);
  // ε as `tactigrasp quality` prints it (README: 0.262272 for this grasp).
  const auto eps = std::find_if(page.figures.begin(), page.figures.end(),
                                [](const auto& f) { return f.first.find("epsilon") != std::string::npos; });
  ASSERT_NE(eps, page.figures.end());
  EXPECT_EQ(eps->second, "0.262272");
  EXPECT_TRUE(page.notes.empty());  // 3200 triangles: not decimated
  ViewOptions small;
  small.max_triangles = 1000;
  const Page coarse = grasp_page(scene, s, small);
  ASSERT_EQ(coarse.notes.size(), 1u);
  EXPECT_NE(coarse.notes[0].find("decimated for display: 3200 -> "), std::string::npos) << coarse.notes[0];
  EXPECT_LE(coarse.layer("object").items[0]["indices"].size(), 3000u);
}

TEST(LiftRecording, ReadsWhatTheLiftTestWrites) {
  physics::LiftResult r;
  for (int i = 0; i < 3; ++i) {
    physics::TracePoint p;
    p.time = 0.01 * (i + 1);
    p.phase = i == 2 ? physics::LiftPhase::shake : physics::LiftPhase::lift;
    p.position = Vec3(0.1, -0.02 * i, 0.003);
    p.quaternion_wxyz = Eigen::Vector4d(0.5, 0.5, -0.5, 0.5);
    p.slip_distance = 1e-3 * i;
    p.slip_angle = 0.01 * i;
    p.object_height = 0.07 + 0.01 * i;
    p.hand_contacts = 4 + i;
    p.normal_force = 12.5;
    r.trace.push_back(p);
  }
  const std::string path = test::temp_file("viz", "lift.csv");
  physics::write_trace_csv(r, path);
  const auto back = read_lift_recording(path);
  ASSERT_EQ(back.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_NEAR(back[i].time, r.trace[i].time, 1e-9);
    EXPECT_EQ(back[i].phase, r.trace[i].phase);
    EXPECT_NEAR((back[i].position - r.trace[i].position).norm(), 0, 1e-9);
    EXPECT_NEAR((back[i].quaternion_wxyz - r.trace[i].quaternion_wxyz).norm(), 0, 1e-9);
    EXPECT_NEAR(back[i].slip_distance, r.trace[i].slip_distance, 1e-9);
    EXPECT_NEAR(back[i].slip_angle, r.trace[i].slip_angle, 1e-8);
    EXPECT_EQ(back[i].hand_contacts, r.trace[i].hand_contacts);
  }
  {
    std::ofstream out(path, std::ios::app);
    out << "0.04,lift,0.1,nan,0,1,0,0,0,0,0,0,4,1\n";
  }
  try {
    read_lift_recording(path);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("lift.csv:5: field 4: 'nan' is not a finite number"), std::string::npos)
        << e.what();
  }
}

TEST(Replay, ATrialReplaysToTheRunsTraceWithTheHandAtEveryStep) {
  experiments::ClosedLoopSpec spec;
  spec.trials = 2;
  spec.options.mode = pipeline::Mode::ground_truth;
  spec.options.stable_epsilon = 10;  // never stable: query, adjust, up to the cap
  spec.options.adjust.t1 = 0;
  spec.options.adjust.t2 = 1.0;
  spec.options.max_adjustments = 2;
  spec.options.give_up_lift = pipeline::GiveUpLift::current;
  experiments::ExperimentOptions ro;
  ro.progress = false;
  ro.threads = 1;
  const auto& data = test::small_box_data("viz");
  const auto run = experiments::run_closed_loop(spec, data, test::barrett(), test::catalog(), nullptr, ro);
  experiments::ReplayRequest q;
  q.object = "box";
  q.trial = 1;
  const auto replay = experiments::replay_closed_loop_trial(spec, data, test::barrett(), test::catalog(), nullptr, q);
  const auto& ran = run.trials.at(1).with;
  EXPECT_TRUE(same_trace(replay.result.trace, ran.trace));
  EXPECT_EQ(replay.error.x, run.trials.at(1).error.x);
  EXPECT_EQ(replay.result.score, ran.score);
  EXPECT_EQ(replay.result.adjustments, 2);
  const auto& rec = replay.recording;
  ASSERT_EQ(rec.grasps.size(), ran.trace.size());
  ASSERT_EQ(rec.tactile.size(), ran.trace.size());
  // An adjustment's step holds the adjusted grasp: the hand moved there, and the next sense
  // reads that grasp.
  for (std::size_t i = 1; i < ran.trace.size(); ++i) {
    const double moved = (rec.grasps[i].T_world_palm.translation() - rec.grasps[i - 1].T_world_palm.translation()).norm();
    if (ran.trace[i].state == pipeline::State::adjust) {
      EXPECT_GT(moved, 1e-5) << i;
    } else {
      EXPECT_EQ(moved, 0.0) << i;
    }
    if (ran.trace[i].state == pipeline::State::sense) {
      EXPECT_EQ(static_cast<int>(std::count_if(rec.tactile[i].begin(), rec.tactile[i].end(), [](double f) { return f > 1e-5; })),
                ran.trace[i].contacts);
    }
  }
  ASSERT_TRUE(rec.lift.has_value());
  EXPECT_FALSE(rec.lift->trace.empty());  // recorded every 0.02 s
  const Page page = trial_page(replay, nullptr);
  EXPECT_EQ(page.frames.size(), ran.trace.size() + rec.lift->trace.size());
  EXPECT_TRUE(page.frames.back().transforms.contains("object"));
  // Another trace of the same trial differs.
  auto other = ran.trace;
  other.back().note += " ";
  EXPECT_FALSE(same_trace(replay.result.trace, other));
  q.trial = 2;
  EXPECT_THROW(experiments::replay_closed_loop_trial(spec, data, test::barrett(), test::catalog(), nullptr, q), Error);
}

}  // namespace
}  // namespace tg::viz
