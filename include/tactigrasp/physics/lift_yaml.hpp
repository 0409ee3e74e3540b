#pragma once
// YAML form of lift-test options, one parser for every file that sets them: the `options:`
// and per-run keys of lift-batch specs and the `lift:` block of run problems. Keys are the
// LiftOptions field names, except three in people's units: shake_deg, slip_mm, slip_deg.
#include <string>

#include "tactigrasp/core/yaml.hpp"
#include "tactigrasp/physics/lift_test.hpp"

namespace tg::physics {

/// True if `key` names a lift option.
bool is_lift_option(const std::string& key);
/// Sets one option from `value`; an unknown key or a value of the wrong type fails with the
/// file, line and the list of valid keys. Ranges are checked by LiftOptions::validate.
void set_lift_option(LiftOptions& options, const std::string& key, const YamlNode& value);
/// Every key of the map `node` (a map is required).
void read_lift_options(const YamlNode& node, LiftOptions& options);

}  // namespace tg::physics
