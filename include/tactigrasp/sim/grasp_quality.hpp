#pragma once
// From an executed grasp to the quality module's inputs: sim contacts become quality
// contacts in the object frame, and an object's mesh and centre of mass give the torque
// centre and scale (GraspIt! conventions). The quality module itself works on wrench sets
// alone and knows nothing of hands or meshes.
#include <optional>
#include <span>
#include <vector>

#include "tactigrasp/geometry/trimesh.hpp"
#include "tactigrasp/quality/quality.hpp"
#include "tactigrasp/quality/wrench_set.hpp"
#include "tactigrasp/sim/autograsp.hpp"
#include "tactigrasp/sim/contacts.hpp"
#include "tactigrasp/sim/scene.hpp"
#include "tactigrasp/sim/soft_contact.hpp"

namespace tg::sim {

/// The grasp's contacts on the object as quality contacts: positions and the object's
/// outward normals mapped to the object frame (T_world_object maps the object frame to
/// the world the contacts are in); table contacts are dropped. mu, model, torsion and
/// ellipse come from `prototype`.
std::vector<quality::Contact> quality_contacts(std::span<const Contact> contacts, const Pose& T_world_object,
                                               const quality::Contact& prototype);

/// Soft contacts (soft_contacts) as quality contacts of model soft, in the object frame:
/// each with its own ellipse (a, b), its torsion scale e_tau (Eq. 12, computed once by
/// soft_contacts) and the ellipse's major axis as the first tangent; friction `mu`.
std::vector<quality::Contact> quality_contacts(std::span<const SoftContact> contacts, const Pose& T_world_object,
                                               double mu);

/// Wrench options for an object: torque centre its centre of mass, torque scale rho the
/// largest centre-to-vertex distance (quality::torque_scale_from_vertices).
quality::WrenchOptions object_wrench_options(const geometry::TriMesh& mesh, const Vec3& center_of_mass);

/// How to score an executed grasp.
struct GraspQualityOptions {
  /// point: cone_edges friction-cone edges per contact; soft: GraspIt!'s 20 friction-
  /// ellipsoid directions, each contact with its own ellipse and torsion (soft_contacts:
  /// local curvature fits, joint-torque normal forces).
  quality::ContactModel model = quality::ContactModel::point;
  std::optional<double> mu;  ///< friction; unset: the object's catalog friction
  int cone_edges = 8;
  quality::GwsType gws = quality::GwsType::l1;
  void validate() const;     ///< throws tg::Error naming the field
};

/// The quality of an executed grasp and what it was computed from.
struct GraspQualityReport {
  quality::QualityResult quality;          ///< status invalid_input and a message without object contacts
  std::vector<quality::Contact> contacts;  ///< object frame
  quality::WrenchOptions wrench;           ///< torque centre and scale of the object, cone edges, GWS
  quality::WrenchSetResult wrenches;
  double mu = 0;                           ///< as used
};

/// Quality of `grasp` (world frame) on the scene's object at its current pose: the `quality`
/// command's computation.
GraspQualityReport evaluate_grasp(const Scene& scene, const AutograspResult& grasp,
                                  const GraspQualityOptions& options = {});

/// A run's one definition of point-contact grasp quality on one object: the contacts'
/// friction and the wrench-space options (torque centre and scale from the object's mesh,
/// GWS type, cone edges), fixed once so labels, scores and figures agree.
class GraspQuality {
 public:
  GraspQuality(const geometry::TriMesh& mesh, const Vec3& center_of_mass, double mu, quality::GwsType gws,
               int cone_edges);
  /// Quality of the object contacts of `contacts` (world frame), the object at T_world_object.
  quality::QualityResult operator()(std::span<const Contact> contacts, const Pose& T_world_object,
                                    bool epsilon_only) const;
  const quality::WrenchOptions& wrench() const { return wrench_; }
  double mu() const { return mu_; }

 private:
  quality::WrenchOptions wrench_;
  double mu_;
};

}  // namespace tg::sim
