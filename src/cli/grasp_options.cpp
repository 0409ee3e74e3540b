#include "cli/grasp_options.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "tactigrasp/core/error.hpp"
#include "tactigrasp/core/units.hpp"
#include "tactigrasp/sim/grasp_request.hpp"

namespace tg::cli {

std::string hand_of(const experience::ExperienceSpec& s) { return s.hand.empty() ? kDefaultHand.path() : s.hand; }
std::string catalog_of(const experience::ExperienceSpec& s) {
  return s.catalog.empty() ? kDefaultCatalog.path() : s.catalog;
}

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

void print_warnings(const geometry::ResolvedObject& object) {
  for (const auto& w : object.warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
}

void add_grasp_options(CLI::App& cmd, GraspArgs& a) {
  cmd.add_option("--hand", a.hand, "Hand directory (hand.yaml + URDF)")->default_str(kDefaultHand.shown());
  cmd.add_option("--object", a.object, "Catalog name or mesh file (OFF, OBJ, PLY, STL)")->required();
  cmd.add_option("--catalog", a.catalog, "Object catalog YAML")->default_str(kDefaultCatalog.shown());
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
  cmd.add_flag("--table,!--no-table", a.table,
               "Stand the object on a table (z = 0), which also blocks the hand; --no-table: free space, the world "
               "is the object frame")
      ->capture_default_str();
  cmd.add_option("--pose-error", a.pose_error,
                 "x y theta: move the object by (x, y) metres and turn it theta degrees about the vertical through "
                 "its centre of mass after the grasp was placed (the paper's pose error)")
      ->expected(3);
}

sim::GraspRequest to_request(const GraspArgs& a) {
  sim::GraspRequest r;
  r.object = a.object;
  r.catalog = a.catalog;
  r.scale_to = a.scale_to;
  r.on_table = a.table;
  if (!a.pose_error.empty()) {
    r.pose_error.x = a.pose_error[0];
    r.pose_error.y = a.pose_error[1];
    r.pose_error.theta = deg_to_rad(a.pose_error[2]);
  }
  r.grasp = a.grasp_file;
  if (!a.approach_dir.empty()) r.approach_dir = parse_vec3(a.approach_dir, "--approach-dir");
  r.roll = a.roll;
  r.spread = a.spread;
  r.approach = !a.no_approach;
  return r;
}

sim::GraspSpec start_grasp(const GraspArgs& a, const sim::Scene& scene) {
  return sim::request_start(to_request(a), scene);
}

sim::Scene grasp_scene(const GraspArgs& a, const hand::HandModel& hand) {
  sim::Scene scene = sim::request_scene(hand, to_request(a));
  print_warnings(scene.object());
  return scene;
}

GraspRun execute_grasp(const GraspArgs& a) {
  const sim::GraspRequest request = to_request(a);
  request.validate();
  auto hand = std::make_unique<const hand::HandModel>(hand::HandModel::load(a.hand));
  sim::Scene scene = sim::request_scene(*hand, request);
  print_warnings(scene.object());
  const sim::GraspSpec g = sim::request_start(request, scene);
  sim::AutograspOptions opt;
  opt.approach = request.approach;
  sim::AutograspResult result = sim::execute_grasp(scene, g, opt);
  return {std::move(hand), std::move(scene), g.T_object_palm, std::move(result)};
}

}  // namespace tg::cli
