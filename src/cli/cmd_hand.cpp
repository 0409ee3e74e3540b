// tactigrasp hand info|fk: inspect a hand model (links, joints, DOFs, pads) and its
// forward kinematics in the palm frame, in metres and radians.
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cli/commands.hpp"
#include "tactigrasp/core/error.hpp"
#include "tactigrasp/hand/hand_model.hpp"

namespace tg::cli {
namespace {

using nlohmann::json;
using tg::hand::HandModel;

json vec(const Eigen::VectorXd& v) { return json(std::vector<double>(v.data(), v.data() + v.size())); }

json matrix(const Pose& T) {
  json rows = json::array();
  for (const auto& r : to_matrix_rows(T)) rows.push_back(json(std::vector<double>(r.begin(), r.end())));
  return rows;
}

const char* shape_type(hand::Shape::Type t) {
  switch (t) {
    case hand::Shape::Type::box: return "box";
    case hand::Shape::Type::cylinder: return "cylinder";
    case hand::Shape::Type::sphere: return "sphere";
    case hand::Shape::Type::mesh: return "mesh";
  }
  return "?";
}

/// --dofs "v0,v1,...": exactly num_dofs numbers within the DOF limits. Out-of-limit values
/// are an error rather than clamped, so what is printed is always what was asked for.
Eigen::VectorXd parse_dofs(const HandModel& h, const std::string& text) {
  std::vector<std::string> parts;
  std::stringstream ss(text);
  for (std::string p; std::getline(ss, p, ',');) parts.push_back(p);
  if (!text.empty() && text.back() == ',') parts.emplace_back();
  std::string names;
  for (const auto& d : h.dofs) names += (names.empty() ? "" : ",") + d.name;
  if (static_cast<int>(parts.size()) != h.num_dofs())
    throw Error("--dofs: expected " + std::to_string(h.num_dofs()) + " comma-separated values (" + names +
                "), got " + std::to_string(parts.size()));
  Eigen::VectorXd v(h.num_dofs());
  for (int i = 0; i < h.num_dofs(); ++i) {
    const auto& d = h.dofs[i];
    std::size_t used = 0;
    double x = 0;
    try {
      x = std::stod(parts[i], &used);
    } catch (const std::exception&) {
      used = 0;
    }
    while (used < parts[i].size() && std::isspace(static_cast<unsigned char>(parts[i][used]))) ++used;
    if (used == 0 || used != parts[i].size() || !std::isfinite(x))
      throw Error("--dofs: value " + std::to_string(i + 1) + " (" + d.name + ") '" + parts[i] + "' is not a number");
    v[i] = x;
  }
  if (const std::string problem = h.dof_values_problem(v); !problem.empty()) throw Error("--dofs: " + problem);
  return v;
}

json info_json(const HandModel& h) {
  json j;
  j["name"] = h.name;
  j["urdf"] = h.urdf_file;
  j["yaml"] = h.yaml_file;
  j["approach_direction"] = vec(h.approach_direction);
  j["counts"] = {{"links", h.links.size()},   {"joints", h.joints.size()},
                 {"dofs", h.dofs.size()},     {"tactile_pads", h.pads.size()},
                 {"tactile_cells", h.cells.size()}, {"virtual_contacts", h.virtual_contacts.size()}};
  for (const auto& l : h.links) {
    json shapes = json::array();
    for (const auto& s : l.collision) {
      json js{{"type", shape_type(s.type)}, {"T_link_shape", matrix(s.T_link_shape)}};
      if (s.type == hand::Shape::Type::box) js["size"] = vec(s.box_size);
      if (s.type != hand::Shape::Type::box) js["radius"] = s.radius;
      if (s.type == hand::Shape::Type::cylinder) js["length"] = s.length;
      shapes.push_back(js);
    }
    j["links"].push_back({{"name", l.name},
                          {"parent_joint", l.parent_joint < 0 ? json() : json(h.joints[l.parent_joint].name)},
                          {"mass", l.mass},
                          {"collision", shapes}});
  }
  for (const auto& jt : h.joints)
    j["joints"].push_back({{"name", jt.name},
                           {"type", jt.type == hand::Joint::Type::revolute ? "revolute" : "prismatic"},
                           {"parent", h.links[jt.parent_link].name},
                           {"child", h.links[jt.child_link].name},
                           {"T_parent_joint", matrix(jt.T_parent_joint)},
                           {"axis", vec(jt.axis)},
                           {"lower", jt.lower},
                           {"upper", jt.upper},
                           {"dof", h.dofs[jt.dof].name},
                           {"ratio", jt.ratio},
                           {"offset", jt.offset}});
  for (const auto& d : h.dofs) {
    json joints = json::array();
    for (int k : d.joints) joints.push_back(h.joints[k].name);
    j["dofs"].push_back({{"name", d.name},
                         {"joints", joints},
                         {"lower", d.lower},
                         {"upper", d.upper},
                         {"role", hand::to_string(d.role)},
                         {"closes", d.closes()},
                         {"breakaway_torque", d.breakaway_torque},
                         {"default", d.default_value}});
  }
  json dirs = json::array();
  for (int r = 0; r < h.eigengrasps.num_eigengrasps(); ++r) dirs.push_back(vec(h.eigengrasps.directions.row(r).transpose()));
  j["eigengrasps"] = {{"origin", vec(h.eigengrasps.origin)},
                      {"directions", dirs},
                      {"amplitude_range", {h.eigengrasps.amplitude_min, h.eigengrasps.amplitude_max}}};
  j["tactile_pads"] = json::array();
  for (const auto& p : h.pads)
    j["tactile_pads"].push_back({{"name", p.name},
                                 {"link", h.links[p.link].name},
                                 {"cells", p.cells.size()},
                                 {"first_cell", p.cells.front()},
                                 {"last_cell", p.cells.back()}});
  json fingertips = json::array();
  for (int l : h.fingertip_links()) fingertips.push_back(h.links[l].name);
  j["fingertip_links"] = fingertips;
  return j;
}

void print_info_text(const HandModel& h) {
  std::printf("hand %s: %zu links, %zu joints, %d DOFs, %zu tactile cells in %zu pads, %zu virtual contacts\n",
              h.name.c_str(), h.links.size(), h.joints.size(), h.num_dofs(), h.cells.size(), h.pads.size(),
              h.virtual_contacts.size());
  std::printf("DOFs:\n");
  for (const auto& d : h.dofs) {
    std::string joints;
    for (int k : d.joints) joints += (joints.empty() ? "" : ", ") + h.joints[k].name;
    char breakaway[48] = "";
    if (d.breakaway_torque > 0) std::snprintf(breakaway, sizeof breakaway, "  breakaway %g N.m", d.breakaway_torque);
    std::printf("  %-8s [%g, %g]  %s%s  joints: %s\n", d.name.c_str(), d.lower, d.upper, hand::to_string(d.role),
                breakaway, joints.c_str());
  }
  std::printf("joints:\n");
  for (const auto& jt : h.joints)
    std::printf("  %-18s %-9s %s -> %s  [%g, %g]  q = %g * %s + %g\n", jt.name.c_str(),
                jt.type == hand::Joint::Type::revolute ? "revolute" : "prismatic", h.links[jt.parent_link].name.c_str(),
                h.links[jt.child_link].name.c_str(), jt.lower, jt.upper, jt.ratio, h.dofs[jt.dof].name.c_str(),
                jt.offset);
  std::printf("links:\n");
  for (const auto& l : h.links) std::printf("  %-12s %.4f kg, %zu shapes\n", l.name.c_str(), l.mass, l.collision.size());
  std::printf("tactile pads:\n");
  for (const auto& p : h.pads)
    std::printf("  %-6s on %-12s cells %d-%d\n", p.name.c_str(), h.links[p.link].name.c_str(), p.cells.front(),
                p.cells.back());
}

json fk_json(const HandModel& h, const Eigen::VectorXd& dofs) {
  const Eigen::VectorXd q = h.joint_values(h.state_from_dofs(dofs));
  const auto k = h.forward_kinematics(q);
  json j;
  j["hand"] = h.name;
  j["frame"] = "palm";
  j["units"] = "metres, radians";
  for (int d = 0; d < h.num_dofs(); ++d) j["dofs"].push_back({{"name", h.dofs[d].name}, {"value", dofs[d]}});
  for (int i = 0; i < h.num_joints(); ++i) {
    const auto& jt = h.joints[i];
    j["joints"].push_back({{"name", jt.name},
                           {"value", q[i]},
                           {"axis_origin", vec(k.T_palm_joint[i].translation())},
                           {"axis_direction", vec(k.T_palm_joint[i].linear() * jt.axis)}});
  }
  for (std::size_t l = 0; l < h.links.size(); ++l)
    j["links"].push_back({{"name", h.links[l].name}, {"T_palm_link", matrix(k.T_palm_link[l])}});
  j["tactile_cells"] = json::array();
  for (const auto& c : h.cells) {
    const Pose T = h.cell_pose(k, c.index);
    j["tactile_cells"].push_back({{"index", c.index},
                                  {"pad", h.pads[c.pad].name},
                                  {"centre", vec(T.translation())},
                                  {"normal", vec(T.linear().col(2))}});
  }
  j["virtual_contacts"] = json::array();
  for (const auto& vc : h.virtual_contacts)
    j["virtual_contacts"].push_back({{"link", h.links[vc.link].name},
                                     {"point", vec(k.T_palm_link[vc.link] * vc.point)},
                                     {"normal", vec(k.T_palm_link[vc.link].linear() * vc.normal)}});
  return j;
}

void print_fk_text(const HandModel& h, const json& j) {
  std::printf("hand %s, palm frame, metres and radians\n", h.name.c_str());
  for (const auto& jt : j["joints"]) {
    const auto& o = jt["axis_origin"];
    const auto& d = jt["axis_direction"];
    std::printf("  %-18s q = %8.4f  axis through (%8.4f, %8.4f, %8.4f) along (%6.3f, %6.3f, %6.3f)\n",
                jt["name"].get<std::string>().c_str(), jt["value"].get<double>(), o[0].get<double>(),
                o[1].get<double>(), o[2].get<double>(), d[0].get<double>(), d[1].get<double>(), d[2].get<double>());
  }
  std::printf("(--json adds every link's T_palm_link and every tactile cell)\n");
}

}  // namespace

void add_hand_commands(CLI::App& app) {
  auto* hand = app.add_subcommand("hand", "Inspect a hand model: structure and forward kinematics");
  hand->require_subcommand(1);

  struct Opts {
    std::string dir;
    std::string dofs;
    bool json = false;
  };
  auto opts = std::make_shared<Opts>();

  auto* info = hand->add_subcommand("info", "Links, joints, DOFs and limits, tactile pads, counts");
  info->add_option("--hand", opts->dir, "hand directory (hand.yaml + URDF), e.g. models/hands/barrett_bh8_280")
      ->required();
  info->add_flag("--json", opts->json, "print JSON instead of text");
  info->callback([opts] {
    const HandModel h = HandModel::load(opts->dir);
    if (opts->json)
      std::cout << info_json(h).dump(2) << "\n";
    else
      print_info_text(h);
  });

  auto* fk = hand->add_subcommand("fk", "Forward kinematics in the palm frame: joints, links, tactile cells");
  fk->add_option("--hand", opts->dir, "hand directory (hand.yaml + URDF)")->required();
  fk->add_option("--dofs", opts->dofs,
                 "DOF values, comma-separated in the hand's DOF order (Barrett: spread,f1,f2,f3 in rad); "
                 "default: the hand's defaults; out-of-limit values are an error");
  fk->add_flag("--json", opts->json, "print JSON (joints, T_palm_link of every link, every tactile cell)");
  fk->callback([opts] {
    const HandModel h = HandModel::load(opts->dir);
    const Eigen::VectorXd dofs = opts->dofs.empty() ? h.default_dofs() : parse_dofs(h, opts->dofs);
    const json j = fk_json(h, dofs);
    if (opts->json)
      std::cout << j.dump(2) << "\n";
    else
      print_fk_text(h, j);
  });
}

}  // namespace tg::cli
