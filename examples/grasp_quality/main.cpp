// Executes a Barrett BH8-280 grasp on a catalog object (the cylinder unless named) and
// prints its wrench-space quality: epsilon and volume of the grasp wrench space.
#include <cstdio>
#include <exception>
#include <string>

#include "tactigrasp/core/data_dir.hpp"
#include "tactigrasp/hand/hand_model.hpp"
#include "tactigrasp/sim/grasp_quality.hpp"
#include "tactigrasp/sim/grasp_request.hpp"
#include "tactigrasp/sim/scene.hpp"

int main(int argc, char** argv) try {
  using namespace tg;
  const std::filesystem::path data = data_dir(TACTIGRASP_DATA_HINT);
  const auto hand = hand::HandModel::load((data / "models/hands/barrett_bh8_280").string());

  // What to grasp and how: the open hand starts outside the object on the ray from its
  // centre of mass along +x, approaches until it touches, then closes. No table: the
  // world is the object frame.
  sim::GraspRequest request;
  request.object = argc > 1 ? argv[1] : "cylinder";
  request.catalog = (data / "models/objects/objects.yaml").string();
  request.approach_dir = Vec3::UnitX();
  sim::Scene scene = sim::request_scene(hand, request);
  const sim::AutograspResult grasp = sim::execute_grasp(scene, sim::request_start(request, scene));

  // Point contacts with the object's catalog friction; torques about its centre of mass.
  const auto& object = scene.object();
  const sim::GraspQuality quality(object.mesh, object.mass.center_of_mass, scene.friction(), quality::GwsType::l1,
                                  /*cone_edges=*/8);
  const quality::QualityResult q = quality(grasp.contacts, scene.object_pose(), /*epsilon_only=*/false);

  std::printf("hand %s  object %s  contacts %zu\n", hand.name.c_str(), object.info.name.c_str(),
              grasp.contacts.size());
  std::printf("epsilon %.6g  volume %.6g  (%s)\n", q.epsilon, q.volume, quality::to_string(q.status));
  return 0;
} catch (const std::exception& e) {
  std::fprintf(stderr, "error: %s\n", e.what());
  return 2;
}
