// The stored JSON forms: integers read from files are checked, never cast.
#include <gtest/gtest.h>

#include <limits>

#include "tactigrasp/core/error.hpp"
#include "tactigrasp/core/json.hpp"

namespace tg {
namespace {

using json = nlohmann::json;

TEST(JsonInt, AcceptsIntegralValuesInRange) {
  EXPECT_EQ(json_int(json(-3), "x"), -3);
  EXPECT_EQ(json_int(json(7.0), "x"), 7);
  EXPECT_EQ(json_int(json(std::numeric_limits<int>::max()), "x"), std::numeric_limits<int>::max());
  EXPECT_EQ(json_int(json(std::numeric_limits<int>::min()), "x"), std::numeric_limits<int>::min());
}

TEST(JsonInt, RejectsWhatACastWouldMangle) {
  // 1e300 cast to int is undefined behaviour, 2^31 wraps, 0.5 truncates.
  for (const json& j : {json(1e300), json(-1e300), json(2147483648.0), json(0.5), json("3"), json(nullptr), json::array()}) {
    try {
      json_int(j, "contacts: cell");
      ADD_FAILURE() << "no error for " << j.dump();
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("contacts: cell: expected an integer"), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace tg
