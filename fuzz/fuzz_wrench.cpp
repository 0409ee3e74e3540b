// Wrench files through quality's reader, then the quality measures on what was read
// (as `tactigrasp wrench-quality` does).
#include <sstream>

#include "fuzz_util.hpp"
#include "tactigrasp/quality/quality.hpp"
#include "tactigrasp/quality/wrench_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::istringstream in{std::string(tg::fuzz::as_view(data, size))};
  tg::fuzz::expect_ok_or_error([&] { tg::quality::evaluate(tg::quality::read_wrenches(in, "wrenches.txt")); });
  return 0;
}
