#pragma once
// The one description of the lift-test options (core/schema.hpp): the `options:` and
// per-run keys of lift-batch specs, the `lift:` block of run problems, `--set lift.KEY=V`,
// the options in lift JSON and docs/reference/lift-options.md all come from it. Keys are
// the LiftOptions field names, except three in people's units: shake_deg, slip_mm,
// slip_deg.
#include "tactigrasp/core/schema.hpp"
#include "tactigrasp/physics/lift_test.hpp"

namespace tg::physics {

const Schema<LiftOptions>& lift_options_schema();

}  // namespace tg::physics
