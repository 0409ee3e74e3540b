#include "tactigrasp/sim/grasp_quality.hpp"

#include <cmath>
#include <string>

#include "tactigrasp/core/error.hpp"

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

void GraspQualityOptions::validate() const {
  if (mu && !(*mu >= 0 && std::isfinite(*mu)))
    throw Error("mu: expected a finite coefficient >= 0, got " + std::to_string(*mu));
  if (cone_edges < 3) throw Error("cone_edges: expected at least 3 edges, got " + std::to_string(cone_edges));
}

GraspQualityReport evaluate_grasp(const Scene& scene, const AutograspResult& grasp,
                                  const GraspQualityOptions& options) {
  options.validate();
  const auto& obj = scene.object();
  GraspQualityReport r;
  r.mu = options.mu.value_or(obj.info.friction);
  if (options.model == quality::ContactModel::soft) {
    // Soft contacts carry their own ellipse from the soft-contact model (soft_contact.hpp).
    const std::vector<SoftContact> soft = soft_contacts(scene.hand(), grasp.joints, grasp.T_world_palm,
                                                        grasp.contacts, scene.surface(), scene.object_pose());
    r.contacts = quality_contacts(soft, scene.object_pose(), r.mu);
  } else {
    quality::Contact prototype;
    prototype.mu = r.mu;
    prototype.model = options.model;
    r.contacts = quality_contacts(grasp.contacts, scene.object_pose(), prototype);
  }
  r.wrench = object_wrench_options(obj.mesh, obj.mass.center_of_mass);
  r.wrench.cone_edges = options.cone_edges;
  r.wrench.type = options.gws;
  r.wrench.validate();
  r.wrenches = quality::build_wrench_set(r.contacts, r.wrench);
  if (r.contacts.empty())
    r.quality.message = "the grasp has no contacts on the object";
  else if (r.wrenches.status != quality::WrenchStatus::ok)
    r.quality.message = r.wrenches.message;
  else
    r.quality = quality::evaluate(r.wrenches.wrenches);
  return r;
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
