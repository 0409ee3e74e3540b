// SQLite datasets and experience databases: the bytes as a file, opened read-only-style
// by both stores and read in full (corrupted, truncated or foreign files).
#include "fuzz_util.hpp"
#include "tactigrasp/experience/database.hpp"
#include "tactigrasp/learning/store.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using tg::fuzz::expect_ok_or_error;
  const std::string_view bytes = tg::fuzz::as_view(data, size);
  const std::string path = tg::fuzz::write_file("store.sqlite", bytes);
  expect_ok_or_error([&] {
    tg::learning::GraspStore store(path, false);
    store.metadata();
    store.objects();
    store.finished_objects();
    store.grasps();
    store.count_stable();
  });
  tg::fuzz::write_file("store.sqlite", bytes);  // the dataset store may have added its tables
  expect_ok_or_error([&] { tg::experience::load_experience(path); });
  return 0;
}
