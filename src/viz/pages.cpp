#include "tactigrasp/viz/pages.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "tactigrasp/collision/world.hpp"
#include "tactigrasp/core/error.hpp"
#include "tactigrasp/core/units.hpp"
#include "tactigrasp/sim/grasp_quality.hpp"
#include "tactigrasp/sim/tactile.hpp"

namespace tg::viz {

using nlohmann::json;

namespace {

// Colours, chosen apart in hue so that a screenshot tells them apart: the object blue, the
// hand green, the tactile scale white to red, contacts black, friction cones purple.
constexpr const char* kObject = "#4f78b8";
constexpr const char* kGhost = "#8c9bb0";
constexpr const char* kHand = "#5fa052";
constexpr const char* kTable = "#c8c8c8";
constexpr const char* kContact = "#111111";
constexpr const char* kCone = "#9c36b5";
constexpr const char* kCells = "#f08c00";
// Patches and their points, one colour per pad (none blue or green).
constexpr const char* kPadColours[] = {"#e8590c", "#c2255c", "#862e9c", "#a0522d", "#d6336c", "#5c3d2e"};

std::string fixed(double v, int digits) {
  if (!std::isfinite(v)) return "-";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

std::string mm(double metres) { return fixed(1e3 * metres, 1) + " mm"; }

Pose translation(const Vec3& t) {
  Pose T = Pose::Identity();
  T.translation() = t;
  return T;
}

// The hand's collision shapes at T_world_palm and joint values `joints`.
json hand_items(const hand::HandModel& hand, const Pose& T_world_palm, const Eigen::VectorXd& joints) {
  const hand::Kinematics k = hand.forward_kinematics(joints);
  json items = json::array();
  for (std::size_t l = 0; l < hand.links.size(); ++l)
    for (const auto& s : hand.links[l].collision) {
      const Pose T = T_world_palm * k.T_palm_link[l] * s.T_link_shape;
      switch (s.type) {
        case hand::Shape::Type::box: items.push_back(box_item(s.box_size, T)); break;
        case hand::Shape::Type::cylinder: items.push_back(cylinder_item(s.radius, s.length, T)); break;
        case hand::Shape::Type::sphere: items.push_back(sphere_item(s.radius, T.translation())); break;
        case hand::Shape::Type::mesh: items.push_back(mesh_item(s.mesh, T)); break;
      }
    }
  return items;
}

// The tactile cells as boxes coloured by their reading (white: no reading).
json cell_items(const hand::HandModel& hand, const Pose& T_world_palm, const Eigen::VectorXd& joints,
                const std::vector<double>& forces, const Legend& legend) {
  const hand::Kinematics k = hand.forward_kinematics(joints);
  json items = json::array();
  for (const auto& c : hand.cells) {
    const double f = forces.empty() ? 0.0 : forces[static_cast<std::size_t>(c.index)];
    const Pose T = T_world_palm * k.T_palm_link[static_cast<std::size_t>(c.link)] * translation(c.box.center());
    // A little proud of the link surface they sit on, so they are not hidden in it.
    items.push_back(box_item(c.box.sizes() + Vec3::Constant(4e-4), T, legend.colour(f)));
  }
  return items;
}

// Friction cones (apex at the contact, opening out of the object along its normal, half
// angle atan(mu)), one mesh for all of them.
geometry::TriMesh cones(const std::vector<sim::Contact>& contacts, double mu, double height) {
  constexpr int kSides = 16;
  geometry::TriMesh m;
  for (const auto& c : contacts) {
    if (c.body != collision::Body::object) continue;
    const Vec3 n = c.object_normal.normalized();
    const Vec3 u = n.unitOrthogonal(), v = n.cross(u);
    const int apex = static_cast<int>(m.vertices.size());
    m.vertices.push_back(c.point);
    const double r = height * mu;
    for (int i = 0; i < kSides; ++i) {
      const double a = 2 * kPi * i / kSides;
      m.vertices.push_back(c.point + height * n + r * (std::cos(a) * u + std::sin(a) * v));
    }
    for (int i = 0; i < kSides; ++i) m.faces.push_back({apex, apex + 1 + i, apex + 1 + (i + 1) % kSides});
  }
  return m;
}

// The layers a grasp state fills: hand, tactile cells, contacts (points and normals),
// friction cones.
struct GraspItems {
  json hand, cells, contacts, cones;
};

GraspItems grasp_items(const sim::Scene& scene, const sim::AutograspResult& g, const std::vector<double>& tactile,
                       const Legend& legend) {
  const auto& hand = scene.hand();
  GraspItems it;
  it.hand = hand_items(hand, g.T_world_palm, g.joints);
  it.cells = cell_items(hand, g.T_world_palm, g.joints, tactile, legend);
  std::vector<Vec3> points;
  std::vector<std::pair<Vec3, Vec3>> normals;
  for (const auto& c : g.contacts) {
    points.push_back(c.point);
    normals.emplace_back(c.point, c.point + 0.02 * c.object_normal.normalized());
  }
  it.contacts = json::array({points_item(points, kContact, 6), lines_item(normals, kContact)});
  it.cones = json::array();
  const geometry::TriMesh m = cones(g.contacts, scene.friction(), 0.012);
  if (!m.empty()) it.cones.push_back(mesh_item(m, Pose::Identity(), kCone, 0.45));
  return it;
}

void set_frame_layers(Frame& f, const GraspItems& it) {
  f.layers["hand"] = it.hand;
  f.layers["tactile cells"] = it.cells;
  f.layers["contacts"] = it.contacts;
  f.layers["friction cones"] = it.cones;
}

void add_grasp_layers(Page& page, const GraspItems& it) {
  page.layers.push_back({"hand", kHand, true, it.hand});
  page.layers.push_back({"tactile cells", kCells, true, it.cells});
  page.layers.push_back({"contacts", kContact, true, it.contacts});
  page.layers.push_back({"friction cones", kCone, true, it.cones});
}

// The object mesh (decimated for display if large) at T_world_object, with the page's note.
json object_item(Page& page, const geometry::ResolvedObject& object, const Pose& T_world_object,
                 const ViewOptions& options, const std::string& colour, double opacity) {
  const DisplayMesh d = display_mesh(object.mesh, options.max_triangles);
  if (d.decimated) {
    const std::string note = d.note("the object mesh") + "; the figures use the full mesh";
    if (std::find(page.notes.begin(), page.notes.end(), note) == page.notes.end()) page.notes.push_back(note);
  }
  return mesh_item(d.mesh, T_world_object, colour, opacity, d.decimated);
}

double object_radius(const geometry::ResolvedObject& object) {
  double r = 0;
  for (const Vec3& v : object.mesh.vertices) r = std::max(r, (v - object.mass.center_of_mass).norm());
  return r;
}

void add_scene_layers(Page& page, const sim::Scene& scene, const ViewOptions& options) {
  const auto& object = scene.object();
  page.layers.push_back(
      {"object", kObject, true, json::array({object_item(page, object, scene.object_pose(), options, kObject, 1.0)})});
  if (scene.table()) {
    // The table top z = 0 (the half-space's boundary) under the object, 5 mm thick.
    const Vec3 c = scene.object_pose() * object.mass.center_of_mass;
    const double side = 6 * object_radius(object) + 0.2;
    const Vec3 n = scene.table()->normal.normalized();
    Pose T = Pose::Identity();
    T.linear() = Eigen::Quaterniond::FromTwoVectors(Vec3::UnitZ(), n).toRotationMatrix();
    T.translation() = c - (n.dot(c) - scene.table()->offset) * n - 0.0025 * n;
    page.layers.push_back({"table", kTable, true, json::array({box_item(Vec3(side, side, 0.005), T, kTable)})});
  }
}

// Framing the object and the hand: the object's centre, out to the palm.
Camera scene_camera(const sim::Scene& scene, const Pose& T_world_palm) {
  const Vec3 c = scene.object_pose() * scene.object().mass.center_of_mass;
  const double r = std::max(object_radius(scene.object()), (T_world_palm.translation() - c).norm() + 0.04);
  return Camera::framing(c, r);
}

double max_force(const std::vector<double>& f) {
  const double m = f.empty() ? 0.0 : *std::max_element(f.begin(), f.end());
  return m > 0 ? m : 1.0;
}

Figures grasp_figures(const sim::Scene& scene, const GraspState& s) {
  const auto& hand = scene.hand();
  const auto& g = s.grasp;
  Figures f;
  f.emplace_back("autograsp", sim::status_name(g.status));
  std::string links;
  for (int l : g.links_in_contact) links += (links.empty() ? "" : ", ") + hand.links[static_cast<std::size_t>(l)].name;
  f.emplace_back("links in contact", links.empty() ? "-" : links);
  f.emplace_back("contacts", std::to_string(g.contacts.size()));
  if (s.quality) {
    f.emplace_back("\u03b5 (epsilon)", fixed(s.quality->epsilon, 6));
    f.emplace_back("volume", fixed(s.quality->volume, 6));
    f.emplace_back("quality", quality::to_string(s.quality->status));
  }
  if (!s.tactile.empty()) {
    double total = 0;
    int pads = 0;
    for (const auto& pad : hand.pads) {
      double t = 0;
      for (int c : pad.cells) t += s.tactile[static_cast<std::size_t>(c)];
      total += t;
      pads += t > 0 ? 1 : 0;
      f.emplace_back("pad " + pad.name, fixed(t, 2) + " N");
    }
    f.emplace_back("tactile total", fixed(total, 2) + " N");
    f.emplace_back("pads in contact", std::to_string(pads));
  }
  for (int d = 0; d < hand.num_dofs(); ++d) f.emplace_back(hand.dofs[d].name, fixed(g.state.dofs[d], 4) + " rad");
  f.emplace_back("approach", mm(g.approach_travel));
  return f;
}

std::string object_subtitle(const sim::Scene& scene) {
  const auto& o = scene.object();
  return scene.hand().name + " on " + o.info.name + " (" + std::to_string(o.mesh.num_faces()) + " triangles" +
         (scene.table() ? ", on the table)" : ")");
}

// A lift's recorded samples as frames moving the object layer (items at T_world_object)
// against the hand held still at T_world_palm.
void add_lift_frames(Page& page, std::span<const physics::TracePoint> trace, const Pose& T_world_palm,
                     const Pose& T_world_object) {
  for (const auto& p : trace) {
    Pose T_palm_object = Pose::Identity();
    const auto& q = p.quaternion_wxyz;
    T_palm_object.linear() = Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized().toRotationMatrix();
    T_palm_object.translation() = p.position;
    Frame f;
    f.label = "lift " + fixed(p.time, 2) + " s (" + physics::phase_name(p.phase) + ")";
    f.figures = {{"time", fixed(p.time, 3) + " s"},
                 {"phase", physics::phase_name(p.phase)},
                 {"slip", fixed(1e3 * p.slip_distance, 2) + " mm, " + fixed(p.slip_angle * 180.0 / kPi, 2) + " deg"},
                 {"object height", mm(p.object_height)},
                 {"hand contacts", std::to_string(p.hand_contacts)},
                 {"normal force", fixed(p.normal_force, 2) + " N"}};
    f.transforms["object"] = matrix_json(T_world_palm * T_palm_object * T_world_object.inverse());
    page.frames.push_back(std::move(f));
  }
}

}  // namespace

void ViewOptions::validate() const {
  if (max_triangles < 100) throw Error("viz::ViewOptions.max_triangles: expected >= 100");
}

GraspState grasp_state(const sim::Scene& scene, sim::AutograspResult grasp, std::string label) {
  GraspState s;
  s.label = std::move(label);
  s.tactile = sim::read_tactile(scene.hand(), scene.world(), grasp).frame.forces;
  const auto& obj = scene.object();
  const sim::GraspQuality quality(obj.mesh, obj.mass.center_of_mass, scene.friction(), quality::GwsType::l1, 8);
  s.quality = quality(grasp.contacts, scene.object_pose(), false);
  s.grasp = std::move(grasp);
  return s;
}

Page grasp_page(const sim::Scene& scene, const GraspState& s, const ViewOptions& options) {
  options.validate();
  Page page;
  page.title = "Grasp: " + scene.object().info.name;
  page.subtitle = object_subtitle(scene);
  page.figures = grasp_figures(scene, s);
  page.legend = force_legend(max_force(s.tactile));
  add_scene_layers(page, scene, options);
  add_grasp_layers(page, grasp_items(scene, s.grasp, s.tactile, *page.legend));
  page.camera = scene_camera(scene, s.grasp.T_world_palm);
  return page;
}

Page plan_page(const sim::Scene& scene, const std::vector<GraspState>& grasps,
               std::span<const planning::TracePoint> trace, const ViewOptions& options) {
  options.validate();
  if (grasps.empty()) throw Error("viz::plan_page: no grasp to show");
  Page page;
  page.title = "Plan: " + scene.object().info.name;
  page.subtitle = object_subtitle(scene) + "; " + std::to_string(grasps.size()) + " grasps, best first";
  page.timeline_title = "Best grasps";
  page.fps = 1;
  double fmax = 0;
  for (const auto& g : grasps) fmax = std::max(fmax, max_force(g.tactile));
  page.legend = force_legend(fmax);
  add_scene_layers(page, scene, options);
  add_grasp_layers(page, {});
  for (const auto& g : grasps) {
    Frame f;
    f.label = g.label;
    f.figures = grasp_figures(scene, g);
    set_frame_layers(f, grasp_items(scene, g.grasp, g.tactile, *page.legend));
    page.frames.push_back(std::move(f));
  }
  if (!trace.empty()) {
    json x = json::array(), y = json::array();
    for (const auto& p : trace) x.push_back(p.evaluation), y.push_back(p.best_epsilon);
    page.chart = {{"title", "Convergence"}, {"xlabel", "evaluations"}, {"ylabel", "best \u03b5"},
                  {"series", json::array({{{"name", "best epsilon"}, {"colour", "#1971c2"}, {"x", x}, {"y", y}}})}};
    page.figures.emplace_back("evaluations", std::to_string(trace.back().evaluation));
    page.figures.emplace_back("best \u03b5 (planner)", fixed(trace.back().best_epsilon, 6));
  }
  page.camera = scene_camera(scene, grasps.front().grasp.T_world_palm);
  return page;
}

Page patches_page(const hand::HandModel& hand, const planning::PatchSet& set, const sim::Scene* truth,
                  const ViewOptions& options) {
  options.validate();
  if (!set.hand.empty() && set.hand != hand.name)
    throw Error("viz::patches_page: the patches were explored with hand '" + set.hand + "', not '" + hand.name + "'");
  Page page;
  page.title = "Exploration patches";
  page.subtitle = hand.name + ": " + std::to_string(set.patches.size()) + " patches (Eq. 8), world frame";
  const Pose& W = set.T_world_frame;
  json points = json::array(), surfaces = json::array();
  std::vector<Vec3> all;
  for (std::size_t i = 0; i < set.patches.size(); ++i) {
    const auto& p = set.patches[i];
    const char* colour = kPadColours[i % std::size(kPadColours)];
    std::vector<Vec3> pts;
    for (const Vec3& q : p.points) pts.push_back(W * q), all.push_back(W * q);
    points.push_back(points_item(pts, colour, 5));
    const geometry::TriMesh m = planning::patch_mesh(p, set.fit);
    if (!m.empty()) surfaces.push_back(mesh_item(m, W, colour, 0.75));
    page.figures.emplace_back(
        "patch " + p.name, std::string(planning::to_string(p.status)) + ", " + std::to_string(p.points.size()) +
                               " pts" + (p.status == planning::PatchStatus::ok ? ", RMS " + fixed(1e3 * p.rms, 2) + " mm" : ""));
  }
  page.layers.push_back({"explored points", kPadColours[0], true, points});
  page.layers.push_back({"patches", kPadColours[1], true, surfaces});
  Vec3 centre = W.translation();
  double radius = 0.1;
  if (truth) {
    const auto& object = truth->object();
    page.layers.push_back({"true object (ghost)", kObject, true,
                           json::array({object_item(page, object, truth->object_pose(), options, kObject, 0.3)})});
    centre = truth->object_pose() * object.mass.center_of_mass;
    radius = object_radius(object);
    page.subtitle += "; ghost: " + object.info.name;
  } else if (!all.empty()) {
    centre = Vec3::Zero();
    for (const Vec3& q : all) centre += q;
    centre /= static_cast<double>(all.size());
  }
  const hand::HandState state = hand.state_from_dofs(set.dofs);
  page.layers.push_back({"hand", kHand, true, hand_items(hand, W * set.T_frame_palm, hand.joint_values(state))});
  page.notes.push_back("the hand at the grasp the exploration started from (its DOF values; the file keeps no "
                       "joints held by contact)");
  page.camera = Camera::framing(centre, std::max(radius, (W.translation() - centre).norm() + 0.04));
  return page;
}

Page lift_page(const sim::Scene& scene, const GraspState& s, std::span<const physics::TracePoint> trace,
               const ViewOptions& options) {
  options.validate();
  if (trace.empty()) throw Error("viz::lift_page: the recording has no sample");
  Page page = grasp_page(scene, s, options);
  page.title = "Lift: " + scene.object().info.name;
  page.timeline_title = "Lift recording";
  page.fps = trace.size() > 1 ? std::min(50.0, 1.0 / std::max(1e-3, trace[1].time - trace[0].time)) : 1.0;
  page.notes.push_back("the object against the palm (T_palm_object of the recording); the hand is drawn still at "
                       "its grasp");
  add_lift_frames(page, trace, s.grasp.T_world_palm, scene.object_pose());
  double peak = 0;
  for (const auto& p : trace) peak = std::max(peak, p.slip_distance);
  page.figures.emplace_back("samples", std::to_string(trace.size()));
  page.figures.emplace_back("peak slip (recorded)", mm(peak));
  return page;
}

bool same_trace(const std::vector<pipeline::TraceStep>& a, const std::vector<pipeline::TraceStep>& b) {
  auto same = [](double x, double y) { return (std::isnan(x) && std::isnan(y)) || x == y; };
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const auto &s = a[i], &t = b[i];
    if (s.state != t.state || s.adjustment != t.adjustment || s.contacts != t.contacts || s.pads != t.pads ||
        !same(s.epsilon, t.epsilon) || !same(s.volume, t.volume) || !same(s.estimate, t.estimate) ||
        s.stable != t.stable || !same(s.distance, t.distance) || s.decision != t.decision || s.note != t.note ||
        !same(s.score, t.score))
      return false;
  }
  return true;
}

Page trial_page(const experiments::ClosedLoopReplay& r, const pipeline::LabelledTrace* recorded,
                const ViewOptions& options) {
  options.validate();
  const sim::Scene& scene = r.scene;
  const auto& res = r.result;
  const auto& rec = r.recording;
  Page page;
  page.title = "Trial: " + r.object + " #" + std::to_string(r.trial);
  page.subtitle = std::string(pipeline::to_string(res.mode)) + (r.baseline ? " (the baseline)" : "") +
                  ", closed loop of Fig. 2, object on the table";
  page.timeline_title = "States";
  page.fps = 1.5;
  page.figures = {{"pose error", mm(r.error.x) + ", " + mm(r.error.y) + ", " + fixed(r.error.theta * 180 / kPi, 1) + " deg"},
                  {"adjustments", std::to_string(res.adjustments)},
                  {"explorations", std::to_string(res.explorations)},
                  {"lifted", res.lifted ? "yes" : "no"},
                  {"gave up", res.gave_up ? "yes" : "no"},
                  {"score", fixed(res.score, 1)},
                  {"final \u03b5", fixed(res.epsilon, 6)},
                  {"final volume", fixed(res.volume, 6)}};
  if (recorded)
    page.figures.emplace_back("same as traces.csv", same_trace(res.trace, recorded->trace) ? "yes" : "NO");
  double fmax = 0;
  for (const auto& t : rec.tactile) fmax = std::max(fmax, max_force(t));
  page.legend = force_legend(fmax);
  add_scene_layers(page, scene, options);
  // Where the robot believes the object is (the planned grasp's frame).
  page.layers.push_back({"object, believed pose", kGhost, true,
                         json::array({object_item(page, scene.object(), scene.nominal_object_pose(), options, kGhost, 0.25)})});
  add_grasp_layers(page, {});
  for (std::size_t i = 0; i < res.trace.size(); ++i) {
    const auto& t = res.trace[i];
    Frame f;
    f.label = pipeline::to_string(t.state) + (t.note.empty() ? std::string() : " (" + t.note + ")");
    f.figures.emplace_back("state", pipeline::to_string(t.state));
    f.figures.emplace_back("adjustments so far", std::to_string(t.adjustment));
    if (t.contacts >= 0) f.figures.emplace_back("active cells", std::to_string(t.contacts));
    if (t.pads >= 0) f.figures.emplace_back("pads in contact", std::to_string(t.pads));
    if (!std::isnan(t.epsilon)) f.figures.emplace_back("\u03b5 (true)", fixed(t.epsilon, 6));
    if (!std::isnan(t.volume)) f.figures.emplace_back("volume (true)", fixed(t.volume, 6));
    if (!std::isnan(t.estimate))
      f.figures.emplace_back(t.state == pipeline::State::explore ? "\u03b5 on patches" : "estimate", fixed(t.estimate, 4));
    if (t.stable >= 0) f.figures.emplace_back("estimated stable", t.stable ? "yes" : "no");
    if (!std::isnan(t.distance)) f.figures.emplace_back("distance (Eq. 6)", mm(t.distance));
    if (!t.decision.empty()) f.figures.emplace_back("decision", t.decision);
    if (!std::isnan(t.score)) f.figures.emplace_back("lift score", fixed(t.score, 1));
    f.figures.emplace_back("wall time", fixed(1e3 * t.seconds, 1) + " ms");
    set_frame_layers(f, grasp_items(scene, rec.grasps[i], rec.tactile[i], *page.legend));
    page.frames.push_back(std::move(f));
  }
  if (rec.lift && !rec.lift->trace.empty()) {
    add_lift_frames(page, rec.lift->trace, rec.grasps.back().T_world_palm, scene.object_pose());
    page.notes.push_back("the lift's frames move the object against the palm (its recorded T_palm_object); the "
                         "hand is drawn still at its grasp");
  }
  page.camera = scene_camera(scene, rec.grasps.front().T_world_palm);
  return page;
}

std::vector<physics::TracePoint> read_lift_recording(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw Error(path + ": cannot read");
  std::string line;
  const std::string header = "time,phase,x,y,z,qw,qx,qy,qz,slip_mm,slip_deg,object_height,hand_contacts,normal_force";
  if (!std::getline(in, line) || line != header)
    throw Error(path + ":1: expected the lift recording header '" + header + "'");
  std::vector<physics::TracePoint> out;
  for (int n = 2; std::getline(in, line); ++n) {
    if (line.empty()) continue;
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, ',');) f.push_back(cell);
    if (f.size() != 14) throw Error(path + ":" + std::to_string(n) + ": expected 14 fields, got " + std::to_string(f.size()));
    auto number = [&](int i) {
      std::size_t used = 0;
      double v = 0;
      try {
        v = std::stod(f[static_cast<std::size_t>(i)], &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used == 0 || used != f[static_cast<std::size_t>(i)].size() || !std::isfinite(v))
        throw Error(path + ":" + std::to_string(n) + ": field " + std::to_string(i + 1) + ": '" +
                    f[static_cast<std::size_t>(i)] + "' is not a finite number");
      return v;
    };
    physics::TracePoint p;
    p.time = number(0);
    bool known = false;
    for (auto ph : {physics::LiftPhase::settle, physics::LiftPhase::squeeze, physics::LiftPhase::lift,
                    physics::LiftPhase::shake, physics::LiftPhase::hold})
      if (f[1] == physics::phase_name(ph)) p.phase = ph, known = true;
    if (!known) throw Error(path + ":" + std::to_string(n) + ": unknown phase '" + f[1] + "'");
    p.position = Vec3(number(2), number(3), number(4));
    p.quaternion_wxyz = Eigen::Vector4d(number(5), number(6), number(7), number(8));
    if (p.quaternion_wxyz.norm() < 1e-9) throw Error(path + ":" + std::to_string(n) + ": zero quaternion");
    p.slip_distance = number(9) * 1e-3;
    p.slip_angle = number(10) * kPi / 180.0;
    p.object_height = number(11);
    p.hand_contacts = static_cast<int>(number(12));
    p.normal_force = number(13);
    out.push_back(p);
  }
  return out;
}

}  // namespace tg::viz
