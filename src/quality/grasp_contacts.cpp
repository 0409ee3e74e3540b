#include "tactigrasp/quality/grasp_contacts.hpp"

namespace tg::quality {

std::vector<Contact> contacts_from_grasp(std::span<const sim::Contact> contacts,
                                         const Pose& T_world_object, const Contact& prototype) {
  const Pose T_object_world = T_world_object.inverse();
  std::vector<Contact> out;
  for (const auto& c : contacts) {
    if (c.body != collision::Body::object) continue;
    Contact q = prototype;
    q.position = T_object_world * c.point;
    q.normal = (T_object_world.linear() * c.object_normal).normalized();
    out.push_back(q);
  }
  return out;
}

std::vector<Contact> contacts_from_soft(std::span<const sim::SoftContact> contacts, const Pose& T_world_object,
                                        double mu) {
  const Pose T_object_world = T_world_object.inverse();
  std::vector<Contact> out;
  for (const auto& s : contacts) {
    Contact q;
    q.position = T_object_world * s.contact.point;
    q.normal = (T_object_world.linear() * s.contact.object_normal).normalized();
    q.mu = mu;
    q.model = ContactModel::soft;
    q.tangent = T_object_world.linear() * s.major_axis;
    q.ellipse = std::make_pair(s.a, s.b);
    q.torsion = s.torsion;
    out.push_back(q);
  }
  return out;
}

WrenchOptions object_wrench_options(const geometry::TriMesh& mesh, const Vec3& center_of_mass) {
  WrenchOptions w;
  w.torque_center = center_of_mass;
  w.torque_scale = torque_scale_from_vertices(mesh.vertices, center_of_mass);
  return w;
}

}  // namespace tg::quality
