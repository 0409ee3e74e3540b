#pragma once
// Bounding spheres of hand links (internal to sim): lever arms for the step bound and the
// hand's reach for placement.
#include "tactigrasp/core/pose.hpp"
#include "tactigrasp/hand/hand_model.hpp"

namespace tg::sim {

struct Sphere {
  Vec3 centre = Vec3::Zero();
  double radius = 0.0;  ///< 0 for a link without collision shapes
};

/// A sphere around all of a link's collision shapes, in the link frame.
Sphere bounding_sphere(const hand::Link& link);

}  // namespace tg::sim
