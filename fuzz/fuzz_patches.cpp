// Patch files (JSON) through the planner's reader.
#include "fuzz_util.hpp"
#include "tactigrasp/planning/patches.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = tg::fuzz::write_file("patches.json", tg::fuzz::as_view(data, size));
  tg::fuzz::expect_ok_or_error([&] { tg::planning::load_patch_set(path); });
  return 0;
}
