#include "tactigrasp/quality/wrench_set.hpp"

#include <cmath>
#include <numbers>

#include "tactigrasp/core/error.hpp"

namespace tg::quality {

const char* to_string(ContactModel m) {
  switch (m) {
    case ContactModel::frictionless: return "frictionless";
    case ContactModel::point: return "point";
    case ContactModel::soft: return "soft";
  }
  return "unknown";
}

const char* to_string(GwsType t) { return t == GwsType::l1 ? "l1" : "linf"; }

const char* to_string(WrenchStatus s) {
  switch (s) {
    case WrenchStatus::ok: return "ok";
    case WrenchStatus::invalid_input: return "invalid_input";
    case WrenchStatus::too_large: return "too_large";
  }
  return "unknown";
}

std::vector<SoftRing> WrenchOptions::default_soft_rings() {
  const double q = std::numbers::pi / 4.0;
  return {{2 * q, 1}, {q, 5}, {0.0, 8}, {-q, 5}, {-2 * q, 1}};
}

void WrenchOptions::validate() const {
  if (cone_edges < 3 || cone_edges > 1000)
    throw Error("wrench options: cone_edges must be in [3, 1000], got " +
                std::to_string(cone_edges));
  if (soft_rings.empty()) throw Error("wrench options: soft_rings is empty");
  for (std::size_t i = 0; i < soft_rings.size(); ++i) {
    const SoftRing& r = soft_rings[i];
    if (!(std::abs(r.latitude) <= std::numbers::pi / 2 + 1e-12) || r.count < 1 || r.count > 1000)
      throw Error("wrench options: soft_rings[" + std::to_string(i) +
                  "] needs latitude in [-pi/2, pi/2] and count in [1, 1000]");
  }
  if (!torque_center.allFinite()) throw Error("wrench options: torque_center is not finite");
  if (!(torque_scale > 0.0) || !std::isfinite(torque_scale))
    throw Error("wrench options: torque_scale must be finite and > 0");
  if (max_wrenches < 1) throw Error("wrench options: max_wrenches must be >= 1");
}

double torsion_from_ellipse(double a, double b) {
  return 3.0 * std::numbers::pi / 16.0 * std::sqrt(a * b);
}

double torque_scale_from_vertices(std::span<const Vec3> vertices, const Vec3& center) {
  double r = 0.0;
  for (const Vec3& v : vertices) r = std::max(r, (v - center).norm());
  return r;
}

namespace {

std::string check_contact(const Contact& c) {
  if (!c.position.allFinite()) return "position is not finite";
  if (!c.normal.allFinite() || std::abs(c.normal.norm() - 1.0) > 1e-6)
    return "normal must be a finite unit vector";
  if (!(c.mu >= 0.0) || !std::isfinite(c.mu)) return "mu must be finite and >= 0";
  if (c.tangent && (!c.tangent->allFinite() ||
                    (*c.tangent - c.normal * c.normal.dot(*c.tangent)).norm() < 1e-9))
    return "tangent must be finite and not parallel to the normal";
  if (c.model == ContactModel::soft) {
    if (c.torsion) {
      if (!(*c.torsion >= 0.0) || !std::isfinite(*c.torsion))
        return "torsion must be finite and >= 0";
    } else if (c.ellipse) {
      const auto [a, b] = *c.ellipse;
      if (!(a >= 0.0) || !(b >= 0.0) || !std::isfinite(a) || !std::isfinite(b))
        return "ellipse semi-axes must be finite and >= 0";
    } else {
      return "a soft contact needs torsion or ellipse";
    }
  }
  return {};
}

// Edge directions (e0, e1, e2) of the contact's friction model.
std::vector<Vec3> edge_directions(const Contact& c, const WrenchOptions& o) {
  std::vector<Vec3> e;
  if (c.model == ContactModel::frictionless) {
    e.emplace_back(0.0, 0.0, 0.0);
  } else if (c.model == ContactModel::point) {
    for (int k = 0; k < o.cone_edges; ++k) {
      const double t = 2.0 * std::numbers::pi * k / o.cone_edges;
      e.emplace_back(std::cos(t), std::sin(t), 0.0);
    }
  } else {
    for (const SoftRing& r : o.soft_rings) {
      for (int k = 0; k < r.count; ++k) {
        const double t = 2.0 * std::numbers::pi * k / r.count;
        e.emplace_back(std::cos(r.latitude) * std::cos(t), std::cos(r.latitude) * std::sin(t),
                       std::sin(r.latitude));
      }
    }
  }
  return e;
}

}  // namespace

WrenchSet contact_wrenches(const Contact& c, const WrenchOptions& o) {
  const Vec3 n = -c.normal;  // the force pushes into the object
  Vec3 t1;
  if (c.tangent) {
    t1 = (*c.tangent - n * n.dot(*c.tangent)).normalized();
  } else {
    Eigen::Index axis;
    n.cwiseAbs().minCoeff(&axis);
    t1 = n.cross(Vec3::Unit(axis)).normalized();
  }
  const Vec3 t2 = n.cross(t1);
  const double e_tau = c.model != ContactModel::soft ? 0.0
                       : c.torsion                   ? *c.torsion
                                   : torsion_from_ellipse(c.ellipse->first, c.ellipse->second);
  const Vec3 r = c.position - o.torque_center;
  const std::vector<Vec3> dirs = edge_directions(c, o);
  WrenchSet w(6, static_cast<Eigen::Index>(dirs.size()));
  for (std::size_t k = 0; k < dirs.size(); ++k) {
    const Vec3& e = dirs[k];
    const Vec3 f = n + c.mu * (e[0] * t1 + e[1] * t2);
    const Vec3 tau = (r.cross(f) + n * (c.mu * e_tau * e[2])) / o.torque_scale;
    w.col(static_cast<Eigen::Index>(k)) << f, tau;
  }
  return w;
}

WrenchSetResult build_wrench_set(std::span<const Contact> contacts, const WrenchOptions& o) {
  WrenchSetResult res;
  try {
    o.validate();
  } catch (const Error& e) {
    res.message = e.what();
    return res;
  }
  if (contacts.empty()) {
    res.message = "no contacts";
    return res;
  }
  std::vector<WrenchSet> per;
  for (std::size_t i = 0; i < contacts.size(); ++i) {
    if (std::string bad = check_contact(contacts[i]); !bad.empty()) {
      res.message = "contact " + std::to_string(i) + ": " + bad;
      return res;
    }
    per.push_back(contact_wrenches(contacts[i], o));
  }
  if (o.type == GwsType::l1) {
    Eigen::Index total = 0;
    for (const auto& w : per) total += w.cols();
    if (static_cast<std::size_t>(total) > o.max_wrenches) {
      res.status = WrenchStatus::too_large;
      res.message = "the L1 wrench set has " + std::to_string(total) +
                    " wrenches, over max_wrenches = " + std::to_string(o.max_wrenches);
      return res;
    }
    res.wrenches.resize(6, total);
    Eigen::Index at = 0;
    for (std::size_t i = 0; i < per.size(); ++i) {
      res.wrenches.middleCols(at, per[i].cols()) = per[i];
      res.contact_of.insert(res.contact_of.end(), static_cast<std::size_t>(per[i].cols()),
                            static_cast<int>(i));
      at += per[i].cols();
    }
  } else {
    // Minkowski sum: every choice of one wrench per contact. Check the size first.
    double total = 1.0;
    for (const auto& w : per) total *= static_cast<double>(w.cols());
    if (total > static_cast<double>(o.max_wrenches)) {
      res.status = WrenchStatus::too_large;
      res.message = "the L-infinity wrench set would have " + std::to_string(total) +
                    " wrenches, over max_wrenches = " + std::to_string(o.max_wrenches);
      return res;
    }
    WrenchSet acc = per[0];
    for (std::size_t i = 1; i < per.size(); ++i) {
      WrenchSet next(6, acc.cols() * per[i].cols());
      for (Eigen::Index a = 0; a < acc.cols(); ++a)
        for (Eigen::Index b = 0; b < per[i].cols(); ++b)
          next.col(a * per[i].cols() + b) = acc.col(a) + per[i].col(b);
      acc = std::move(next);
    }
    res.wrenches = std::move(acc);
  }
  res.status = WrenchStatus::ok;
  return res;
}

}  // namespace tg::quality
