// Executes a Barrett BH8-280 grasp on a catalog object (the cylinder unless named) and
// prints its wrench-space quality: epsilon and volume of the grasp wrench space.
#include <cstdio>
#include <exception>
#include <string>

#include "tactigrasp/collision/world.hpp"
#include "tactigrasp/core/data_dir.hpp"
#include "tactigrasp/geometry/objects.hpp"
#include "tactigrasp/hand/hand_model.hpp"
#include "tactigrasp/quality/grasp_contacts.hpp"
#include "tactigrasp/quality/quality.hpp"
#include "tactigrasp/sim/autograsp.hpp"
#include "tactigrasp/sim/placement.hpp"

int main(int argc, char** argv) try {
  using namespace tg;
  const std::filesystem::path data = data_dir(TACTIGRASP_DATA_HINT);
  const auto hand = hand::HandModel::load((data / "models/hands/barrett_bh8_280").string());
  geometry::ResolveOptions objects;
  objects.catalog_path = (data / "models/objects/objects.yaml").string();
  const auto object = geometry::resolve_object(argc > 1 ? argv[1] : "cylinder", objects);

  // The world is the object frame. The open hand starts outside the object on the ray
  // from its centre of mass along +x, approaches until it touches, then closes.
  const hand::HandState open = hand.state_from_dofs(hand.default_dofs());
  const Pose T_object_palm =
      sim::palm_pose_from_direction(hand, open, object.mesh, object.mass.center_of_mass, Vec3::UnitX(), 0.0);
  collision::World world(hand, object.mesh);
  const sim::AutograspResult grasp = sim::autograsp(hand, world, T_object_palm, open);

  // Point contacts with the object's catalog friction; torques about its centre of mass.
  quality::Contact prototype;
  prototype.mu = object.info.friction;
  const auto contacts = quality::contacts_from_grasp(grasp.contacts, Pose::Identity(), prototype);
  const quality::QualityResult q =
      quality::evaluate(contacts, quality::object_wrench_options(object.mesh, object.mass.center_of_mass));

  std::printf("hand %s  object %s  contacts %zu\n", hand.name.c_str(), object.info.name.c_str(), contacts.size());
  std::printf("epsilon %.6g  volume %.6g  (%s)\n", q.epsilon, q.volume, quality::to_string(q.status));
  return 0;
} catch (const std::exception& e) {
  std::fprintf(stderr, "error: %s\n", e.what());
  return 2;
}
