// Validation and repair of polygon soups (see mesh_io.hpp for the contract).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <map>
#include <numeric>
#include <unordered_map>

#include "geometry/internal.hpp"
#include "tactigrasp/core/error.hpp"
#include "tactigrasp/core/units.hpp"
#include "tactigrasp/geometry/mesh_io.hpp"

namespace tg::geometry {
namespace {

using Face = std::array<int, 3>;

std::string fmt_point(const Vec3& p) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "(%g, %g, %g)", p.x(), p.y(), p.z());
  return buf;
}

std::string plural(std::size_t n, const std::string& word) {
  if (n == 1) return "1 " + word;
  const bool vertex = word.size() >= 6 && word.compare(word.size() - 6, 6, "vertex") == 0;
  return std::to_string(n) + " " + (vertex ? word.substr(0, word.size() - 2) + "ices" : word + "s");
}

// Collects repairs, or rejects them when repair is off.
struct Log {
  const std::string& name;
  bool repair;
  std::vector<std::string>& lines;
  void repaired(const std::string& what) {
    if (!repair) throw Error(name + ": " + what + " (repair is off)");
    lines.push_back(what);
  }
};

Vec3 newell_normal(const std::vector<Vec3>& p) {
  Vec3 n = Vec3::Zero();
  for (std::size_t i = 0; i < p.size(); ++i) n += p[i].cross(p[(i + 1) % p.size()]);
  return n;
}

// Merge vertices closer than tol; representatives are the first in index order, found
// through a hash grid of cell size tol (neighbouring cells checked).
std::size_t merge_vertices(std::vector<Vec3>& pts, std::vector<int>& remap, double tol) {
  remap.assign(pts.size(), -1);
  if (!(tol > 0)) {
    std::iota(remap.begin(), remap.end(), 0);
    return 0;
  }
  // Unsigned arithmetic: the products wrap instead of overflowing (cells far from the
  // origin have indices up to 2^62).
  struct Hash {
    std::size_t operator()(const std::array<long long, 3>& k) const {
      return static_cast<std::size_t>(k[0]) * 73856093u ^ static_cast<std::size_t>(k[1]) * 19349663u ^
             static_cast<std::size_t>(k[2]) * 83492791u;
    }
  };
  // The grid only narrows the exact distance test below, so clamping a cell index (a
  // coordinate beyond 2^62 cells, where a plain cast would be undefined) keeps the result.
  auto cell = [tol](double x) {
    return static_cast<long long>(std::clamp(std::floor(x / tol), -0x1p62, 0x1p62));
  };
  std::unordered_map<std::array<long long, 3>, std::vector<int>, Hash> grid;
  std::vector<Vec3> kept;
  std::size_t merged = 0;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const std::array<long long, 3> c{cell(pts[i].x()), cell(pts[i].y()), cell(pts[i].z())};
    int found = -1;
    for (int dx = -1; dx <= 1 && found < 0; ++dx)
      for (int dy = -1; dy <= 1 && found < 0; ++dy)
        for (int dz = -1; dz <= 1 && found < 0; ++dz) {
          auto it = grid.find({c[0] + dx, c[1] + dy, c[2] + dz});
          if (it == grid.end()) continue;
          for (int k : it->second)
            if ((kept[k] - pts[i]).norm() <= tol && (found < 0 || k < found)) found = k;
        }
    if (found >= 0) {
      remap[i] = found;
      ++merged;
    } else {
      remap[i] = static_cast<int>(kept.size());
      grid[c].push_back(remap[i]);
      kept.push_back(pts[i]);
    }
  }
  pts = std::move(kept);
  return merged;
}

