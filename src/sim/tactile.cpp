#include "tactigrasp/sim/tactile.hpp"

#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>

#include "tactigrasp/core/error.hpp"
#include "tactigrasp/core/rng.hpp"

namespace tg::sim {

void TactileOptions::validate() const {
  auto fail = [](const std::string& what) { throw Error("sim::TactileOptions: " + what); };
  if (grid < 1 || grid > 1000) fail("grid must be in [1, 1000], got " + std::to_string(grid));
  if (!(activation_threshold >= 0) || !std::isfinite(activation_threshold))
    fail("activation_threshold must be a finite number >= 0");
  if (!(noise_stddev >= 0) || !std::isfinite(noise_stddev)) fail("noise_stddev must be a finite number >= 0");
  if (!(normal_tolerance >= 0) || !std::isfinite(normal_tolerance))
    fail("normal_tolerance must be a finite number >= 0");
  soft.validate();
}

double TactileFrame::total() const { return std::accumulate(forces.begin(), forces.end(), 0.0); }

double TactileFrame::pad_total(const hand::HandModel& hand, int pad) const {
  double sum = 0;
  for (int c : hand.pads.at(static_cast<std::size_t>(pad)).cells) sum += forces[static_cast<std::size_t>(c)];
  return sum;
}

TactileSensor::TactileSensor(const hand::HandModel& hand, const TactileOptions& options)
    : hand_(&hand), options_(options) {
  options_.validate();
  link_cells_.resize(hand.links.size());
  for (const auto& hc : hand.cells) {
    // The face half-extents and depth of the cell box, from its link-frame bounding box:
    // along each link axis k the box of [-hu, hu] x [-hv, hv] x [-depth, 0] (cell frame)
    // spans 2 hu |x_k| + 2 hv |y_k| + depth |z_k|, three linear equations.
    const Mat3 R = hc.T_link_cell.linear();
    Mat3 M;
    for (int k = 0; k < 3; ++k) M.row(k) << 2 * std::abs(R(k, 0)), 2 * std::abs(R(k, 1)), std::abs(R(k, 2));
    const Vec3 ext = M.colPivHouseholderQr().solve(hc.box.sizes());
    if (!ext.allFinite() || (M * ext - hc.box.sizes()).norm() > 1e-9 || ext.minCoeff() <= 0)
      throw Error("sim::TactileSensor: cell " + std::to_string(hc.index) +
                  " has a box that is not a cell-frame box seen from its link");
    Cell c;
    c.T_cell_link = hc.T_link_cell.inverse();
    c.half_u = ext.x();
    c.half_v = ext.y();
    c.depth = ext.z();
    c.centre_link = hc.T_link_cell.translation();
    c.reach = std::hypot(c.half_u, c.half_v);
    cells_.push_back(c);
    link_cells_[static_cast<std::size_t>(hc.link)].push_back(hc.index);
  }
  // Algorithm 4: grid x grid sub-regions over the ellipse's bounding rectangle; each
  // inside sub-region carries the Hertzian pressure at its centre times its area, scaled
  // so the shares of one contact sum to its force. In units of (a, b) the shares are the
  // same for every ellipse, so they are computed once here.
  const int g = options_.grid;
  double sum = 0;
  for (int i = 0; i < g; ++i)
    for (int j = 0; j < g; ++j) {
      const double x = -1 + (2 * i + 1.0) / g, y = -1 + (2 * j + 1.0) / g;
      const double p = hertz_pressure(1.0, 1.0, 1.0, x, y);
      if (p <= 0) continue;
      samples_.push_back({x, y, p});
      sum += p;
    }
  for (auto& s : samples_) s.weight /= sum;
}

TactileFrame TactileSensor::simulate(const hand::Kinematics& k, const Pose& T_world_palm,
                                     const std::vector<SoftContact>& contacts) const {
  TactileFrame frame;
  frame.forces.assign(cells_.size(), 0.0);
  const double tol = options_.normal_tolerance;
  std::vector<int> candidates;
  for (const auto& sc : contacts) {
    const int link = sc.contact.link;
    if (link < 0 || static_cast<std::size_t>(link) >= link_cells_.size() || link_cells_[link].empty()) continue;
    if (!(sc.normal_force > 0 && sc.a > 0 && sc.b > 0)) continue;
    const Pose T_link_world = (T_world_palm * k.T_palm_link[static_cast<std::size_t>(link)]).inverse();
    const Vec3 p = T_link_world * sc.contact.point;
    const Vec3 u = T_link_world.linear() * (sc.a * sc.major_axis);
    const Vec3 v = T_link_world.linear() * (sc.b * sc.minor_axis());
    // Only cells the ellipse can reach.
    candidates.clear();
    for (int ci : link_cells_[link]) {
      const Cell& c = cells_[static_cast<std::size_t>(ci)];
      if ((c.centre_link - p).norm() <= sc.a + c.reach + c.depth + tol) candidates.push_back(ci);
    }
    if (candidates.empty()) continue;
    for (const auto& s : samples_) {
      const Vec3 q = p + s.x * u + s.y * v;
      for (int ci : candidates) {
        const Cell& c = cells_[static_cast<std::size_t>(ci)];
        const Vec3 qc = c.T_cell_link * q;
        if (std::abs(qc.x()) <= c.half_u && std::abs(qc.y()) <= c.half_v && qc.z() <= tol &&
            qc.z() >= -(c.depth + tol)) {
          frame.forces[static_cast<std::size_t>(ci)] += s.weight * sc.normal_force;
          break;  // cells do not overlap
        }
      }
    }
  }
  if (options_.noise_stddev > 0) {
    Rng rng(options_.noise_seed);
    for (auto& f : frame.forces) {
      f = std::max(0.0, f + options_.noise_stddev * rng.normal());
      if (f <= options_.activation_threshold) f = 0.0;
    }
  }
  return frame;
}

TactileFrame TactileSensor::simulate(const Eigen::VectorXd& joints, const Pose& T_world_palm,
                                     const std::vector<SoftContact>& contacts) const {
  return simulate(hand_->forward_kinematics(joints), T_world_palm, contacts);
}

TactileFrame simulate_tactile(const hand::HandModel& hand, const Eigen::VectorXd& joints, const Pose& T_world_palm,
                              const std::vector<SoftContact>& contacts, const TactileOptions& options) {
  return TactileSensor(hand, options).simulate(joints, T_world_palm, contacts);
}

std::vector<TactileContact> tactile_contacts(const hand::HandModel& hand, const Eigen::VectorXd& joints,
                                             const TactileFrame& frame, double activation_threshold) {
  std::vector<TactileContact> out;
  const hand::Kinematics k = hand.forward_kinematics(joints);
  for (std::size_t i = 0; i < frame.forces.size() && i < hand.cells.size(); ++i) {
    if (!(frame.forces[i] > activation_threshold)) continue;
    // Eq. 1: T_palm_cell = T_palm_link(J) * T_link_cell.
    const Pose T = hand.cell_pose(k, static_cast<int>(i));
    TactileContact c;
    c.cell = static_cast<int>(i);
    c.pad = hand.cells[i].pad;
    c.link = hand.cells[i].link;
    c.position = T.translation();
    c.orientation = Eigen::Quaterniond(T.linear()).normalized();
    c.force = frame.forces[i];
    out.push_back(c);
  }
  return out;
}

int pads_in_contact(const hand::HandModel& hand, const TactileFrame& frame, double activation_threshold) {
  int n = 0;
  for (const auto& pad : hand.pads)
    n += std::any_of(pad.cells.begin(), pad.cells.end(),
                     [&](int c) { return frame.forces[static_cast<std::size_t>(c)] > activation_threshold; });
  return n;
}

TactileReading read_tactile(const TactileSensor& sensor, const geometry::SurfaceIndex& object,
                            const Pose& T_world_object, const AutograspResult& grasp) {
  const hand::HandModel& hand = sensor.hand();
  const TactileOptions& o = sensor.options();
  TactileReading r;
  r.soft_contacts = soft_contacts(hand, grasp.joints, grasp.T_world_palm, grasp.contacts, object, T_world_object, o.soft);
  r.frame = sensor.simulate(grasp.joints, grasp.T_world_palm, r.soft_contacts);
  r.contacts = tactile_contacts(hand, grasp.joints, r.frame, o.activation_threshold);
  r.pads_in_contact = pads_in_contact(hand, r.frame, o.activation_threshold);
  return r;
}

TactileReading read_tactile(const hand::HandModel& hand, const collision::World& world, const AutograspResult& grasp,
                            const TactileOptions& options) {
  const TactileSensor sensor(hand, options);
  const geometry::SurfaceIndex index(world.object(), options.soft.fit.radius);
  return read_tactile(sensor, index, world.object_pose(), grasp);
}

}  // namespace tg::sim
