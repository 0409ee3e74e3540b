#include "tactigrasp/geometry/topology.hpp"

#include <algorithm>
#include <numeric>
#include <tuple>

namespace tg::geometry {
namespace {

struct DirectedEdge {
  int lo, hi;      // undirected key
  int face;
  bool forward;    // traversed lo -> hi by its face
  bool operator<(const DirectedEdge& o) const {
    return std::tie(lo, hi, face) < std::tie(o.lo, o.hi, o.face);
  }
};

std::vector<DirectedEdge> sorted_edges(const TriMesh& mesh) {
  std::vector<DirectedEdge> edges;
  edges.reserve(mesh.faces.size() * 3);
  for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
    const auto& t = mesh.faces[f];
    for (int k = 0; k < 3; ++k) {
      const int a = t[k], b = t[(k + 1) % 3];
      if (a == b) continue;
      edges.push_back({std::min(a, b), std::max(a, b), static_cast<int>(f), a < b});
    }
  }
  std::sort(edges.begin(), edges.end());
  return edges;
}

int find(std::vector<int>& parent, int x) {
  while (parent[x] != x) x = parent[x] = parent[parent[x]];
  return x;
}

void unite(std::vector<int>& parent, int a, int b) {
  a = find(parent, a);
  b = find(parent, b);
  if (a != b) parent[std::max(a, b)] = std::min(a, b);
}

// Dense ids 0.. in order of first appearance, for the union-find roots of `items`.
std::size_t relabel(std::vector<int>& parent, std::vector<int>& label) {
  label.assign(parent.size(), -1);
  std::vector<int> id_of_root(parent.size(), -1);
  int next = 0;
  for (std::size_t i = 0; i < parent.size(); ++i) {
    const int r = find(parent, static_cast<int>(i));
    if (id_of_root[r] < 0) id_of_root[r] = next++;
    label[i] = id_of_root[r];
  }
  return static_cast<std::size_t>(next);
}


// For every vertex: its incident faces and, for each, the fan (group of faces joined
// through edges at the vertex) it belongs to. A manifold vertex has one fan.
struct VertexFans {
  std::vector<int> faces;
  std::vector<int> fan;
  int groups = 0;
};

std::vector<VertexFans> vertex_fans(const TriMesh& mesh) {
  std::vector<VertexFans> out(mesh.vertices.size());
  for (std::size_t f = 0; f < mesh.faces.size(); ++f)
    for (int v : mesh.faces[f])
      if (out[v].faces.empty() || out[v].faces.back() != static_cast<int>(f)) out[v].faces.push_back(static_cast<int>(f));
  for (std::size_t v = 0; v < out.size(); ++v) {
    auto& fs = out[v].faces;
    std::vector<std::pair<int, int>> spokes;  // (other vertex, local face index)
    for (std::size_t k = 0; k < fs.size(); ++k)
      for (int w : mesh.faces[fs[k]])
        if (w != static_cast<int>(v)) spokes.emplace_back(w, static_cast<int>(k));
    std::sort(spokes.begin(), spokes.end());
    std::vector<int> p(fs.size());
    std::iota(p.begin(), p.end(), 0);
    for (std::size_t k = 1; k < spokes.size(); ++k)
      if (spokes[k].first == spokes[k - 1].first) unite(p, spokes[k].second, spokes[k - 1].second);
    out[v].groups = static_cast<int>(relabel(p, out[v].fan));
  }
  return out;
}

}  // namespace

std::size_t split_non_manifold_vertices(TriMesh& mesh) {
  const auto fans = vertex_fans(mesh);
  std::size_t split = 0;
  for (std::size_t v = 0; v < fans.size(); ++v) {
    if (fans[v].groups < 2) continue;
    ++split;
    std::vector<int> copy(fans[v].groups, static_cast<int>(v));
    for (int g = 1; g < fans[v].groups; ++g) {
      copy[g] = static_cast<int>(mesh.vertices.size());
      mesh.vertices.push_back(mesh.vertices[v]);
    }
    for (std::size_t k = 0; k < fans[v].faces.size(); ++k)
      for (int& w : mesh.faces[fans[v].faces[k]])
        if (w == static_cast<int>(v)) w = copy[fans[v].fan[k]];
  }
  return split;
}

