// Mesh files: CGAL's polygon-soup readers, in-house byte-stable writers, and the
// CGAL hole triangulation used for polygons (the CGAL includes stay in this file).
#include "tactigrasp/geometry/mesh_io.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/IO/OFF/File_header_OFF.h>
#include <CGAL/IO/polygon_soup_io.h>
#include <CGAL/Polygon_mesh_processing/triangulate_hole.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <tuple>
#include <vector>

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

// A number read from a file, for a message.
std::string number_text(double v) {
  std::ostringstream out;
  out << v;
  return out.str();
}

// Bytes of a PLY scalar type; 0 for a name PLY does not define.
int ply_type_size(const std::string& type) {
  if (type == "char" || type == "int8" || type == "uchar" || type == "uint8") return 1;
  if (type == "short" || type == "int16" || type == "ushort" || type == "uint16") return 2;
  if (type == "int" || type == "int32" || type == "uint" || type == "uint32" || type == "float" || type == "float32")
    return 4;
  if (type == "double" || type == "float64") return 8;
  return 0;
}

// CGAL's PLY reader trusts the file (undefined behaviour or worse, found by fuzzing and by
// hand): that a `property` line follows an `element` line, that a vertex's x, y, z are
// float or double, and a list's count: it reads as many entries as a face claims, one by
// one, whatever the file holds (a 150-byte file claiming a face of 2e9 vertices took 7.8 GB
// and had not ended after a minute). The header is checked, then the body walked, each
// element count and list count against the bytes left. Empty when fine, else the problem;
// what CGAL refuses by itself (an unknown type, a truncated body) is left to it.
std::string ply_problem(const std::string& path) {
  struct Property {
    std::string name;
    int size = 0;        // of the scalar, or of a list's entries
    int count_size = 0;  // a list's count; 0 for a scalar
    bool signed_count = false;
  };
  struct Element {
    std::string name;
    std::uint64_t count = 0;
    std::vector<Property> properties;
  };
  std::ifstream in(path, std::ios::binary);
  std::string format;
  std::vector<Element> elements;
  bool header_ended = false;
  for (std::string line; std::getline(in, line);) {
    std::istringstream words(line);
    std::string keyword;
    words >> keyword;
    if (keyword == "end_header") {
      header_ended = true;
      break;
    }
    if (keyword == "format") words >> format;
    if (keyword == "element") {
      elements.emplace_back();
      if (!(words >> elements.back().name >> elements.back().count)) return {};
    }
    if (keyword != "property") continue;
    if (elements.empty()) return "PLY header: 'property' before any 'element'";
    Property property;
    std::string type;
    words >> type;
    const bool list = type == "list";
    if (list) {
      std::string count_type;
      words >> count_type >> type;
      property.count_size = ply_type_size(count_type);
      property.signed_count = !count_type.empty() && count_type.front() != 'u';
      if (property.count_size == 0) return {};
    }
    words >> property.name;
    property.size = ply_type_size(type);
    if (property.size == 0 || words.fail()) return {};
    const std::string& element = elements.back().name;
    const bool coordinate = (element == "vertex" || element == "vertices") &&
                            (property.name == "x" || property.name == "y" || property.name == "z");
    if (coordinate && type != "float" && type != "float32" && type != "double" && type != "float64")
      return "PLY header: vertex property '" + property.name + "' is '" + type + "' (expected float or double)";
    elements.back().properties.push_back(property);
  }
  if (!header_ended) return {};
  const bool ascii = format == "ascii";
  if (!ascii && format != "binary_little_endian" && format != "binary_big_endian") return {};
  const auto file_bytes = static_cast<double>(std::filesystem::file_size(path));
  auto bytes_left = [&]() { return file_bytes - static_cast<double>(in.tellg()); };
  // In ASCII every number takes at least 2 bytes (a digit and a separator).
  auto min_bytes = [&](const Property& p) { return ascii ? 2 : p.count_size > 0 ? p.count_size : p.size; };
  for (const Element& e : elements) {
    double entry_bytes = 0;
    bool lists = false;
    for (const Property& p : e.properties) entry_bytes += min_bytes(p), lists = lists || p.count_size > 0;
    if (static_cast<double>(e.count) * entry_bytes > bytes_left())
      return "element '" + e.name + "' claims " + std::to_string(e.count) + " entries, more than the " +
             std::to_string(static_cast<std::uint64_t>(bytes_left())) + " bytes left in the file can hold";
    if (!ascii && !lists) {
      if (!in.ignore(static_cast<std::streamsize>(static_cast<double>(e.count) * entry_bytes))) return {};
      continue;
    }
    for (std::uint64_t i = 0; i < e.count; ++i)
      for (const Property& p : e.properties) {
        double n = 1;  // numbers to skip
        if (p.count_size > 0) {
          if (ascii) {
            std::string word;
            if (!(in >> word)) return {};
            char* end = nullptr;
            n = std::strtod(word.c_str(), &end);
            if (end != word.c_str() + word.size()) return {};
          } else {
            unsigned char raw[4] = {0, 0, 0, 0};
            if (!in.read(reinterpret_cast<char*>(raw), p.count_size)) return {};
            if (format == "binary_big_endian") std::reverse(raw, raw + p.count_size);
            std::uint32_t u = 0;
            for (int k = p.count_size - 1; k >= 0; --k) u = (u << 8) | raw[k];
            const int bits = 8 * p.count_size;
            const bool negative = p.signed_count && (u >> (bits - 1)) != 0;
            n = negative ? static_cast<double>(u) - std::ldexp(1.0, bits) : static_cast<double>(u);
          }
          const std::string where = "element '" + e.name + "' " + std::to_string(i) + ": list '" + p.name + "'";
          if (!(n >= 0) || n != std::floor(n)) return where + " has " + number_text(n) + " entries";
          // Only a long list can outgrow the file (tellg costs a system call).
          if (n * (ascii ? 2 : p.size) > 65536 && n * (ascii ? 2 : p.size) > bytes_left())
            return where + " claims " + std::to_string(static_cast<std::uint64_t>(n)) + " entries, more than the " +
                   std::to_string(static_cast<std::uint64_t>(bytes_left())) + " bytes left in the file can hold";
        }
        if (ascii) {
          std::string word;
          for (double k = 0; k < n; ++k)
            if (!(in >> word)) return {};
        } else if (!in.ignore(static_cast<std::streamsize>(n * p.size))) {
          return {};
        }
      }
  }
  return {};
}

