// The YAML form of lift options (lift-batch specs, run problems' lift: block): units,
// errors naming the file and the key, and every option of the JSON form settable.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <set>

#include "test_files.hpp"
#include "tactigrasp/core/error.hpp"
#include "tactigrasp/physics/lift_json.hpp"
#include "tactigrasp/physics/lift_yaml.hpp"

namespace tg::physics {
namespace {

YamlNode write_and_load(const std::string& name, const std::string& text) {
  const std::string path = test::temp_file("lift_yaml", name);
  std::ofstream(path) << text;
  return load_yaml_file(path);
}

TEST(LiftYaml, SetsFieldsInTheirUnits) {
  LiftOptions o;
  read_lift_options(write_and_load("ok.yaml", "{shake_deg: 30, slip_mm: 3, slip_deg: 4, link_contacts: 3, "
                                              "worm_lock: true, exact_solver: true, mu: 0.7}\n"),
                    o);
  EXPECT_NEAR(o.shake_angle, M_PI / 6, 1e-12);
  EXPECT_NEAR(o.slip_distance, 3e-3, 1e-15);
  EXPECT_NEAR(o.slip_angle, 4 * M_PI / 180, 1e-12);
  EXPECT_EQ(o.link_contacts, 3);
  EXPECT_TRUE(o.worm_lock);
  EXPECT_TRUE(o.exact_solver);
  EXPECT_DOUBLE_EQ(o.mu, 0.7);
  EXPECT_FALSE(o.non_backdrivable);  // untouched fields keep their defaults
}

TEST(LiftYaml, ErrorsNameTheFileAndKey) {
  auto message = [](const YamlNode& n) {
    LiftOptions o;
    try {
      read_lift_options(n, o);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string unknown = message(write_and_load("unknown.yaml", "{mu: 1, shake_angle_deg: 30}\n"));
  EXPECT_NE(unknown.find("unknown.yaml"), std::string::npos) << unknown;
  EXPECT_NE(unknown.find("shake_angle_deg"), std::string::npos) << unknown;
  EXPECT_NE(unknown.find("shake_deg"), std::string::npos) << unknown;  // the valid keys are listed
  const std::string type = message(write_and_load("type.yaml", "{link_contacts: 2.5}\n"));
  EXPECT_NE(type.find("type.yaml"), std::string::npos) << type;
  EXPECT_NE(message(write_and_load("list.yaml", "[1, 2]\n")).find("map"), std::string::npos);
}

// Every option of the JSON form is settable from YAML (the angles and lengths in their
// people's units), so a new LiftOptions field cannot be forgotten here.
TEST(LiftYaml, EveryJsonOptionHasAKey) {
  const std::set<std::string> per_run = {"seed", "record_interval", "squeeze_limits"};
  const std::set<std::string> renamed = {"shake_angle", "shake_angle_deg", "slip_distance", "slip_angle"};
  const nlohmann::json options = to_json(LiftOptions{});
  for (const auto& [key, value] : options.items()) {
    if (per_run.count(key) || renamed.count(key)) continue;
    EXPECT_TRUE(is_lift_option(key)) << key;
  }
  for (const char* k : {"shake_deg", "slip_mm", "slip_deg"}) EXPECT_TRUE(is_lift_option(k)) << k;
}

}  // namespace
}  // namespace tg::physics
