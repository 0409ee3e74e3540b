#include <gtest/gtest.h>

#include <cstdio>
#include <sstream>

#include "tactigrasp/core/error.hpp"
#include "tactigrasp/quality/wrench_io.hpp"

using namespace tg::quality;

namespace {
std::string error_of(const std::string& text) {
  std::istringstream in(text);
  try {
    read_wrenches(in, "w.txt");
  } catch (const tg::Error& e) {
    return e.what();
  }
  return "no error";
}
}  // namespace

TEST(WrenchIo, ParsesCommentsAndBlankLines) {
  std::istringstream in("# header\n1 2 3 4 5 6  # first\n\n  -1e-3 0 0 0 0 7.5\n");
  const WrenchSet w = read_wrenches(in, "w.txt");
  ASSERT_EQ(w.cols(), 2);
  EXPECT_EQ(w(5, 0), 6.0);
  EXPECT_EQ(w(0, 1), -1e-3);
}

TEST(WrenchIo, ErrorsNameFileAndLine) {
  EXPECT_EQ(error_of("1 2 3 4 5 6\n1 2 3 4 5\n"), "w.txt:2: expected 6 numbers, got 5");
  EXPECT_EQ(error_of("1 2 3 4 5 6 7\n"), "w.txt:1: expected 6 numbers, got more");
  EXPECT_EQ(error_of("\n\n1 2 x 4 5 6\n"), "w.txt:3: 'x' is not a number");
  EXPECT_EQ(error_of("1 2 3 4 5 1.5e\n"), "w.txt:1: '1.5e' is not a number");
  EXPECT_EQ(error_of("1 2 3 4 5 nan\n"), "w.txt:1: 'nan' is not a finite number");
  EXPECT_EQ(error_of("1 2 3 4 5 1e999\n"), "w.txt:1: '1e999' is not a finite number");
  EXPECT_EQ(error_of("# only a comment\n"), "w.txt: no wrenches (expected one 6-D wrench per line)");
  EXPECT_THROW(read_wrench_file("/nonexistent/w.txt"), tg::Error);
}

TEST(WrenchIo, RoundTripIsExact) {
  WrenchSet w = WrenchSet::Random(6, 13);
  w(3, 4) = 1.0 / 3.0;
  const std::string path = std::string(TG_BINARY_DIR) + "/test_wrench_io_roundtrip.txt";
  write_wrench_file(path, w);
  const WrenchSet r = read_wrench_file(path);
  std::remove(path.c_str());
  ASSERT_EQ(r.cols(), 13);
  EXPECT_EQ((r - w).cwiseAbs().maxCoeff(), 0.0);
}
