#pragma once
// Reading, validating, repairing and writing triangle meshes.
//
// load_mesh reads OFF, OBJ, PLY or STL (CGAL's polygon-soup readers), then repairs what
// can be repaired without changing the shape and rejects the rest:
//   rejected (tg::Error "FILE: ..."): unknown extension, missing or unreadable file, no
//     faces, a face index out of range, a used vertex with a NaN/Inf coordinate,
//     non-manifold edges (three or more faces on one edge; not split, because which
//     faces belong together is ambiguous), a non-orientable component.
//   repaired (one line each in `warnings`): faces with fewer than 3 vertices dropped,
//     duplicate vertices merged (tolerance relative to the bbox diagonal), polygons
//     triangulated (non-planar ones by CGAL's minimal-area hole triangulation),
//     zero-area faces removed (a neighbour across the long edge is split at the middle
//     vertex so no hole opens), duplicate faces removed, non-manifold vertices split,
//     orientation made consistent per component, closed components turned outward
//     (cavities inward, by winding number), unreferenced vertices removed.
//   kept and reported: open boundaries ("mesh is open: ..."; mass properties then use
//     their fallback).
// With repair off every repair above becomes an error instead.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "tactigrasp/geometry/topology.hpp"
#include "tactigrasp/geometry/trimesh.hpp"

namespace tg::geometry {

struct MeshLoadOptions {
  bool repair = true;        ///< false: any defect that needs a repair is an error
  std::string units = "m";   ///< file units: "m", "cm", "mm" or "in"
  double scale = 1.0;        ///< extra uniform factor after units (ignored if scale_to > 0)
  double scale_to = 0;       ///< > 0: scale so the largest bbox side is this many metres
  bool recentre = false;     ///< translate so the centre of mass is at the origin
  double merge_tolerance = 1e-7;  ///< duplicate-vertex distance / bbox diagonal
  void validate() const;
};

/// A mesh as read from a file, before repair: points and polygons (any size).
struct PolygonSoup {
  std::vector<Vec3> points;
  std::vector<std::vector<std::size_t>> polygons;
};

struct MeshLoadResult {
  TriMesh mesh;                       ///< repaired, in the output frame
  std::vector<std::string> warnings;  ///< one line per repair or notice
  MeshReport report;                  ///< of `mesh`
  /// Maps mesh-file coordinates to `mesh` coordinates (uniform scale, then translation).
  Eigen::Matrix4d T_mesh_file = Eigen::Matrix4d::Identity();
  double scale = 1.0;                 ///< the uniform factor inside T_mesh_file
};

/// Read, repair and optionally scale/recentre a mesh file (see the header comment).
MeshLoadResult load_mesh(const std::string& path, const MeshLoadOptions& options = {});

/// What load_mesh does after the repair: units, scale or scale_to, recentring (sets scale,
/// T_mesh_file and the report). `name` stands for the mesh in errors.
void scale_loaded_mesh(MeshLoadResult& r, const MeshLoadOptions& options, const std::string& name);

/// Read a file into a polygon soup with no checks beyond parsing.
PolygonSoup read_polygon_soup(const std::string& path);

/// Validate and repair a soup; `name` stands for the file in error messages. Fills
/// mesh, warnings and report; no scaling.
MeshLoadResult repair_polygon_soup(PolygonSoup soup, const std::string& name, bool repair = true,
                                   double merge_tolerance = 1e-7);

/// Uniform scale `s` then translation `t` as a 4x4 matrix.
Eigen::Matrix4d similarity_matrix(double s, const Vec3& t);

struct MeshWriteOptions {
  int decimals = 9;  ///< fixed-point digits after the decimal point ("%.*f")
};

/// Write by extension: .off, .obj, .stl (ASCII) or .ply (ASCII). Byte-stable output.
/// Throws tg::Error naming the file on an unknown extension or a write failure.
void save_mesh(const TriMesh& mesh, const std::string& path, const MeshWriteOptions& options = {});

/// The same text save_mesh writes, for format `ext` ("off", "obj", "stl", "ply").
std::string format_mesh(const TriMesh& mesh, const std::string& ext, const MeshWriteOptions& options = {});

}  // namespace tg::geometry
