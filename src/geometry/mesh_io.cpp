// Mesh files: CGAL's polygon-soup readers, in-house byte-stable writers, and the
// CGAL hole triangulation used for polygons (the CGAL includes stay in this file).
#include "tactigrasp/geometry/mesh_io.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/IO/polygon_soup_io.h>
#include <CGAL/Polygon_mesh_processing/triangulate_hole.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <tuple>

#include "geometry/internal.hpp"
#include "tactigrasp/core/error.hpp"
#include "tactigrasp/core/file.hpp"
#include "tactigrasp/geometry/mass_properties.hpp"

namespace tg::geometry {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;

std::string extension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  if (!ext.empty()) ext.erase(0, 1);
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext;
}

bool supported(const std::string& ext) { return ext == "off" || ext == "obj" || ext == "ply" || ext == "stl"; }

// CGAL's PLY reader trusts two things in the header that a file can get wrong (undefined
// behaviour, found by fuzzing): that a `property` line follows an `element` line, and
// that a vertex's x, y, z are float or double. The header is checked here first. Empty
// when fine, else the problem.
std::string ply_header_problem(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::string element;  // the current element's name; empty before the first
  bool in_element = false;
  for (std::string line; std::getline(in, line);) {
    std::istringstream words(line);
    std::string keyword, type, name;
    words >> keyword;
    if (keyword == "end_header") break;
    if (keyword == "element") {
      words >> element;
      in_element = true;
    }
    if (keyword != "property") continue;
    if (!in_element) return "PLY header: 'property' before any 'element'";
    words >> type >> name;
    const bool coordinate = (element == "vertex" || element == "vertices") && (name == "x" || name == "y" || name == "z");
    if (coordinate && type != "float" && type != "float32" && type != "double" && type != "float64")
      return "PLY header: vertex property '" + name + "' is '" + type + "' (expected float or double)";
  }
  return {};
}

double unit_factor(const std::string& units) {
  if (units == "m") return 1.0;
  if (units == "cm") return 0.01;
  if (units == "mm") return 0.001;
  if (units == "in") return 0.0254;
  throw Error("mesh units must be m, cm, mm or in, got '" + units + "'");
}

}  // namespace

namespace internal {

std::vector<std::array<int, 3>> triangulate_polygon(const std::vector<Vec3>& polygon) {
  std::vector<Point> pts;
  for (const Vec3& p : polygon) pts.emplace_back(p.x(), p.y(), p.z());
  std::vector<std::tuple<int, int, int>> tris;
  CGAL::Polygon_mesh_processing::triangulate_hole_polyline(pts, std::back_inserter(tris));
  std::vector<std::array<int, 3>> out;
  for (const auto& [a, b, c] : tris) out.push_back({a, b, c});
  if (out.size() != polygon.size() - 2) out.clear();  // partial: let the caller fall back
  return out;
}

}  // namespace internal

void MeshLoadOptions::validate() const {
  unit_factor(units);
  if (!(scale > 0) || !std::isfinite(scale)) throw Error("mesh scale must be a positive number");
  if (!(scale_to >= 0) || !std::isfinite(scale_to)) throw Error("mesh scale_to must be >= 0 (0 = off)");
  if (!(merge_tolerance >= 0) || !(merge_tolerance < 0.01)) throw Error("mesh merge_tolerance must be in [0, 0.01)");
}

Eigen::Matrix4d similarity_matrix(double s, const Vec3& t) {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.topLeftCorner<3, 3>() *= s;
  m.topRightCorner<3, 1>() = t;
  return m;
}

PolygonSoup read_polygon_soup(const std::string& path) {
  const std::string ext = extension(path);
  if (!supported(ext))
    throw Error(path + ": unsupported mesh format '" + (ext.empty() ? std::string("(no extension)") : "." + ext) +
                "' (expected .off, .obj, .ply or .stl)");
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw Error(path + ": no such mesh file");
  if (!std::ifstream(path).good()) throw Error(path + ": cannot open mesh file for reading");
  if (ext == "ply") {
    const std::string problem = ply_header_problem(path);
    if (!problem.empty()) throw Error(path + ": cannot parse as ply: " + problem);
  }
  std::vector<Point> points;
  std::vector<std::vector<std::size_t>> polygons;
  bool ok = false;
  try {
    ok = CGAL::IO::read_polygon_soup(path, points, polygons, CGAL::parameters::verbose(false));
  } catch (const std::exception& e) {
    throw Error(path + ": cannot parse as " + ext + ": " + e.what());
  }
  if (!ok) throw Error(path + ": cannot parse as " + ext + " (malformed or truncated file)");
  PolygonSoup soup;
  soup.points.reserve(points.size());
  for (const Point& p : points) soup.points.emplace_back(p.x(), p.y(), p.z());
  soup.polygons = std::move(polygons);
  return soup;
}

