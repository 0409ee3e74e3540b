#pragma once
// YAML blocks more than one experiment's spec reads, read one way.
#include "tactigrasp/core/schema.hpp"
#include "tactigrasp/experience/adjustment.hpp"
#include "tactigrasp/sim/adjustment.hpp"

namespace tg::experiments {

/// `adjust: {k, local, t1, t2}` (Algorithm 1's settings).
const Schema<experience::AdjustOptions>& adjust_block_schema();
/// `execution: {standoff, max_backoff}` (Sec. 4.6).
const Schema<sim::AdjustmentOptions>& execution_block_schema();

}  // namespace tg::experiments
