#pragma once
// Random vectors in a fixed order of draws (rng.hpp gives the numbers).

namespace tg {

/// Three draws of `draw` as the vector (x, y, z), z drawn first. C++ leaves the order of a
/// call's arguments open, so `Vec3(draw(), draw(), draw())` gives clang other vectors than
/// GCC, which evaluates them right to left: the order the committed models and results
/// were made with.
template <class V, class Draw>
V draw3(Draw&& draw) {
  const double z = draw(), y = draw(), x = draw();
  return V(x, y, z);
}

}  // namespace tg
