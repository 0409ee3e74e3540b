#include "tactigrasp/sim/grasp_request.hpp"

#include <cmath>
#include <filesystem>

#include "tactigrasp/core/error.hpp"

namespace tg::sim {

void GraspRequest::validate() const {
  if (object.empty()) throw Error("object: expected a catalog name or a mesh file");
  if (!(scale_to >= 0) || !std::isfinite(scale_to)) throw Error("scale_to: expected a length >= 0 in metres");
  if (!grasp.empty() && approach_dir) throw Error("grasp and approach_dir both give the palm pose; use one");
  if (approach_dir && (!approach_dir->allFinite() || approach_dir->norm() == 0))
    throw Error("approach_dir: the direction must be finite and non-zero");
  if (!std::isfinite(roll)) throw Error("roll: expected a finite angle in rad");
  if (spread && !std::isfinite(*spread)) throw Error("spread: expected a finite angle in rad");
  const PoseError& e = pose_error;
  for (const double v : {e.x, e.y, e.z, e.roll, e.pitch, e.theta})
    if (!std::isfinite(v)) throw Error("pose_error: expected finite numbers");
}

Scene request_scene(const hand::HandModel& hand, const GraspRequest& r) {
  r.validate();
  geometry::ResolveOptions ro;
  ro.catalog_path = std::filesystem::exists(r.catalog) ? r.catalog : "";
  ro.scale_to = r.scale_to;
  ro.recentre = r.scale_to > 0;
  ro.validate();
  auto object = load_object(r.object, ro);
  Scene scene = r.on_table ? Scene::on_table(hand, std::move(object)) : Scene::free_space(hand, std::move(object));
  scene.set_object_pose(apply_pose_error(scene.nominal_object_pose(), r.pose_error, scene.nominal_com()));
  return scene;
}

GraspSpec request_start(const GraspRequest& r, const Scene& scene) {
  r.validate();
  const auto& h = scene.hand();
  const auto& obj = scene.object();
  GraspSpec g;
  g.dofs = h.default_dofs();
  if (!r.grasp.empty()) g = load_grasp_file(r.grasp, h);
  if (r.spread) {
    const int d = h.dof_index(hand::DofRole::spread);
    if (!(*r.spread >= h.dofs[d].lower && *r.spread <= h.dofs[d].upper))
      throw Error("spread: " + std::to_string(*r.spread) + " is outside [" + std::to_string(h.dofs[d].lower) + ", " +
                  std::to_string(h.dofs[d].upper) + "]");
    g.dofs[d] = *r.spread;
  }
  if (r.grasp.empty()) {
    const Vec3 dir = r.approach_dir.value_or(Vec3::UnitX());
    g.T_object_palm = palm_pose_from_direction(h, h.state_from_dofs(g.dofs), obj.mesh, obj.mass.center_of_mass, dir,
                                               r.roll);
  }
  return g;
}

}  // namespace tg::sim
