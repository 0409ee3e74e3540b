#pragma once
// From an executed grasp to quality inputs: sim contacts become quality contacts in the
// object frame, and an object's mesh and centre of mass give the torque centre and scale
// (GraspIt! conventions). The rest of the module works on wrench sets alone.
#include <span>
#include <vector>

#include "tactigrasp/geometry/trimesh.hpp"
#include "tactigrasp/quality/wrench_set.hpp"
#include "tactigrasp/sim/contacts.hpp"
#include "tactigrasp/sim/soft_contact.hpp"

namespace tg::quality {

/// The grasp's contacts on the object as quality contacts: positions and the object's
/// outward normals mapped to the object frame (T_world_object maps the object frame to
/// the world the contacts are in); table contacts are dropped. mu, model, torsion and
/// ellipse come from `prototype`.
std::vector<Contact> contacts_from_grasp(std::span<const sim::Contact> contacts,
                                         const Pose& T_world_object, const Contact& prototype);

/// Soft contacts (sim::soft_contacts) as quality contacts of model soft, in the object
/// frame: each with its own ellipse (a, b), the torsion scale e_tau = (3 pi / 16) sqrt(ab)
/// (Eq. 12) and the ellipse's major axis as the first tangent; friction `mu`.
std::vector<Contact> contacts_from_soft(std::span<const sim::SoftContact> contacts, const Pose& T_world_object,
                                        double mu);

/// Wrench options for an object: torque centre its centre of mass, torque scale rho the
/// largest centre-to-vertex distance (torque_scale_from_vertices).
WrenchOptions object_wrench_options(const geometry::TriMesh& mesh, const Vec3& center_of_mass);

}  // namespace tg::quality
