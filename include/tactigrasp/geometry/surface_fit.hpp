#pragma once
// Small linear local surface fits (paper Appendix, Eq. 10; GraspIt!'s soft contacts):
// in a frame at a surface point with z along the outward normal, fit
//   z = A x^2 + B y^2 + C xy + D x + E y + F
// by linear least squares to the surface points of a neighbourhood (the linear terms
// absorb a facet's tilt and offset from the true surface; with fewer than 6 points only
// A, B, C are fitted), then take the principal curvatures of the fitted Monge patch at
// the origin. Sign convention: curvature > 0 where the surface bends away from its
// outward normal (a convex body: a sphere of radius r has k1 = k2 = 1/r).
// Full quadric patches fitted with Ceres live in `planning`; this is the small local fit.
#include <span>
#include <vector>

#include "tactigrasp/core/pose.hpp"
#include "tactigrasp/geometry/trimesh.hpp"

namespace tg::geometry {

/// Principal curvatures at a surface point; k1 >= k2, dir1 ⟂ dir2 ⟂ normal (unit).
struct LocalCurvature {
  enum class Status {
    ok,             ///< fitted
    too_few_points  ///< fewer than 3 usable neighbours: reported flat (k1 = k2 = 0)
  };
  Status status = Status::too_few_points;
  double k1 = 0.0, k2 = 0.0;  ///< 1/m
  Vec3 dir1 = Vec3::UnitX(), dir2 = Vec3::UnitY();
  int points = 0;             ///< neighbours used by the fit
  double radius = 0.0;        ///< neighbourhood radius finally used (metres)
};

/// Fit to `points` (world coordinates) in the frame at `origin` with z = `normal`
/// (outward, need not be unit). Never throws; fewer than 3 points give too_few_points.
LocalCurvature fit_local_quadric(std::span<const Vec3> points, const Vec3& origin, const Vec3& normal);

struct SurfaceFitOptions {
  /// First neighbourhood radius (metres); doubled until `min_points` vertices are found
  /// or `max_radius` is passed. Default 5 mm: a few fingertip-cell widths.
  double radius = 0.005;
  double max_radius = 0.04;  ///< default 40 mm
  int min_points = 8;        ///< >= 3; 6 or more allow the full 6-term fit
  /// Vertices whose normal is more than this far from the query normal are not the same
  /// side of the surface (e.g. the inside of a thin cup wall). Radians, default 60 deg.
  double max_normal_angle = 1.0471975511965976;
  void validate() const;  ///< throws tg::Error naming the field
};

/// A mesh prepared for local fits: the face normals around each vertex and a uniform grid
/// of vertices for radius queries. Build once per mesh (O(V log V)); it keeps a pointer
/// to the mesh, which must outlive it. Queries are read-only: one index can be shared
/// by threads.
class SurfaceIndex {
 public:
  /// `cell` is the grid spacing (metres, > 0); the default suits SurfaceFitOptions{}.
  explicit SurfaceIndex(const TriMesh& mesh, double cell = 0.005);

  /// Vertices within `radius` of `p` with at least one incident face whose normal is
  /// within `max_angle` of `normal` (so a rim vertex between a cylinder's side and its cap
  /// counts for the side, and the far side of a thin wall does not), into `out`
  /// (cleared first).
  void neighbours(const Vec3& p, const Vec3& normal, double radius, double max_angle,
                  std::vector<Vec3>& out) const;

  /// Principal curvatures of the mesh at surface point `p` with outward normal `normal`,
  /// from the growing neighbourhood described by `options` (assumed valid).
  LocalCurvature curvature(const Vec3& p, const Vec3& normal, const SurfaceFitOptions& options = {}) const;

  const TriMesh& mesh() const { return *mesh_; }

 private:
  const TriMesh* mesh_;
  double cell_;
  std::vector<int> face_start_;         // CSR: normals of vertex v's faces are
  std::vector<Vec3> face_normals_;      //   face_normals_[face_start_[v] .. face_start_[v + 1])
  std::vector<long long> keys_;         // sorted cell keys, one per vertex
  std::vector<int> order_;              // vertex indices sorted by key
  long long key(int i, int j, int k) const;
};

}  // namespace tg::geometry
