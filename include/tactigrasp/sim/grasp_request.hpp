#pragma once
// What to grasp and how, as `tactigrasp grasp`, `quality` and `lift` and the runs of a
// lift-batch spec state it: an object (catalog name or mesh file, optionally scaled), free
// space or a table, where the object really is (a pose error from where it was placed),
// and the palm's start: a grasp file, or a side approach along a direction with a roll,
// the spread DOF optionally set. Every command that executes a grasp builds its scene
// from a request, so the same request gives the same executed grasp in `grasp`, `quality`
// and `lift`. Each field has the same name as the YAML key and (with dashes) the
// command-line flag.
#include <optional>
#include <string>

#include "tactigrasp/hand/hand_model.hpp"
#include "tactigrasp/sim/placement.hpp"
#include "tactigrasp/sim/pose_error.hpp"
#include "tactigrasp/sim/scene.hpp"

namespace tg::sim {

struct GraspRequest {
  std::string object;                ///< catalog name or mesh file (OFF, OBJ, PLY, STL)
  std::string catalog;               ///< objects.yaml for names; "" or a missing file: mesh files only
  double scale_to = 0;               ///< metres: > 0 scales the largest bounding-box side to this and recentres
  bool on_table = false;             ///< stand the object on the table z = 0 (which also blocks the hand)
  /// The true object moved from its nominal pose (sim::apply_pose_error about the centre of
  /// mass, after the start pose was placed on the nominal object): the paper's pose error.
  PoseError pose_error;
  std::string grasp;                 ///< grasp file: palm pose (object frame) and DOF values
  std::optional<Vec3> approach_dir;  ///< palm on the ray from the centre of mass along this (default +x)
  double roll = 0;                   ///< rad, of the palm about the approach direction
  std::optional<double> spread;      ///< rad, the spread DOF's value (default: the hand's)
  bool approach = true;              ///< false: close from the start pose without approaching
  void validate() const;             ///< throws tg::Error naming the field
};

/// The request's scene: its object resolved and placed (free space, or on the table), the
/// true object moved by the pose error (nominal_object_pose() stays). Loading warnings (repairs) are in scene.object().warnings. The scene points to `hand`.
Scene request_scene(const hand::HandModel& hand, const GraspRequest& request);

/// The palm start pose (object frame) and DOFs the request gives, before any motion: the
/// grasp file, or the palm placed from approach_dir and roll; `spread` overrides.
/// Throws tg::Error naming the field for a spread outside its limits or a hand without a
/// spread DOF.
GraspSpec request_start(const GraspRequest& request, const Scene& scene);

}  // namespace tg::sim
