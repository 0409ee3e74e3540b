// Values through a byte string and back are the same bits (the form of results between
// ranks); a truncated message is an error, not garbage. One process is rank 0 of 1.
#include <gtest/gtest.h>

#include <array>
#include <bit>
#include <cmath>
#include <limits>
#include <optional>

#include "tactigrasp/core/bytes.hpp"
#include "tactigrasp/core/pose.hpp"
#include "tactigrasp/core/ranks.hpp"

namespace {

struct Sample {
  int id = 0;
  std::string name;
  std::vector<double> values;
  tg::Pose pose = tg::Pose::Identity();
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  Eigen::VectorXd dofs;
  tg::Vec3 p = tg::Vec3::Zero();
  std::vector<std::array<int, 3>> faces;
  std::optional<double> maybe;
};

template <class A>
void visit(A& a, Sample& s) {
  a(s.id, s.name, s.values, s.pose, s.q, s.dofs, s.p, s.faces, s.maybe);
}

std::uint64_t bits(double x) { return std::bit_cast<std::uint64_t>(x); }

}  // namespace

TEST(Bytes, RoundTripKeepsEveryBit) {
  std::vector<Sample> in(2);
  in[0].id = -7;
  in[0].name = std::string("with\0nul", 8);
  in[0].values = {0.1, -0.0, std::numeric_limits<double>::denorm_min(), std::nan("0x5"), 1e308};
  in[0].pose = tg::make_pose_rpy({0.1, -0.2, 0.3}, 0.4, 0.5, 0.6);
  in[0].q = Eigen::Quaterniond(0.5, -0.5, 0.5, 0.5);
  in[0].dofs = Eigen::VectorXd::LinSpaced(5, 0.0, 1.0 / 3.0);
  in[0].p = {1.0 / 7.0, 2.0, 3.0};
  in[0].faces = {{0, -1, 2}, {7, 8, 2147483647}};
  in[0].maybe = -1.0 / 3.0;
  tg::ByteWriter w;
  w(in, std::uint64_t{42});
  std::vector<Sample> out(2);
  out[1].maybe = 5.0;
  std::uint64_t tail = 0;
  const std::string bytes = w.take();
  tg::ByteReader r{bytes};
  r(out, tail);
  EXPECT_TRUE(r.at_end());
  EXPECT_EQ(tail, 42u);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[0].id, -7);
  EXPECT_EQ(out[0].name, in[0].name);
  ASSERT_EQ(out[0].values.size(), in[0].values.size());
  for (std::size_t i = 0; i < in[0].values.size(); ++i) EXPECT_EQ(bits(out[0].values[i]), bits(in[0].values[i]));
  EXPECT_EQ(out[0].pose.matrix(), in[0].pose.matrix());
  EXPECT_EQ(out[0].q.coeffs(), in[0].q.coeffs());
  EXPECT_EQ(out[0].dofs, in[0].dofs);
  EXPECT_EQ(out[0].p, in[0].p);
  EXPECT_EQ(out[0].faces, in[0].faces);
  ASSERT_TRUE(out[0].maybe);
  EXPECT_EQ(bits(*out[0].maybe), bits(*in[0].maybe));
  EXPECT_FALSE(out[1].maybe) << "an empty optional is sent as empty and replaces the reader's value";
  EXPECT_EQ(out[1].dofs.size(), 0);
  EXPECT_TRUE(out[1].values.empty());
}

TEST(Bytes, TruncatedMessageThrows) {
  Sample s;
  s.name = "abc";
  s.dofs = Eigen::VectorXd::Ones(3);
  tg::ByteWriter w;
  w(s);
  const std::string bytes = w.take();
  for (std::size_t n : {std::size_t{0}, std::size_t{3}, bytes.size() - 1}) {
    const std::string cut = bytes.substr(0, n);
    Sample back;
    EXPECT_THROW(tg::ByteReader{cut}(back), tg::Error) << n << " of " << bytes.size() << " bytes";
  }
}

TEST(Ranks, OneProcessIsRankZeroOfOne) {
  const tg::Ranks r = tg::Ranks::of_job();  // no launcher in a unit test
  EXPECT_EQ(r.rank(), 0);
  EXPECT_EQ(r.size(), 1);
  for (std::size_t k = 0; k < 5; ++k) EXPECT_TRUE(r.owns(k));
  EXPECT_EQ(r.own_items(3), (std::vector<std::size_t>{0, 1, 2}));
  EXPECT_EQ(r.broadcast("x"), "x");
  EXPECT_EQ(r.gather("y"), std::vector<std::string>{"y"});
}