// Split each quad along the diagonal whose triangles both agree with the polygon normal;
// larger polygons go to CGAL. Returns false (fan used) when neither works.
bool triangulate(const std::vector<Vec3>& pts, const std::vector<std::size_t>& poly, std::vector<Face>& out) {
  std::vector<Vec3> p;
  for (std::size_t i : poly) p.push_back(pts[i]);
  const Vec3 n = newell_normal(p);
  auto tri = [&](int a, int b, int c) { return Face{static_cast<int>(poly[a]), static_cast<int>(poly[b]), static_cast<int>(poly[c])}; };
  auto agrees = [&](int a, int b, int c) { return (p[b] - p[a]).cross(p[c] - p[a]).dot(n) > 0; };
  if (p.size() == 4) {
    for (int d = 0; d < 2; ++d) {
      const int a = d, b = d + 1, c = d + 2, e = (d + 3) % 4;
      if (agrees(a, b, c) && agrees(a, c, e)) {
        out.push_back(tri(a, b, c));
        out.push_back(tri(a, c, e));
        return true;
      }
    }
  } else {
    auto tris = internal::triangulate_polygon(p);
    if (!tris.empty()) {
      Vec3 sum = Vec3::Zero();
      for (const auto& t : tris) sum += (p[t[1]] - p[t[0]]).cross(p[t[2]] - p[t[0]]);
      const bool flip = sum.dot(n) < 0;
      for (const auto& t : tris) out.push_back(flip ? tri(t[0], t[2], t[1]) : tri(t[0], t[1], t[2]));
      return true;
    }
  }
  for (std::size_t k = 1; k + 1 < p.size(); ++k) out.push_back(tri(0, static_cast<int>(k), static_cast<int>(k + 1)));
  return false;
}

bool is_planar(const std::vector<Vec3>& pts, const std::vector<std::size_t>& poly) {
  std::vector<Vec3> p;
  Vec3 c = Vec3::Zero();
  for (std::size_t i : poly) {
    p.push_back(pts[i]);
    c += pts[i];
  }
  c /= static_cast<double>(p.size());
  const Vec3 n = newell_normal(p).normalized();
  double diameter = 0, off = 0;
  for (const Vec3& q : p) {
    diameter = std::max(diameter, (q - c).norm());
    off = std::max(off, std::abs((q - c).dot(n)));
  }
  return off <= 1e-6 * diameter;
}

// Faces on each undirected edge; only looked up or scanned order-independently.
struct EdgeMap {
  std::unordered_map<std::uint64_t, std::vector<int>> map;
  static std::uint64_t key(int a, int b) {
    const auto [lo, hi] = std::minmax(a, b);
    return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(lo)) << 32) | static_cast<std::uint32_t>(hi);
  }
  const std::vector<int>& at(int a, int b) const { return map.at(key(a, b)); }
};

EdgeMap edge_map(const std::vector<Face>& faces) {
  EdgeMap m;
  m.map.reserve(faces.size() * 2);
  for (std::size_t f = 0; f < faces.size(); ++f)
    for (int k = 0; k < 3; ++k) m.map[EdgeMap::key(faces[f][k], faces[f][(k + 1) % 3])].push_back(static_cast<int>(f));
  return m;
}

// Zero-area faces whose vertices are distinct are needles or caps: one vertex b lies on
// the long edge (a, c). Each other face on (a, c) is split at b, which keeps the surface
// closed and the geometry unchanged; then the flat face goes. Repeats until none remain.
std::pair<std::size_t, std::size_t> remove_flat_faces(const std::vector<Vec3>& v, std::vector<Face>& faces) {
  std::size_t removed = 0, split = 0;
  auto flat = [&](const Face& t) {
    const Vec3 e1 = v[t[1]] - v[t[0]], e2 = v[t[2]] - v[t[0]], e3 = v[t[2]] - v[t[1]];
    const double longest = std::max({e1.squaredNorm(), e2.squaredNorm(), e3.squaredNorm()});
    return e1.cross(e2).norm() <= 1e-12 * longest;
  };
  for (int pass = 0; pass < 64; ++pass) {
    if (std::none_of(faces.begin(), faces.end(), flat)) break;
    const EdgeMap em = edge_map(faces);
    std::vector<char> touched(faces.size(), 0), drop(faces.size(), 0);
    std::vector<Face> added;
    bool any = false;
    for (std::size_t f = 0; f < faces.size(); ++f) {
      if (touched[f] || !flat(faces[f])) continue;
      const Face t = faces[f];
      int k = 0;  // b = t[k] is the vertex opposite the longest edge
      double best = -1;
      for (int i = 0; i < 3; ++i) {
        const double len = (v[t[(i + 2) % 3]] - v[t[(i + 1) % 3]]).squaredNorm();
        if (len > best) best = len, k = i;
      }
      const int b = t[k], c = t[(k + 1) % 3], a = t[(k + 2) % 3];
      const auto& nbrs = em.at(a, c);
      bool blocked = false;
      for (int g : nbrs) blocked |= g != static_cast<int>(f) && touched[g];
      if (blocked) continue;
      touched[f] = drop[f] = 1;
      any = true;
      ++removed;
      for (int g : nbrs) {
        if (g == static_cast<int>(f)) continue;
        touched[g] = 1;
        Face& h = faces[g];
        int i = 0;
        while (!((h[i] == a && h[(i + 1) % 3] == c) || (h[i] == c && h[(i + 1) % 3] == a))) ++i;
        const int p = h[i], q = h[(i + 1) % 3], r = h[(i + 2) % 3];
        h = {p, b, r};
        added.push_back({b, q, r});
        ++split;
      }
    }
    if (!any) break;
    std::vector<Face> next;
    for (std::size_t f = 0; f < faces.size(); ++f)
      if (!drop[f]) next.push_back(faces[f]);
    next.insert(next.end(), added.begin(), added.end());
    faces = std::move(next);
  }
  return {removed, split};
}

