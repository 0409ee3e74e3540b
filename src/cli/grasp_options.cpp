#include "cli/grasp_options.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "tactigrasp/collision/world.hpp"
#include "tactigrasp/core/error.hpp"
#include "tactigrasp/sim/placement.hpp"
#include "tactigrasp/sim/pose_error.hpp"

namespace tg::cli {

const std::string kDefaultHand = std::string(TG_SOURCE_DIR) + "/models/hands/barrett_bh8_280";
const std::string kDefaultCatalog = std::string(TG_SOURCE_DIR) + "/models/objects/objects.yaml";
const std::string kDefaultStabilityModel = std::string(TG_SOURCE_DIR) + "/models/stability";

namespace {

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

}  // namespace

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

void add_grasp_options(CLI::App& cmd, GraspArgs& a) {
  cmd.add_option("--hand", a.hand, "Hand directory (hand.yaml + URDF)")->capture_default_str();
  cmd.add_option("--object", a.object, "Catalog name or mesh file (OFF, OBJ, PLY, STL)")->required();
  cmd.add_option("--catalog", a.catalog, "Object catalog YAML")->capture_default_str();
  cmd.add_option("--scale-to", a.scale_to,
                 "Scale the mesh so its largest bounding-box side is L metres and recentre it at its centre of mass");
  cmd.add_option("--approach-dir", a.approach_dir,
                 "dx,dy,dz: palm outside the object on the ray from its centre of mass along d, approaching "
                 "toward the centre (default 1,0,0)");
  cmd.add_option("--roll", a.roll, "Roll of the palm about the approach direction, rad")->capture_default_str();
  cmd.add_option_function<double>(
      "--spread", [&a](double v) { a.spread = v; }, "Value of the hand's DOF of role spread, rad");
  cmd.add_option("--grasp", a.grasp_file, "Grasp YAML: palm pose in the object frame and DOF values");
  cmd.add_flag("--no-approach", a.no_approach, "Close from the given palm pose without approaching");
}

sim::GraspSpec start_grasp(const GraspArgs& a, const Scene& scene) {
  if (!a.grasp_file.empty() && !a.approach_dir.empty())
    throw Error("--grasp and --approach-dir both give the palm pose; use one");
  const auto& h = scene.hand;
  const auto& obj = scene.object;
  sim::GraspSpec g;
  g.dofs = h.default_dofs();
  if (!a.grasp_file.empty()) g = sim::load_grasp_file(a.grasp_file, h);
  if (a.spread) {
    const int d = h.dof_index(hand::DofRole::spread);
    if (!(*a.spread >= h.dofs[d].lower && *a.spread <= h.dofs[d].upper))
      throw Error("--spread: " + std::to_string(*a.spread) + " is outside [" + std::to_string(h.dofs[d].lower) + ", " +
                  std::to_string(h.dofs[d].upper) + "]");
    g.dofs[d] = *a.spread;
  }
  const hand::HandState start = h.state_from_dofs(g.dofs);
  if (a.grasp_file.empty()) {
    const Vec3 dir = a.approach_dir.empty() ? Vec3::UnitX() : parse_vec3(a.approach_dir, "--approach-dir");
    g.T_object_palm = sim::palm_pose_from_direction(h, start, obj.mesh, obj.mass.center_of_mass, dir, a.roll);
  }
  return g;
}

GraspRun execute_grasp(const GraspArgs& a, bool on_table) {
  if (!(a.scale_to >= 0) || !std::isfinite(a.scale_to)) throw Error("--scale-to: expected a length >= 0 in metres");
  GraspRun e{load_scene(a.hand, a.object, a.catalog, a.scale_to), Pose::Identity(), Pose::Identity(), {}};
  const auto& h = e.scene.hand;
  const sim::GraspSpec g = start_grasp(a, e.scene);
  e.T_start = g.T_object_palm;

  collision::World world(h, e.scene.object.mesh);
  if (on_table) {
    e.T_world_object = sim::table_top_pose(e.scene.object.mesh);
    world.set_object_pose(e.T_world_object);
    world.set_table(Vec3::UnitZ(), 0.0);
  }
  sim::AutograspOptions opt;
  opt.approach = !a.no_approach;
  e.result = sim::autograsp(h, world, e.T_world_object * g.T_object_palm, h.state_from_dofs(g.dofs), opt);
  return e;
}

}  // namespace tg::cli
