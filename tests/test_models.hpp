#pragma once
// The shipped hand models, loaded once per test program.
#include <string>

#include "tactigrasp/hand/hand_model.hpp"

namespace tg::test {

inline const hand::HandModel& barrett() {
  static const hand::HandModel h = hand::HandModel::load(std::string(TG_SOURCE_DIR) + "/models/hands/barrett_bh8_280");
  return h;
}

}  // namespace tg::test
