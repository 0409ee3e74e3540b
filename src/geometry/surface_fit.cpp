#include "tactigrasp/geometry/surface_fit.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <numeric>

#include "tactigrasp/core/error.hpp"

namespace tg::geometry {

namespace {

// An orthonormal tangent basis of the plane with normal n.
void tangent_basis(const Vec3& n, Vec3& t1, Vec3& t2) {
  const Vec3 seed = std::abs(n.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
  t1 = (seed - seed.dot(n) * n).normalized();
  t2 = n.cross(t1);
}

constexpr long long kBias = 1 << 20;  // grid coordinates in (-2^20, 2^20): +-5 km at 5 mm

}  // namespace

LocalCurvature fit_local_quadric(std::span<const Vec3> points, const Vec3& origin, const Vec3& normal) {
  LocalCurvature out;
  out.points = static_cast<int>(points.size());
  const Vec3 n = normal.normalized();
  Vec3 t1, t2;
  tangent_basis(n, t1, t2);
  out.dir1 = t1;
  out.dir2 = t2;
  if (points.size() < 3) return out;

  // Eq. 10 with linear terms: columns x^2, y^2, xy, x, y, 1 (the first three alone when
  // there are too few points for six unknowns). Coordinates are scaled by the
  // neighbourhood size so the normal equations stay well conditioned.
  const bool full = points.size() >= 6;
  const int m = full ? 6 : 3;
  double scale = 0;
  for (const auto& p : points) scale = std::max(scale, (p - origin).norm());
  if (!(scale > 0)) return out;
  Eigen::MatrixXd M(static_cast<Eigen::Index>(points.size()), m);
  Eigen::VectorXd z(static_cast<Eigen::Index>(points.size()));
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Vec3 d = (points[i] - origin) / scale;
    const double x = d.dot(t1), y = d.dot(t2);
    const auto r = static_cast<Eigen::Index>(i);
    M(r, 0) = x * x;
    M(r, 1) = y * y;
    M(r, 2) = x * y;
    if (full) {
      M(r, 3) = x;
      M(r, 4) = y;
      M(r, 5) = 1;
    }
    z(r) = d.dot(n);
  }
  const Eigen::VectorXd c = M.colPivHouseholderQr().solve(z);
  if (!c.allFinite()) return out;
  // Back to metres: z = s * f(x/s, y/s), so second derivatives scale by 1/s, slopes not.
  const double fxx = 2 * c(0) / scale, fyy = 2 * c(1) / scale, fxy = c(2) / scale;
  const double fx = full ? c(3) : 0.0, fy = full ? c(4) : 0.0;
  // Principal curvatures of the Monge patch: II v = k I v with the first and second
  // fundamental forms; the sign flips so that a surface bending away from +z is positive.
  Eigen::Matrix2d I, II;
  I << 1 + fx * fx, fx * fy, fx * fy, 1 + fy * fy;
  II << fxx, fxy, fxy, fyy;
  II *= -1.0 / std::sqrt(1 + fx * fx + fy * fy);
  const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::Matrix2d> eig(II, I);
  if (eig.info() != Eigen::Success) return out;
  // Ascending eigenvalues: k1 (largest) is the second.
  out.k1 = eig.eigenvalues()(1);
  out.k2 = eig.eigenvalues()(0);
  const Eigen::Vector2d v = eig.eigenvectors().col(1);
  // The principal direction in 3-D is tangent to the patch; projected on the tangent plane
  // at the origin it is (v.x t1 + v.y t2), exact for a small slope.
  out.dir1 = (v.x() * t1 + v.y() * t2).normalized();
  out.dir2 = n.cross(out.dir1);
  out.status = LocalCurvature::Status::ok;
  return out;
}

void SurfaceFitOptions::validate() const {
  if (!(radius > 0) || !std::isfinite(radius)) throw Error("geometry::SurfaceFitOptions: radius must be > 0");
  if (!(max_radius >= radius) || !std::isfinite(max_radius))
    throw Error("geometry::SurfaceFitOptions: max_radius must be finite and >= radius");
  if (min_points < 3) throw Error("geometry::SurfaceFitOptions: min_points must be >= 3");
  if (!(max_normal_angle >= 0 && max_normal_angle <= 3.14159265358979))
    throw Error("geometry::SurfaceFitOptions: max_normal_angle must be in [0, pi]");
}

SurfaceIndex::SurfaceIndex(const TriMesh& mesh, double cell) : mesh_(&mesh), cell_(cell) {
  if (!(cell > 0) || !std::isfinite(cell)) throw Error("geometry::SurfaceIndex: cell must be > 0");
  face_start_.assign(mesh.num_vertices() + 1, 0);
  for (const auto& f : mesh.faces)
    for (int v : f) ++face_start_[static_cast<std::size_t>(v) + 1];
  for (std::size_t v = 0; v < mesh.num_vertices(); ++v) face_start_[v + 1] += face_start_[v];
  face_normals_.resize(static_cast<std::size_t>(face_start_.back()));
  std::vector<int> fill(face_start_.begin(), face_start_.end() - 1);
  for (std::size_t f = 0; f < mesh.num_faces(); ++f) {
    const Vec3 n = mesh.face_normal(f);
    for (int v : mesh.faces[f]) face_normals_[static_cast<std::size_t>(fill[static_cast<std::size_t>(v)]++)] = n;
  }
  std::vector<long long> key_of(mesh.num_vertices());
  for (std::size_t v = 0; v < mesh.num_vertices(); ++v) {
    const Vec3 g = mesh.vertices[v] / cell_;
    key_of[v] = key(static_cast<int>(std::floor(g.x())), static_cast<int>(std::floor(g.y())),
                    static_cast<int>(std::floor(g.z())));
  }
  order_.resize(mesh.num_vertices());
  std::iota(order_.begin(), order_.end(), 0);
  std::stable_sort(order_.begin(), order_.end(), [&](int a, int b) { return key_of[a] < key_of[b]; });
  keys_.resize(order_.size());
  for (std::size_t i = 0; i < order_.size(); ++i) keys_[i] = key_of[order_[i]];
}

long long SurfaceIndex::key(int i, int j, int k) const {
  return ((i + kBias) << 42) | ((j + kBias) << 21) | (k + kBias);
}

void SurfaceIndex::neighbours(const Vec3& p, const Vec3& normal, double radius, double max_angle,
                              std::vector<Vec3>& out) const {
  out.clear();
  const Vec3 n = normal.normalized();
  const double cos_max = std::cos(max_angle), r2 = radius * radius;
  const Vec3 lo = (p.array() - radius) / cell_, hi = (p.array() + radius) / cell_;
  const int k0 = static_cast<int>(std::floor(lo.z())), k1 = static_cast<int>(std::floor(hi.z()));
  for (int i = static_cast<int>(std::floor(lo.x())); i <= static_cast<int>(std::floor(hi.x())); ++i)
    for (int j = static_cast<int>(std::floor(lo.y())); j <= static_cast<int>(std::floor(hi.y())); ++j) {
      // Keys are ordered (i, j, k): the k-range of one (i, j) column is contiguous.
      const long long last = key(i, j, k1);
      for (auto it = std::lower_bound(keys_.begin(), keys_.end(), key(i, j, k0)); it != keys_.end() && *it <= last;
           ++it) {
        const int v = order_[static_cast<std::size_t>(it - keys_.begin())];
        const Vec3& q = mesh_->vertices[v];
        if ((q - p).squaredNorm() > r2) continue;
        const auto first = face_normals_.begin() + face_start_[static_cast<std::size_t>(v)];
        const auto last_face = face_normals_.begin() + face_start_[static_cast<std::size_t>(v) + 1];
        if (std::any_of(first, last_face, [&](const Vec3& fn) { return fn.dot(n) >= cos_max; })) out.push_back(q);
      }
    }
}

LocalCurvature SurfaceIndex::curvature(const Vec3& p, const Vec3& normal, const SurfaceFitOptions& options) const {
  std::vector<Vec3> pts;
  double r = options.radius;
  for (;;) {
    neighbours(p, normal, r, options.max_normal_angle, pts);
    if (static_cast<int>(pts.size()) >= options.min_points || r >= options.max_radius) break;
    r = std::min(2 * r, options.max_radius);
  }
  LocalCurvature c = fit_local_quadric(pts, p, normal);
  c.radius = r;
  return c;
}

}  // namespace tg::geometry
