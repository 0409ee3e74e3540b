#pragma once
// In-house convex hull in D = 3..6 dimensions (Quickhull with simplicial facets, as
// Qhull's "Qt" output) and an epsilon-only search for the hull facet nearest the origin
// that builds only the part of the hull near the origin (an expanding polytope driven by
// support queries, as EPA). Neither throws: results carry a status.
//
// Tolerances are scaled to the input (see HullOptions). Points within the distance
// tolerance of a facet count as on it, which absorbs duplicate, near-duplicate, coplanar
// and cospherical points. Inputs of lower affine dimension are reported with volume 0.
// If floating-point noise ever makes an insertion topologically inconsistent, the run is
// repeated on input joggled by a tiny deterministic perturbation (reported in `joggles`).
#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <string>
#include <vector>

namespace tg::quality {

enum class HullStatus {
  ok,                 ///< full-dimensional hull
  lower_dimensional,  ///< affine dimension < D; volume 0, no facets
  invalid_input,      ///< no points, or a NaN/Inf coordinate
  failed,             ///< numerical failure even after joggling (not seen in practice)
};
const char* to_string(HullStatus s);

struct HullOptions {
  /// Distance under which a point counts as on a facet. 0 (default): automatic,
  /// 100 * D * machine epsilon * max |coordinate|.
  double distance_tolerance = 0.0;
  /// Affine-dimension threshold relative to max |coordinate| (default 1e-10): a set whose
  /// extent in some direction is below it is reported lower-dimensional.
  double dimension_tolerance = 1e-10;
  /// Retries on joggled input after a numerical inconsistency (default 3; the joggle is
  /// 1e-11, 1e-9, 1e-7 times max |coordinate|).
  int max_joggles = 3;
  /// Store the facets in the result (default true; evaluate() only needs counts).
  bool keep_facets = true;
  /// Throws tg::Error naming the bad field.
  void validate() const;
};

template <int D>
struct HullFacet {
  std::array<int, D> vertices{};                                   ///< point indices, ascending
  Eigen::Matrix<double, D, 1> normal = Eigen::Matrix<double, D, 1>::Zero();  ///< outward unit
  double offset = 0.0;  ///< normal . x = offset on the facet
};

template <int D>
struct HullResult {
  HullStatus status = HullStatus::invalid_input;
  int affine_dimension = -1;
  std::vector<HullFacet<D>> facets;  ///< simplicial (triangulated) facets
  std::size_t facet_count = 0;       ///< facets.size() even when not kept
  std::vector<int> vertices;         ///< indices of the points that are hull vertices
  double volume = 0.0;
  /// min over facets of offset: the signed distance from the origin to the boundary
  /// (positive when the origin is inside). 0 when not full-dimensional.
  double origin_distance = 0.0;
  double tolerance = 0.0;  ///< the distance tolerance used
  int joggles = 0;
  std::string message;
};

/// Convex hull of n points stored as n x D contiguous doubles (column-major D x n).
template <int D>
HullResult<D> convex_hull(const double* points, std::size_t n, const HullOptions& options = {});

template <int D>
HullResult<D> convex_hull(const Eigen::Matrix<double, D, Eigen::Dynamic>& points,
                          const HullOptions& options = {}) {
  return convex_hull<D>(points.data(), static_cast<std::size_t>(points.cols()), options);
}

/// Result of the epsilon-only search.
template <int D>
struct NearestFacetResult {
  HullStatus status = HullStatus::invalid_input;
  int affine_dimension = -1;
  /// Signed distance from the origin to the hull boundary along the nearest facet:
  /// equals HullResult::origin_distance when the origin is inside; when it is not, it is
  /// <= the tolerance (a separating or supporting plane was found).
  double origin_distance = 0.0;
  HullFacet<D> facet{};          ///< the hull facet attaining it
  std::size_t facets_built = 0;  ///< facets of the partial polytope created
  std::size_t insertions = 0;    ///< points inserted
  double tolerance = 0.0;
  int joggles = 0;
  std::string message;
};

/// Distance from the origin to the hull boundary without building the whole hull: grows a
/// polytope inside the hull from the facet nearest the origin outward, using support
/// queries, until that facet is a facet of the hull (Q subset of hull gives
/// dist(0, dQ) <= dist(0, dhull), so a supporting nearest facet of Q is exact).
template <int D>
NearestFacetResult<D> nearest_facet(const double* points, std::size_t n,
                                    const HullOptions& options = {});

template <int D>
NearestFacetResult<D> nearest_facet(const Eigen::Matrix<double, D, Eigen::Dynamic>& points,
                                    const HullOptions& options = {}) {
  return nearest_facet<D>(points.data(), static_cast<std::size_t>(points.cols()), options);
}

}  // namespace tg::quality
