#include "tactigrasp/physics/lift_yaml.hpp"

#include <cmath>
#include <functional>
#include <map>

namespace tg::physics {
namespace {

using Setter = std::function<void(LiftOptions&, const YamlNode&)>;

Setter real(double LiftOptions::*field, double unit = 1.0) {
  return [field, unit](LiftOptions& o, const YamlNode& v) { o.*field = v.as_finite() * unit; };
}
Setter integer(int LiftOptions::*field) {
  return [field](LiftOptions& o, const YamlNode& v) { o.*field = v.as<int>("an integer"); };
}
Setter flag(bool LiftOptions::*field) {
  return [field](LiftOptions& o, const YamlNode& v) { o.*field = v.as<bool>(); };
}

const std::map<std::string, Setter>& setters() {
  static const std::map<std::string, Setter> s = {
      {"mu", real(&LiftOptions::mu)},
      {"table_mu", real(&LiftOptions::table_mu)},
      {"contact_stiffness", real(&LiftOptions::contact_stiffness)},
      {"contact_damping", real(&LiftOptions::contact_damping)},
      {"torsion", real(&LiftOptions::torsion)},
      {"link_contact_buffer", integer(&LiftOptions::link_contact_buffer)},
      {"link_contacts", integer(&LiftOptions::link_contacts)},
      {"table_contacts", integer(&LiftOptions::table_contacts)},
      {"table_contact_buffer", integer(&LiftOptions::table_contact_buffer)},
      {"time_step", real(&LiftOptions::time_step)},
      {"iterations", integer(&LiftOptions::iterations)},
      {"exact_solver", flag(&LiftOptions::exact_solver)},
      {"erp", real(&LiftOptions::erp)},
      {"cfm", real(&LiftOptions::cfm)},
      {"surface_layer", real(&LiftOptions::surface_layer)},
      {"gravity", real(&LiftOptions::gravity)},
      {"table_height", real(&LiftOptions::table_height)},
      {"table", flag(&LiftOptions::table)},
      {"squeeze_torque", real(&LiftOptions::squeeze_torque)},
      {"squeeze_force", real(&LiftOptions::squeeze_force)},
      {"squeeze_speed", real(&LiftOptions::squeeze_speed)},
      {"hold_torque", real(&LiftOptions::hold_torque)},
      {"coupling_factor", real(&LiftOptions::coupling_factor)},
      {"servo_time", real(&LiftOptions::servo_time)},
      {"non_backdrivable", flag(&LiftOptions::non_backdrivable)},
      {"ratchet_backlash", real(&LiftOptions::ratchet_backlash)},
      {"ratchet_backlash_prismatic", real(&LiftOptions::ratchet_backlash_prismatic)},
      {"worm_lock", flag(&LiftOptions::worm_lock)},
      {"lock_stiffness", real(&LiftOptions::lock_stiffness)},
      {"lock_damping", real(&LiftOptions::lock_damping)},
      {"lock_stiffness_prismatic", real(&LiftOptions::lock_stiffness_prismatic)},
      {"lock_damping_prismatic", real(&LiftOptions::lock_damping_prismatic)},
      {"link_density", real(&LiftOptions::link_density)},
      {"settle_time", real(&LiftOptions::settle_time)},
      {"squeeze_time", real(&LiftOptions::squeeze_time)},
      {"lift_height", real(&LiftOptions::lift_height)},
      {"lift_time", real(&LiftOptions::lift_time)},
      {"shake_deg", real(&LiftOptions::shake_angle, M_PI / 180.0)},
      {"shake_time", real(&LiftOptions::shake_time)},
      {"shake_cycles", integer(&LiftOptions::shake_cycles)},
      {"hold_time", real(&LiftOptions::hold_time)},
      {"slip_mm", real(&LiftOptions::slip_distance, 1e-3)},
      {"slip_deg", real(&LiftOptions::slip_angle, M_PI / 180.0)},
      {"drop_fraction", real(&LiftOptions::drop_fraction)},
      {"max_speed", real(&LiftOptions::max_speed)},
  };
  return s;
}

}  // namespace

bool is_lift_option(const std::string& key) { return setters().count(key) > 0; }

void set_lift_option(LiftOptions& options, const std::string& key, const YamlNode& value) {
  const auto it = setters().find(key);
  if (it == setters().end()) {
    std::string keys;
    for (const auto& [k, s] : setters()) keys += (keys.empty() ? "" : ", ") + k;
    value.fail("unknown lift option '" + key + "' (valid: " + keys + ")");
  }
  it->second(options, value);
}

void read_lift_options(const YamlNode& node, LiftOptions& options) {
  if (!node.is_map()) node.fail("expected a map of lift options");
  for (const auto& k : node.keys()) set_lift_option(options, k, node[k]);
}

}  // namespace tg::physics