MeshLoadResult load_mesh(const std::string& path, const MeshLoadOptions& options) {
  try {
    options.validate();
  } catch (const Error& e) {
    throw Error(path + ": " + e.what());
  }
  MeshLoadResult r = repair_polygon_soup(read_polygon_soup(path), path, options.repair, options.merge_tolerance);
  scale_loaded_mesh(r, options, path);
  return r;
}

void scale_loaded_mesh(MeshLoadResult& r, const MeshLoadOptions& options, const std::string& name) {
  double s = unit_factor(options.units) * options.scale;
  if (options.scale_to > 0) {
    const double side = r.mesh.bounding_box().sizes().maxCoeff();
    s = options.scale_to / side;
  }
  Vec3 t = Vec3::Zero();
  if (options.recentre) {
    TriMesh scaled = r.mesh;
    for (Vec3& v : scaled.vertices) v *= s;
    const MassProperties mp = compute_mass_properties(scaled);
    if (mp.status == MassStatus::kFailed) throw Error(name + ": cannot recentre: " + mp.message);
    t = -mp.center_of_mass;
  }
  if (s != 1.0 || !t.isZero()) {
    for (Vec3& v : r.mesh.vertices) v = s * v + t;
    r.report = analyze_mesh(r.mesh);
  }
  r.scale = s;
  r.T_mesh_file = similarity_matrix(s, t);
}

std::string format_mesh(const TriMesh& mesh, const std::string& ext_in, const MeshWriteOptions& options) {
  std::string ext = ext_in;
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  if (!supported(ext)) throw Error("unsupported mesh format '" + ext + "' (expected off, obj, ply or stl)");
  const int d = std::clamp(options.decimals, 0, 17);
  std::string out;
  char buf[256];
  auto put = [&](const char* fmt, auto... args) {
    const int n = std::snprintf(buf, sizeof buf, fmt, args...);
    out.append(buf, static_cast<std::size_t>(n));
  };
  auto point = [&](const char* prefix, const Vec3& p) { put("%s%.*f %.*f %.*f\n", prefix, d, p.x(), d, p.y(), d, p.z()); };
  if (ext == "off") {
    put("OFF\n%zu %zu 0\n", mesh.vertices.size(), mesh.faces.size());
    for (const Vec3& p : mesh.vertices) point("", p);
    for (const auto& f : mesh.faces) put("3 %d %d %d\n", f[0], f[1], f[2]);
  } else if (ext == "obj") {
    put("# tactigrasp mesh: %zu vertices, %zu triangles\n", mesh.vertices.size(), mesh.faces.size());
    for (const Vec3& p : mesh.vertices) point("v ", p);
    for (const auto& f : mesh.faces) put("f %d %d %d\n", f[0] + 1, f[1] + 1, f[2] + 1);
  } else if (ext == "ply") {
    put("ply\nformat ascii 1.0\ncomment tactigrasp mesh\nelement vertex %zu\n", mesh.vertices.size());
    put("property double x\nproperty double y\nproperty double z\nelement face %zu\n", mesh.faces.size());
    out += "property list uchar int vertex_indices\nend_header\n";
    for (const Vec3& p : mesh.vertices) point("", p);
    for (const auto& f : mesh.faces) put("3 %d %d %d\n", f[0], f[1], f[2]);
  } else {
    out += "solid tactigrasp\n";
    for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
      const Vec3 n = mesh.face_normal(f);
      put("facet normal %.6f %.6f %.6f\nouter loop\n", n.x(), n.y(), n.z());
      for (int v : mesh.faces[f]) point("vertex ", mesh.vertices[v]);
      out += "endloop\nendfacet\n";
    }
    out += "endsolid tactigrasp\n";
  }
  return out;
}

void save_mesh(const TriMesh& mesh, const std::string& path, const MeshWriteOptions& options) {
  const std::string ext = extension(path);
  if (!supported(ext))
    throw Error(path + ": unsupported mesh format '." + ext + "' (expected .off, .obj, .ply or .stl)");
  const std::string text = format_mesh(mesh, ext, options);
  write_file(path, text);
}

}  // namespace tg::geometry
