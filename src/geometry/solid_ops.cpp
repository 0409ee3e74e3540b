// The CGAL-heavy solid operations live in this one translation unit (compile time).
#include "tactigrasp/geometry/solid_ops.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/corefinement.h>
#include <CGAL/Polygon_mesh_processing/orientation.h>
#include <CGAL/Polygon_mesh_processing/polygon_mesh_to_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/convex_hull_3.h>

#include <algorithm>
#include <array>
#include <functional>
#include <map>
#include <numeric>

#include "tactigrasp/core/error.hpp"

namespace tg::geometry {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using Mesh = CGAL::Surface_mesh<Point>;
namespace PMP = CGAL::Polygon_mesh_processing;

Mesh to_cgal(const TriMesh& m) {
  Mesh out;
  std::vector<Mesh::Vertex_index> v;
  v.reserve(m.vertices.size());
  for (const Vec3& p : m.vertices) v.push_back(out.add_vertex(Point(p.x(), p.y(), p.z())));
  for (const auto& f : m.faces)
    if (out.add_face(v[f[0]], v[f[1]], v[f[2]]) == Mesh::null_face())
      throw Error("mesh is not a valid 2-manifold (CGAL could not add a face)");
  return out;
}

TriMesh from_cgal(const Mesh& m) {
  std::vector<Point> points;
  std::vector<std::vector<std::size_t>> polygons;
  PMP::polygon_mesh_to_polygon_soup(m, points, polygons);
  TriMesh out;
  out.vertices.reserve(points.size());
  for (const Point& p : points) out.vertices.emplace_back(p.x(), p.y(), p.z());
  for (const auto& poly : polygons) {
    // CGAL outputs triangles here; fan any larger face to be safe.
    for (std::size_t k = 1; k + 1 < poly.size(); ++k)
      out.faces.push_back({static_cast<int>(poly[0]), static_cast<int>(poly[k]), static_cast<int>(poly[k + 1])});
  }
  return out;
}

void check_solid(const Mesh& m, const char* which) {
  if (!CGAL::is_closed(m)) throw Error(std::string("mesh_union: ") + which + " mesh is not closed");
  if (PMP::does_self_intersect(m)) throw Error(std::string("mesh_union: ") + which + " mesh self-intersects");
  if (!PMP::does_bound_a_volume(m)) throw Error(std::string("mesh_union: ") + which + " mesh does not bound a volume");
}

}  // namespace

TriMesh mesh_union(const TriMesh& a, const TriMesh& b) {
  Mesh ma = to_cgal(a), mb = to_cgal(b), out;
  check_solid(ma, "first");
  check_solid(mb, "second");
  if (!PMP::corefine_and_compute_union(ma, mb, out)) throw Error("mesh_union: CGAL corefinement failed");
  return from_cgal(out);
}

