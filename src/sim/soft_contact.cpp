#include "tactigrasp/sim/soft_contact.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>

#include "tactigrasp/collision/shape_distance.hpp"
#include "tactigrasp/core/error.hpp"
#include "tactigrasp/core/units.hpp"
#include "tactigrasp/quality/wrench_set.hpp"

namespace tg::sim {

const char* to_string(NormalForceModel m) {
  return m == NormalForceModel::fixed ? "fixed" : "joint_torque";
}

NormalForceModel normal_force_model_from_string(const std::string& s) {
  if (s == "fixed") return NormalForceModel::fixed;
  if (s == "joint_torque") return NormalForceModel::joint_torque;
  throw Error("normal force model: expected 'fixed' or 'joint_torque', got '" + s + "'");
}

void SoftContactOptions::validate() const {
  auto positive = [](double v, const char* field) {
    if (!(v > 0) || !std::isfinite(v))
      throw Error(std::string("sim::SoftContactOptions: ") + field + " must be a finite number > 0");
  };
  positive(youngs_modulus, "youngs_modulus");
  positive(mattress_height, "mattress_height");
  positive(fixed_force, "fixed_force");
  positive(joint_torque, "joint_torque");
  positive(max_force, "max_force");
  positive(max_relative_radius, "max_relative_radius");
  fit.validate();
}

double hertz_pressure(double F, double a, double b, double x, double y) {
  if (!(a > 0 && b > 0)) return 0.0;
  const double s = 1.0 - (x * x) / (a * a) - (y * y) / (b * b);
  return s > 0 ? 3.0 * F / (2.0 * kPi * a * b) * std::sqrt(s) : 0.0;
}

std::pair<double, double> mattress_ellipse(double R1, double R2, double force, const SoftContactOptions& o) {
  if (!(force > 0)) return {0.0, 0.0};
  const double delta = std::sqrt(force * o.mattress_height / (o.youngs_modulus * kPi * std::sqrt(R1 * R2)));
  const double a = std::sqrt(2 * delta * std::max(R1, R2)), b = std::sqrt(2 * delta * std::min(R1, R2));
  return {a, b};
}

BodyCurvature link_curvature(const hand::Link& link, const Vec3& p_link) {
  const hand::Shape* best = nullptr;
  double best_d = std::numeric_limits<double>::infinity();
  for (const auto& s : link.collision) {
    const double d = std::abs(collision::shape_signed_distance(s, s.T_link_shape.inverse() * p_link));
    if (d < best_d) best_d = d, best = &s;
  }
  BodyCurvature c;
  if (!best) return c;
  const Vec3 p = best->T_link_shape.inverse() * p_link;
  const Mat3 R = best->T_link_shape.linear();
  switch (best->type) {
    case hand::Shape::Type::box:
      break;  // flat faces (edges and corners too: the pad or face is what presses)
    case hand::Shape::Type::sphere: {
      c.k1 = c.k2 = 1.0 / best->radius;
      const Vec3 n = p.norm() > 0 ? Vec3(p.normalized()) : Vec3::UnitZ();
      c.dir1 = R * (std::abs(n.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY()).cross(n).normalized();
      break;
    }
    case hand::Shape::Type::cylinder: {
      const double radial = std::hypot(p.x(), p.y());
      const double side = std::abs(radial - best->radius), cap = std::abs(std::abs(p.z()) - 0.5 * best->length);
      if (side <= cap && radial > 0) {
        c.k1 = 1.0 / best->radius;  // around the axis; 0 along it
        c.dir1 = R * Vec3(-p.y(), p.x(), 0).normalized();
      }
      break;
    }
    case hand::Shape::Type::mesh: {
      Vec3 n;
      collision::shape_signed_distance(*best, p, &n);
      const geometry::SurfaceIndex index(best->mesh);
      const auto lc = index.curvature(p, n);
      c.k1 = lc.k1, c.k2 = lc.k2, c.dir1 = R * lc.dir1;
      break;
    }
  }
  return c;
}

namespace {

// Non-negative regularised least squares, min |A x - t|^2 + lambda |x|^2 with x >= 0, by
// an active set that drops negative components and re-solves (the systems are a few
// joints by a few contacts). The small ridge makes identical columns share equally.
Eigen::VectorXd nonnegative_least_squares(const Eigen::MatrixXd& A, const Eigen::VectorXd& t) {
  const Eigen::Index n = A.cols();
  Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
  if (n == 0 || A.rows() == 0) return x;
  const double lambda = 1e-6 * std::max(1e-12, A.colwise().squaredNorm().maxCoeff());
  std::vector<Eigen::Index> free(static_cast<std::size_t>(n));
  for (Eigen::Index i = 0; i < n; ++i) free[static_cast<std::size_t>(i)] = i;
  while (!free.empty()) {
    const auto m = static_cast<Eigen::Index>(free.size());
    Eigen::MatrixXd Af(A.rows(), m);
    for (Eigen::Index k = 0; k < m; ++k) Af.col(k) = A.col(free[static_cast<std::size_t>(k)]);
    const Eigen::MatrixXd H = Af.transpose() * Af + lambda * Eigen::MatrixXd::Identity(m, m);
    const Eigen::VectorXd xf = H.ldlt().solve(Af.transpose() * t);
    std::vector<Eigen::Index> keep;
    for (Eigen::Index k = 0; k < m; ++k)
      if (xf(k) > 0) keep.push_back(free[static_cast<std::size_t>(k)]);
    if (static_cast<Eigen::Index>(keep.size()) == m) {
      x.setZero();
      for (Eigen::Index k = 0; k < m; ++k) x(free[static_cast<std::size_t>(k)]) = xf(k);
      break;
    }
    free = std::move(keep);
  }
  return x;
}

// Tangent basis of the plane with unit normal n.
void plane_basis(const Vec3& n, Vec3& t1, Vec3& t2) {
  const Vec3 seed = std::abs(n.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
  t1 = (seed - seed.dot(n) * n).normalized();
  t2 = n.cross(t1);
}

// Adds a body's curvature tensor, projected onto the contact plane (t1, t2), to K.
void add_curvature(Eigen::Matrix2d& K, const BodyCurvature& c, const Vec3& body_normal, const Vec3& t1,
                   const Vec3& t2) {
  const Vec3 d2 = body_normal.cross(c.dir1);
  for (const auto& [k, d] : {std::pair{c.k1, c.dir1}, std::pair{c.k2, d2}}) {
    Eigen::Vector2d v(d.dot(t1), d.dot(t2));
    if (v.norm() < 1e-12) continue;
    v.normalize();
    K += k * v * v.transpose();
  }
}

}  // namespace

namespace {

std::vector<double> forces_at(const hand::HandModel& hand, const hand::Kinematics& k, const Pose& T_world_palm,
                              const std::vector<Contact>& contacts, const SoftContactOptions& options) {
  std::vector<double> N(contacts.size(), 0.0);
  std::vector<std::size_t> fingers, others;
  for (std::size_t i = 0; i < contacts.size(); ++i) {
    if (contacts[i].body != collision::Body::object) continue;
    if (options.force_model == NormalForceModel::fixed) {
      N[i] = options.fixed_force;
      continue;
    }
    bool driven = false;
    for (int j = hand.links[contacts[i].link].parent_joint; j >= 0 && !driven;
         j = hand.links[hand.joints[j].parent_link].parent_joint)
      driven = hand.dofs[hand.joints[j].dof].closes();
    (driven ? fingers : others).push_back(i);
  }
  if (options.force_model == NormalForceModel::fixed) return N;

  // Finger contacts balance the torque of their link's nearest closing joint: one row per
  // such joint, J(j, c) = (axis_j x (p_c - o_j)) . (-n_c) in the closing sense.
  std::vector<int> rows;
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(hand.num_joints(), static_cast<Eigen::Index>(fingers.size()));
  for (std::size_t col = 0; col < fingers.size(); ++col) {
    const Contact& c = contacts[fingers[col]];
    for (int j = hand.links[c.link].parent_joint; j >= 0; j = hand.links[hand.joints[j].parent_link].parent_joint) {
      const hand::Joint& joint = hand.joints[j];
      if (!hand.dofs[joint.dof].closes()) continue;
      const Pose T_world_joint = T_world_palm * k.T_palm_joint[j];
      const Vec3 axis = (joint.ratio < 0 ? -1.0 : 1.0) * (T_world_joint.linear() * joint.axis);
      const Vec3 motion = joint.type == hand::Joint::Type::revolute
                              ? Vec3(axis.cross(c.point - T_world_joint.translation()))
                              : axis;
      J(j, static_cast<Eigen::Index>(col)) = motion.dot(-c.object_normal);
      if (std::find(rows.begin(), rows.end(), j) == rows.end()) rows.push_back(j);
      break;  // only the nearest closing joint: the drives upstream hold (see the header)
    }
  }
  Eigen::MatrixXd A(static_cast<Eigen::Index>(rows.size()), static_cast<Eigen::Index>(fingers.size()));
  for (std::size_t r = 0; r < rows.size(); ++r) A.row(static_cast<Eigen::Index>(r)) = J.row(rows[r]);
  const Eigen::VectorXd nf =
      nonnegative_least_squares(A, Eigen::VectorXd::Constant(A.rows(), options.joint_torque));
  Vec3 push = Vec3::Zero();  // the fingers' net force on the object
  for (std::size_t col = 0; col < fingers.size(); ++col) {
    N[fingers[col]] = std::min(nf(static_cast<Eigen::Index>(col)), options.max_force);
    push -= N[fingers[col]] * contacts[fingers[col]].object_normal;
  }

  // The palm (and other undriven links) push along -n against the fingers' net push.
  Eigen::MatrixXd B(3, static_cast<Eigen::Index>(others.size()));
  for (std::size_t col = 0; col < others.size(); ++col)
    B.col(static_cast<Eigen::Index>(col)) = -contacts[others[col]].object_normal;
  const Eigen::VectorXd np = nonnegative_least_squares(B, -push);
  for (std::size_t col = 0; col < others.size(); ++col)
    N[others[col]] = std::min(np(static_cast<Eigen::Index>(col)), options.max_force);
  return N;
}

}  // namespace

std::vector<double> normal_forces(const hand::HandModel& hand, const Eigen::VectorXd& joints,
                                  const Pose& T_world_palm, const std::vector<Contact>& contacts,
                                  const SoftContactOptions& options) {
  return forces_at(hand, hand.forward_kinematics(joints), T_world_palm, contacts, options);
}

std::vector<SoftContact> soft_contacts(const hand::HandModel& hand, const Eigen::VectorXd& joints,
                                       const Pose& T_world_palm, const std::vector<Contact>& contacts,
                                       const geometry::SurfaceIndex& object, const Pose& T_world_object,
                                       const SoftContactOptions& options) {
  const hand::Kinematics k = hand.forward_kinematics(joints);
  const std::vector<double> N = forces_at(hand, k, T_world_palm, contacts, options);
  const Pose T_object_world = T_world_object.inverse();
  const double k_min = 1.0 / options.max_relative_radius;
  std::vector<SoftContact> out;
  for (std::size_t i = 0; i < contacts.size(); ++i) {
    const Contact& c = contacts[i];
    if (c.body != collision::Body::object) continue;
    SoftContact s;
    s.contact = c;
    s.normal_force = N[i];
    const Vec3 n = c.object_normal.normalized();

    // Eq. 10, object side: the local fit in the object frame.
    const auto oc = object.curvature(T_object_world * c.point, T_object_world.linear() * n, options.fit);
    s.object_curvature = {oc.k1, oc.k2, T_world_object.linear() * oc.dir1};
    // Link side: its own primitive.
    const Pose T_world_link = T_world_palm * k.T_palm_link[c.link];
    BodyCurvature lc = link_curvature(hand.links[c.link], T_world_link.inverse() * c.point);
    lc.dir1 = T_world_link.linear() * lc.dir1;
    s.link_curvature = lc;

    // Eq. 11: relative curvature tensor in the contact plane.
    Vec3 t1, t2;
    plane_basis(n, t1, t2);
    Eigen::Matrix2d K = Eigen::Matrix2d::Zero();
    add_curvature(K, s.object_curvature, n, t1, t2);
    add_curvature(K, lc, -n, t1, t2);
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(K);  // ascending
    const double k_small = std::max(eig.eigenvalues()(0), k_min), k_large = std::max(eig.eigenvalues()(1), k_min);
    s.R1 = 1.0 / k_large;
    s.R2 = 1.0 / k_small;
    const Eigen::Vector2d major = eig.eigenvectors().col(0);  // least curved: the long axis
    s.major_axis = (major.x() * t1 + major.y() * t2).normalized();
    std::tie(s.a, s.b) = mattress_ellipse(s.R1, s.R2, s.normal_force, options);
    s.torsion = quality::torsion_from_ellipse(s.a, s.b);  // Eq. 12
    out.push_back(s);
  }
  return out;
}

}  // namespace tg::sim