double signed_volume(const TriMesh& mesh) {
  if (mesh.vertices.empty()) return 0;
  const Vec3 c = mesh.bounding_box().center();
  double six_v = 0;
  for (const auto& t : mesh.faces) {
    const Vec3 a = mesh.vertices[t[0]] - c, b = mesh.vertices[t[1]] - c,
               d = mesh.vertices[t[2]] - c;
    six_v += a.dot(b.cross(d));
  }
  return six_v / 6;
}

std::size_t face_components(const TriMesh& mesh, std::vector<int>& component) {
  std::vector<int> parent(mesh.faces.size());
  std::iota(parent.begin(), parent.end(), 0);
  const auto edges = sorted_edges(mesh);
  for (std::size_t i = 1; i < edges.size(); ++i)
    if (edges[i].lo == edges[i - 1].lo && edges[i].hi == edges[i - 1].hi)
      unite(parent, edges[i].face, edges[i - 1].face);
  return relabel(parent, component);
}

MeshReport analyze_mesh(const TriMesh& mesh) {
  MeshReport r;
  r.num_vertices = mesh.vertices.size();
  r.num_faces = mesh.faces.size();
  const auto edges = sorted_edges(mesh);
  std::vector<int> vparent(mesh.vertices.size());
  std::iota(vparent.begin(), vparent.end(), 0);
  std::vector<char> on_boundary(mesh.vertices.size(), 0);
  for (std::size_t i = 0; i < edges.size();) {
    std::size_t j = i;
    while (j < edges.size() && edges[j].lo == edges[i].lo && edges[j].hi == edges[i].hi) ++j;
    const std::size_t n = j - i;
    ++r.num_edges;
    if (n == 1) {
      ++r.boundary_edges;
      unite(vparent, edges[i].lo, edges[i].hi);
      on_boundary[edges[i].lo] = on_boundary[edges[i].hi] = 1;
    } else if (n == 2) {
      if (edges[i].forward == edges[i + 1].forward) ++r.inconsistent_edges;
    } else {
      if (r.non_manifold_edges == 0) r.first_non_manifold_edge = {edges[i].lo, edges[i].hi};
      ++r.non_manifold_edges;
    }
    i = j;
  }
  {
    std::vector<int> roots;
    for (std::size_t v = 0; v < on_boundary.size(); ++v)
      if (on_boundary[v]) roots.push_back(find(vparent, static_cast<int>(v)));
    std::sort(roots.begin(), roots.end());
    r.boundary_loops = static_cast<std::size_t>(std::unique(roots.begin(), roots.end()) - roots.begin());
  }
  std::vector<int> comp;
  r.num_components = face_components(mesh, comp);

  {
    const auto fans = vertex_fans(mesh);
    for (const auto& fan : fans) r.non_manifold_vertices += fan.groups > 1;
  }
  for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
    const auto& t = mesh.faces[f];
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2] || mesh.face_area(f) == 0) ++r.degenerate_faces;
  }
  r.manifold = r.non_manifold_edges == 0 && r.non_manifold_vertices == 0;
  r.closed = r.manifold && r.boundary_edges == 0 && r.inconsistent_edges == 0 && r.num_faces > 0;
  r.signed_volume = signed_volume(mesh);
  return r;
}

std::string describe(const MeshReport& r) {
  std::string s = r.closed ? "closed" : "open";
  s += r.manifold ? " manifold" : " non-manifold";
  s += ", " + std::to_string(r.num_components) + " component" + (r.num_components == 1 ? "" : "s");
  s += ", " + std::to_string(r.boundary_edges) + " boundary edges";
  if (r.boundary_loops) s += " in " + std::to_string(r.boundary_loops) + " loops";
  if (r.non_manifold_edges) s += ", " + std::to_string(r.non_manifold_edges) + " non-manifold edges";
  if (r.non_manifold_vertices) s += ", " + std::to_string(r.non_manifold_vertices) + " non-manifold vertices";
  if (r.inconsistent_edges) s += ", " + std::to_string(r.inconsistent_edges) + " inconsistently oriented edges";
  return s;
}

}  // namespace tg::geometry
