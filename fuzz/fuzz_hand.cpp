// A hand directory: hand.yaml, then a line "%%%%", then the URDF it names as "hand.urdf".
#include <console_bridge/console.h>

#include "fuzz_util.hpp"
#include "tactigrasp/hand/hand_model.hpp"

// urdfdom logs every parse error through console_bridge; the errors reach us as tg::Error.
extern "C" int LLVMFuzzerInitialize(int*, char***) {
  console_bridge::setLogLevel(console_bridge::CONSOLE_BRIDGE_LOG_NONE);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view in = tg::fuzz::as_view(data, size);
  const std::string_view sep = "\n%%%%\n";
  const std::size_t cut = in.find(sep);
  const std::string_view yaml = in.substr(0, cut);
  const std::string_view urdf = cut == std::string_view::npos ? std::string_view{} : in.substr(cut + sep.size());
  tg::fuzz::write_file("hand.yaml", yaml);
  tg::fuzz::write_file("hand.urdf", urdf);
  tg::fuzz::expect_ok_or_error([] { tg::hand::HandModel::load(tg::fuzz::work_dir().string()); });
  return 0;
}
