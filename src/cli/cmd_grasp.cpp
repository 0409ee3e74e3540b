// tactigrasp grasp | demo: place the hand, approach, close (sim::autograsp), report.
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "cli/commands.hpp"
#include "cli/grasp_options.hpp"
#include "tactigrasp/collision/world.hpp"
#include "tactigrasp/core/error.hpp"
#include "tactigrasp/core/json.hpp"
#include "tactigrasp/geometry/objects.hpp"
#include "tactigrasp/geometry/primitives.hpp"
#include "tactigrasp/hand/hand_model.hpp"
#include "tactigrasp/sim/grasp_quality.hpp"
#include "tactigrasp/quality/quality.hpp"
#include "tactigrasp/sim/autograsp.hpp"
#include "tactigrasp/sim/placement.hpp"
#include "tactigrasp/sim/tactile.hpp"

namespace tg::cli {
namespace {

using nlohmann::json;

json vec(const Vec3& v) { return json::array({v.x(), v.y(), v.z()}); }

json matrix(const Eigen::Matrix4d& M) {
  json rows = json::array();
  for (int i = 0; i < 4; ++i) rows.push_back(json::array({M(i, 0), M(i, 1), M(i, 2), M(i, 3)}));
  return rows;
}

json pose_matrix_json(const Pose& T) {
  json j = pose_json(T);
  j["matrix"] = matrix(T.matrix());
  return j;
}

json result_json(const sim::Scene& s, const sim::AutograspResult& r, const Pose& T_start) {
  const auto& h = s.hand();
  const auto& object = s.object();
  json j;
  j["status"] = sim::status_name(r.status);
  j["message"] = r.message;
  j["hand"] = h.name;
  j["object"] = {{"name", object.info.name}, {"file", object.info.file},
                 {"triangles", object.mesh.num_faces()},
                 {"center_of_mass", vec(object.mass.center_of_mass)}};
  j["frame"] = "world: the object frame (the mesh after --scale-to; object_transform maps file coordinates to it) "
               "unless --table or --pose-error placed the object at object_pose; start_palm_pose is in the "
               "object frame";
  j["object_transform"] = matrix(object.T_object_file);
  j["table"] = s.table().has_value();
  j["object_pose"] = pose_matrix_json(s.object_pose());
  j["start_palm_pose"] = pose_matrix_json(T_start);
  j["palm_pose"] = pose_matrix_json(r.T_world_palm);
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

// Soft contacts, frame, per-pad totals and Eq. 1 contacts of a reading.
json tactile_json(const hand::HandModel& h, const sim::TactileReading& t, const sim::TactileOptions& o) {
  json j;
  j["units"] = "N";
  j["force_model"] = sim::to_string(o.soft.force_model);
  j["frame"] = t.frame.forces;
  json pads = json::object();
  for (std::size_t p = 0; p < h.pads.size(); ++p) pads[h.pads[p].name] = t.frame.pad_total(h, static_cast<int>(p));
  j["pad_totals"] = pads;
  j["total"] = t.frame.total();
  j["pads_in_contact"] = t.pads_in_contact;
  json contacts = json::array();
  for (const auto& c : t.contacts) {
    const Eigen::Quaterniond& q = c.orientation;
    contacts.push_back({{"cell", c.cell}, {"pad", h.pads[c.pad].name}, {"link", h.links[c.link].name},
                        {"position", vec(c.position)}, {"orientation_xyzw", json::array({q.x(), q.y(), q.z(), q.w()})},
                        {"force", c.force}});
  }
  j["contacts"] = contacts;
  j["contacts_frame"] = "palm";
  json soft = json::array();
  for (const auto& s : t.soft_contacts)
    soft.push_back({{"link", h.links[s.contact.link].name}, {"point", vec(s.contact.point)},
                    {"normal_force", s.normal_force}, {"a", s.a}, {"b", s.b}, {"major_axis", vec(s.major_axis)},
                    {"relative_radii", json::array({s.R1, s.R2})}, {"torsion", s.torsion}});
  j["soft_contacts"] = soft;
  return j;
}

// A text picture of the pads: each pad's cells grouped in rows (cells of one row share
// their coordinate along the first cell's x axis); the palm first, then the other pads
// side by side. "." is a cell below the activation threshold.
void print_tactile(const hand::HandModel& h, const sim::TactileReading& t, const sim::TactileOptions& o) {
  auto rows_of = [&](const hand::TactilePad& pad) {
    std::vector<std::vector<int>> rows;
    const Vec3 axis = h.cells[pad.cells.front()].T_link_cell.linear().col(0);
    double last = 0;
    for (int c : pad.cells) {
      const double r = axis.dot(h.cells[c].T_link_cell.translation());
      if (rows.empty() || std::abs(r - last) > 1e-4) rows.emplace_back();
      rows.back().push_back(c);
      last = r;
    }
    return rows;
  };
  auto cell_text = [&](int c) {
    char buf[16];
    const double f = t.frame.forces[c];
    if (f > o.activation_threshold) std::snprintf(buf, sizeof buf, "%6.2f", f);
    else std::snprintf(buf, sizeof buf, "%6s", ".");
    return std::string(buf);
  };
  std::printf("  tactile (N, %s forces): %d pads in contact, total %.2f N\n", sim::to_string(o.soft.force_model),
              t.pads_in_contact, t.frame.total());
  std::vector<std::vector<std::vector<int>>> blocks;
  std::vector<std::string> names;
  for (const auto& pad : h.pads) {
    if (pad.cells.empty()) continue;
    blocks.push_back(rows_of(pad));
    names.push_back(pad.name);
  }
  std::vector<std::size_t> width(blocks.size(), 0);
  for (std::size_t b = 0; b < blocks.size(); ++b)
    for (const auto& row : blocks[b]) width[b] = std::max(width[b], 6 * row.size());
  // Block 0 (the palm) alone, the rest side by side; rows centred in their block.
  auto print_group = [&](std::size_t first, std::size_t last) {
    std::string header = "   ";
    std::size_t rows = 0;
    for (std::size_t b = first; b < last; ++b) {
      header += names[b] + std::string(width[b] + 3 - std::min(width[b] + 3, names[b].size()), ' ');
      rows = std::max(rows, blocks[b].size());
    }
    std::printf("%s\n", header.c_str());
    for (std::size_t r = 0; r < rows; ++r) {
      std::string line = "   ";
      for (std::size_t b = first; b < last; ++b) {
        std::string cells;
        if (r < blocks[b].size())
          for (int c : blocks[b][r]) cells += cell_text(c);
        const std::size_t pad_left = (width[b] - cells.size()) / 2;
        line += std::string(pad_left, ' ') + cells + std::string(width[b] - cells.size() - pad_left + 3, ' ');
      }
      std::printf("%s\n", line.c_str());
    }
  };
  if (blocks.empty()) return;
  print_group(0, 1);
  if (blocks.size() > 1) print_group(1, blocks.size());
}

std::string link_names(const hand::HandModel& h, const std::vector<int>& links) {
  std::string out;
  for (int l : links) out += (out.empty() ? "" : ", ") + h.links[l].name;
  return out.empty() ? "-" : out;
}

struct GraspCommandArgs {
  GraspArgs grasp;
  std::string force_model = sim::to_string(sim::SoftContactOptions{}.force_model);
  bool json = false;
};

void run_grasp(const GraspCommandArgs& args) {
  const GraspRun e = execute_grasp(args.grasp);
  const sim::Scene& s = e.scene;
  const auto& h = s.hand();
  const auto& r = e.result;
  sim::TactileOptions topt;
  topt.soft.force_model = sim::normal_force_model_from_string(args.force_model);
  const sim::TactileSensor sensor(h, topt);
  const geometry::SurfaceIndex index(s.mesh(), topt.soft.fit.radius);
  const sim::TactileReading tactile = sim::read_tactile(sensor, index, s.object_pose(), r);
  if (args.json) {
    json j = result_json(s, r, e.T_start);
    j["tactile"] = tactile_json(h, tactile, topt);
    std::cout << j.dump(2) << "\n";
    return;
  }
  std::printf("%s on %s (%zu triangles): %s - %s\n", h.name.c_str(), s.object().info.name.c_str(),
              s.mesh().num_faces(), sim::status_name(r.status), r.message.c_str());
  std::printf("  links in contact: %s\n  contacts: %zu, approach %.1f mm, %d steps, %.2f ms\n",
              link_names(h, r.links_in_contact).c_str(), r.contacts.size(), 1e3 * r.approach_travel, r.steps,
              1e3 * r.seconds);
  for (int d = 0; d < h.num_dofs(); ++d) std::printf("  %s = %.4f\n", h.dofs[d].name.c_str(), r.state.dofs[d]);
  print_tactile(h, tactile, topt);
}

struct DemoArgs {
  std::string hand = kDefaultHand.path();
  std::string object = "snapple_bottle";
  std::string catalog = kDefaultCatalog.path();
  bool json = false;
};

void run_demo(const DemoArgs& a) {
  const hand::HandModel h = hand::HandModel::load(a.hand);
  sim::GraspRequest request;
  request.object = a.object;
  request.catalog = a.catalog;
  sim::Scene s = sim::request_scene(h, request);
  print_warnings(s.object());
  const auto& object = s.object();
  const Vec3 com = object.mass.center_of_mass;
  const std::vector<std::pair<std::string, Vec3>> directions = {
      {"side +x", Vec3::UnitX()},         {"side +y", Vec3::UnitY()},  {"side -x", -Vec3::UnitX()},
      {"diagonal +x+y", Vec3(1, 1, 0)},   {"top +z", Vec3::UnitZ()},   {"oblique +x+z", Vec3(1, 0, 1)}};
  const hand::HandState open = h.state_from_dofs(h.default_dofs());
  // Quality as the paper labels grasps: point contacts, the object's friction, L1 GWS.
  quality::Contact prototype;
  prototype.mu = object.info.friction;
  const quality::WrenchOptions wrench_options = sim::object_wrench_options(object.mesh, com);
  json all = json::array();
  if (!a.json) {
    std::printf("tactigrasp demo: %s grasps %s (%zu triangles) from %zu directions\n", h.name.c_str(),
                object.info.name.c_str(), object.mesh.num_faces(), directions.size());
    std::printf("quality: L1 GWS, point contacts, mu %.2f; stable (Eq. 9) iff epsilon > 0.07 and volume > 0.1\n\n",
                prototype.mu);
    std::printf("%-14s %-8s %8s %8s %8s %7s  %s\n", "direction", "status", "contacts", "epsilon", "volume",
                "time ms", "links in contact");
  }
  for (const auto& [label, d] : directions) {
    const Pose T = sim::palm_pose_from_direction(h, open, object.mesh, com, d, 0.0);
    const auto r = sim::autograsp(h, s.world(), T, open);
    const auto q = quality::evaluate(sim::quality_contacts(r.contacts, Pose::Identity(), prototype), wrench_options);
    if (a.json) {
      json j = result_json(s, r, T);
      j["direction"] = label;
      j["epsilon"] = q.epsilon;
      j["volume"] = q.volume;
      j["quality_status"] = quality::to_string(q.status);
      all.push_back(j);
      continue;
    }
    std::printf("%-14s %-8s %8zu %8.3f %8.3f %7.2f  %s\n", label.c_str(), sim::status_name(r.status), r.contacts.size(),
                q.epsilon, q.volume, 1e3 * r.seconds, link_names(h, r.links_in_contact).c_str());
  }
  if (a.json) std::cout << all.dump(2) << "\n";
}

}  // namespace

void add_grasp_commands(CLI::App& app) {
  auto ga = std::make_shared<GraspCommandArgs>();
  auto* grasp = app.add_subcommand("grasp", "Place the hand, approach to contact and close (GraspIt!-style autograsp)");
  add_grasp_options(*grasp, ga->grasp);
  grasp->add_option("--force-model", ga->force_model,
                    "Normal force of each contact for the tactile frame: joint_torque (closing torques balanced "
                    "through the contacts) or fixed (10 N per contact, the paper's implementation)")
      ->check(CLI::IsMember({"joint_torque", "fixed"}))
      ->capture_default_str();
  grasp->add_flag("--json", ga->json, "JSON on stdout (default: a short summary and the tactile pads)");
  grasp->callback([ga] { run_grasp(*ga); });

  auto da = std::make_shared<DemoArgs>();
  auto* demo = app.add_subcommand("demo", "Grasp the default object from a few directions and summarise");
  demo->add_option("--hand", da->hand, "Hand directory")->default_str(kDefaultHand.shown());
  demo->add_option("--object", da->object, "Catalog name or mesh file")->capture_default_str();
  demo->add_option("--catalog", da->catalog, "Object catalog YAML")->default_str(kDefaultCatalog.shown());
  demo->add_flag("--json", da->json, "JSON on stdout");
  demo->callback([da] { run_demo(*da); });
}

}  // namespace tg::cli
