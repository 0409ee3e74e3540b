#include "experiments/spec_yaml.hpp"

namespace tg::experiments {

const Schema<experience::AdjustOptions>& adjust_block_schema() {
  static const Schema<experience::AdjustOptions> schema = [] {
    using O = experience::AdjustOptions;
    Schema<O> s("adjust", "Algorithm 1's settings.");
    s.field("k", &O::k, "stable neighbours (Algorithm 1 line 1)");
    s.field("local", &O::local, "nearest local entries summed and averaged (Algorithm 1 lines 8, 12)");
    s.field("t1", &O::t1, unit::m, "Eq. 6 distance below which a stable grasp is close enough");
    s.field("t2", &O::t2, unit::m, "Eq. 6 distance above which nothing in the experience is close: explore");
    return s;
  }();
  return schema;
}

const Schema<sim::AdjustmentOptions>& execution_block_schema() {
  static const Schema<sim::AdjustmentOptions> schema = [] {
    using O = sim::AdjustmentOptions;
    Schema<O> s("execution", "Executing an adjustment (Sec. 4.6).");
    s.field("standoff", &O::standoff, unit::m, "the approach starts this far short of the goal");
    s.field("max_backoff", &O::max_backoff, unit::m, "the farthest start behind the goal");
    return s;
  }();
  return schema;
}

}  // namespace tg::experiments
