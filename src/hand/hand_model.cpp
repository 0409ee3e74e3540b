#include "tactigrasp/hand/hand_model.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "tactigrasp/core/error.hpp"

namespace tg::hand {
namespace {

template <typename T>
int index_by_name(const std::vector<T>& items, const std::string& name, const char* what,
                  const std::string& hand) {
  for (std::size_t i = 0; i < items.size(); ++i)
    if (items[i].name == name) return static_cast<int>(i);
  std::string known;
  for (const auto& it : items) known += (known.empty() ? "" : ", ") + it.name;
  throw Error("hand '" + hand + "': unknown " + what + " '" + name + "' (known: " + known + ")");
}

void check_size(Eigen::Index got, int expected, const char* what) {
  if (got != expected)
    throw Error(std::string(what) + ": expected " + std::to_string(expected) + " values, got " +
                std::to_string(got));
}

}  // namespace

Eigen::VectorXd Eigengrasps::dofs_from_amplitudes(const Eigen::VectorXd& a) const {
  check_size(a.size(), num_eigengrasps(), "eigengrasp amplitudes");
  Eigen::VectorXd d = origin + directions.transpose() * a;
  if (dof_lower.size() == d.size()) d = d.cwiseMax(dof_lower).cwiseMin(dof_upper);
  return d;
}

int HandModel::link_index(const std::string& n) const { return index_by_name(links, n, "link", name); }
int HandModel::joint_index(const std::string& n) const { return index_by_name(joints, n, "joint", name); }
int HandModel::dof_index(const std::string& n) const { return index_by_name(dofs, n, "DOF", name); }
int HandModel::pad_index(const std::string& n) const { return index_by_name(pads, n, "tactile pad", name); }

const char* to_string(DofRole role) {
  switch (role) {
    case DofRole::close: return "close";
    case DofRole::spread: return "spread";
    case DofRole::preshape: return "preshape";
  }
  return "?";
}

std::optional<int> HandModel::dof_with_role(DofRole role) const {
  for (int d = 0; d < num_dofs(); ++d)
    if (dofs[d].role == role) return d;
  return std::nullopt;
}

int HandModel::dof_index(DofRole role) const {
  if (const auto d = dof_with_role(role)) return *d;
  std::string known;
  for (const auto& d : dofs) known += (known.empty() ? "" : ", ") + d.name + ": " + to_string(d.role);
  throw Error("hand '" + name + "' has no DOF with role '" + to_string(role) + "' (its DOFs: " + known + ")");
}

std::vector<int> HandModel::fingertip_links() const {
  std::vector<int> out;
  for (const auto& p : pads)
    if (p.link != palm_link && std::find(out.begin(), out.end(), p.link) == out.end()) out.push_back(p.link);
  return out;
}

Eigen::VectorXd HandModel::dof_lower() const {
  Eigen::VectorXd v(num_dofs());
  for (int d = 0; d < num_dofs(); ++d) v[d] = dofs[d].lower;
  return v;
}

Eigen::VectorXd HandModel::dof_upper() const {
  Eigen::VectorXd v(num_dofs());
  for (int d = 0; d < num_dofs(); ++d) v[d] = dofs[d].upper;
  return v;
}

Eigen::VectorXd HandModel::default_dofs() const {
  Eigen::VectorXd v(num_dofs());
  for (int d = 0; d < num_dofs(); ++d) v[d] = dofs[d].default_value;
  return v;
}

std::string HandModel::dof_values_problem(const Eigen::VectorXd& v) const {
  if (v.size() != num_dofs())
    return "expected " + std::to_string(num_dofs()) + " DOF values for " + name + ", got " +
           std::to_string(v.size());
  for (int d = 0; d < num_dofs(); ++d)
    if (!std::isfinite(v[d]) || v[d] < dofs[d].lower - 1e-9 || v[d] > dofs[d].upper + 1e-9) {
      std::ostringstream msg;
      msg << "DOF '" << dofs[d].name << "' = " << v[d] << " is outside its limits [" << dofs[d].lower
          << ", " << dofs[d].upper << "]";
      return msg.str();
    }
  return "";
}

HandState HandModel::state_from_dofs(const Eigen::VectorXd& dof_values) const {
  check_size(dof_values.size(), num_dofs(), "HandModel::state_from_dofs: DOF values");
  if (!dof_values.allFinite()) throw Error("HandModel::state_from_dofs: DOF values must be finite");
  HandState s;
  s.dofs = dof_values.cwiseMax(dof_lower()).cwiseMin(dof_upper());
  s.frozen_joints = Eigen::VectorXd::Constant(num_joints(), std::numeric_limits<double>::quiet_NaN());
  return s;
}

Eigen::VectorXd HandModel::joint_values(const HandState& state) const {
  check_size(state.dofs.size(), num_dofs(), "HandModel::joint_values: DOF values");
  const bool any_frozen = state.frozen_joints.size() != 0;
  if (any_frozen) check_size(state.frozen_joints.size(), num_joints(), "HandModel::joint_values: frozen joints");
  Eigen::VectorXd q(num_joints());
  for (int j = 0; j < num_joints(); ++j) {
    const Joint& jt = joints[j];
    const double held = any_frozen ? state.frozen_joints[j] : std::numeric_limits<double>::quiet_NaN();
    const double v = std::isnan(held) ? jt.ratio * state.dofs[jt.dof] + jt.offset : held;
    q[j] = std::clamp(v, jt.lower, jt.upper);
  }
  return q;
}

Kinematics HandModel::forward_kinematics(const Eigen::VectorXd& q) const {
  Kinematics k;
  forward_kinematics(q, k);
  return k;
}

void HandModel::forward_kinematics(const Eigen::VectorXd& q, Kinematics& k) const {
  check_size(q.size(), num_joints(), "HandModel::forward_kinematics: joint values");
  // Link 0 is the palm; every other entry is overwritten below.
  k.T_palm_link.resize(links.size(), Pose::Identity());
  k.T_palm_joint.resize(joints.size(), Pose::Identity());
  if (!k.T_palm_link.empty()) k.T_palm_link.front() = Pose::Identity();
  for (int j = 0; j < num_joints(); ++j) {  // parents come first (depth-first order)
    const Joint& jt = joints[j];
    Pose motion = Pose::Identity();
    if (jt.type == Joint::Type::revolute)
      motion.linear() = Eigen::AngleAxisd(q[j], jt.axis).toRotationMatrix();
    else
      motion.translation() = q[j] * jt.axis;
    k.T_palm_joint[j] = k.T_palm_link[jt.parent_link] * jt.T_parent_joint * motion;
    k.T_palm_link[jt.child_link] = k.T_palm_joint[j];
  }
}

Pose HandModel::cell_pose(const Kinematics& k, int cell) const {
  const TactileCell& c = cells.at(static_cast<std::size_t>(cell));
  return k.T_palm_link[c.link] * c.T_link_cell;
}

}  // namespace tg::hand
