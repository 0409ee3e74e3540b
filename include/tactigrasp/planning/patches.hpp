#pragma once
// Quadric surface patches fitted to explored tactile points (paper Sec. 4.4, Eq. 8).
//
// Each point cloud (one per sensor link) gets a frame at its centroid: z along the normal
// estimated by PCA (the direction of least spread), oriented away from the object (the
// caller passes an outward hint: minus the mean pad normal, since the pads face the
// object), x along the first principal direction, y = z x x (right-handed). In that frame
//   z = a20 x^2 + a11 x y + a02 y^2 + a10 x + a01 y + a00          (Eq. 8)
// is fitted by Ceres (Levenberg-Marquardt, as the paper's levmar) with a selectable
// robust loss, started from the closed-form linear least-squares fit. A small ridge on
// the quadratic terms keeps a nearly one-dimensional cloud (one row of cells) from
// giving an arbitrary curvature across it.
//
// A patch set (the file `tactigrasp explore` writes) holds the patches in one fixed
// frame: the palm frame of the grasp the exploration started from (the robot does not
// know the object frame), with that grasp and the table in the same frame.
#include <Eigen/Core>
#include <nlohmann/json_fwd.hpp>
#include <span>
#include <string>
#include <vector>

#include "tactigrasp/core/pose.hpp"
#include "tactigrasp/geometry/trimesh.hpp"

namespace tg::planning {

/// Eq. 8 coefficients in the order (a20, a11, a02, a10, a01, a00).
using Quadric = Eigen::Matrix<double, 6, 1>;
/// z of the quadric at (x, y) of its frame.
double quadric_height(const Quadric& q, double x, double y);

enum class RobustLoss { none, huber, cauchy, soft_l1 };
const char* to_string(RobustLoss loss);
/// "none", "huber", "cauchy" or "soft_l1"; throws tg::Error otherwise.
RobustLoss robust_loss_from_string(const std::string& name);

struct PatchFitOptions {
  RobustLoss loss = RobustLoss::huber;  ///< residuals beyond loss_scale count less
  double loss_scale = 1e-3;             ///< metres: the robust loss's scale (Ceres' a)
  double outlier_distance = 3e-3;       ///< metres: |residual| above this is an outlier
  /// Weight of the ridge on a20, a11, a02 (dimensionless: relative to the cloud's RMS
  /// radius r, the ridge residual is sqrt(ridge) a r^2 per point).
  double ridge = 1e-4;
  int max_iterations = 100;             ///< Ceres iterations
  int min_points = 6;                   ///< distinct points needed for a fit (>= 6)
  double mesh_margin = 2e-3;            ///< metres beyond the points' extent
  int mesh_cells = 12;                  ///< grid cells per side of the patch mesh
  void validate() const;                ///< throws tg::Error naming the field
};

/// The closed-form fit: linear least squares of Eq. 8 on points given in the patch frame,
/// with the ridge above (ridge 0: plain least squares). Needs at least 6 points.
Quadric fit_quadric_linear(std::span<const Vec3> points, double ridge = 0.0);

struct QuadricFit {
  Quadric coefficients = Quadric::Zero();
  double rms = 0.0;       ///< metres, residual RMS over the inliers
  double rms_all = 0.0;   ///< over all points
  int outliers = 0;       ///< |residual| > outlier_distance
  int iterations = 0;     ///< Ceres iterations
  bool converged = false;
};

/// The Ceres fit of Eq. 8 (points in the patch frame), started from fit_quadric_linear.
QuadricFit fit_quadric(std::span<const Vec3> points, const PatchFitOptions& options = {});

/// T_ref_patch: the PCA frame of points (ref frame) described in the file comment.
/// Throws tg::Error for fewer than 3 points or a zero outward hint.
Pose pca_frame(std::span<const Vec3> points, const Vec3& outward);

enum class PatchStatus { ok, too_few_points };
const char* to_string(PatchStatus s);

struct Patch {
  std::string name;               ///< the sensor link's pads, e.g. "palm", "f1"
  std::string link;               ///< link name
  std::vector<Vec3> points;       ///< explored points, ref frame
  std::vector<Vec3> pad_normals;  ///< the pad's outward normal at each point (toward the object)
  PatchStatus status = PatchStatus::too_few_points;
  Pose T_ref_patch = Pose::Identity();
  Quadric coefficients = Quadric::Zero();
  Eigen::Vector4d extent = Eigen::Vector4d::Zero();  ///< x_min, x_max, y_min, y_max (patch frame)
  double rms = 0.0, rms_all = 0.0;
  int outliers = 0;
};

/// Fits one patch (status too_few_points, no fit, below options.min_points distinct points).
Patch fit_patch(std::string name, std::string link, std::vector<Vec3> points, std::vector<Vec3> pad_normals,
                const PatchFitOptions& options = {});

/// Triangle mesh of the patch over its extent plus mesh_margin, ref frame, normals along
/// the patch's +z (away from the object). Empty for a patch that is not ok.
geometry::TriMesh patch_mesh(const Patch& patch, const PatchFitOptions& options = {});
/// The ok patches' meshes merged into one.
geometry::TriMesh patches_mesh(std::span<const Patch> patches, const PatchFitOptions& options = {});

/// Explored patches in one frame (see the file comment) plus what planning on them needs.
struct PatchSet {
  std::string hand;                      ///< hand name (checked when planning)
  Pose T_frame_palm = Pose::Identity();  ///< the current grasp's palm pose (frame: identity)
  Eigen::VectorXd dofs;                  ///< the current grasp's DOFs
  std::vector<std::string> dof_names;
  bool has_table = false;
  Vec3 table_normal = Vec3::UnitZ();     ///< half-space n.x <= offset, frame coordinates
  double table_offset = 0.0;
  /// Where the frame was in the simulated world (for plots and evaluation only; the
  /// planner does not use it).
  Pose T_world_frame = Pose::Identity();
  PatchFitOptions fit;                   ///< the options the patches were fitted with
  std::vector<Patch> patches;
};

/// The patch-set JSON (format in docs/formats.md, "Patch files").
nlohmann::json patch_set_to_json(const PatchSet& set);
/// Parses it; `name` stands for the file in errors, which name the field.
PatchSet patch_set_from_json(const nlohmann::json& j, const std::string& name = "<patches>");
void save_patch_set(const std::string& path, const PatchSet& set);
PatchSet load_patch_set(const std::string& path);

}  // namespace tg::planning
