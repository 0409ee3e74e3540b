#include "tactigrasp/physics/pinch.hpp"

#include "tactigrasp/core/error.hpp"
#include "tactigrasp/geometry/primitives.hpp"

namespace tg::physics {

PinchSetup make_pinch(const hand::HandModel& hand, const geometry::TriMesh& mesh, double mass_kg, double table_height,
                      double gap, double clearance) {
  if (hand.num_dofs() != 1 || !hand.dofs[0].closes() ||
      hand.joints[hand.dofs[0].joints.front()].type != hand::Joint::Type::prismatic)
    throw Error("pinch: hand " + hand.name + " needs one prismatic closing DOF");
  const int leader = hand.dofs[0].joints.front();
  const auto& jaw = hand.links[hand.joints[leader].child_link];
  if (jaw.collision.empty() || jaw.collision.front().type != hand::Shape::Type::box)
    throw Error("pinch: the jaw link " + jaw.name + " needs a box collision shape");
  const auto box = mesh.bounding_box();
  const double half_width = 0.5 * box.sizes().x();

  // Inner face of the leader's jaw at DOF value 0, in the palm frame.
  const hand::Kinematics k0 = hand.forward_kinematics(hand.state_from_dofs(Eigen::VectorXd::Zero(1)));
  const auto& shape = jaw.collision.front();
  const Vec3 face = k0.T_palm_link[hand.joints[leader].child_link] * shape.T_link_shape * Vec3(0.5 * shape.box_size.x(), 0, 0);
  const double q = -face.x() - half_width - gap;
  if (q < hand.dofs[0].lower || q > hand.dofs[0].upper)
    throw Error("pinch: the jaws of " + hand.name + " cannot open to " + std::to_string(2 * (half_width + gap)) + " m");

  PinchSetup s;
  s.object = make_lift_object(mesh, mass_kg, 1000.0,
                              Pose(Eigen::Translation3d(-box.center().x(), -box.center().y(),
                                                        table_height - box.min().z())));
  // Palm down: its z (approach) along world -z, clearance above the object's top.
  const double top = table_height + box.sizes().z();
  s.T_world_palm = make_pose(Vec3(0, 0, top + clearance), Vec3::UnitX(), M_PI);
  s.state = hand.state_from_dofs(Eigen::VectorXd::Constant(1, q));
  return s;
}

geometry::TriMesh pinch_cube() { return geometry::make_box(Vec3(0.06, 0.06, 0.06)); }

geometry::TriMesh pinch_cylinder() { return geometry::make_cylinder(0.03, 0.12, 500); }

PinchCase run_pinch_case(const hand::HandModel& hand, const std::string& object, double mu, double force,
                         LiftOptions options) {
  if (object != "cube" && object != "cylinder") throw Error("pinch: unknown object '" + object + "' (cube, cylinder)");
  const PinchSetup s = make_pinch(hand, object == "cube" ? pinch_cube() : pinch_cylinder(), kPinchMass,
                                  options.table_height);
  options.mu = mu;
  options.squeeze_force = force;
  PinchCase c;
  c.object = object;
  c.mu = mu;
  c.force = force;
  c.expected_hold = 2 * mu * force >= kPinchMass * options.gravity;
  c.result = run_lift_test(hand, s.object, s.T_world_palm, s.state, options);
  return c;
}

double critical_pinch_force(const hand::HandModel& hand, const std::string& object, double mu, double lo, double hi,
                            double tolerance, LiftOptions options) {
  while (hi - lo > tolerance) {
    const double mid = 0.5 * (lo + hi);
    (run_pinch_case(hand, object, mu, mid, options).result.score > 0 ? hi : lo) = mid;
  }
  return hi;
}

}  // namespace tg::physics