// Generalised winding number of p with respect to the faces in `ids` (Van Oosterom and
// Strackee's solid angle): about +-1 inside a closed surface, 0 outside.
double winding_number(const Vec3& p, const std::vector<Vec3>& v, const std::vector<Face>& faces, const std::vector<int>& ids) {
  double sum = 0;
  for (int f : ids) {
    const Vec3 a = v[faces[f][0]] - p, b = v[faces[f][1]] - p, c = v[faces[f][2]] - p;
    const double la = a.norm(), lb = b.norm(), lc = c.norm();
    const double num = a.dot(b.cross(c));
    const double den = la * lb * lc + a.dot(b) * lc + a.dot(c) * lb + b.dot(c) * la;
    sum += 2 * std::atan2(num, den);
  }
  return sum / (4 * kPi);
}

}  // namespace

MeshLoadResult repair_polygon_soup(PolygonSoup soup, const std::string& name, bool repair, double merge_tolerance) {
  MeshLoadResult result;
  Log log{name, repair, result.warnings};
  auto& pts = soup.points;
  if (pts.empty() || soup.polygons.empty())
    throw Error(name + ": mesh is empty (" + plural(pts.size(), "vertex") + ", " +
                plural(soup.polygons.size(), "face") + ")");
  std::vector<char> used(pts.size(), 0);
  for (std::size_t f = 0; f < soup.polygons.size(); ++f)
    for (std::size_t i : soup.polygons[f]) {
      if (i >= pts.size())
        throw Error(name + ": face " + std::to_string(f) + " refers to vertex " + std::to_string(i) +
                    " but the mesh has only " + plural(pts.size(), "vertex"));
      used[i] = 1;
    }
  for (std::size_t i = 0; i < pts.size(); ++i)
    if (used[i] && !pts[i].allFinite())
      throw Error(name + ": vertex " + std::to_string(i) + " has a non-finite coordinate " + fmt_point(pts[i]));

  // Unreferenced vertices (including non-finite ones) go first so the bbox is sound.
  {
    std::vector<int> remap(pts.size(), -1);
    std::vector<Vec3> kept;
    for (std::size_t i = 0; i < pts.size(); ++i)
      if (used[i]) {
        remap[i] = static_cast<int>(kept.size());
        kept.push_back(pts[i]);
      }
    if (kept.size() != pts.size()) {
      log.repaired("removed " + plural(pts.size() - kept.size(), "unreferenced vertex"));
      for (auto& poly : soup.polygons)
        for (auto& i : poly) i = static_cast<std::size_t>(remap[i]);
      pts = std::move(kept);
    }
  }
  Eigen::AlignedBox3d box;
  for (const Vec3& p : pts) box.extend(p);
  const double diag = box.diagonal().norm();
  if (!(diag > 0)) throw Error(name + ": all vertices coincide (zero-size mesh)");

  {
    std::vector<int> remap;
    const double tol = merge_tolerance * diag;
    const std::size_t merged = merge_vertices(pts, remap, tol);
    if (merged) {
      char buf[64];
      std::snprintf(buf, sizeof buf, "%g", tol);
      log.repaired("merged " + plural(merged, "duplicate vertex") + " (tolerance " + buf + " in file units)");
      for (auto& poly : soup.polygons)
        for (auto& i : poly) i = static_cast<std::size_t>(remap[i]);
    }
  }

  std::vector<Face> faces;
  std::size_t short_faces = 0, collapsed = 0, polygons = 0, non_planar = 0, fan = 0, from_polygons = 0;
  for (auto& poly : soup.polygons) {
    if (poly.size() < 3) {
      ++short_faces;
      continue;
    }
    // Repeated vertices (often from merging) carry no area.
    std::vector<std::size_t> q;
    for (std::size_t k = 0; k < poly.size(); ++k)
      if (poly[k] != poly[(k + 1) % poly.size()]) q.push_back(poly[k]);
    if (q.size() < 3) {
      ++collapsed;
      continue;
    }
    if (q.size() == 3) {
      faces.push_back({static_cast<int>(q[0]), static_cast<int>(q[1]), static_cast<int>(q[2])});
      continue;
    }
    ++polygons;
    if (!is_planar(pts, q)) ++non_planar;
    const std::size_t before = faces.size();
    if (!triangulate(pts, q, faces)) ++fan;
    from_polygons += faces.size() - before;
  }
  if (short_faces) log.repaired("dropped " + plural(short_faces, "face") + " with fewer than 3 vertices");
  if (polygons)
    log.repaired("triangulated " + plural(polygons, "polygon") + " (" + std::to_string(non_planar) +
                 " non-planar" + (fan ? ", " + std::to_string(fan) + " by fan" : std::string()) + ") into " +
                 plural(from_polygons, "triangle"));
  {
    // Exact duplicates (same vertex set) are removed, keeping the first.
    std::map<std::array<int, 3>, int> seen;
    std::vector<Face> kept;
    std::size_t dups = 0;
    for (const Face& t : faces) {
      Face key = t;
      std::sort(key.begin(), key.end());
      if (key[0] == key[1] || key[1] == key[2]) {
        ++collapsed;
        continue;
      }
      if (!seen.emplace(key, 1).second) {
        ++dups;
        continue;
      }
      kept.push_back(t);
    }
    faces = std::move(kept);
    if (dups) log.repaired("removed " + plural(dups, "duplicate face"));
  }
  const auto [flat, split] = remove_flat_faces(pts, faces);
  if (collapsed + flat)
    log.repaired("removed " + plural(collapsed + flat, "zero-area face") +
                 (split ? " (split " + plural(split, "neighbouring face") + " to keep the surface closed)" : std::string()));
  if (faces.empty()) throw Error(name + ": no faces with non-zero area");

  TriMesh mesh;
  mesh.vertices = std::move(pts);
  mesh.faces = std::move(faces);
  MeshReport report = analyze_mesh(mesh);
  if (report.non_manifold_edges) {
    const auto [a, b] = report.first_non_manifold_edge;
    throw Error(name + ": " + plural(report.non_manifold_edges, "non-manifold edge") +
                " (three or more faces on one edge), the first between vertex " + std::to_string(a) + " " +
                fmt_point(mesh.vertices[a]) + " and vertex " + std::to_string(b) + " " + fmt_point(mesh.vertices[b]));
  }
  if (report.non_manifold_vertices) {
    split_non_manifold_vertices(mesh);
    log.repaired("split " + plural(report.non_manifold_vertices, "non-manifold vertex") +
                 " (faces meeting only at a point)");
  }

  // Orientation, per component: breadth-first, each neighbour made to traverse the
  // shared edge opposite to the current face.
  std::vector<int> comp;
  const std::size_t ncomp = face_components(mesh, comp);
  std::vector<std::vector<int>> comp_faces(ncomp);
  for (std::size_t f = 0; f < mesh.faces.size(); ++f) comp_faces[comp[f]].push_back(static_cast<int>(f));
  {
    const EdgeMap em = edge_map(mesh.faces);
    std::vector<signed char> flip(mesh.faces.size(), -1);
    auto traverses = [&](const Face& t, int a, int b) {
      for (int k = 0; k < 3; ++k)
        if (t[k] == a && t[(k + 1) % 3] == b) return true;
      return false;
    };
    std::size_t flipped = 0, comps_flipped = 0;
    for (std::size_t c = 0; c < ncomp; ++c) {
      std::vector<int> queue{comp_faces[c][0]};
      flip[queue[0]] = 0;
      for (std::size_t qi = 0; qi < queue.size(); ++qi) {
        const int f = queue[qi];
        Face t = mesh.faces[f];
        if (flip[f]) std::swap(t[1], t[2]);
        for (int k = 0; k < 3; ++k) {
          const int a = t[k], b = t[(k + 1) % 3];
          for (int g : em.at(a, b)) {
            if (g == f) continue;
            // g must traverse b -> a once oriented.
            const bool want_flip = traverses(mesh.faces[g], a, b);
            if (flip[g] < 0) {
              flip[g] = want_flip;
              queue.push_back(g);
            } else if (flip[g] != static_cast<signed char>(want_flip)) {
              throw Error(name + ": component " + std::to_string(c) +
                          " is not orientable (a Moebius-like strip); cannot orient its faces consistently");
            }
          }
        }
      }
      std::size_t n = 0;
      for (int f : comp_faces[c]) n += flip[f];
      // Keep the majority's orientation.
      if (2 * n > comp_faces[c].size()) {
        for (int f : comp_faces[c]) flip[f] = !flip[f];
        n = comp_faces[c].size() - n;
      }
      if (n) ++comps_flipped;
      flipped += n;
    }
    for (std::size_t f = 0; f < mesh.faces.size(); ++f)
      if (flip[f]) std::swap(mesh.faces[f][1], mesh.faces[f][2]);
    if (flipped)
      log.repaired("made orientation consistent: flipped " + plural(flipped, "face") + " in " +
                   plural(comps_flipped, "component"));
  }

  // Closed components face outward; one nested inside an odd number of others is a
  // cavity and faces inward.
  {
    const EdgeMap em = edge_map(mesh.faces);
    std::vector<char> closed(ncomp, 1);
    for (const auto& [e, fs] : em.map)
      if (fs.size() != 2) closed[comp[fs[0]]] = 0;
    std::vector<int> closed_ids;
    for (std::size_t c = 0; c < ncomp; ++c)
      if (closed[c]) closed_ids.push_back(static_cast<int>(c));
    std::size_t reversed = 0;
    constexpr std::size_t kMaxNestingChecks = 256;  // beyond this, assume no nesting
    for (int c : closed_ids) {
      double six_v = 0;
      const Vec3 ref = mesh.vertices[mesh.faces[comp_faces[c][0]][0]];
      for (int f : comp_faces[c]) {
        const auto& t = mesh.faces[f];
        six_v += (mesh.vertices[t[0]] - ref).dot((mesh.vertices[t[1]] - ref).cross(mesh.vertices[t[2]] - ref));
      }
      int depth = 0;
      if (closed_ids.size() <= kMaxNestingChecks)
        for (int o : closed_ids)
          if (o != c && std::abs(winding_number(ref, mesh.vertices, mesh.faces, comp_faces[o])) > 0.5) ++depth;
      const bool want_positive = depth % 2 == 0;
      if ((six_v > 0) != want_positive && six_v != 0) {
        for (int f : comp_faces[c]) std::swap(mesh.faces[f][1], mesh.faces[f][2]);
        ++reversed;
      }
    }
    if (reversed)
      log.repaired("reversed " + plural(reversed, "closed component") + " to face outward");
  }

  report = analyze_mesh(mesh);
  if (report.boundary_edges)
    result.warnings.push_back("mesh is open: " + plural(report.boundary_edges, "boundary edge") + " in " +
                              plural(report.boundary_loops, "loop") +
                              "; kept as is (mass properties use a fallback)");
  result.mesh = std::move(mesh);
  result.report = report;
  return result;
}

}  // namespace tg::geometry
