#pragma once
// JSON form of lift-test options and results (CLI output, isolated runs). Options: every
// key of lift_options_schema() plus shake_angle, slip_distance, slip_angle in SI and
// shake_angle_deg. Results: lengths in metres and angles in radians as in the structs,
// plus *_mm / *_deg copies for people.
#include <nlohmann/json.hpp>

#include "tactigrasp/physics/lift_test.hpp"

namespace tg::physics {

nlohmann::json to_json(const LiftOptions& options);
/// The trace is included only with `with_trace` (it can be long; --record writes CSV).
nlohmann::json to_json(const LiftResult& result, bool with_trace = false);
/// Inverse of to_json(result, true); throws tg::Error on a malformed document.
LiftResult lift_result_from_json(const nlohmann::json& j);
/// {tests, statuses: {ok, unstable_simulation, ode_error, crashed}, dropped}.
nlohmann::json to_json(const LiftTally& tally);

}  // namespace tg::physics
