#include "tactigrasp/pipeline/warm_start.hpp"

#include "tactigrasp/core/error.hpp"
#include "tactigrasp/sim/tactile.hpp"

namespace tg::pipeline {

std::vector<ExperienceGoal> experience_goals(const hand::HandModel& hand, const experience::ExperienceIndex& index,
                                             const experience::GraspSignature& gx, const Pose& T_frame_palm,
                                             const Eigen::VectorXd& dofs, int k, int local) {
  if (k < 1) throw Error("k_starts: expected >= 1 stable neighbours, got " + std::to_string(k));
  experience::AdjustOptions ao;
  ao.k = k;
  ao.local = local;
  const std::vector<int> sel = experience::selected_dofs(hand);
  std::vector<ExperienceGoal> goals;
  for (experience::NeighbourAdjustment& n : experience::neighbour_adjustments(index, gx, ao)) {
    ExperienceGoal g;
    g.goal.T_object_palm = T_frame_palm * n.adjustment.motion;
    g.goal.dofs = experience::adjusted_dofs(hand, sel, dofs, n.adjustment);
    g.neighbour = std::move(n);
    goals.push_back(std::move(g));
  }
  return goals;
}

experience::ExperienceIndex replanning_index(const experience::ExperienceData& data, const std::string& db,
                                             const hand::HandModel& hand, const std::string& object,
                                             std::vector<int>* stable_ids) {
  const auto it = data.metadata.find("hand");
  if (it != data.metadata.end() && it->second != hand.name)
    throw Error(db + ": metadata hand: the database was built for hand '" + it->second + "', not '" + hand.name + "'");
  if (!data.stable.empty() && data.stable[0].dofs.size() != hand.num_dofs())
    throw Error(db + ": stable_grasps dofs: " + std::to_string(data.stable[0].dofs.size()) + " values, hand '" +
                hand.name + "' has " + std::to_string(hand.num_dofs()) + " DOFs");
  int object_id = -1;
  for (const auto& o : data.objects)
    if (o.name == object) object_id = o.id;
  return experience::make_index(data, object_id, stable_ids);
}

ExperiencePlanOptions::ExperiencePlanOptions() { plan.mode = planning::PlanMode::warm; }

void ExperiencePlanOptions::validate() const {
  if (k_starts < 1) throw Error("k_starts: expected >= 1 stable neighbours, got " + std::to_string(k_starts));
  if (local < 1) throw Error("local: expected >= 1 local entries, got " + std::to_string(local));
  if (plan.mode == planning::PlanMode::global) throw Error("plan.mode: global searches the whole sphere, not from starts");
  plan.validate();
}

ExperiencePlan plan_from_experience(sim::Scene& scene, const experience::ExperienceIndex& index,
                                    const sim::GraspSpec& failed, const ExperiencePlanOptions& options) {
  options.validate();
  const hand::HandModel& hand = scene.hand();
  ExperiencePlan out;
  sim::AutograspOptions ao;
  ao.approach = options.plan.approach;
  out.failed = sim::execute_grasp(scene, failed, ao);
  const sim::TactileSensor sensor(hand);
  const sim::TactileReading reading = sim::read_tactile(sensor, scene.surface(), scene.object_pose(), out.failed);
  out.tactile_contacts = static_cast<int>(reading.contacts.size());
  out.pads_in_contact = reading.pads_in_contact;
  const experience::GraspSignature gx = experience::signature(
      reading.contacts, experience::selected_values(experience::selected_dofs(hand), out.failed.state.dofs));
  // Where the hand was, in the true object's frame: its start and its closed palm.
  const Pose T_object_world = scene.object_pose().inverse();
  const Pose T_object_start = T_object_world * scene.nominal_object_pose() * failed.T_object_palm;
  const Pose T_object_palm = T_object_world * out.failed.T_world_palm;
  out.goals = experience_goals(hand, index, gx, T_object_palm, failed.dofs, options.k_starts, options.local);
  // Each goal's start: the failed grasp's start relative to its closed palm, from the goal.
  const Pose T_palm_start = T_object_palm.inverse() * T_object_start;
  for (const ExperienceGoal& g : out.goals) out.starts.push_back({g.goal.T_object_palm * T_palm_start, g.goal.dofs});
  out.starts.push_back({T_object_start, failed.dofs});
  out.plan = planning::plan_in_scene(scene, out.starts.front(), options.plan,
                                     std::span(out.starts).subspan(1));
  return out;
}

}  // namespace tg::pipeline
