#pragma once
// The shipped hand models, loaded once per test program, and a one-link probe hand.
#include <string>

#include "tactigrasp/hand/hand_model.hpp"

namespace tg::test {

inline const hand::HandModel& barrett() {
  static const hand::HandModel h = hand::HandModel::load(std::string(TG_SOURCE_DIR) + "/models/hands/barrett_bh8_280");
  return h;
}

/// A hand of one link, "palm", whose collision geometry is `shape` (collision probes).
inline hand::HandModel one_link_hand(const hand::Shape& shape) {
  hand::HandModel h;
  h.name = "probe";
  hand::Link palm;
  palm.name = "palm";
  palm.collision.push_back(shape);
  h.links.push_back(palm);
  return h;
}

}  // namespace tg::test
