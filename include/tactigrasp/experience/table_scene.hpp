#pragma once
// The table-top scene shared by the builder, the adjustment experiment and the closed loop: an object
// standing on the table z = 0, its surface index for the pads, and the grasp quality of
// the database's settings (point contacts, the spec's mu, cone edges and GWS).
#include <memory>

#include "tactigrasp/collision/world.hpp"
#include "tactigrasp/experience/database.hpp"
#include "tactigrasp/geometry/objects.hpp"
#include "tactigrasp/geometry/surface_fit.hpp"
#include "tactigrasp/quality/quality.hpp"

namespace tg::experience {

struct TableScene {
  geometry::ResolvedObject object;
  Pose T_world_object = Pose::Identity();  ///< unperturbed, on the table
  std::unique_ptr<geometry::SurfaceIndex> surface;
  quality::WrenchOptions wrench;
  double mu = 1.0;

  /// Resolves `name` in `catalog` (empty: names not allowed) and sets the scene up.
  TableScene(const std::string& name, const std::string& catalog, const ExperienceSpec& spec);
  Vec3 world_com() const { return T_world_object * object.mass.center_of_mass; }
  /// A World with the object at T_world_object (default: unperturbed) and the table.
  collision::World make_world(const hand::HandModel& hand) const;
  /// Point-contact quality of a grasp executed with the object at T_world_object.
  quality::QualityResult quality(const sim::AutograspResult& grasp, const Pose& T_world_object,
                                 bool epsilon_only) const;
};

}  // namespace tg::experience
