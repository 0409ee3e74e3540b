// tactigrasp grasp | demo: place the hand, approach, close (sim::autograsp), report.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cli/commands.hpp"
#include "tactigrasp/collision/world.hpp"
#include "tactigrasp/core/error.hpp"
#include "tactigrasp/geometry/objects.hpp"
#include "tactigrasp/geometry/primitives.hpp"
#include "tactigrasp/hand/hand_model.hpp"
#include "tactigrasp/sim/autograsp.hpp"
#include "tactigrasp/sim/placement.hpp"

namespace tg::cli {
namespace {

using nlohmann::json;

const std::string kDefaultHand = std::string(TG_SOURCE_DIR) + "/models/hands/barrett_bh8_280";
const std::string kDefaultCatalog = std::string(TG_SOURCE_DIR) + "/models/objects/objects.yaml";

json vec(const Vec3& v) { return json::array({v.x(), v.y(), v.z()}); }

json matrix(const Eigen::Matrix4d& M) {
  json rows = json::array();
  for (int i = 0; i < 4; ++i) rows.push_back(json::array({M(i, 0), M(i, 1), M(i, 2), M(i, 3)}));
  return rows;
}

json pose_json(const Pose& T) {
  const Eigen::Quaterniond q(T.linear());
  return {{"position", vec(T.translation())},
          {"orientation_xyzw", json::array({q.x(), q.y(), q.z(), q.w()})},
          {"matrix", matrix(T.matrix())}};
}

Vec3 parse_vec3(const std::string& text, const std::string& option) {
  std::stringstream ss(text);
  std::string item;
  std::vector<double> v;
  while (std::getline(ss, item, ',')) {
    try {
      std::size_t used = 0;
      v.push_back(std::stod(item, &used));
      if (used != item.size()) throw std::invalid_argument(item);
    } catch (const std::exception&) {
      throw Error(option + ": '" + item + "' is not a number (expected dx,dy,dz)");
    }
  }
  if (v.size() != 3) throw Error(option + ": expected three comma-separated numbers dx,dy,dz, got '" + text + "'");
  const Vec3 d(v[0], v[1], v[2]);
  if (!d.allFinite() || d.norm() == 0) throw Error(option + ": the direction must be finite and non-zero");
  return d;
}

struct Scene {
  hand::HandModel hand;
  geometry::ResolvedObject object;
};

Scene load_scene(const std::string& hand_dir, const std::string& object, const std::string& catalog,
                 double scale_to) {
  Scene s{hand::HandModel::load(hand_dir), {}};
  geometry::ResolveOptions ro;
  ro.catalog_path = std::filesystem::exists(catalog) ? catalog : "";
  ro.scale_to = scale_to;
  ro.recentre = scale_to > 0;
  ro.validate();
  s.object = geometry::resolve_object(object, ro);
  for (const auto& w : s.object.warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
  return s;
}

json result_json(const Scene& s, const sim::AutograspResult& r, const Pose& T_start) {
  const auto& h = s.hand;
  json j;
  j["status"] = sim::status_name(r.status);
  j["message"] = r.message;
  j["hand"] = h.name;
  j["object"] = {{"name", s.object.info.name}, {"file", s.object.info.file},
                 {"triangles", s.object.mesh.num_faces()},
                 {"center_of_mass", vec(s.object.mass.center_of_mass)}};
  j["frame"] = "object (the mesh after --scale-to; object_transform maps file coordinates to it)";
  j["object_transform"] = matrix(s.object.T_object_file);
  j["start_palm_pose"] = pose_json(T_start);
  j["palm_pose"] = pose_json(r.T_world_palm);
  j["approach_travel"] = r.approach_travel;
  json dofs = json::object(), joints = json::object();
  for (int d = 0; d < h.num_dofs(); ++d) dofs[h.dofs[d].name] = r.state.dofs[d];
  for (int i = 0; i < h.num_joints(); ++i) joints[h.joints[i].name] = r.joints[i];
  j["dofs"] = dofs;
  j["dof_values"] = std::vector<double>(r.state.dofs.data(), r.state.dofs.data() + r.state.dofs.size());
  j["joints"] = joints;
  json frozen = json::array(), breakaway = json::array(), links = json::array(), contacts = json::array();
  for (int i = 0; i < h.num_joints(); ++i)
    if (r.state.frozen_joints.size() && !std::isnan(r.state.frozen_joints[i])) frozen.push_back(h.joints[i].name);
  for (int i : r.breakaway_joints) breakaway.push_back(h.joints[i].name);
  for (int l : r.links_in_contact) links.push_back(h.links[l].name);
  for (const auto& c : r.contacts)
    contacts.push_back({{"link", h.links[c.link].name},
                        {"body", collision::body_name(c.body)},
                        {"point", vec(c.point)},
                        {"object_normal", vec(c.object_normal)},
                        {"link_normal", vec(c.link_normal)},
                        {"gap", c.gap},
                        {"triangle", c.triangle}});
  j["stopped_joints"] = frozen;
  j["breakaway_joints"] = breakaway;
  j["links_in_contact"] = links;
  j["contacts"] = contacts;
  j["steps"] = r.steps;
  j["configurations_checked"] = r.collision_checks;
  j["fcl_queries"] = {{"collide", r.queries.collide}, {"contacts", r.queries.contacts},
                      {"distance", r.queries.distance}};
  j["max_sweep"] = r.max_sweep;
  j["time_ms"] = 1e3 * r.seconds;
  return j;
}

std::string link_names(const hand::HandModel& h, const std::vector<int>& links) {
  std::string out;
  for (int l : links) out += (out.empty() ? "" : ", ") + h.links[l].name;
  return out.empty() ? "-" : out;
}

struct GraspArgs {
  std::string hand = kDefaultHand;
  std::string object;
  std::string catalog = kDefaultCatalog;
  double scale_to = 0;
  std::string approach_dir;
  double roll = 0;
  double spread = std::numeric_limits<double>::quiet_NaN();
  std::string grasp_file;
  bool no_approach = false;
  bool json = false;
};

void run_grasp(const GraspArgs& a) {
  if (!a.grasp_file.empty() && !a.approach_dir.empty())
    throw Error("--grasp and --approach-dir both give the palm pose; use one");
  if (!(a.scale_to >= 0) || !std::isfinite(a.scale_to)) throw Error("--scale-to: expected a length >= 0 in metres");
  const Scene s = load_scene(a.hand, a.object, a.catalog, a.scale_to);
  const auto& h = s.hand;

  sim::GraspSpec g;
  g.dofs = h.default_dofs();
  if (!a.grasp_file.empty()) g = sim::load_grasp_file(a.grasp_file, h);
  if (!std::isnan(a.spread)) {
    const int d = h.dof_index("spread");
    if (a.spread < h.dofs[d].lower || a.spread > h.dofs[d].upper)
      throw Error("--spread: " + std::to_string(a.spread) + " is outside [" + std::to_string(h.dofs[d].lower) + ", " +
                  std::to_string(h.dofs[d].upper) + "]");
    g.dofs[d] = a.spread;
  }
  const hand::HandState start = h.state_from_dofs(g.dofs);
  if (a.grasp_file.empty()) {
    const Vec3 dir = a.approach_dir.empty() ? Vec3::UnitX() : parse_vec3(a.approach_dir, "--approach-dir");
    g.T_object_palm = sim::palm_pose_from_direction(h, start, s.object.mesh, s.object.mass.center_of_mass, dir, a.roll);
  }

  collision::World world(h, s.object.mesh);
  sim::AutograspOptions opt;
  opt.approach = !a.no_approach;
  const auto r = sim::autograsp(h, world, g.T_object_palm, start, opt);
  if (a.json) {
    std::cout << result_json(s, r, g.T_object_palm).dump(2) << "\n";
    return;
  }
  std::printf("%s on %s (%zu triangles): %s - %s\n", h.name.c_str(), s.object.info.name.c_str(),
              s.object.mesh.num_faces(), sim::status_name(r.status), r.message.c_str());
  std::printf("  links in contact: %s\n  contacts: %zu, approach %.1f mm, %d steps, %.2f ms\n",
              link_names(h, r.links_in_contact).c_str(), r.contacts.size(), 1e3 * r.approach_travel, r.steps,
              1e3 * r.seconds);
  for (int d = 0; d < h.num_dofs(); ++d) std::printf("  %s = %.4f\n", h.dofs[d].name.c_str(), r.state.dofs[d]);
}

struct DemoArgs {
  std::string hand = kDefaultHand;
  std::string object = "snapple_bottle";
  std::string catalog = kDefaultCatalog;
  bool json = false;
};

void run_demo(const DemoArgs& a) {
  Scene s{hand::HandModel::load(a.hand), {}};
  const bool have_catalog = std::filesystem::exists(a.catalog);
  if (have_catalog || a.object != "snapple_bottle") {
    s = load_scene(a.hand, a.object, a.catalog, 0.0);
  } else {
    // No catalog yet: a bottle-sized cylinder stands in for the Snapple bottle.
    s.object.info.name = "cylinder (r 32 mm, h 200 mm; no object catalog found)";
    s.object.mesh = geometry::make_cylinder(0.032, 0.2, 96);
    s.object.mass.center_of_mass = Vec3::Zero();
  }
  const auto& h = s.hand;
  const Vec3 com = s.object.mass.center_of_mass;
  const std::vector<std::pair<std::string, Vec3>> directions = {
      {"side +x", Vec3::UnitX()},         {"side +y", Vec3::UnitY()},  {"side -x", -Vec3::UnitX()},
      {"diagonal +x+y", Vec3(1, 1, 0)},   {"top +z", Vec3::UnitZ()},   {"oblique +x+z", Vec3(1, 0, 1)}};
  collision::World world(h, s.object.mesh);
  const hand::HandState open = h.state_from_dofs(h.default_dofs());
  json all = json::array();
  if (!a.json)
    std::printf("tactigrasp demo: %s grasps %s (%zu triangles) from %zu directions\n\n", h.name.c_str(),
                s.object.info.name.c_str(), s.object.mesh.num_faces(), directions.size());
  if (!a.json) std::printf("%-14s %-16s %8s  %7s  %s\n", "direction", "status", "contacts", "time ms", "links in contact");
  for (const auto& [label, d] : directions) {
    const Pose T = sim::palm_pose_from_direction(h, open, s.object.mesh, com, d, 0.0);
    const auto r = sim::autograsp(h, world, T, open);
    if (a.json) {
      json j = result_json(s, r, T);
      j["direction"] = label;
      all.push_back(j);
      continue;
    }
    std::printf("%-14s %-16s %8zu  %7.2f  %s\n", label.c_str(), sim::status_name(r.status), r.contacts.size(),
                1e3 * r.seconds, link_names(h, r.links_in_contact).c_str());
  }
  if (a.json) std::cout << all.dump(2) << "\n";
}

}  // namespace

void add_grasp_commands(CLI::App& app) {
  auto ga = std::make_shared<GraspArgs>();
  auto* grasp = app.add_subcommand("grasp", "Place the hand, approach to contact and close (GraspIt!-style autograsp)");
  grasp->add_option("--hand", ga->hand, "Hand directory (hand.yaml + URDF)")->capture_default_str();
  grasp->add_option("--object", ga->object, "Catalog name or mesh file (OFF, OBJ, PLY, STL)")->required();
  grasp->add_option("--catalog", ga->catalog, "Object catalog YAML")->capture_default_str();
  grasp->add_option("--scale-to", ga->scale_to,
                    "Scale the mesh so its largest bounding-box side is L metres and recentre it at its centre of mass");
  grasp->add_option("--approach-dir", ga->approach_dir,
                    "dx,dy,dz: palm outside the object on the ray from its centre of mass along d, approaching "
                    "toward the centre (default 1,0,0)");
  grasp->add_option("--roll", ga->roll, "Roll of the palm about the approach direction, rad")->capture_default_str();
  grasp->add_option("--spread", ga->spread, "Spread DOF value, rad (hands with a DOF named 'spread')");
  grasp->add_option("--grasp", ga->grasp_file, "Grasp YAML: palm pose in the object frame and DOF values");
  grasp->add_flag("--no-approach", ga->no_approach, "Close from the given palm pose without approaching");
  grasp->add_flag("--json", ga->json, "JSON on stdout (default: a short summary)");
  grasp->callback([ga] { run_grasp(*ga); });

  auto da = std::make_shared<DemoArgs>();
  auto* demo = app.add_subcommand("demo", "Grasp the default object from a few directions and summarise");
  demo->add_option("--hand", da->hand, "Hand directory")->capture_default_str();
  demo->add_option("--object", da->object, "Catalog name or mesh file")->capture_default_str();
  demo->add_option("--catalog", da->catalog, "Object catalog YAML")->capture_default_str();
  demo->add_flag("--json", da->json, "JSON on stdout");
  demo->callback([da] { run_demo(*da); });
}

}  // namespace tg::cli
