#include "tactigrasp/sim/scene.hpp"

#include "tactigrasp/core/error.hpp"
#include "tactigrasp/sim/pose_error.hpp"

namespace tg::sim {

namespace {

std::unique_ptr<collision::World> make_world(const hand::HandModel& hand, const geometry::TriMesh& mesh,
                                             const std::optional<Table>& table, const Pose& T_world_object) {
  auto w = std::make_unique<collision::World>(hand, mesh);
  w->set_object_pose(T_world_object);
  if (table) w->set_table(table->normal, table->offset);
  return w;
}

}  // namespace

Scene::Scene(const hand::HandModel& hand, std::shared_ptr<const geometry::ResolvedObject> object,
             std::optional<Table> table, const Pose& T_world_object)
    : hand_(&hand), object_(std::move(object)), table_(table), T_world_nominal_(T_world_object) {
  if (!object_) throw Error("sim::Scene: a scene needs an object");
  surface_ = std::make_shared<const geometry::SurfaceIndex>(object_->mesh);
  world_ = make_world(*hand_, object_->mesh, table_, T_world_nominal_);
}

Scene Scene::free_space(const hand::HandModel& hand, std::shared_ptr<const geometry::ResolvedObject> object) {
  return Scene(hand, std::move(object), std::nullopt, Pose::Identity());
}

Scene Scene::on_table(const hand::HandModel& hand, std::shared_ptr<const geometry::ResolvedObject> object) {
  if (!object) throw Error("sim::Scene: a scene needs an object");
  const Pose T = table_top_pose(object->mesh);
  return Scene(hand, std::move(object), Table{}, T);
}

Scene::Scene(const Scene& o)
    : hand_(o.hand_), object_(o.object_), surface_(o.surface_), table_(o.table_), T_world_nominal_(o.T_world_nominal_),
      world_(make_world(*hand_, object_->mesh, table_, o.object_pose())) {}

Scene& Scene::operator=(const Scene& o) {
  if (this != &o) *this = Scene(o);
  return *this;
}

Scene::Scene(Scene&&) noexcept = default;
Scene& Scene::operator=(Scene&&) noexcept = default;
Scene::~Scene() = default;

const Pose& Scene::object_pose() const { return world_->object_pose(); }

void Scene::set_object_pose(const Pose& T_world_object) { world_->set_object_pose(T_world_object); }

AutograspResult execute_grasp(Scene& scene, const GraspSpec& grasp, const AutograspOptions& options) {
  const hand::HandModel& hand = scene.hand();
  return autograsp(hand, scene.world(), scene.nominal_object_pose() * grasp.T_object_palm,
                   hand.state_from_dofs(grasp.dofs), options);
}

std::shared_ptr<const geometry::ResolvedObject> load_object(const std::string& name_or_file,
                                                            const geometry::ResolveOptions& options) {
  return std::make_shared<const geometry::ResolvedObject>(geometry::resolve_object(name_or_file, options));
}

}  // namespace tg::sim
