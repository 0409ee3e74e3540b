// tactigrasp objects generate|info
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>

#include "cli/commands.hpp"
#include "cli/shipped.hpp"
#include "tactigrasp/core/error.hpp"
#include "tactigrasp/geometry/objects.hpp"

namespace tg::cli {
namespace {

using nlohmann::json;
using namespace tg::geometry;

json vec(const Vec3& v) { return json::array({v.x(), v.y(), v.z()}); }

json mat(const Mat3& m) {
  json rows = json::array();
  for (int i = 0; i < 3; ++i) rows.push_back(json::array({m(i, 0), m(i, 1), m(i, 2)}));
  return rows;
}

json object_json(const ResolvedObject& o) {
  const auto box = o.mesh.bounding_box();
  json j;
  j["name"] = o.info.name;
  j["file"] = o.info.file;
  j["from_catalog"] = o.from_catalog;
  j["material"] = o.info.material;
  j["friction"] = o.info.friction;
  j["description"] = o.info.description;
  j["vertices"] = o.mesh.num_vertices();
  j["triangles"] = o.mesh.num_faces();
  j["bbox_min"] = vec(box.min());
  j["bbox_max"] = vec(box.max());
  j["dimensions"] = vec(box.sizes());
  j["closed"] = o.report.closed;
  j["manifold"] = o.report.manifold;
  j["components"] = o.report.num_components;
  j["boundary_edges"] = o.report.boundary_edges;
  j["surface_area"] = o.mass.surface_area;
  j["mass_status"] = to_string(o.mass.status);
  j["mass_message"] = o.mass.message;
  j["volume"] = o.mass.volume;
  j["mass_kg"] = o.mass.mass;
  j["density"] = o.mass.density;
  j["center_of_mass"] = vec(o.mass.center_of_mass);
  j["inertia"] = mat(o.mass.inertia);
  j["principal_moments"] = vec(o.mass.principal_moments);
  j["repairs"] = o.warnings;
  json t = json::array();
  for (int i = 0; i < 4; ++i)
    t.push_back(json::array({o.T_object_file(i, 0), o.T_object_file(i, 1), o.T_object_file(i, 2), o.T_object_file(i, 3)}));
  j["object_transform"] = t;
  return j;
}

}  // namespace

void add_objects_commands(CLI::App& app) {
  auto* objects = app.add_subcommand("objects", "Generate and inspect test objects");
  objects->require_subcommand(1);

  auto* gen = objects->add_subcommand("generate", "Write the procedural test objects and objects.yaml");
  auto out = std::make_shared<std::string>(kObjectsDir.path());
  auto seed = std::make_shared<std::uint64_t>(1);
  gen->add_option("--out", *out, "Output folder")->default_str(kObjectsDir.shown());
  gen->add_option("--seed", *seed, "Seed (the rock's shape)")->capture_default_str();
  gen->callback([out, seed] {
    const auto objs = generate_objects(*seed);
    json j;
    j["seed"] = *seed;
    j["files"] = write_objects(objs, *seed, *out);
    for (const auto& o : objs) {
      j["objects"].push_back({{"name", o.info.name}, {"triangles", o.mesh.num_faces()}, {"mass_kg", o.info.mass_kg},
                              {"dimensions", vec(o.info.dimensions)}});
    }
    std::cout << j.dump(2) << "\n";
  });

  auto* info = objects->add_subcommand("info", "List the catalog, or report one object or mesh file");
  auto target = std::make_shared<std::string>();
  auto catalog = std::make_shared<std::string>(kDefaultCatalog.path());
  auto scale_to = std::make_shared<double>(0);
  auto units = std::make_shared<std::string>("m");
  auto as_json = std::make_shared<bool>(false);
  info->add_option("object", *target, "Catalog name or mesh file (OFF, OBJ, PLY, STL); none: list the catalog");
  info->add_option("--catalog", *catalog, "Object catalog YAML")->default_str(kDefaultCatalog.shown());
  info->add_option("--scale-to", *scale_to, "Scale so the largest bbox side is L metres, recentred at the COM");
  info->add_option("--units", *units, "Units of a mesh file: m, cm, mm, in")
      ->check(CLI::IsMember({"m", "cm", "mm", "in"}))
      ->capture_default_str();
  info->add_flag("--json", *as_json, "JSON output");
  info->callback([=] {
    if (target->empty()) {
      ObjectCatalog cat = load_object_catalog(*catalog);
      // A mesh entry that gives no dimensions_m (one scaled by scale_to, say) is measured.
      ResolveOptions measure;
      measure.catalog_path = *catalog;
      for (auto& o : cat.objects)
        if (o.dimensions.isZero()) o.dimensions = resolve_object(o.name, measure).info.dimensions;
      json j = json::array();
      for (const auto& o : cat.objects)
        j.push_back({{"name", o.name}, {"file", o.file}, {"mass_kg", o.mass_kg}, {"material", o.material},
                     {"friction", o.friction}, {"dimensions", vec(o.dimensions)}, {"description", o.description}});
      if (*as_json) {
        std::cout << j.dump(2) << "\n";
      } else {
        for (const auto& o : cat.objects)
          std::printf("%-18s %6.3f kg  %5.0f x %5.0f x %5.0f mm  mu %.2f  %s\n", o.name.c_str(), o.mass_kg,
                      o.dimensions.x() * 1e3, o.dimensions.y() * 1e3, o.dimensions.z() * 1e3, o.friction,
                      o.description.c_str());
      }
      return;
    }
    ResolveOptions ro;
    ro.catalog_path = std::filesystem::exists(*catalog) ? *catalog : "";
    ro.scale_to = *scale_to;
    ro.units = *units;
    const ResolvedObject o = resolve_object(*target, ro);
    for (const auto& w : o.warnings) std::fprintf(stderr, "warning: %s: %s\n", o.info.file.c_str(), w.c_str());
    const json j = object_json(o);
    if (*as_json) {
      std::cout << j.dump(2) << "\n";
      return;
    }
    const Vec3 d = o.mesh.bounding_box().sizes();
    std::printf("%s (%s)\n  %zu triangles, %s\n  bbox %.1f x %.1f x %.1f mm\n  volume %.4g m^3, mass %.4g kg (%s)\n"
                "  centre of mass (%.4f, %.4f, %.4f) m\n  principal moments %.4g %.4g %.4g kg m^2\n",
                o.info.name.c_str(), o.info.file.c_str(), o.mesh.num_faces(), describe(o.report).c_str(), d.x() * 1e3,
                d.y() * 1e3, d.z() * 1e3, o.mass.volume, o.mass.mass, to_string(o.mass.status),
                o.mass.center_of_mass.x(), o.mass.center_of_mass.y(), o.mass.center_of_mass.z(),
                o.mass.principal_moments.x(), o.mass.principal_moments.y(), o.mass.principal_moments.z());
  });
}

}  // namespace tg::cli
