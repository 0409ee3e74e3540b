#pragma once
// What several benchmark programs share.
#include <ctime>

#include "tactigrasp/hand/hand_model.hpp"

namespace tg::bench {

/// This thread's CPU time in ms: the machine is shared, so wall time includes preemption.
inline double cpu_ms() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return 1e3 * static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_nsec);
}

/// The shipped Barrett BH8-280, loaded once.
inline const hand::HandModel& barrett() {
  static const hand::HandModel h = hand::HandModel::load(TG_SOURCE_DIR "/models/hands/barrett_bh8_280");
  return h;
}

}  // namespace tg::bench
