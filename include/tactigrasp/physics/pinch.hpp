#pragma once
// The analytic two-finger pinch (the lift test's validation): a parallel-jaw gripper held palm-down
// over an upright object on the table, jaws squeezing its sides with a force N each. By
// Coulomb the object holds iff 2 mu N >= m g (the lift's acceleration raises the need by a
// few per cent: critical N measured x1.08-1.22 of m g / (2 mu) with QuickStep).
#include <vector>

#include "tactigrasp/physics/lift_test.hpp"

namespace tg::physics {

/// An executed pinch ready for run_lift_test.
struct PinchSetup {
  LiftObject object;
  Pose T_world_palm = Pose::Identity();
  hand::HandState state;
};

/// `hand` must have one prismatic closing DOF whose first joint's child link carries a box
/// whose +x face is the inner jaw face, the jaws closing along palm x (models/hands/
/// parallel_jaw). `mesh` is centred at its bounding-box centre with z up; it is stood on the
/// table (z = table_height), the palm sits `clearance` above its top and the jaws open to
/// `gap` from its sides (half_width = its half extent along x). Throws tg::Error if the jaws
/// cannot open that far or the hand does not fit the description.
PinchSetup make_pinch(const hand::HandModel& hand, const geometry::TriMesh& mesh, double mass_kg,
                      double table_height = 0.0, double gap = 5e-4, double clearance = 5e-3);

/// One case of the 24-case table and its outcome.
struct PinchCase {
  std::string object;     ///< "cube" or "cylinder"
  double mu = 1.0;
  double force = 5.0;     ///< N per jaw
  bool expected_hold = false;  ///< 2 mu N >= m g
  LiftResult result;
  bool agrees() const { return expected_hold == (result.score > 0); }
};

/// The test objects: a 60 mm cube (12 triangles) and a cylinder r 30 mm, h 120 mm
/// with 2,000 triangles; 0.3 kg each.
geometry::TriMesh pinch_cube();
geometry::TriMesh pinch_cylinder();
constexpr double kPinchMass = 0.3;

/// Runs one case (options.mu and options.squeeze_force are set from the case).
PinchCase run_pinch_case(const hand::HandModel& hand, const std::string& object, double mu, double force,
                         LiftOptions options = {});

/// Smallest jaw force that holds (score > 0), by bisection on [lo, hi] to `tolerance` N.
double critical_pinch_force(const hand::HandModel& hand, const std::string& object, double mu, double lo, double hi,
                            double tolerance, LiftOptions options = {});

}  // namespace tg::physics
