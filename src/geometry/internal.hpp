#pragma once
// Helpers shared by the geometry sources (not part of the public API).
#include <array>
#include <vector>

#include "tactigrasp/core/pose.hpp"

namespace tg::geometry::internal {

/// Triangles (indices into `polygon`) of a simple, possibly non-planar polygon by
/// CGAL's minimal-area hole triangulation; empty when CGAL finds none.
std::vector<std::array<int, 3>> triangulate_polygon(const std::vector<Vec3>& polygon);

}  // namespace tg::geometry::internal
