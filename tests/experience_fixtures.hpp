#pragma once
// A small experience space on the box for tests (experience and pipeline): one stable
// grasp, 3 x positions (0, +-10 mm) x 3 thetas (0, +-5 deg) x the default spreads.
#include "tactigrasp/core/units.hpp"
#include "tactigrasp/experience/database.hpp"

namespace tg::test {

inline experience::ExperienceSpec small_box_spec() {
  experience::ExperienceSpec s;
  s.objects = {"box"};
  s.evaluations = 300;
  s.starts = 1;
  s.space.x = {-0.01, 0.01, 0.01};
  s.space.y = {0, 0, 0};
  s.space.theta = {-deg_to_rad(5), deg_to_rad(5), deg_to_rad(5)};
  return s;
}

}  // namespace tg::test
