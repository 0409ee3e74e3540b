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

TriMesh convex_hull(const std::vector<Vec3>& points) {
  std::vector<Point> pts;
  pts.reserve(points.size());
  for (const Vec3& p : points) pts.emplace_back(p.x(), p.y(), p.z());
  if (pts.size() < 4) throw Error("convex hull needs at least four points");
  Mesh hull;
  CGAL::convex_hull_3(pts.begin(), pts.end(), hull);
  if (hull.number_of_faces() < 4 || !CGAL::is_closed(hull))
    throw Error("convex hull is flat (the points are coplanar or collinear)");
  // CGAL's output order follows the addresses of its internal records, which change from
  // call to call within a process; mass properties summed over the faces would then differ
  // in their last bits. The hull in a canonical order: vertices sorted by coordinates, each
  // face starting at its smallest vertex (orientation kept), faces sorted.
  const TriMesh raw = from_cgal(hull);
  std::vector<int> order(raw.vertices.size());
  std::iota(order.begin(), order.end(), 0);
  const auto less = [](const Vec3& a, const Vec3& b) {
    return std::lexicographical_compare(a.data(), a.data() + 3, b.data(), b.data() + 3);
  };
  std::sort(order.begin(), order.end(), [&](int a, int b) { return less(raw.vertices[a], raw.vertices[b]); });
  TriMesh out;
  std::vector<int> index(raw.vertices.size());
  for (std::size_t i = 0; i < order.size(); ++i) {
    index[order[i]] = static_cast<int>(i);
    out.vertices.push_back(raw.vertices[order[i]]);
  }
  for (const auto& f : raw.faces) {
    std::array<int, 3> g{index[f[0]], index[f[1]], index[f[2]]};
    std::rotate(g.begin(), std::min_element(g.begin(), g.end()), g.end());
    out.faces.push_back(g);
  }
  std::sort(out.faces.begin(), out.faces.end());
  return out;
}

bool self_intersects(const TriMesh& mesh) { return PMP::does_self_intersect(to_cgal(mesh)); }

}  // namespace tg::geometry
