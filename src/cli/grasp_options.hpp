#pragma once
// Shared by `grasp`, `demo`, `quality` and `experiment`: the grasp options (what to grasp
// and how), loading the hand and object, and running sim::autograsp.
#include <CLI/CLI.hpp>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "cli/shipped.hpp"
#include "tactigrasp/core/pose.hpp"
#include "tactigrasp/experience/database.hpp"
#include "tactigrasp/geometry/objects.hpp"
#include "tactigrasp/hand/hand_model.hpp"
#include "tactigrasp/sim/autograsp.hpp"
#include "tactigrasp/sim/grasp_request.hpp"
#include "tactigrasp/sim/placement.hpp"
#include "tactigrasp/sim/scene.hpp"

namespace tg::cli {

/// An experience spec's hand and catalog, or the defaults when it names none.
std::string hand_of(const experience::ExperienceSpec& spec);
std::string catalog_of(const experience::ExperienceSpec& spec);

/// Prints an object's loading warnings (repairs) to stderr.
void print_warnings(const geometry::ResolvedObject& object);

/// The options of `tactigrasp grasp` that say what to grasp and how (sim::GraspRequest).
struct GraspArgs {
  std::string hand = kDefaultHand.path();
  std::string object;
  std::string catalog = kDefaultCatalog.path();
  double scale_to = 0;
  std::string approach_dir;
  double roll = 0;
  std::optional<double> spread;  ///< unset: the hand's default
  std::string grasp_file;
  bool no_approach = false;
  bool table = false;              ///< the command's default; `lift` and `query` stand the object on the table
  std::vector<double> pose_error;  ///< x, y (m), theta (deg); empty: none
};

/// Registers the GraspArgs options (--hand, --object, --catalog, --scale-to, --approach-dir,
/// --roll, --spread, --grasp, --no-approach, --table/--no-table, --pose-error) on `cmd`,
/// bound to `args`; set args.table first to the command's default.
void add_grasp_options(CLI::App& cmd, GraspArgs& args);

/// The library request the options make (--approach-dir parsed: errors name the flag).
sim::GraspRequest to_request(const GraspArgs& args);

/// The palm start pose (object frame) and DOFs the options give, before any motion: the
/// grasp file, or the palm placed from --approach-dir/--roll; --spread overrides.
sim::GraspSpec start_grasp(const GraspArgs& args, const sim::Scene& scene);

/// The scene the options name: the world is the object frame, or with --table the object
/// stands with its lowest point on the table top z = 0; --pose-error moves the true object.
/// The scene points to `hand`.
sim::Scene grasp_scene(const GraspArgs& args, const hand::HandModel& hand);

/// An executed grasp, with the hand its scene points to.
struct GraspRun {
  std::unique_ptr<const hand::HandModel> hand;
  sim::Scene scene;
  Pose T_start = Pose::Identity();  ///< palm pose before the approach (object frame)
  sim::AutograspResult result;      ///< world frame
};

/// Validates the options, places the palm (grasp file or approach direction) on the nominal
/// object and runs sim::autograsp on the true one (sim::execute_grasp); with --table the
/// table also blocks the hand. Throws tg::Error for bad options or files.
GraspRun execute_grasp(const GraspArgs& args);

}  // namespace tg::cli
