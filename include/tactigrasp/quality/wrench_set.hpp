#pragma once
// Grasp wrench sets from contacts, with GraspIt!'s conventions (Miller & Allen; Ferrari &
// Canny 1992). Per contact the forces have unit normal component,
//   f = n + mu (e0 t1 + e1 t2),
// over the edges of the friction cone, and the wrench is (f, tau) with
//   tau = ((p - c) x f + n mu e_tau e2) / rho,
// c the torque centre (the object's centre of mass) and rho the torque scale (default:
// the largest centre-to-vertex distance), so quality is dimensionless and unit-free.
// Point contacts use m edges on the unit circle (e2 = 0); soft contacts use GraspIt!'s
// 20 directions on the friction ellipsoid with eccentricities (1, 1, e_tau)
// (Ciocarlie, Lackner & Allen 2007).
#include <Eigen/Core>
#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "tactigrasp/core/pose.hpp"

namespace tg::quality {

/// Wrenches as columns (fx, fy, fz, tx, ty, tz), contiguous.
using WrenchSet = Eigen::Matrix<double, 6, Eigen::Dynamic>;
using Wrench = Eigen::Matrix<double, 6, 1>;

enum class ContactModel { frictionless, point, soft };
const char* to_string(ContactModel m);

/// One contact on the object, in the object frame (metres).
struct Contact {
  Vec3 position = Vec3::Zero();
  /// The object's OUTWARD unit surface normal at the contact; the finger pushes along
  /// -normal.
  Vec3 normal = Vec3::UnitZ();
  double mu = 1.0;  ///< Coulomb friction coefficient, >= 0
  ContactModel model = ContactModel::point;
  /// First tangent direction (the cone edges start there); projected onto the tangent
  /// plane. Unset: a deterministic direction from the normal.
  std::optional<Vec3> tangent;
  /// Soft contacts: the torsion scale e_tau in metres (max torsion / (mu N)). Unset:
  /// from `ellipse`, e_tau = (3 pi / 16) sqrt(a b).
  std::optional<double> torsion;
  /// Soft contacts: contact ellipse semi-axes (a, b) in metres.
  std::optional<std::pair<double, double>> ellipse;
};

enum class GwsType {
  l1,     ///< convex hull of the union of the contact wrenches (the paper's, GraspIt!'s)
  linf,   ///< Minkowski sum of the per-contact wrench sets
};
const char* to_string(GwsType t);

/// One latitude ring of soft-contact directions on the friction ellipsoid.
struct SoftRing {
  double latitude;  ///< radians, in [-pi/2, pi/2]
  int count;        ///< directions, equally spaced in longitude from 0
};

struct WrenchOptions {
  /// Point-contact friction-cone edges (default 8, GraspIt!).
  int cone_edges = 8;
  /// Soft-contact rings (default GraspIt!'s: latitudes 90, 45, 0, -45, -90 deg with
  /// 1, 5, 8, 5, 1 directions, 20 in all).
  std::vector<SoftRing> soft_rings = default_soft_rings();
  /// Torque centre c: the object's centre of mass (object frame).
  Vec3 torque_center = Vec3::Zero();
  /// Torque scale rho in metres, > 0 (see torque_scale_from_vertices).
  double torque_scale = 1.0;
  GwsType type = GwsType::l1;
  /// Largest wrench set built (default 100000); a larger L-infinity set is refused.
  std::size_t max_wrenches = 100000;

  static std::vector<SoftRing> default_soft_rings();
  /// Throws tg::Error naming the bad field.
  void validate() const;
};

enum class WrenchStatus { ok, invalid_input, too_large };
const char* to_string(WrenchStatus s);

struct WrenchSetResult {
  WrenchStatus status = WrenchStatus::invalid_input;
  WrenchSet wrenches;
  /// L1: the contact each wrench comes from; L-infinity: empty.
  std::vector<int> contact_of;
  std::string message;
};

/// Builds the GWS generators of a grasp. Never throws; bad contacts or options give
/// invalid_input naming the contact and field, an L-infinity set over max_wrenches
/// gives too_large.
WrenchSetResult build_wrench_set(std::span<const Contact> contacts, const WrenchOptions& options);

/// The wrenches of one contact (cone edges), in order of the edges.
WrenchSet contact_wrenches(const Contact& contact, const WrenchOptions& options);

/// Default torque scale rho: the largest distance from `center` to a vertex (0 if none).
double torque_scale_from_vertices(std::span<const Vec3> vertices, const Vec3& center);

/// Torsion scale e_tau = (3 pi / 16) sqrt(a b) of a Hertzian contact ellipse.
double torsion_from_ellipse(double a, double b);

}  // namespace tg::quality
