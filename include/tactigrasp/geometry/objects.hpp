#pragma once
// Test objects: the procedural generator behind models/objects/ and the catalog that
// describes them (models/objects/objects.yaml).
//
// Generated objects are closed, watertight, outward-oriented meshes in metres, standing
// on z = 0 with their footprint centred on the z axis. The paper's five (Dang & Allen
// 2014, Sec. 5.2.3): snapple_bottle, box, detergent_bottle, cup, rock; plus mug,
// wine_glass, cylinder and sphere.
//
// Catalog YAML:
//   objects:
//     - name: mug                 # unique
//       file: mug.off             # relative to the YAML file's folder
//       mass_kg: 0.35
//       material: ceramic
//       friction: 1.0             # Coulomb coefficient against the rubber-covered hand
//       dimensions_m: [x, y, z]   # bounding-box sides (informative)
//       description: "..."
//       scale_to: 0.15            # optional: the mesh scaled so its largest side is this (m),
//                                 # centre of mass at the origin (a scan in other units)
//     - name: vase_s7             # a procedural object (geometry/families.hpp) instead of a file,
//       family: vase              # generated when loaded; mass_kg optional (default: the
//       seed: 7                   # family's density)
//       index: 0
//   include: [../other/objects.yaml]   # optional: other catalogs' objects join this one
//                                      # (relative to this file; names stay unique)
#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "tactigrasp/geometry/mass_properties.hpp"
#include "tactigrasp/geometry/mesh_io.hpp"
#include "tactigrasp/geometry/trimesh.hpp"

namespace tg::geometry {

struct ObjectInfo {
  std::string name;
  std::string file;  ///< mesh path (resolved against the catalog folder when loaded)
  double mass_kg = 0;
  std::string material;
  double friction = 1.0;
  Vec3 dimensions = Vec3::Zero();  ///< bounding-box sides, m
  std::string description;
  double scale_to = 0;             ///< > 0: the file's mesh is scaled to this largest side (m) and recentred
  /// Non-empty: a procedural object, make_family_object(family, family_seed, family_index);
  /// `file` is then empty.
  std::string family;
  std::uint64_t family_seed = 1;
  int family_index = 0;
};

struct GeneratedObject {
  ObjectInfo info;  ///< info.file is the bare file name
  TriMesh mesh;
};

/// All catalog objects, reproducibly from `seed` (only the rock uses it). Meshes are
/// rounded to the micrometre grid they are written with and checked closed.
std::vector<GeneratedObject> generate_objects(std::uint64_t seed = 1);

/// Write every mesh (OFF, %.6f metres) and objects.yaml into `dir` (created if needed);
/// returns the written paths. The bytes depend only on the seed.
std::vector<std::string> write_objects(const std::vector<GeneratedObject>& objects, std::uint64_t seed,
                                       const std::string& dir);

struct ObjectCatalog {
  std::string path;  ///< the YAML file
  std::vector<ObjectInfo> objects;
  /// The entry called `name`, or nullptr.
  const ObjectInfo* find(const std::string& name) const;
};

/// Read a catalog YAML and the catalogs it includes; errors name the file and the field.
/// Files become paths relative to their YAML's folder (they need not exist yet: a missing
/// one is an error naming the catalog and field when the object is resolved).
ObjectCatalog load_object_catalog(const std::string& yaml_path);

struct ResolveOptions {
  std::string catalog_path;    ///< objects.yaml used for names ("" = names not allowed)
  double scale_to = 0;         ///< > 0: largest bbox side becomes this (m), and recentre
  bool recentre = false;       ///< move the centre of mass to the origin
  double default_density = 1000;  ///< kg/m^3 for a mesh file not in the catalog
  double default_friction = 1.0;
  std::string units = "m";     ///< units of a mesh file not in the catalog
  void validate() const;
};

struct ResolvedObject {
  ObjectInfo info;       ///< catalog entry, or defaults for a plain mesh file
  bool from_catalog = false;
  TriMesh mesh;          ///< in the object frame (after scaling/recentring)
  MassProperties mass;   ///< of `mesh`, with info.mass_kg
  MeshReport report;
  std::vector<std::string> warnings;  ///< repairs and notices from loading
  /// Maps mesh-file coordinates to the object frame of `mesh` (scale, then translation).
  Eigen::Matrix4d T_object_file = Eigen::Matrix4d::Identity();
};

/// A catalog name gives its mesh and metadata; an existing file, or anything that looks
/// like a path (has an extension or a slash), is read as a mesh file
/// (mass from default_density). Scaling keeps the density, so a catalog object's mass
/// scales with the cube of the factor. Throws tg::Error for unknown names or bad files.
ResolvedObject resolve_object(const std::string& name_or_file, const ResolveOptions& options);

/// An in-memory mesh (object frame) as an object named `name`: mass properties at
/// `density` (kg/m^3), or with `mass` (kg) > 0 that mass (the density follows), friction
/// `friction`. Throws tg::Error for a mesh without mass properties.
ResolvedObject object_from_mesh(TriMesh mesh, const std::string& name = "mesh", double density = 1000,
                                double friction = 1.0, double mass = 0);

}  // namespace tg::geometry
