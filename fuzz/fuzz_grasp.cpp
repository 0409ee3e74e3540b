// Grasp files, read against the shipped Barrett hand.
#include "fuzz_util.hpp"
#include "tactigrasp/core/data_dir.hpp"
#include "tactigrasp/hand/hand_model.hpp"
#include "tactigrasp/sim/placement.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const tg::hand::HandModel hand = tg::hand::HandModel::load(tg::data_path("models/hands/barrett_bh8_280").string());
  tg::fuzz::expect_ok_or_error([&] { tg::sim::parse_grasp_yaml(std::string(tg::fuzz::as_view(data, size)), hand); });
  return 0;
}