namespace {

// The hull's facets as polygons: adjacent triangles joined where they are exactly coplanar,
// each polygon's boundary cycle (outward orientation) with its exactly collinear vertices
// dropped, so that only the strictly convex polygon of each facet remains.
std::vector<std::vector<int>> hull_facets(const std::vector<Point>& p, const std::vector<std::array<int, 3>>& faces) {
  std::map<std::pair<int, int>, int> face_of_edge;  // directed edge -> its face
  for (std::size_t f = 0; f < faces.size(); ++f)
    for (int k = 0; k < 3; ++k) face_of_edge[{faces[f][k], faces[f][(k + 1) % 3]}] = static_cast<int>(f);
  std::vector<int> group(faces.size());
  std::iota(group.begin(), group.end(), 0);
  const std::function<int(int)> root = [&](int f) { return group[f] == f ? f : group[f] = root(group[f]); };
  for (std::size_t f = 0; f < faces.size(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int a = faces[f][k], b = faces[f][(k + 1) % 3], c = faces[f][(k + 2) % 3];
      const auto other = face_of_edge.find({b, a});
      if (other == face_of_edge.end()) throw Error("convex hull: an edge has one face");
      const auto& g = faces[other->second];
      const int d = g[0] + g[1] + g[2] - a - b;  // g's vertex off the shared edge
      if (CGAL::orientation(p[a], p[b], p[c], p[d]) == CGAL::COPLANAR) {
        const int x = root(static_cast<int>(f)), y = root(other->second);
        group[std::max(x, y)] = std::min(x, y);
      }
    }
  // Each group's boundary: its directed edges whose reverse lies in another group.
  std::map<int, std::map<int, int>> next;  // group -> (vertex -> next boundary vertex)
  for (std::size_t f = 0; f < faces.size(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int a = faces[f][k], b = faces[f][(k + 1) % 3];
      if (root(face_of_edge.at({b, a})) != root(static_cast<int>(f))) next[root(static_cast<int>(f))][a] = b;
    }
  std::vector<std::vector<int>> polygons;
  for (const auto& [g, step] : next) {
    std::vector<int> cycle{step.begin()->first};
    while (cycle.size() <= step.size()) {
      const int v = step.at(cycle.back());
      if (v == cycle.front()) break;
      cycle.push_back(v);
    }
    if (cycle.size() != step.size()) throw Error("convex hull: a facet's boundary is not one polygon");
    std::vector<int> corners;
    for (std::size_t i = 0; i < cycle.size(); ++i) {
      const int prev = cycle[(i + cycle.size() - 1) % cycle.size()], next_vertex = cycle[(i + 1) % cycle.size()];
      if (!CGAL::collinear(p[prev], p[cycle[i]], p[next_vertex])) corners.push_back(cycle[i]);
    }
    std::rotate(corners.begin(), std::min_element(corners.begin(), corners.end()), corners.end());
    polygons.push_back(corners);
  }
  return polygons;
}

}  // namespace

TriMesh convex_hull(const std::vector<Vec3>& points) {
  std::vector<Point> pts;
  pts.reserve(points.size());
  for (const Vec3& p : points) pts.emplace_back(p.x(), p.y(), p.z());
  if (pts.size() < 4) throw Error("convex hull needs at least four points");
  Mesh hull;
  CGAL::convex_hull_3(pts.begin(), pts.end(), hull);
  if (hull.number_of_faces() < 4 || !CGAL::is_closed(hull))
    throw Error("convex hull is flat (the points are coplanar or collinear)");
  // CGAL's output depends on the addresses of its internal records, which change from call
  // to call within a process and with the process's allocations before it: the order of
  // the faces, and how a facet holding more than three points (coplanar points are common
  // in meshes: a flat base, a box) is cut into triangles and which points on its edges it
  // keeps. Mass properties summed over the faces would then differ in their last bits.
  // The hull in a canonical form instead: each facet as its strictly convex polygon, fanned
  // from its smallest vertex, with the vertices sorted by coordinates and the faces sorted.
  const TriMesh raw = from_cgal(hull);
  std::vector<int> order(raw.vertices.size());
  std::iota(order.begin(), order.end(), 0);
  const auto less = [](const Vec3& a, const Vec3& b) {
    return std::lexicographical_compare(a.data(), a.data() + 3, b.data(), b.data() + 3);
  };
  std::sort(order.begin(), order.end(), [&](int a, int b) { return less(raw.vertices[a], raw.vertices[b]); });
  std::vector<int> rank(raw.vertices.size());
  for (std::size_t i = 0; i < order.size(); ++i) rank[order[i]] = static_cast<int>(i);
  std::vector<std::array<int, 3>> sorted_faces;  // faces over the sorted vertices
  std::vector<Point> sorted_points;
  for (int i : order) sorted_points.emplace_back(raw.vertices[i].x(), raw.vertices[i].y(), raw.vertices[i].z());
  for (const auto& f : raw.faces) sorted_faces.push_back({rank[f[0]], rank[f[1]], rank[f[2]]});
  TriMesh out;
  std::vector<int> index(sorted_points.size(), -1);  // sorted vertex -> output vertex
  const std::vector<std::vector<int>> facets = hull_facets(sorted_points, sorted_faces);
  for (const auto& polygon : facets)
    for (int v : polygon) index[v] = 0;
  for (std::size_t v = 0; v < index.size(); ++v)
    if (index[v] == 0) {
      index[v] = static_cast<int>(out.vertices.size());
      out.vertices.push_back(raw.vertices[order[v]]);
    }
  for (const auto& polygon : facets)
    for (std::size_t k = 1; k + 1 < polygon.size(); ++k)
      out.faces.push_back({index[polygon[0]], index[polygon[k]], index[polygon[k + 1]]});
  std::sort(out.faces.begin(), out.faces.end());
  return out;
}

bool self_intersects(const TriMesh& mesh) { return PMP::does_self_intersect(to_cgal(mesh)); }

}  // namespace tg::geometry
