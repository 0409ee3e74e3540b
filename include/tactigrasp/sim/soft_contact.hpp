#pragma once
// Soft contacts (paper Appendix, Eqs. 10-12; Ciocarlie, Lackner & Allen 2007, as GraspIt!
// implements them): each hand-object contact becomes a contact ellipse with a normal
// force, a Hertzian pressure distribution and a torsion limit.
//
// Per contact:
// - Curvatures (Eq. 10): the object side by a local fit of z = A x^2 + B y^2 + C xy to the
//   mesh neighbourhood (geometry::SurfaceIndex); the link side from the link's own
//   collision primitive nearest the contact (box: flat, the Barrett pads and box links;
//   cylinder side: 1/r around the axis; sphere: 1/r; mesh shapes: the same local fit).
// - Relative curvature (Eq. 11; Johnson, Contact Mechanics ch. 4): the sum of the two
//   bodies' curvature tensors in the contact plane; its eigenvalues are 1/R' >= 1/R''
//   (R' <= R''), each clamped to >= 1/max_relative_radius (flat on flat, or a concave
//   object, would otherwise give an unbounded ellipse).
// - Ellipse (Winkler "mattress" of Young's modulus E and height h under force N):
//   delta = sqrt(N h / (E pi sqrt(R' R''))), semi-major a = sqrt(2 delta R''),
//   semi-minor b = sqrt(2 delta R'). For a sphere of radius R on a flat pad
//   N = (E / h) pi R delta^2 exactly (the mattress integral).
// - Pressure: Hertzian p(x, y) = 3N/(2 pi a b) sqrt(1 - x^2/a^2 - y^2/b^2).
// - Torsion (Eq. 12): max torsion / (mu N) = e_tau = (3 pi / 16) sqrt(a b).
//
// Normal force models (SoftContactOptions::force_model):
// - fixed: every object contact carries fixed_force (10 N; the original implementation's
//   static readings).
// - joint_torque (default): each closing DOF drives each of its joints with joint_torque
//   (Barrett: 0.5 N m, the TorqueSwitch breakaway torque, the torque at which the clutch
//   lets a blocked proximal joint stay while the distal closes on). The contacts on a link
//   balance the torque of the nearest closing joint up its chain through their contact
//   Jacobians,
//     sum_c N_c (axis_j x (p_c - o_j)) . (-n_c) = joint_torque,   N_c >= 0,
//   with the minimum-norm solution, so N_c is proportional to its lever arm and the force
//   of a patch reduced to several points is shared among them. The joints farther up are
//   not balanced: the BH8's worm drives are not back-drivable, so a stopped proximal joint
//   carries whatever moment the distal contacts put on it. Links no closing DOF moves
//   (the palm, the Barrett knuckles) then balance the fingers' net push on the object
//   along their own normals (same solver). Forces are capped at max_force.
//   Default because it makes forces, hence ellipse sizes and pad images, depend on where
//   and how the fingers touch (a fingertip contact far from its joint pushes less than one
//   near it; a palm reads what the fingers press against it), as on the real hand, while
//   `fixed` reproduces the paper's implementation exactly.
#include <string>
#include <utility>
#include <vector>

#include "tactigrasp/collision/world.hpp"
#include "tactigrasp/geometry/surface_fit.hpp"
#include "tactigrasp/hand/hand_model.hpp"
#include "tactigrasp/sim/contacts.hpp"

namespace tg::sim {

enum class NormalForceModel { fixed, joint_torque };
const char* to_string(NormalForceModel m);
/// "fixed" or "joint_torque"; throws tg::Error otherwise.
NormalForceModel normal_force_model_from_string(const std::string& s);

struct SoftContactOptions {
  double youngs_modulus = 1.5e6;    ///< Pa (rubber pad, Dang: 1.5 MPa)
  double mattress_height = 1e-3;    ///< m (Dang: 1 mm)
  NormalForceModel force_model = NormalForceModel::joint_torque;
  double fixed_force = 10.0;        ///< N per contact for the fixed model
  double joint_torque = 0.5;        ///< N m per driven joint for the joint_torque model
  double max_force = 50.0;          ///< N, cap of one contact's force
  double max_relative_radius = 1.0; ///< m: flatter contacts are treated as this curved
  geometry::SurfaceFitOptions fit;  ///< object-side neighbourhood
  void validate() const;            ///< throws tg::Error naming the field
};

/// Principal curvatures of one body at the contact (see geometry::LocalCurvature).
struct BodyCurvature {
  double k1 = 0.0, k2 = 0.0;        ///< 1/m, > 0 convex
  Vec3 dir1 = Vec3::UnitX();        ///< world, unit, direction of k1
};

struct SoftContact {
  Contact contact;                  ///< the sim contact (world frame)
  double normal_force = 0.0;        ///< N
  double R1 = 0.0, R2 = 0.0;        ///< relative radii R' <= R'' (m)
  double a = 0.0, b = 0.0;          ///< ellipse semi-axes, a >= b (m)
  Vec3 major_axis = Vec3::UnitX();  ///< world, unit, tangent: direction of a
  double torsion = 0.0;             ///< e_tau = (3 pi / 16) sqrt(a b) (m)
  BodyCurvature object_curvature, link_curvature;
  /// Direction of the minor axis: object_normal x major_axis.
  Vec3 minor_axis() const { return contact.object_normal.cross(major_axis); }
};

/// Hertzian pressure (Pa) at (x, y) along the (major, minor) axes of an ellipse a x b
/// carrying force F; 0 outside.
double hertz_pressure(double F, double a, double b, double x, double y);

/// Ellipse semi-axes from relative radii and force (mattress model): {a, b}, a >= b.
std::pair<double, double> mattress_ellipse(double R1, double R2, double force, const SoftContactOptions& options);

/// Curvatures of a link's surface at a point (link frame), from its nearest collision
/// primitive: box flat, cylinder side 1/r around its axis, sphere 1/r, mesh by local fit.
/// dir1 in the link frame.
BodyCurvature link_curvature(const hand::Link& link, const Vec3& p_link);

/// Normal force of each contact (N), in the order of `contacts`; table contacts get 0.
/// `joints`: the hand's joint values; T_world_palm places the palm.
std::vector<double> normal_forces(const hand::HandModel& hand, const Eigen::VectorXd& joints,
                                  const Pose& T_world_palm, const std::vector<Contact>& contacts,
                                  const SoftContactOptions& options = {});

/// Soft contacts of a grasp's object contacts (table contacts are skipped). `object`
/// indexes the object mesh in the object frame; T_world_object places it. Never throws
/// for valid options.
std::vector<SoftContact> soft_contacts(const hand::HandModel& hand, const Eigen::VectorXd& joints,
                                       const Pose& T_world_palm, const std::vector<Contact>& contacts,
                                       const geometry::SurfaceIndex& object, const Pose& T_world_object,
                                       const SoftContactOptions& options = {});

}  // namespace tg::sim
