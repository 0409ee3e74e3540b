#pragma once
// SI inside the code. The paper's millimetre and degree constants are converted where
// they are defined, with the original value in a comment.
#include <numbers>

namespace tg {

constexpr double kPi = std::numbers::pi;
constexpr double deg_to_rad(double deg) { return deg * kPi / 180.0; }
constexpr double rad_to_deg(double rad) { return rad * 180.0 / kPi; }
constexpr double mm(double millimetres) { return millimetres * 1e-3; }

}  // namespace tg
