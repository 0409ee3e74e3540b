#pragma once
// A small experience space on the box for tests (experience, pipeline, experiments): one
// stable grasp, 3 x positions (0, +-10 mm) x 3 thetas (0, +-5 deg) x the default spreads.
#include <string>

#include "tactigrasp/core/units.hpp"
#include "tactigrasp/experience/database.hpp"
#include "tactigrasp/experiments/experience_builder.hpp"
#include "test_files.hpp"
#include "test_models.hpp"

namespace tg::test {

inline experience::ExperienceSpec small_box_spec() {
  experience::ExperienceSpec s;
  s.objects = {"box"};
  s.max_evaluations = 300;
  s.starts = 1;
  s.space.x = {-0.01, 0.01, 0.01};
  s.space.y = {0, 0, 0};
  s.space.theta = {-deg_to_rad(5), deg_to_rad(5), deg_to_rad(5)};
  return s;
}

inline const std::string& catalog() {
  static const std::string c = std::string(TG_SOURCE_DIR) + "/models/objects/objects.yaml";
  return c;
}

/// The small box space without spread changes (9 grasps), built once per test process
/// into the scratch folder of `suite`.
inline const experience::ExperienceData& small_box_data(const std::string& suite) {
  static const experience::ExperienceData d = [&] {
    experience::ExperienceSpec s = small_box_spec();
    s.space.spread = {0, 0, 0};
    experiments::BuildOptions bo;
    bo.progress = false;
    const std::string p = temp_file(suite, "box.sqlite");
    experiments::build_experience(s, barrett(), catalog(), p, bo);
    return experience::load_experience(p);
  }();
  return d;
}

}  // namespace tg::test
