// The YAML form of lift options (lift-batch specs, run problems' lift: block): units,
// errors naming the file and the key, and the JSON form carrying every key.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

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

void read_lift_options(const YamlNode& n, LiftOptions& o) { lift_options_schema().read(n, o); }

TEST(LiftYaml, SetsFieldsInTheirUnits) {
  LiftOptions o;
  read_lift_options(write_and_load("ok.yaml", "{shake_deg: 30, slip_distance_mm: 3, slip_angle_deg: 4, link_contacts: 3, "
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

// Lift JSON keeps the SI copies it has always carried next to the schema's keys.
TEST(LiftYaml, JsonHasEveryKeyAndTheSiCopies) {
  LiftOptions o;
  o.shake_angle = 0.5;
  const nlohmann::json j = to_json(o);
  for (const auto& key : lift_options_schema().keys()) EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_DOUBLE_EQ(j.at("shake_angle").get<double>(), 0.5);
  EXPECT_NEAR(j.at("shake_angle_deg").get<double>(), 0.5 * 180 / M_PI, 1e-12);
  EXPECT_NEAR(j.at("shake_deg").get<double>(), 0.5 * 180 / M_PI, 1e-12);
  EXPECT_DOUBLE_EQ(j.at("slip_distance").get<double>(), o.slip_distance);
  EXPECT_DOUBLE_EQ(j.at("slip_distance_mm").get<double>(), 2.0);
  EXPECT_DOUBLE_EQ(j.at("slip_angle").get<double>(), o.slip_angle);
  EXPECT_EQ(j.size(), lift_options_schema().keys().size() + 4);
}

}  // namespace
}  // namespace tg::physics
