#include "tactigrasp/planning/explore.hpp"

#include <omp.h>

#include <chrono>
#include <cmath>

#include "tactigrasp/collision/world.hpp"
#include "tactigrasp/core/error.hpp"

namespace tg::planning {

const char* to_string(ExplorationStatus s) { return s == ExplorationStatus::ok ? "ok" : "no_contact"; }

void ExploreOptions::validate() const {
  auto range = [](double lo, double hi, const char* field) {
    if (!(std::isfinite(lo) && std::isfinite(hi) && lo <= hi))
      throw Error(std::string("ExploreOptions.") + field + ": expected finite bounds with min <= max (metres)");
  };
  range(x_min, x_max, "x_min/x_max");
  range(z_min, z_max, "z_min/z_max");
  if (!(step > 0 && std::isfinite(step))) throw Error("ExploreOptions.step: expected a finite length > 0 (metres)");
  if ((x_max - x_min) / step > 1000 || (z_max - z_min) / step > 1000)
    throw Error("ExploreOptions.step: more than 1000 waypoints per axis");
  if (threads < 0) throw Error("ExploreOptions.threads: expected >= 0");
  move.validate();
  tactile.validate();
}

std::vector<Vec3> ExploreOptions::waypoints() const {
  // + 1e-9: a range that is a whole number of steps includes its end.
  const int nx = static_cast<int>(std::floor((x_max - x_min) / step + 1e-9)) + 1;
  const int nz = static_cast<int>(std::floor((z_max - z_min) / step + 1e-9)) + 1;
  std::vector<Vec3> w;
  for (int k = 0; k < nz; ++k)
    for (int i = 0; i < nx; ++i) w.emplace_back(x_min + i * step, 0.0, z_min + k * step);
  return w;
}

ExplorationResult explore(const sim::Scene& scene, const Pose& T_world_start, const Eigen::VectorXd& dofs,
                          const ExploreOptions& options) {
  options.validate();
  const hand::HandModel& hand = scene.hand();
  if (dofs.size() != hand.num_dofs())
    throw Error("explore: expected " + std::to_string(hand.num_dofs()) + " DOF values, got " + std::to_string(dofs.size()));
  const auto t0 = std::chrono::steady_clock::now();
  const sim::TactileSensor sensor(hand, options.tactile);  // built once, shared (read-only)
  const geometry::SurfaceIndex index(scene.mesh(), options.tactile.soft.fit.radius);
  const std::vector<Vec3> offsets = options.waypoints();
  const int n = static_cast<int>(offsets.size());

  ExplorationResult r;
  r.T_world_frame = T_world_start;
  r.waypoints.resize(n);
  std::vector<std::vector<ExplorationPoint>> found(n);
  const Pose T_frame_world = T_world_start.inverse();
  const int threads = options.threads > 0 ? options.threads : omp_get_max_threads();
#pragma omp parallel num_threads(threads)
  {
    sim::Scene own = scene;  // one world per thread
    collision::World& world = own.world();
#pragma omp for schedule(dynamic)
    for (int w = 0; w < n; ++w) {
      const Pose T_world_waypoint = T_world_start * Eigen::Translation3d(offsets[w]);
      // Sec. 4.6 moves: open, back off, guarded move to the waypoint, close.
      const sim::AutograspResult g = sim::execute_adjustment(hand, world, T_world_waypoint, dofs, options.move);
      r.waypoints[w].offset = offsets[w];
      r.waypoints[w].status = g.status;
      if (g.status == sim::AutograspStatus::in_collision_at_start || g.contacts.empty()) continue;
      const sim::TactileReading reading = sim::read_tactile(sensor, index, scene.object_pose(), g);
      const Pose T_frame_palm = T_frame_world * g.T_world_palm;
      for (const auto& c : reading.contacts) {
        ExplorationPoint p;
        p.position = T_frame_palm * c.position;  // Eq. 1, then into the start palm frame
        p.normal = T_frame_palm.linear() * (c.orientation * Vec3::UnitZ());
        p.cell = c.cell;
        p.pad = c.pad;
        p.link = c.link;
        p.waypoint = w;
        p.force = c.force;
        found[w].push_back(p);
      }
      r.waypoints[w].points = static_cast<int>(found[w].size());
    }
  }

  // Groups in link order, points in waypoint order: independent of the threads.
  for (int link = 0; link < static_cast<int>(hand.links.size()); ++link) {
    PointGroup g;
    g.link = link;
    for (const auto& pad : hand.pads)
      if (pad.link == link) g.name += (g.name.empty() ? "" : "+") + pad.name;
    if (g.name.empty()) continue;
    for (const auto& f : found)
      for (const auto& p : f)
        if (p.link == link) g.points.push_back(p);
    r.groups.push_back(std::move(g));
  }
  for (const auto& w : r.waypoints) r.waypoints_with_contact += w.points > 0;
  r.status = r.waypoints_with_contact > 0 ? ExplorationStatus::ok : ExplorationStatus::no_contact;
  r.message = std::to_string(r.waypoints_with_contact) + " of " + std::to_string(n) + " waypoints activated cells";
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

std::vector<Patch> fit_patches(const hand::HandModel& hand, const ExplorationResult& exploration,
                               const PatchFitOptions& options) {
  std::vector<Patch> patches;
  for (const auto& g : exploration.groups) {
    std::vector<Vec3> points, normals;
    for (const auto& p : g.points) {
      points.push_back(p.position);
      normals.push_back(p.normal);
    }
    patches.push_back(fit_patch(g.name, hand.links[g.link].name, std::move(points), std::move(normals), options));
  }
  return patches;
}

PatchSet make_patch_set(const sim::Scene& scene, const ExplorationResult& exploration, const Eigen::VectorXd& dofs,
                        std::vector<Patch> patches, const PatchFitOptions& options) {
  const hand::HandModel& hand = scene.hand();
  PatchSet s;
  s.hand = hand.name;
  s.T_frame_palm = Pose::Identity();
  s.dofs = dofs;
  for (const auto& d : hand.dofs) s.dof_names.push_back(d.name);
  s.T_world_frame = exploration.T_world_frame;
  s.fit = options;
  s.patches = std::move(patches);
  s.has_table = scene.table().has_value();
  if (scene.table())
    s.table_normal = half_space_in_frame(s.T_world_frame, scene.table()->normal, scene.table()->offset, s.table_offset);
  return s;
}

Vec3 half_space_in_frame(const Pose& T_world_frame, const Vec3& normal, double offset, double& frame_offset) {
  // n.x <= c in the world is (R^T n).y <= c - n.t for x = T y (n unit).
  const Vec3 n = normal.normalized();
  frame_offset = offset / normal.norm() - n.dot(T_world_frame.translation());
  return T_world_frame.linear().transpose() * n;
}

}  // namespace tg::planning
