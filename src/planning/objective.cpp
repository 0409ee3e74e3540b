#include "tactigrasp/planning/objective.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "tactigrasp/core/error.hpp"
#include "tactigrasp/core/rng.hpp"
#include "tactigrasp/sim/grasp_quality.hpp"

namespace tg::planning {

const char* to_string(EvaluationStatus s) {
  switch (s) {
    case EvaluationStatus::force_closure: return "force_closure";
    case EvaluationStatus::no_force_closure: return "no_force_closure";
    case EvaluationStatus::infeasible: return "infeasible";
  }
  return "?";
}

void ObjectiveOptions::validate() const {
  if (!(mu >= 0 && std::isfinite(mu))) throw Error("ObjectiveOptions.mu: expected a finite coefficient >= 0");
  if (cone_edges < 3) throw Error("ObjectiveOptions.cone_edges: expected at least 3");
  if (!(infeasible_energy > 0 && std::isfinite(infeasible_energy)))
    throw Error("ObjectiveOptions.infeasible_energy: expected a finite value > 0");
  if (surface_samples < 1) throw Error("ObjectiveOptions.surface_samples: expected at least 1");
  if (!(torque_scale >= 0 && std::isfinite(torque_scale)))
    throw Error("ObjectiveOptions.torque_scale: expected a finite length >= 0 (0: from the mesh)");
  if (use_table && !(table_normal.allFinite() && table_normal.norm() > 0 && std::isfinite(table_offset)))
    throw Error("ObjectiveOptions.table_normal/table_offset: expected a finite non-zero normal and a finite offset");
  autograsp.validate();
  robustness.validate();
}

namespace {
constexpr std::uint64_t kSampleSeed = 0x5eed5a3b1e;  // fixed: the objective is a function
constexpr double kMm = 1000.0;
constexpr double kAlignmentWeight = 50.0;  // GraspIt! contact energy: |d| + 50 (1 - n.d^)
}  // namespace

Objective::Objective(const hand::HandModel& hand, const geometry::TriMesh& object, const Vec3& center_of_mass,
                     ObjectiveOptions options, const quality::MeasureRegistry& measures)
    : hand_(hand), object_(object), com_(center_of_mass), options_(std::move(options)) {
  options_.validate();
  measure_ = measures.get(options_.measure, "ObjectiveOptions.measure");
  if (object.empty()) throw Error("planning objective: the object mesh is empty");
  wrench_options_ = sim::object_wrench_options(object, center_of_mass);
  wrench_options_.cone_edges = options_.cone_edges;
  if (options_.torque_scale > 0) wrench_options_.torque_scale = options_.torque_scale;
  wrench_options_.validate();
  if (measure_.over_pose_errors) {
    const sim::RobustnessOptions& r = options_.robustness;
    pose_errors_ = sim::sample_pose_errors(r.range, r.distribution, r.samples, r.seed);
    const Pose& T = options_.T_world_object;
    const Pose T_inv = T.inverse();
    for (const sim::PoseError& e : pose_errors_) displaced_.push_back(T_inv * sim::apply_pose_error(T, e, T * center_of_mass));
  }

  // Area-weighted surface samples: cumulative areas, then a seeded draw per sample.
  std::vector<double> cumulative(object.num_faces());
  double total = 0;
  for (std::size_t f = 0; f < object.num_faces(); ++f) {
    const auto& t = object.faces[f];
    total += 0.5 * (object.vertices[t[1]] - object.vertices[t[0]]).cross(object.vertices[t[2]] - object.vertices[t[0]]).norm();
    cumulative[f] = total;
  }
  const int m = options_.surface_samples;
  samples_.resize(3, m);
  sample_normals_.resize(3, m);
  Rng rng(kSampleSeed);
  for (int i = 0; i < m; ++i) {
    const auto it = std::lower_bound(cumulative.begin(), cumulative.end(), rng.uniform() * total);
    const std::size_t f = std::min<std::size_t>(it - cumulative.begin(), object.num_faces() - 1);
    const auto& t = object.faces[f];
    double u = rng.uniform(), v = rng.uniform();
    if (u + v > 1) u = 1 - u, v = 1 - v;
    samples_.col(i) = object.vertices[t[0]] + u * (object.vertices[t[1]] - object.vertices[t[0]]) +
                      v * (object.vertices[t[2]] - object.vertices[t[0]]);
    sample_normals_.col(i) = object.face_normal(f);
  }
}

collision::World Objective::make_world() const {
  collision::World world(hand_, object_);
  if (options_.use_table) world.set_table(options_.table_normal, options_.table_offset);
  return world;
}

double Objective::contact_energy(const Pose& T_object_palm, const hand::Kinematics& k) const {
  if (hand_.virtual_contacts.empty()) return 0.0;
  double sum = 0;
  for (const auto& vc : hand_.virtual_contacts) {
    const Pose T = T_object_palm * k.T_palm_link[vc.link];
    const Vec3 p = T * vc.point;
    const Vec3 n = T.linear() * vc.normal;
    Eigen::Index nearest = 0;
    (samples_.colwise() - p).colwise().squaredNorm().minCoeff(&nearest);
    const Vec3 d = samples_.col(nearest) - p;
    const double dist = d.norm();
    // The contact's normal should point at the surface; touching (d ~ 0) counts as aligned.
    const double alignment = dist > 1e-9 ? n.dot(d / dist) : 1.0;
    sum += dist * kMm + kAlignmentWeight * (1.0 - alignment);
  }
  return sum / static_cast<double>(hand_.virtual_contacts.size());
}

Objective::Execution Objective::execute(const sim::GraspSpec& grasp, collision::World& world, bool full) const {
  Execution x;
  const hand::HandState start = hand_.state_from_dofs(grasp.dofs);
  x.grasp = sim::autograsp(hand_, world, grasp.T_object_palm, start, options_.autograsp);
  if (x.grasp.status == sim::AutograspStatus::in_collision_at_start) return x;
  quality::Contact prototype;
  prototype.mu = options_.mu;
  prototype.model = quality::ContactModel::point;
  const auto contacts = sim::quality_contacts(x.grasp.contacts, world.object_pose(), prototype);
  if (contacts.empty()) return x;
  // The same path as `tactigrasp quality`: build the wrench set, then evaluate it.
  const quality::WrenchSetResult ws = quality::build_wrench_set(contacts, wrench_options_);
  if (ws.status == quality::WrenchStatus::ok) {
    quality::QualityOptions qo;
    qo.epsilon_only = !full && !measure_.needs_volume;
    x.quality = quality::evaluate(ws.wrenches, qo);
  }
  return x;
}

namespace {
bool in_force_closure(const quality::QualityResult& q) {
  return q.status == quality::QualityStatus::ok && q.epsilon > 0;
}
}  // namespace

std::vector<double> Objective::sample_values(const sim::GraspSpec& grasp, collision::World& world) const {
  std::vector<double> values;
  values.reserve(displaced_.size());
  for (const Pose& T_object_displaced : displaced_) {
    world.set_object_pose(T_object_displaced);
    const quality::QualityResult q = execute(grasp, world, false).quality;
    values.push_back(in_force_closure(q) ? measure_.value(q) : 0.0);
  }
  world.set_object_pose(Pose::Identity());
  return values;
}

Evaluation Objective::evaluate(const sim::GraspSpec& grasp, collision::World& world, bool full) const {
  Evaluation e;
  const Execution x = execute(grasp, world, full);
  const sim::AutograspResult& r = x.grasp;
  e.grasp_status = r.status;
  if (r.status == sim::AutograspStatus::in_collision_at_start) {
    e.status = EvaluationStatus::infeasible;
    e.energy = options_.infeasible_energy;
    return e;
  }
  const quality::QualityResult& q = x.quality;
  e.contacts = static_cast<int>(std::count_if(r.contacts.begin(), r.contacts.end(), [](const sim::Contact& c) {
    return c.body == collision::Body::object;
  }));
  e.epsilon = q.epsilon;
  e.volume = q.volume;
  e.volume_computed = q.volume_computed;
  if (in_force_closure(q)) {
    e.status = EvaluationStatus::force_closure;
    if (measure_.over_pose_errors) {
      e.robust = sim::robust_statistic(sample_values(grasp, world), options_.robustness);
      e.energy = -(measure_.energy_scale * *e.robust);
    } else {
      e.energy = -(measure_.energy_scale * measure_.value(q));
    }
    return e;
  }
  // GraspIt! (guided autograsp energy) scores the pre-grasp state: the pre-shaped hand
  // where the approach stopped, before the fingers close.
  e.status = EvaluationStatus::no_force_closure;
  const hand::HandState start = hand_.state_from_dofs(grasp.dofs);
  const Pose T_pre = grasp.T_object_palm * Eigen::Translation3d(hand_.approach_direction.normalized() * r.approach_travel);
  e.contact_energy = contact_energy(T_pre, hand_.forward_kinematics(start));
  e.energy = e.contact_energy;
  return e;
}

}  // namespace tg::planning