// CGAL's OFF reader trusts the file's counts and numbers: it allocates the vertices and
// faces the header claims before reading them (a one-line file claiming 2e9 vertices takes
// 48 GB), and in ASCII it reads each face's size and vertex indices as doubles and casts
// them to size_t, undefined for a negative, huge or non-finite value (found by fuzzing: an
// index of 1.67e73) and a huge allocation for a size the line does not hold. Checked here
// first, reading the header with CGAL's own parser and each vertex and face line as its
// scanner does (comment lines skipped, one element a line, the line's leading numbers).
// Empty when fine, else the problem. Indices past the vertex count are the soup's check.
std::string off_problem(const std::string& path) {
  // Every vertex takes at least 12 bytes in binary ("x y z" and a newline: 6 in ASCII);
  // every face 4 bytes in binary (2 in ASCII).
  const auto bytes = static_cast<double>(std::filesystem::file_size(path));
  auto too_many = [&](double count, double min_bytes, const char* what) -> std::string {
    if (!(count * min_bytes > bytes)) return {};
    const bool whole = count == std::floor(count) && count < 1e18;
    return "the header claims " + (whole ? std::to_string(static_cast<std::uint64_t>(count)) : number_text(count)) +
           " " + what + ", more than the file's " +
           std::to_string(static_cast<std::uint64_t>(bytes)) + " bytes can hold";
  };
  {
    // CGAL's header parser itself computes an int from the ASCII counts (undefined past
    // 2^31), so they are read here first: an optional keyword (and nOFF's dimension), then
    // the counts. Binary counts are int32 and left to CGAL.
    std::ifstream text(path, std::ios::binary);
    std::vector<std::string> words;
    for (std::string line; words.size() < 5 && std::getline(text, line);) {
      std::istringstream w(line.substr(0, line.find('#')));
      for (std::string word; w >> word;) words.push_back(word);
    }
    std::size_t i = 0;
    if (!words.empty() && !std::isdigit(static_cast<unsigned char>(words[0][0]))) {
      const std::string& keyword = words[0];
      i = 1;
      if (keyword.size() >= 4 && keyword.compare(keyword.size() - 4, 4, "nOFF") == 0) ++i;
    }
    const bool binary = words.size() > 1 && words[1] == "BINARY";
    if (!binary && i + 1 < words.size()) {
      const std::string counts[2] = {too_many(std::strtod(words[i].c_str(), nullptr), 6, "vertices"),
                                     too_many(std::strtod(words[i + 1].c_str(), nullptr), 2, "faces")};
      for (const std::string& problem : counts)
        if (!problem.empty()) return problem;
    }
  }
  std::ifstream in(path, std::ios::binary);
  CGAL::File_header_OFF header(false);
  in >> header;
  if (!in) return {};  // CGAL refuses it the same way
  if (header.binary()) {  // the ASCII counts were checked above; binary sizes and indices are int32
    for (const std::string& problem : {too_many(static_cast<double>(header.size_of_vertices()), 12, "vertices"),
                                       too_many(static_cast<double>(header.size_of_facets()), 4, "faces")})
      if (!problem.empty()) return problem;
    return {};
  }
  // The next element's leading numbers, as CGAL's scanner reads them.
  std::vector<double> entries;
  auto next_element = [&]() {
    entries.clear();
    for (char c; in >> c;) {  // CGAL's skip_comment_OFF: blanks and '#' lines
      if (c != '#') {
        in.putback(c);
        break;
      }
      in.ignore(std::numeric_limits<std::streamsize>::max(), '\n');
    }
    std::string line;
    if (!std::getline(in, line)) return;
    std::istringstream numbers(line.substr(0, line.find('#')));
    for (double d; numbers >> d;) entries.push_back(d);
  };
  // A face size or index CGAL can cast to size_t exactly: integral, in [0, 2^53].
  auto integral = [](double v) { return v >= 0 && v <= 9007199254740992.0 && v == std::floor(v); };
  const std::size_t min_coordinates = header.is_homogeneous() ? 4 : 3;
  for (std::size_t v = 0; v < header.size_of_vertices(); ++v) {
    next_element();
    if (entries.size() < min_coordinates) return {};  // CGAL refuses it
  }
  for (std::size_t f = 0; f < header.size_of_facets(); ++f) {
    next_element();
    if (entries.empty()) return {};  // CGAL refuses it
    const std::string face = "face " + std::to_string(f);
    if (!integral(entries[0])) return face + " has " + number_text(entries[0]) + " vertices (expected a non-negative integer)";
    if (entries[0] + 1 > static_cast<double>(entries.size()))
      return face + " lists " + number_text(entries[0]) + " vertices but its line holds " +
             std::to_string(entries.size() - 1) + " numbers after the count";
    for (std::size_t i = 1; i <= static_cast<std::size_t>(entries[0]); ++i)
      if (!integral(entries[i]))
        return face + " has the vertex index " + number_text(entries[i]) + " (expected a non-negative integer)";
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
  const std::string problem = ext == "ply" ? ply_problem(path) : ext == "off" ? off_problem(path) : "";
  if (!problem.empty()) throw Error(path + ": cannot parse as " + ext + ": " + problem);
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
