#include "tactigrasp/sim/grasp_quality.hpp"

namespace tg::sim {

std::vector<quality::Contact> quality_contacts(std::span<const Contact> contacts, const Pose& T_world_object,
                                               const quality::Contact& prototype) {
  const Pose T_object_world = T_world_object.inverse();
  std::vector<quality::Contact> out;
  for (const auto& c : contacts) {
    if (c.body != collision::Body::object) continue;
    quality::Contact q = prototype;
    q.position = T_object_world * c.point;
    q.normal = (T_object_world.linear() * c.object_normal).normalized();
    out.push_back(q);
  }
  return out;
}

std::vector<quality::Contact> quality_contacts(std::span<const SoftContact> contacts, const Pose& T_world_object,
                                               double mu) {
  const Pose T_object_world = T_world_object.inverse();
  std::vector<quality::Contact> out;
  for (const auto& s : contacts) {
    quality::Contact q;
    q.position = T_object_world * s.contact.point;
    q.normal = (T_object_world.linear() * s.contact.object_normal).normalized();
    q.mu = mu;
    q.model = quality::ContactModel::soft;
    q.tangent = T_object_world.linear() * s.major_axis;
    q.ellipse = std::make_pair(s.a, s.b);
    q.torsion = s.torsion;
    out.push_back(q);
  }
  return out;
}

quality::WrenchOptions object_wrench_options(const geometry::TriMesh& mesh, const Vec3& center_of_mass) {
  quality::WrenchOptions w;
  w.torque_center = center_of_mass;
  w.torque_scale = quality::torque_scale_from_vertices(mesh.vertices, center_of_mass);
  return w;
}

GraspQuality::GraspQuality(const geometry::TriMesh& mesh, const Vec3& center_of_mass, double mu,
                           quality::GwsType gws, int cone_edges)
    : wrench_(object_wrench_options(mesh, center_of_mass)), mu_(mu) {
  wrench_.type = gws;
  wrench_.cone_edges = cone_edges;
}

quality::QualityResult GraspQuality::operator()(std::span<const Contact> contacts, const Pose& T_world_object,
                                                bool epsilon_only) const {
  quality::Contact proto;
  proto.mu = mu_;
  quality::QualityOptions qo;
  qo.epsilon_only = epsilon_only;
  return quality::evaluate(quality_contacts(contacts, T_world_object, proto), wrench_, qo);
}

}  // namespace tg::sim
