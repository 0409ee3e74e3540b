#include "tactigrasp/geometry/mass_properties.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>

#include "tactigrasp/core/error.hpp"
#include "tactigrasp/geometry/solid_ops.hpp"
#include "tactigrasp/geometry/topology.hpp"

namespace tg::geometry {
namespace {

// Second moments (about the origin) of a simplex with vertices v_k and measure m:
// m / ((n+1)(n+2)) * (sum v_k v_k^T + s s^T), s = sum v_k (n = 2: triangle, n = 3:
// tetrahedron with one vertex at the origin, which contributes nothing).
Mat3 simplex_second_moment(const Vec3& a, const Vec3& b, const Vec3& c, double measure, double denom) {
  const Vec3 s = a + b + c;
  return measure / denom * (a * a.transpose() + b * b.transpose() + c * c.transpose() + s * s.transpose());
}

Mat3 inertia_from_covariance(const Mat3& cov) {
  return cov.trace() * Mat3::Identity() - cov;
}

void finish(MassProperties& p, double density, const Mat3& inertia_unit) {
  p.density = density;
  p.mass = density * p.volume;
  p.inertia = density * inertia_unit;
  Eigen::SelfAdjointEigenSolver<Mat3> eig(p.inertia);
  p.principal_moments = eig.eigenvalues();
  p.principal_axes = eig.eigenvectors();
}

}  // namespace

const char* to_string(MassStatus s) {
  switch (s) {
    case MassStatus::kSolid: return "solid";
    case MassStatus::kConvexHull: return "convex_hull";
    case MassStatus::kThinShell: return "thin_shell";
    case MassStatus::kFailed: return "failed";
  }
  return "unknown";
}

void MassOptions::validate() const {
  if (!(density > 0) || !std::isfinite(density)) throw Error("MassOptions: density must be positive");
  if (!(mass >= 0) || !std::isfinite(mass)) throw Error("MassOptions: mass must be >= 0");
  if (!(shell_thickness > 0)) throw Error("MassOptions: shell_thickness must be positive");
}

void solid_integrals(const TriMesh& mesh, double& volume, Vec3& centroid, Mat3& inertia_unit) {
  // A reference point inside the bounding box keeps the tetrahedra small (less cancellation).
  const Vec3 ref = mesh.bounding_box().center();
  double v = 0;
  Vec3 first = Vec3::Zero();
  Mat3 second = Mat3::Zero();
  for (const auto& t : mesh.faces) {
    const Vec3 a = mesh.vertices[t[0]] - ref, b = mesh.vertices[t[1]] - ref,
               c = mesh.vertices[t[2]] - ref;
    const double vt = a.dot(b.cross(c)) / 6;
    v += vt;
    first += vt * (a + b + c) / 4;
    second += simplex_second_moment(a, b, c, vt, 20);
  }
  volume = v;
  const Vec3 c = v != 0 ? Vec3(first / v) : Vec3::Zero();
  centroid = ref + c;
  inertia_unit = inertia_from_covariance(second - v * c * c.transpose());
}

MassProperties compute_mass_properties(const TriMesh& mesh, const MassOptions& options) {
  options.validate();
  MassProperties p;
  p.surface_area = mesh.surface_area();
  if (mesh.empty()) {
    p.message = "mesh has no faces";
    return p;
  }
  const MeshReport report = analyze_mesh(mesh);
  Mat3 inertia_unit;
  if (report.closed) {
    solid_integrals(mesh, p.volume, p.center_of_mass, inertia_unit);
    if (!(p.volume > 0)) {
      p.message = "closed mesh encloses no positive volume (inward-facing or flat)";
      p.volume = 0;
      return p;
    }
    p.status = MassStatus::kSolid;
    p.message = "closed mesh: exact solid integrals";
  }
  std::string hull_failure;
  if (!report.closed && options.open_fallback == OpenMeshFallback::kConvexHull) {
    try {
      solid_integrals(convex_hull(mesh.vertices), p.volume, p.center_of_mass, inertia_unit);
      p.status = MassStatus::kConvexHull;
      p.message = "open mesh (" + describe(report) + "): mass properties of its convex hull";
    } catch (const Error& e) {
      hull_failure = std::string("; no convex hull (") + e.what() + ")";
    }
  }
  if (!report.closed && p.status == MassStatus::kFailed) {
    // Thin shell: surface density = thickness; area-weighted triangle integrals.
    Vec3 first = Vec3::Zero();
    Mat3 second = Mat3::Zero();
    const Vec3 ref = mesh.bounding_box().center();
    for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
      const auto& t = mesh.faces[f];
      const double area = mesh.face_area(f);
      const Vec3 a = mesh.vertices[t[0]] - ref, b = mesh.vertices[t[1]] - ref,
                 c = mesh.vertices[t[2]] - ref;
      first += area * (a + b + c) / 3;
      second += simplex_second_moment(a, b, c, area, 12);
    }
    if (!(p.surface_area > 0)) {
      p.message = "open mesh with zero area";
      return p;
    }
    const Vec3 c = first / p.surface_area;
    p.volume = p.surface_area * options.shell_thickness;
    p.center_of_mass = ref + c;
    inertia_unit = options.shell_thickness * inertia_from_covariance(second - p.surface_area * c * c.transpose());
    p.status = MassStatus::kThinShell;
    p.message = "open mesh (" + describe(report) + "): thin shell of thickness " +
                std::to_string(options.shell_thickness) + " m" + hull_failure;
  }
  if (!(p.volume > 0)) {
    p.status = MassStatus::kFailed;
    p.message = "zero volume";
    p.volume = 0;
    return p;
  }
  finish(p, options.mass > 0 ? options.mass / p.volume : options.density, inertia_unit);
  return p;
}

}  // namespace tg::geometry
