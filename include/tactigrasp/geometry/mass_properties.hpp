#pragma once
// Mass properties of a triangle mesh. Closed meshes: the solid they bound, integrated
// exactly by the divergence theorem (signed tetrahedra from a reference point). Open
// meshes cannot bound a volume, so a stated fallback is used (status says which).
#include <string>

#include "tactigrasp/geometry/trimesh.hpp"

namespace tg::geometry {

enum class OpenMeshFallback {
  kConvexHull,  ///< the solid convex hull of the vertices (default; scans with holes);
                ///< a flat mesh, whose hull has no volume, falls back to kThinShell
  kThinShell,   ///< the surface as a shell of `shell_thickness`
};

struct MassOptions {
  double density = 1000;  ///< kg/m^3; used when mass <= 0
  double mass = 0;        ///< kg; when > 0 it fixes the mass and density = mass / volume
  OpenMeshFallback open_fallback = OpenMeshFallback::kConvexHull;
  double shell_thickness = 0.002;  ///< m, for kThinShell
  void validate() const;           ///< throws tg::Error on non-positive values
};

enum class MassStatus {
  kSolid,       ///< closed mesh, exact solid integrals
  kConvexHull,  ///< open mesh: the convex hull's solid
  kThinShell,   ///< open mesh: a shell of the surface
  kFailed,      ///< empty or zero-volume mesh; the numbers are zero
};
const char* to_string(MassStatus s);

struct MassProperties {
  MassStatus status = MassStatus::kFailed;
  std::string message;
  double volume = 0;      ///< m^3 of the solid used (hull or shell volume for fallbacks)
  double mass = 0;        ///< kg
  double density = 0;     ///< kg/m^3
  double surface_area = 0;
  Vec3 center_of_mass = Vec3::Zero();
  Mat3 inertia = Mat3::Zero();  ///< kg m^2 about the centre of mass, mesh axes
  Vec3 principal_moments = Vec3::Zero();  ///< eigenvalues of `inertia`, ascending
  Mat3 principal_axes = Mat3::Identity();  ///< columns: the matching eigenvectors
};

/// Mass properties of `mesh` (closed and outward for kSolid; see analyze_mesh).
MassProperties compute_mass_properties(const TriMesh& mesh, const MassOptions& options = {});

/// Unit-density solid integrals of a closed, outward mesh: volume, first moments
/// divided by volume (the centroid), and the inertia tensor per unit density about the
/// centroid. No topology check.
void solid_integrals(const TriMesh& mesh, double& volume, Vec3& centroid, Mat3& inertia_unit);

}  // namespace tg::geometry
