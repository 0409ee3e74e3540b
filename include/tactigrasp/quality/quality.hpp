#pragma once
// Grasp quality on a 6-D wrench set (GraspIt! conventions, Ferrari & Canny 1992):
// epsilon = radius of the largest origin-centred ball inside the grasp wrench space (the
// distance from the origin to the nearest hull facet), volume = the hull's 6-volume.
// epsilon is 0 with status not_force_closure when the origin is not strictly inside
// (GraspIt! reports -1 there). Never throws, never returns NaN.
#include <cstddef>
#include <span>
#include <string>

#include "tactigrasp/quality/convex_hull.hpp"
#include "tactigrasp/quality/wrench_set.hpp"

namespace tg::quality {

enum class QualityStatus {
  ok,                 ///< force closure: epsilon > 0
  not_force_closure,  ///< the origin is not strictly inside the GWS; epsilon = 0
  lower_dimensional,  ///< the wrenches span less than 6-D; epsilon = volume = 0
  too_large,          ///< more wrenches than QualityOptions::max_points
  invalid_input,      ///< empty set, NaN/Inf, bad options, or a numerical failure
};
const char* to_string(QualityStatus s);

struct QualityOptions {
  /// Compute epsilon only, without the whole hull (no volume; far faster).
  bool epsilon_only = false;
  /// Largest wrench set accepted (default 100000).
  std::size_t max_points = 100000;
  /// Hull tolerances (defaults scaled to the input).
  HullOptions hull;
  /// Throws tg::Error naming the bad field.
  void validate() const;
};

struct QualityResult {
  QualityStatus status = QualityStatus::invalid_input;
  double epsilon = 0.0;
  double volume = 0.0;          ///< 0 when not computed (epsilon_only) or lower-dimensional
  bool volume_computed = false;
  std::size_t facets = 0;       ///< simplicial hull facets (partial polytope if epsilon_only)
  std::size_t points = 0;
  int affine_dimension = -1;
  std::string message;
};

/// Quality of the GWS spanned by the wrenches (the columns).
QualityResult evaluate(const WrenchSet& wrenches, const QualityOptions& options = {});

/// Quality of a grasp: builds the wrench set from contacts, then evaluates it.
QualityResult evaluate(std::span<const Contact> contacts, const WrenchOptions& wrench_options,
                       const QualityOptions& options = {});

}  // namespace tg::quality
