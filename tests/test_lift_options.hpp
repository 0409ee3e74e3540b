#pragma once
// A short lift protocol for tests: the same phases as the default, a fraction of the time.
#include "tactigrasp/physics/lift_test.hpp"

namespace tg::test {

inline physics::LiftOptions quick_lift() {
  physics::LiftOptions o;
  o.settle_time = 0.05;
  o.squeeze_time = 0.2;
  o.lift_height = 0.05;
  o.lift_time = 0.3;
  o.shake_time = 0.5;
  o.hold_time = 0.1;
  return o;
}

}  // namespace tg::test
