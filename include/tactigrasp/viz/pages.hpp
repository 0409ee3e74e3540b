#pragma once
// The viewer pages of the toolkit's results (`tactigrasp view`, `Grasp.to_html` in Python):
//   grasp    object, table, hand links in their executed pose, contacts with their normals
//            and friction cones, the tactile cells coloured by force with a legend, ε, volume;
//   plan     the best grasps of a plan on a timeline, and the convergence curve;
//   patches  an exploration's points per pad, the fitted quadric patches (Eq. 8) as surfaces,
//            the true object as a ghost, the RMS per patch;
//   lift     a lift test's recorded object motion against the palm;
//   trial    a closed-loop trial (Fig. 2): each visited state a step with the hand there,
//            the estimate and the distance, then the lift's recorded object motion.
// Objects above ViewOptions::max_triangles are decimated for display (viz::display_mesh),
// and the page says so; the figures always come from the full mesh.
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "tactigrasp/experiments/closed_loop.hpp"
#include "tactigrasp/physics/lift_test.hpp"
#include "tactigrasp/pipeline/pipeline.hpp"
#include "tactigrasp/planning/patches.hpp"
#include "tactigrasp/planning/planner.hpp"
#include "tactigrasp/quality/quality.hpp"
#include "tactigrasp/sim/scene.hpp"
#include "tactigrasp/viz/page.hpp"

namespace tg::viz {

struct ViewOptions {
  /// Object meshes with more triangles are decimated for display (20000 draw at 60 fps on
  /// integrated graphics).
  std::size_t max_triangles = 20000;
  void validate() const;  ///< throws tg::Error naming the field
};

/// An executed grasp as the pages show it.
struct GraspState {
  std::string label;
  sim::AutograspResult grasp;          ///< world frame
  std::vector<double> tactile;         ///< one force per cell (N); empty: no reading
  std::optional<quality::QualityResult> quality;
};

/// The grasp read by the pads (sim::read_tactile, default options) and scored as `tactigrasp
/// quality` scores it by default (point contacts, the object's friction, L1, 8 cone edges).
GraspState grasp_state(const sim::Scene& scene, sim::AutograspResult grasp, std::string label = "grasp");

Page grasp_page(const sim::Scene& scene, const GraspState& grasp, const ViewOptions& options = {});

/// `grasps`: the plan's best grasps, executed, best first; `trace`: the convergence trace
/// (empty: no chart).
Page plan_page(const sim::Scene& scene, const std::vector<GraspState>& grasps,
               std::span<const planning::TracePoint> trace, const ViewOptions& options = {});

/// `truth`: the scene the exploration ran in (its true object drawn as a ghost), or null.
/// The patch set's frame is placed in the world by its T_world_frame.
Page patches_page(const hand::HandModel& hand, const planning::PatchSet& set, const sim::Scene* truth,
                  const ViewOptions& options = {});

/// The lift test of `grasp` in `scene`; `trace`: its recorded samples (T_palm_object).
Page lift_page(const sim::Scene& scene, const GraspState& grasp, std::span<const physics::TracePoint> trace,
               const ViewOptions& options = {});

/// A replayed closed-loop trial; `recorded`: the same trial's trace as the run wrote it
/// (traces.csv), compared state by state on the page (null: not compared).
Page trial_page(const experiments::ClosedLoopReplay& replay, const pipeline::LabelledTrace* recorded,
                const ViewOptions& options = {});

/// Whether two traces of one trial visited the same states with the same figures (the wall
/// times aside; numbers as traces.csv writes them).
bool same_trace(const std::vector<pipeline::TraceStep>& a, const std::vector<pipeline::TraceStep>& b);

/// A lift recording as `lift --record` writes it (physics::write_trace_csv); tg::Error names
/// the file and line.
std::vector<physics::TracePoint> read_lift_recording(const std::string& path);

}  // namespace tg::viz
