#include <gtest/gtest.h>

#include "tactigrasp/core/pose.hpp"
#include "tactigrasp/core/yaml.hpp"

using tg::Error;
using tg::load_yaml_string;

namespace {
std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(Yaml, MissingFieldNamesFileAndPath) {
  auto doc = load_yaml_string("hand:\n  name: x\n", "h.yaml");
  const std::string m = message_of([&] { doc["hand"]["dofs"]; });
  EXPECT_NE(m.find("h.yaml"), std::string::npos) << m;
  EXPECT_NE(m.find("hand.dofs"), std::string::npos) << m;
}

TEST(Yaml, WrongTypeNamesLineAndValue) {
  auto doc = load_yaml_string("a: 1\nb: [1, 2, x]\n", "f.yaml");
  const std::string m = message_of([&] { doc["b"].as_numbers(3); });
  EXPECT_NE(m.find("f.yaml:2"), std::string::npos) << m;
  EXPECT_NE(m.find("b[2]"), std::string::npos) << m;
  EXPECT_NE(m.find("'x'"), std::string::npos) << m;
}

TEST(Yaml, RejectsNonFiniteAndWrongLength) {
  auto doc = load_yaml_string("a: .nan\nb: [1, 2]\n", "f.yaml");
  EXPECT_THROW(doc["a"].as_finite(), Error);
  EXPECT_THROW(doc["b"].as_numbers(3), Error);
  EXPECT_EQ(doc["b"].as_numbers(2).size(), 2u);
}

TEST(Yaml, SyntaxErrorNamesFile) {
  const std::string m = message_of([] { load_yaml_string("a: [1, 2\n", "bad.yaml"); });
  EXPECT_NE(m.find("bad.yaml"), std::string::npos) << m;
}

TEST(Pose, RpyComposesAsZyx) {
  const tg::Pose T = tg::make_pose_rpy(tg::Vec3(1, 2, 3), 0.1, 0.2, 0.3);
  const tg::Pose U = tg::make_pose(tg::Vec3(1, 2, 3), tg::Vec3::UnitZ(), 0.3) *
                     tg::make_pose(tg::Vec3::Zero(), tg::Vec3::UnitY(), 0.2) *
                     tg::make_pose(tg::Vec3::Zero(), tg::Vec3::UnitX(), 0.1);
  EXPECT_TRUE(T.matrix().isApprox(U.matrix(), 1e-12));
  EXPECT_NEAR(tg::rotation_angle(tg::make_pose(tg::Vec3::Zero(), tg::Vec3(1, 1, 0), 0.7)), 0.7, 1e-12);
}

TEST(Yaml, UnknownKeyNamesItsOwnLine) {
  auto doc = load_yaml_string("hand:\n  name: x\n\n  palm_lnik: p\n", "h.yaml");
  const std::string m = message_of([&] { doc["hand"].check_keys({"name", "palm_link"}); });
  EXPECT_NE(m.find("h.yaml:4:"), std::string::npos) << m;
  EXPECT_NE(m.find("'palm_lnik'"), std::string::npos) << m;
}
