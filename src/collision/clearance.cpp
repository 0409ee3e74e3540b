#include "collision/clearance.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace tg::collision {
namespace {

// Cross-product axes shorter than this (nearly parallel edges) are skipped: dropping an
// axis only weakens the bound, and dividing by a tiny length would amplify rounding.
constexpr double kMinAxis = 1e-3;

// A node whose gap is at least this fraction of the bound so far is not searched further
// (measured with bench_autograsp: 0.5 and 0.7 take the same time, searching to the
// leaves about 1.3 times as long).
constexpr double kSlack = 0.5;

// Separating-axis gap along L (any length) between the box [-a, a] and a triangle: the
// projections' gap divided by |L|, a lower bound on their distance.
double gap_along(const Vec3& L, const Vec3& a, const Vec3& v0, const Vec3& v1, const Vec3& v2) {
  const double p0 = L.dot(v0), p1 = L.dot(v1), p2 = L.dot(v2);
  const double r = a.dot(L.cwiseAbs());
  const double lo = std::min({p0, p1, p2}), hi = std::max({p0, p1, p2});
  return std::max(lo - r, -r - hi) / L.norm();
}

// Largest gap over the 13 separating axes of a box [-a, a] and a triangle (box frame);
// returns early once the gap reaches `enough`.
double triangle_gap(const Vec3& a, const Vec3& v0, const Vec3& v1, const Vec3& v2, double enough) {
  double best = -std::numeric_limits<double>::infinity();
  for (int i = 0; i < 3; ++i) {
    best = std::max(best, std::max(std::min({v0[i], v1[i], v2[i]}) - a[i], -a[i] - std::max({v0[i], v1[i], v2[i]})));
    if (best >= enough) return best;
  }
  const Vec3 f[3] = {v1 - v0, v2 - v1, v0 - v2};
  const Vec3 n = f[0].cross(f[1]);
  if (n.norm() > kMinAxis * f[0].norm() * f[1].norm()) {
    best = std::max(best, gap_along(n, a, v0, v1, v2));
    if (best >= enough) return best;
  }
  for (const Vec3& e : f)
    for (int i = 0; i < 3; ++i) {
      const Vec3 L = Vec3::Unit(i).cross(e);
      if (L.norm() > kMinAxis * e.norm()) best = std::max(best, gap_along(L, a, v0, v1, v2));
      if (best >= enough) return best;
    }
  return best;
}

// Largest gap over the 15 separating axes of box A = [-a, a] and box B (centre t, axes the
// columns of R, half extents b) in A's frame; returns early once the gap reaches `enough`.
double box_gap(const Vec3& a, const Mat3& R, const Vec3& t, const Vec3& b, double enough) {
  const Mat3 absR = R.cwiseAbs();
  double best = -std::numeric_limits<double>::infinity();
  for (int i = 0; i < 3; ++i) {
    best = std::max(best, std::abs(t[i]) - a[i] - absR.row(i).dot(b));
    if (best >= enough) return best;
  }
  for (int j = 0; j < 3; ++j) {
    best = std::max(best, std::abs(t.dot(R.col(j))) - absR.col(j).dot(a) - b[j]);
    if (best >= enough) return best;
  }
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      const double len2 = 1.0 - R(i, j) * R(i, j);  // |e_i x R_j|^2
      if (len2 < kMinAxis * kMinAxis) continue;
      const int i1 = (i + 1) % 3, i2 = (i + 2) % 3, j1 = (j + 1) % 3, j2 = (j + 2) % 3;
      const double ra = a[i1] * absR(i2, j) + a[i2] * absR(i1, j);
      const double rb = b[j1] * absR(i, j2) + b[j2] * absR(i, j1);
      const double dist = std::abs(t[i2] * R(i1, j) - t[i1] * R(i2, j));
      best = std::max(best, (dist - ra - rb) / std::sqrt(len2));
      if (best >= enough) return best;
    }
  return best;
}

}  // namespace

double box_mesh_clearance(const fcl::BVHModel<fcl::OBBRSSd>& bvh, const geometry::TriMesh& mesh,
                          const OrientedBox& box, double cap, double floor) {
  // Everything is brought into the box's frame. The bound is the smallest gap over the
  // triangles reached and the nodes pruned (a node's triangles lie inside its OBB). A node
  // whose gap is at least kSlack times the bound so far is pruned: the bound then stays within
  // that factor of the search to the leaves, at a fraction of the nodes. The nearer child
  // is searched first so that the bound falls fast where it must.
  const Mat3 Rt = box.R.transpose();
  const double box_radius = box.half.norm();
  const fcl::BVNode<fcl::OBBRSSd>* nodes = &bvh.getBV(0);  // FCL keeps them in one array
  const auto gap = [&](int id, double enough) {
    const auto& obb = nodes[id].bv.obb;
    // Cheap bounds first, most nodes a search meets being pruned by them: the two boxes'
    // circumscribed spheres, then the box against the node's sphere.
    const Vec3 d = obb.To - box.centre;
    const double node_radius = obb.extent.norm();
    const double spheres = d.norm() - box_radius - node_radius;
    if (spheres >= enough) return spheres;
    const Vec3 t = Rt * d;
    const double box_sphere = (t.cwiseAbs() - box.half).cwiseMax(0.0).norm() - node_radius;
    if (box_sphere >= enough) return box_sphere;
    return std::max(box_sphere, box_gap(box.half, Rt * obb.axis, t, obb.extent, enough));
  };
  double bound = cap;
  std::vector<std::pair<int, double>> stack;  // node, its gap
  stack.reserve(64);
  stack.emplace_back(0, gap(0, kSlack * cap));
  while (!stack.empty()) {
    const auto [id, node_gap] = stack.back();
    stack.pop_back();
    if (node_gap >= kSlack * bound) {
      bound = std::min(bound, node_gap);
      continue;
    }
    const int first = nodes[id].first_child;
    if (first >= 0) {  // FCL: children at first_child and first_child + 1
      const double g0 = gap(first, kSlack * bound), g1 = gap(first + 1, kSlack * bound);
      if (g0 <= g1) {
        stack.emplace_back(first + 1, g1);
        stack.emplace_back(first, g0);
      } else {
        stack.emplace_back(first, g0);
        stack.emplace_back(first + 1, g1);
      }
      continue;
    }
    const auto& tri = mesh.faces[-(first + 1)];  // FCL's primitive id: the face index
    const auto local = [&](int k) { return Vec3(Rt * (mesh.vertices[tri[k]] - box.centre)); };
    bound = std::min(bound, std::max(node_gap, triangle_gap(box.half, local(0), local(1), local(2), bound)));
    if (bound <= floor) return std::min(bound, 0.0);  // no bound yet but 0 (a distance is >= 0)
  }
  return bound;
}

double box_halfspace_clearance(const Vec3& n, double d, const OrientedBox& box) {
  return n.dot(box.centre) - (box.R.transpose() * n).cwiseAbs().dot(box.half) - d;
}

double box_displacement(const Vec3& half, const Mat3& R1, const Vec3& c1, const Mat3& R2, const Vec3& c2) {
  const Vec3 dc = c2 - c1;
  const Mat3 D = (R2 - R1) * half.asDiagonal();
  double worst = 0;
  for (int s = 0; s < 8; ++s) {
    const Vec3 v = dc + ((s & 1) ? 1.0 : -1.0) * D.col(0) + ((s & 2) ? 1.0 : -1.0) * D.col(1) +
                   ((s & 4) ? 1.0 : -1.0) * D.col(2);
    worst = std::max(worst, v.squaredNorm());
  }
  return std::sqrt(worst);
}

}  // namespace tg::collision
