#pragma once
// The layouts in which the batch commands' results travel between ranks (core/bytes.hpp):
// every field, so that rank 0 writes what one process would have written; and the two
// exchanges the commands share (share, gather_items).
#include <cstddef>
#include <vector>

#include "tactigrasp/core/bytes.hpp"
#include "tactigrasp/core/ranks.hpp"
#include "tactigrasp/experience/database.hpp"
#include "tactigrasp/experiments/adjust.hpp"
#include "tactigrasp/experiments/patches.hpp"
#include "tactigrasp/geometry/trimesh.hpp"
#include "tactigrasp/learning/store.hpp"
#include "tactigrasp/physics/lift_test.hpp"
#include "tactigrasp/planning/patches.hpp"
#include "tactigrasp/planning/planner.hpp"

namespace tg::sim {
template <class A>
void visit(A& a, TactileContact& c) {
  a(c.cell, c.pad, c.link, c.position, c.orientation, c.force);
}
template <class A>
void visit(A& a, PoseError& e) {
  a(e.x, e.y, e.z, e.roll, e.pitch, e.theta);
}
}  // namespace tg::sim

namespace tg::sim {
template <class A>
void visit(A& a, GraspSpec& g) {
  a(g.T_object_palm, g.dofs);
}
}  // namespace tg::sim

namespace tg::geometry {
template <class A>
void visit(A& a, TriMesh& m) {
  a(m.vertices, m.faces);
}
}  // namespace tg::geometry

namespace tg::learning {
template <class A>
void visit(A& a, ObjectRow& o) {
  a(o.id, o.name, o.family, o.source, o.mass_kg, o.size, o.attempts, o.grasps, o.rejected_pads, o.rejected_failed,
    o.seconds);
}
template <class A>
void visit(A& a, GraspRecord& r) {
  a(r.object_id, r.object, r.family, r.grasp_index, r.attempt, r.sampler, r.planned_grasp, r.start, r.pose_error,
    r.T_object_palm, r.dofs, r.joints, r.frame, r.contacts, r.pads, r.epsilon, r.volume, r.label);
}
}  // namespace tg::learning

namespace tg::physics {
template <class A>
void visit(A& a, LinkForce& f) {
  a(f.link, f.name, f.normal_squeeze, f.normal_end, f.normal_peak);
}
template <class A>
void visit(A& a, TracePoint& t) {
  a(t.time, t.phase, t.position, t.quaternion_wxyz, t.slip_distance, t.slip_angle, t.object_height, t.hand_contacts,
    t.normal_force);
}
template <class A>
void visit(A& a, LiftResult& r) {
  a(r.status, r.message, r.score, r.fell, r.moved, r.end_reason, r.ended_at, r.ended_phase, r.last_contact_at,
    r.peak_slip_distance, r.peak_slip_angle, r.rise, r.final_hand_contacts, r.forces, r.normal_force_squeeze,
    r.normal_force_end, r.delivered, r.joint_limit, r.peak_joint_effort, r.breakaway_joints, r.simulated_time,
    r.wall_time, r.steps, r.trace);
}
}  // namespace tg::physics

namespace tg::experience {
template <class A>
void visit(A& a, StableGrasp& s) {
  a(s.id, s.object_id, s.grasp_index, s.T_object_start, s.start_dofs, s.T_object_palm, s.dofs, s.joints, s.selected,
    s.frame, s.contacts, s.status, s.epsilon, s.volume);
}
template <class A>
void visit(A& a, ExperienceRecord& e) {
  a(e.stable_id, e.index, e.perturbation.error, e.perturbation.spread, e.status, e.T_object_palm, e.adj.motion,
    e.adj.selected, e.dofs, e.joints, e.selected, e.frame, e.contacts);
}
}  // namespace tg::experience

namespace tg::planning {
template <class A>
void visit(A& a, TracePoint& t) {
  a(t.evaluation, t.seconds, t.best_energy, t.best_epsilon);
}
template <class A>
void visit(A& a, StartResult& s) {
  a(s.start, s.space, s.evaluations, s.seconds, s.best_energy, s.best_epsilon, s.first_target_evaluation,
    s.first_target_seconds, s.stop, s.trace);
}
template <class A>
void visit(A& a, Evaluation& e) {
  a(e.status, e.energy, e.epsilon, e.volume, e.volume_computed, e.contact_energy, e.grasp_status, e.contacts);
}
template <class A>
void visit(A& a, PlannedGrasp& g) {
  a(g.grasp, g.x, g.start, g.space, g.evaluation, g.yaml);
}
template <class A>
void visit(A& a, PatchFitOptions& o) {
  a(o.loss, o.loss_scale, o.outlier_distance, o.ridge, o.max_iterations, o.min_points, o.mesh_margin, o.mesh_cells);
}
template <class A>
void visit(A& a, Patch& p) {
  a(p.name, p.link, p.points, p.pad_normals, p.status, p.T_ref_patch, p.coefficients, p.extent, p.rms, p.rms_all,
    p.outliers);
}
template <class A>
void visit(A& a, PatchSet& s) {
  a(s.hand, s.T_frame_palm, s.dofs, s.dof_names, s.has_table, s.table_normal, s.table_offset, s.T_world_frame, s.fit,
    s.patches);
}
}  // namespace tg::planning

namespace tg::experiments {
template <class A>
void visit(A& a, AdjustStep& s) {
  a(s.epsilon, s.distance, s.decision, s.status, s.contacts);
}
template <class A>
void visit(A& a, AdjustTrial& t) {
  a(t.object, t.trial, t.error.error, t.error.spread, t.steps);
}
template <class A>
void visit(A& a, PatchesTrial& t) {
  a(t.object, t.trial, t.error, t.eps_initial, t.eps_patches, t.eps_patch_plan, t.eps_true_plan, t.patch_found,
    t.true_found, t.points, t.patches, t.mesh_rms, t.points_rms, t.explore_s, t.fit_s, t.plan_s, t.true_plan_s);
}
template <class A>
void visit(A& a, PatchesPicture& p) {
  a(p.object, p.set, p.truth);
}

/// Rank 0's value of `v`, on every rank (every rank calls it).
template <class T>
void share(const Ranks& ranks, T& v) {
  if (ranks.size() == 1) return;
  ByteWriter w;
  w(v);
  ByteReader(ranks.broadcast(w.take()))(v);
}

/// Work items computed round robin (rank r computed items r, r + N, ...: Ranks::owns) put
/// together on rank 0: `fields(archive, item)` names what of an item travels (its result).
/// Every rank calls it; the other ranks' items are left as they were.
template <class T, class Fields>
void gather_items(const Ranks& ranks, std::vector<T>& items, Fields fields) {
  if (ranks.size() == 1) return;
  const auto n = static_cast<std::size_t>(ranks.size());
  ByteWriter w;
  for (std::size_t i = static_cast<std::size_t>(ranks.rank()); i < items.size(); i += n) fields(w, items[i]);
  const std::vector<std::string> shares = ranks.gather(w.take());
  for (std::size_t r = 1; r < shares.size(); ++r) {
    ByteReader in{shares[r]};
    for (std::size_t i = r; i < items.size(); i += n) fields(in, items[i]);
    if (!in.at_end()) throw Error("message from another rank: longer than its items");
  }
}

/// The same, for items that travel whole (their visit layout).
template <class T>
void gather_items(const Ranks& ranks, std::vector<T>& items) {
  gather_items(ranks, items, [](auto& archive, T& item) { archive(item); });
}
}  // namespace tg::experiments
