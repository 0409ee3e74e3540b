#pragma once
// Seeded randomness. The generator is SplitMix64 -> xoshiro256** and every distribution
// is written here, so the same seed gives the same numbers on every platform and
// standard library. Parallel work derives each item's stream from (seed, item index)
// with Rng::for_item, so results do not depend on the thread count.
#include <cstdint>

namespace tg {

class Rng {
 public:
  explicit Rng(std::uint64_t seed);

  /// An independent stream for item `index` of a run seeded with `seed`.
  static Rng for_item(std::uint64_t seed, std::uint64_t index);

  std::uint64_t next_u64();
  /// Uniform in [0, 1).
  double uniform();
  /// Uniform in [lo, hi).
  double uniform(double lo, double hi);
  /// Uniform integer in [0, n), n > 0 (unbiased).
  std::uint64_t below(std::uint64_t n);
  /// Standard normal (Box-Muller, no cached second value so state is explicit).
  double normal();
  double normal(double mean, double stddev) { return mean + stddev * normal(); }

 private:
  std::uint64_t s_[4];
};

}  // namespace tg
