#include "tactigrasp/geometry/objects.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <map>
#include <numeric>

#include "tactigrasp/core/error.hpp"
#include "tactigrasp/core/file.hpp"
#include "tactigrasp/core/draw.hpp"
#include "tactigrasp/core/rng.hpp"
#include "tactigrasp/core/units.hpp"
#include "tactigrasp/core/yaml.hpp"
#include "tactigrasp/geometry/families.hpp"
#include "tactigrasp/geometry/primitives.hpp"
#include "tactigrasp/geometry/solid_ops.hpp"
#include "geometry/internal.hpp"

namespace tg::geometry {
namespace internal {

// Circular arc in the (r, z) half-plane from angle a0 to a1 (radians); the start point is
// the profile's last point already, so only the n following points are added.
void arc(Profile& p, double rc, double zc, double radius, double a0, double a1, int n) {
  for (int i = 1; i <= n; ++i) {
    const double a = a0 + (a1 - a0) * i / n;
    p.push_back({rc + radius * std::cos(a), zc + radius * std::sin(a)});
  }
}

// Smooth (cosine-eased) transition from the last profile point to (r1, z1), n steps.
void ease(Profile& p, double r1, double z1, int n) {
  const ProfilePoint p0 = p.back();
  for (int i = 1; i <= n; ++i) {
    const double s = static_cast<double>(i) / n;
    const double w = (1 - std::cos(kPi * s)) / 2;
    p.push_back({p0.r + (r1 - p0.r) * w, p0.z + (z1 - p0.z) * s});
  }
}

void glass_bowl(Profile& p, const std::function<ProfilePoint(double)>& bowl, double z0) {
  const int n = 24;
  for (int i = 0; i <= n; ++i) p.push_back(bowl(static_cast<double>(i) / n));
  const ProfilePoint rim = p.back();
  arc(p, rim.r - 0.001, rim.z, 0.001, 0, kPi, 6);
  for (int i = n - 1; i >= 0; --i) {
    const ProfilePoint q = bowl(static_cast<double>(i) / n);
    if (q.z < z0 + 0.008) break;
    p.push_back({q.r - 0.002, q.z});
  }
  p.push_back({0, z0 + 0.007});
}

void translate(TriMesh& m, const Vec3& t) { m.transform(make_pose(t)); }

// A box whose faces are grids of squares of side <= max_edge, so local surface fits
// (tactile simulation, curvature) find vertices near every contact.
TriMesh make_grid_box(const Vec3& size, double max_edge) {
  std::array<int, 3> n{};
  for (int a = 0; a < 3; ++a) n[a] = std::max(1, static_cast<int>(std::ceil(size[a] / max_edge - 1e-9)));
  TriMesh m;
  std::map<std::array<int, 3>, int> index;
  auto vertex = [&](std::array<int, 3> g) {
    auto [it, inserted] = index.try_emplace(g, static_cast<int>(m.vertices.size()));
    if (inserted) {
      Vec3 p;
      for (int a = 0; a < 3; ++a) p[a] = size[a] * (static_cast<double>(g[a]) / n[a] - 0.5);
      m.vertices.push_back(p);
    }
    return it->second;
  };
  for (int a = 0; a < 3; ++a) {
    const int u = (a + 1) % 3, v = (a + 2) % 3;  // (u, v, a) right-handed
    for (int side = 0; side < 2; ++side)
      for (int i = 0; i < n[u]; ++i)
        for (int j = 0; j < n[v]; ++j) {
          auto g = [&](int di, int dj) {
            std::array<int, 3> c{};
            c[a] = side ? n[a] : 0;
            c[u] = i + di;
            c[v] = j + dj;
            return vertex(c);
          };
          const int q00 = g(0, 0), q10 = g(1, 0), q11 = g(1, 1), q01 = g(0, 1);
          if (side) {
            m.faces.push_back({q00, q10, q11});
            m.faces.push_back({q00, q11, q01});
          } else {
            m.faces.push_back({q00, q11, q10});
            m.faces.push_back({q00, q01, q11});
          }
        }
  }
  return m;
}

// Superellipse ring |x/ax|^e + |y/ay|^e = 1 at height z, centred at (cx, 0).
std::vector<Vec3> superellipse(double ax, double ay, double e, double cx, double z, int n) {
  std::vector<Vec3> ring;
  for (int j = 0; j < n; ++j) {
    const double t = 2 * kPi * j / n, c = std::cos(t), s = std::sin(t);
    ring.emplace_back(cx + ax * std::copysign(std::pow(std::abs(c), 2 / e), c),
                      ay * std::copysign(std::pow(std::abs(s), 2 / e), s), z);
  }
  return ring;
}

// Radial bumps keep the surface star-shaped and so free of self-intersection.
TriMesh make_rock(Rng& rng, const Vec3& radii) {
  struct Bump {
    Vec3 dir;
    double amplitude, width;
  };
  std::vector<Bump> bumps;
  for (int k = 0; k < 14; ++k) {
    const Vec3 d = draw3<Vec3>([&] { return rng.normal(); });
    bumps.push_back({d.normalized(), rng.uniform(-0.10, 0.10), rng.uniform(0.08, 0.35)});
  }
  TriMesh m = make_sphere(1.0, 4);
  for (Vec3& v : m.vertices) {
    double f = 1;
    for (const Bump& b : bumps) f += b.amplitude * std::exp(-(1 - v.dot(b.dir)) / b.width);
    v = (f * v).cwiseProduct(radii);
  }
  const auto box = m.bounding_box();
  translate(m, {-box.center().x(), -box.center().y(), -box.min().z()});
  return m;
}

// CGAL's corefinement returns the same triangles in a run-dependent order, so files are
// written in a canonical one: vertices sorted by coordinates, each face starting at its
// smallest index (orientation kept), faces sorted.
TriMesh canonical_order(TriMesh m) {
  std::vector<int> order(m.vertices.size());
  std::iota(order.begin(), order.end(), 0);
  auto key = [&](int i) { return std::array<double, 3>{m.vertices[i].x(), m.vertices[i].y(), m.vertices[i].z()}; };
  std::sort(order.begin(), order.end(), [&](int a, int b) { return key(a) < key(b); });
  std::vector<int> rank(order.size());
  TriMesh out;
  for (std::size_t k = 0; k < order.size(); ++k) {
    rank[order[k]] = static_cast<int>(k);
    out.vertices.push_back(m.vertices[order[k]]);
  }
  for (auto f : m.faces) {
    for (int& v : f) v = rank[v];
    std::rotate(f.begin(), std::min_element(f.begin(), f.end()), f.end());
    out.faces.push_back(f);
  }
  std::sort(out.faces.begin(), out.faces.end());
  return out;
}

}  // namespace internal

namespace {

using namespace internal;

constexpr int kDecimals = 6;  // micrometres: the written grid of every generated mesh

// 16 fl oz Snapple glass bottle: 65 mm body, shoulder, neck and a 38 mm cap, 200 mm tall.
TriMesh snapple_bottle() {
  Profile p{{0, 0}, {0.029, 0}};
  arc(p, 0.029, 0.0035, 0.0035, -kPi / 2, 0, 4);
  p.push_back({0.0325, 0.125});
  ease(p, 0.0150, 0.170, 12);
  p.push_back({0.0150, 0.178});
  p.push_back({0.0185, 0.179});
  p.push_back({0.0190, 0.181});
  p.push_back({0.0190, 0.199});
  arc(p, 0.0180, 0.199, 0.0010, 0, kPi / 2, 3);
  p.push_back({0, 0.200});
  return make_lathe(p, 64);
}

// YCB cracker box (003): 60 x 158 x 210 mm.
TriMesh cracker_box() {
  TriMesh m = make_grid_box({0.060, 0.158, 0.210}, 0.010);
  translate(m, {0, 0, 0.105});
  return m;
}

// Laundry-detergent bottle, 280 mm: a flattened (superelliptic) 150 x 90 mm body, a
// shoulder leading to an off-centre spout with a 48 mm cap, and a handle at the back.
TriMesh detergent_bottle() {
  const int n = 64;
  struct Ring {
    double z, ax, ay, e, cx;
  };
  std::vector<Ring> rings{{0.0, 0.0675, 0.0405, 3, 0}, {0.003, 0.0735, 0.0441, 3, 0},
                          {0.010, 0.075, 0.045, 3, 0}, {0.205, 0.075, 0.045, 3, 0}};
  const Ring top{0.245, 0.020, 0.020, 2, 0.030};
  for (int i = 1; i <= 8; ++i) {
    const double s = i / 8.0, w = (1 - std::cos(kPi * s)) / 2;
    const Ring& a = rings[3];
    rings.push_back({a.z + (top.z - a.z) * s, a.ax + (top.ax - a.ax) * w, a.ay + (top.ay - a.ay) * w,
                     a.e + (top.e - a.e) * w, a.cx + (top.cx - a.cx) * w});
  }
  rings.push_back({0.250, 0.020, 0.020, 2, 0.030});
  rings.push_back({0.250, 0.024, 0.024, 2, 0.030});
  rings.push_back({0.278, 0.024, 0.024, 2, 0.030});
  rings.push_back({0.280, 0.022, 0.022, 2, 0.030});
  std::vector<std::vector<Vec3>> loops{{Vec3(0, 0, 0)}};
  for (const Ring& r : rings) loops.push_back(superellipse(r.ax, r.ay, r.e, r.cx, r.z, n));
  loops.push_back({Vec3(0.030, 0, 0.280)});
  const TriMesh body = make_ring_surface(loops);
  std::vector<Vec3> path;
  for (int i = 0; i <= 20; ++i) {
    const double t = kPi * i / 20;
    path.emplace_back(-0.058 - 0.045 * std::sin(t), 0, 0.155 + 0.042 * std::cos(t));
  }
  return mesh_union(body, make_tube(path, Vec3::UnitY(), 0.007, 0.011, 16));
}

// Tapered plastic cup, 95 mm tall, 80 mm across the rim, 3 mm walls, rounded rim.
TriMesh cup() {
  Profile p{{0, 0}, {0.026, 0}, {0.028, 0.002}, {0.040, 0.095}};
  arc(p, 0.0385, 0.095, 0.0015, 0, kPi, 8);
  const double slope = 0.012 / 0.093;
  p.push_back({0.037 - slope * 0.091, 0.004});
  p.push_back({0, 0.004});
  return make_lathe(p, 64);
}

// Stoneware mug, 82 mm across, 95 mm tall, 6 mm wall, 8 mm floor, with a handle.
TriMesh mug() {
  Profile p{{0, 0}, {0.039, 0}};
  arc(p, 0.039, 0.002, 0.002, -kPi / 2, 0, 3);
  p.push_back({0.041, 0.095});
  arc(p, 0.038, 0.095, 0.003, 0, kPi, 8);
  p.push_back({0.035, 0.010});
  arc(p, 0.033, 0.010, 0.002, 0, -kPi / 2, 3);
  p.push_back({0, 0.008});
  const TriMesh body = make_lathe(p, 64);
  // The handle's ends sit inside the 6 mm wall (x = 38 mm), so the union adds no hole.
  std::vector<Vec3> path;
  for (int i = 0; i <= 24; ++i) {
    const double t = kPi * i / 24;
    path.emplace_back(0.038 + 0.030 * std::sin(t), 0, 0.050 - 0.030 * std::cos(t));
  }
  return mesh_union(body, make_tube(path, Vec3::UnitY(), 0.006, 0.008, 16));
}

// Wine glass, 200 mm: 70 mm foot, stem, tulip bowl (88 mm widest), 2 mm walls.
TriMesh wine_glass() {
  Profile p{{0, 0}, {0.035, 0}, {0.035, 0.003}, {0.012, 0.006}, {0.0045, 0.011}, {0.004, 0.075}};
  glass_bowl(
      p,
      [](double u) {
        const double r = u <= 0.55 ? 0.008 + 0.036 * std::sin(kPi / 2 * u / 0.55)
                                   : 0.044 - 0.007 * std::pow((u - 0.55) / 0.45, 2);
        return ProfilePoint{r, 0.082 + 0.118 * u};
      },
      0.082);
  return make_lathe(p, 64);
}

// Decorative rock, about 110 x 90 x 70 mm.
TriMesh rock(std::uint64_t seed) {
  Rng rng = Rng::for_item(seed, 0);
  return make_rock(rng, Vec3(0.055, 0.045, 0.035));
}

TriMesh cylinder_object() {
  const double r = 0.035, h = 0.120;
  Profile p{{0, 0}};
  for (int k = 0; k <= 12; ++k) p.push_back({r, h * k / 12});
  p.push_back({0, h});
  return make_lathe(p, 96);
}

TriMesh sphere_object() {
  TriMesh m = make_sphere(0.035, 4);
  translate(m, {0, 0, 0.035});
  return m;
}

// Round to the written grid, then repair (merges or flat faces the rounding created), so
// the file reads back with no repairs.
TriMesh finalize(TriMesh m, const std::string& name) {
  PolygonSoup soup;
  const double q = std::pow(10.0, kDecimals);
  for (Vec3& v : m.vertices) {
    for (int a = 0; a < 3; ++a) {
      v[a] = std::round(v[a] * q) / q;
      if (v[a] == 0) v[a] = 0;  // no "-0.000000"
    }
    soup.points.push_back(v);
  }
  for (const auto& f : m.faces) soup.polygons.push_back({static_cast<std::size_t>(f[0]), static_cast<std::size_t>(f[1]), static_cast<std::size_t>(f[2])});
  MeshLoadResult r = repair_polygon_soup(std::move(soup), name);
  if (!r.report.closed || r.report.signed_volume <= 0)
    throw std::runtime_error("generated object " + name + " is not closed and outward: " + describe(r.report));
  return canonical_order(std::move(r.mesh));
}

struct Recipe {
  const char* name;
  const char* material;
  double friction;
  double mass_kg;   // > 0: fixed (contents), else from density
  double density;   // kg/m^3 of the material
  const char* description;
  std::function<TriMesh(std::uint64_t)> make;
};

// Friction: rubber finger pads on plastic, wood, glass, cardboard or ceramic about 1.0
// (the paper's mu); on rough stone 1.5.
std::vector<Recipe> recipes() {
  return {
      {"snapple_bottle", "glass", 1.0, 0.80, 0, "16 fl oz glass Snapple bottle, full (paper object)",
       [](std::uint64_t) { return snapple_bottle(); }},
      {"box", "cardboard", 1.0, 0.411, 0, "cracker box, 60 x 158 x 210 mm (YCB 003; paper object)",
       [](std::uint64_t) { return cracker_box(); }},
      {"detergent_bottle", "plastic", 1.0, 1.0, 0,
       "laundry detergent bottle with handle and cap, 280 mm, part full (paper object)",
       [](std::uint64_t) { return detergent_bottle(); }},
      {"cup", "plastic", 1.0, 0, 1050, "tapered open cup, 3 mm walls (paper object)",
       [](std::uint64_t) { return cup(); }},
      {"rock", "stone", 1.5, 0, 2600, "decorative rock, seeded bumpy ellipsoid (paper object)",
       [](std::uint64_t s) { return rock(s); }},
      {"mug", "ceramic", 1.0, 0, 2000, "stoneware mug with handle, 82 x 95 mm",
       [](std::uint64_t) { return mug(); }},
      {"wine_glass", "glass", 1.0, 0, 2500, "wine glass, 200 mm, tulip bowl",
       [](std::uint64_t) { return wine_glass(); }},
      {"cylinder", "wood", 1.0, 0, 700, "wooden cylinder, 70 mm diameter, 120 mm tall",
       [](std::uint64_t) { return cylinder_object(); }},
      {"sphere", "wood", 1.0, 0, 700, "wooden sphere, 70 mm diameter",
       [](std::uint64_t) { return sphere_object(); }},
  };
}

std::string fixed(double v, int d) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", d, v);
  return buf;
}

}  // namespace

std::vector<GeneratedObject> generate_objects(std::uint64_t seed) {
  std::vector<GeneratedObject> out;
  for (const Recipe& r : recipes()) {
    GeneratedObject g;
    g.mesh = finalize(r.make(seed), r.name);
    g.info.name = r.name;
    g.info.file = std::string(r.name) + ".off";
    g.info.material = r.material;
    g.info.friction = r.friction;
    g.info.description = r.description;
    g.info.dimensions = g.mesh.bounding_box().sizes();
    g.info.mass_kg = r.mass_kg > 0 ? r.mass_kg : r.density * compute_mass_properties(g.mesh).volume;
    out.push_back(std::move(g));
  }
  return out;
}

std::vector<std::string> write_objects(const std::vector<GeneratedObject>& objects, std::uint64_t seed,
                                       const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw Error(dir + ": cannot create directory: " + ec.message());
  std::vector<std::string> written;
  std::string yaml = "# Generated by `tactigrasp objects generate --seed " + std::to_string(seed) +
                     "`; regenerate rather than edit.\n# Metres, kilograms; meshes stand on z = 0. "
                     "friction: Coulomb coefficient against the hand's rubber.\nseed: " +
                     std::to_string(seed) + "\nobjects:\n";
  for (const GeneratedObject& g : objects) {
    const std::string path = (std::filesystem::path(dir) / g.info.file).string();
    save_mesh(g.mesh, path, {kDecimals});
    written.push_back(path);
    const Vec3& d = g.info.dimensions;
    yaml += "  - name: " + g.info.name + "\n    file: " + g.info.file + "\n    mass_kg: " + fixed(g.info.mass_kg, 3) +
            "\n    material: " + g.info.material + "\n    friction: " + fixed(g.info.friction, 2) +
            "\n    dimensions_m: [" + fixed(d.x(), 4) + ", " + fixed(d.y(), 4) + ", " + fixed(d.z(), 4) + "]" +
            "\n    triangles: " + std::to_string(g.mesh.num_faces()) + "\n    description: \"" + g.info.description +
            "\"\n";
  }
  const std::string ypath = (std::filesystem::path(dir) / "objects.yaml").string();
  write_file(ypath, yaml);
  written.push_back(ypath);
  return written;
}

const ObjectInfo* ObjectCatalog::find(const std::string& name) const {
  for (const ObjectInfo& o : objects)
    if (o.name == name) return &o;
  return nullptr;
}

namespace {

// Appends the objects of `yaml_path` and of the catalogs it includes; `open` holds the
// catalogs being read (an include cycle is an error).
void read_catalog(const std::string& yaml_path, ObjectCatalog& cat, std::vector<std::string>& open) {
  const YamlNode root = load_yaml_file(yaml_path);
  const std::filesystem::path dir = std::filesystem::path(yaml_path).parent_path();
  open.push_back(std::filesystem::weakly_canonical(yaml_path).string());
  const YamlNode list = root["objects"];
  for (std::size_t i = 0; i < list.size(); ++i) {
    const YamlNode e = list[i];
    ObjectInfo o;
    o.name = e["name"].as<std::string>();
    if (o.name.empty()) e["name"].fail("expected a non-empty name");
    if (cat.find(o.name)) e["name"].fail("duplicate object name");
    if (e.has("family") == e.has("file")) e.fail("expected either `file` (a mesh) or `family` (a procedural object)");
    if (e.has("family")) {
      o.family = e["family"].as<std::string>();
      o.family_seed = e.get<std::uint64_t>("seed", 1);
      o.family_index = e.get<int>("index", 0);
      try {
        // Generated here for the error to name the field and for the entry's metadata; the
        // mesh is generated again when resolved.
        const GeneratedObject g = make_family_object(o.family, o.family_seed, o.family_index);
        o.mass_kg = g.info.mass_kg;
        o.dimensions = g.info.dimensions;
        o.material = g.info.material;
        o.description = g.info.description;
      } catch (const Error& x) {
        e["family"].fail(x.what());
      }
    } else {
      o.file = (dir / e["file"].as<std::string>()).string();
    }
    if (e.has("mass_kg") || o.family.empty()) {
      o.mass_kg = e["mass_kg"].as_finite();
      if (!(o.mass_kg > 0)) e["mass_kg"].fail("expected a positive mass in kg");
    }
    o.material = e.get<std::string>("material", o.material);
    o.friction = e.has("friction") ? e["friction"].as_finite() : 1.0;
    if (!(o.friction > 0)) e["friction"].fail("expected a positive friction coefficient");
    if (e.has("dimensions_m")) {
      const auto d = e["dimensions_m"].as_numbers(3);
      o.dimensions = Vec3(d[0], d[1], d[2]);
    }
    o.description = e.get<std::string>("description", o.description);
    if (e.has("scale_to")) {
      if (!o.family.empty()) e["scale_to"].fail("applies to mesh files, not to a family object");
      o.scale_to = e["scale_to"].as_finite();
      if (!(o.scale_to > 0)) e["scale_to"].fail("expected a positive length in metres");
    }
    cat.objects.push_back(std::move(o));
  }
  if (root.has("include")) {
    const YamlNode inc = root["include"];
    for (std::size_t i = 0; i < inc.size(); ++i) {
      const std::string path = (dir / inc[i].as<std::string>()).string();
      if (!std::filesystem::is_regular_file(path)) inc[i].fail("no catalog file " + path);
      if (std::find(open.begin(), open.end(), std::filesystem::weakly_canonical(path).string()) != open.end())
        inc[i].fail("includes itself");
      const std::size_t before = cat.objects.size();
      ObjectCatalog sub;
      for (const ObjectInfo& o : cat.objects) sub.objects.push_back(o);
      read_catalog(path, sub, open);
      for (std::size_t k = before; k < sub.objects.size(); ++k) cat.objects.push_back(std::move(sub.objects[k]));
    }
  }
  open.pop_back();
}

}  // namespace

ObjectCatalog load_object_catalog(const std::string& yaml_path) {
  ObjectCatalog cat;
  cat.path = yaml_path;
  std::vector<std::string> open;
  read_catalog(yaml_path, cat, open);
  return cat;
}

void ResolveOptions::validate() const {
  if (!(scale_to >= 0) || !std::isfinite(scale_to)) throw Error("scale-to must be a positive length in metres");
  if (!(default_density > 0)) throw Error("default density must be positive");
  if (!(default_friction > 0)) throw Error("default friction must be positive");
}

ResolvedObject resolve_object(const std::string& name_or_file, const ResolveOptions& options) {
  options.validate();
  ResolvedObject out;
  MeshLoadOptions load;
  load.scale_to = options.scale_to;
  load.recentre = options.recentre || options.scale_to > 0;
  std::error_code ec;
  const bool is_file = std::filesystem::is_regular_file(name_or_file, ec);
  const ObjectInfo* entry = nullptr;
  ObjectCatalog cat;
  if (!is_file && !options.catalog_path.empty()) {
    cat = load_object_catalog(options.catalog_path);
    entry = cat.find(name_or_file);
  }
  if (entry) {
    out.info = *entry;
    out.from_catalog = true;
  } else if (is_file || std::filesystem::path(name_or_file).has_extension() ||
             name_or_file.find('/') != std::string::npos) {
    // Looks like a path: let load_mesh say what is wrong with it.
    out.info.name = std::filesystem::path(name_or_file).stem().string();
    out.info.file = name_or_file;
    out.info.friction = options.default_friction;
    load.units = options.units;
  } else {
    std::string known;
    for (const ObjectInfo& o : cat.objects) known += (known.empty() ? "" : ", ") + o.name;
    throw Error("'" + name_or_file + "' is neither a mesh file nor an object in the catalog" +
                (options.catalog_path.empty() ? std::string(" (no catalog given)")
                                              : " " + options.catalog_path + " (known: " + known + ")"));
  }
  if (out.from_catalog && out.info.scale_to > 0 && load.scale_to == 0) {
    load.scale_to = out.info.scale_to;  // the catalog's own scale
    load.recentre = true;
  }
  MeshLoadResult r;
  if (!out.info.family.empty()) {
    GeneratedObject g = make_family_object(out.info.family, out.info.family_seed, out.info.family_index);
    r.report = analyze_mesh(g.mesh);
    r.mesh = std::move(g.mesh);
    scale_loaded_mesh(r, load, out.info.name);
  } else {
    if (out.from_catalog && !std::filesystem::is_regular_file(out.info.file, ec))
      throw Error(options.catalog_path + ": object '" + out.info.name + "': file: no mesh at " + out.info.file);
    r = load_mesh(out.info.file, load);
  }
  MassOptions mo;
  mo.density = options.default_density;
  if (out.from_catalog) {
    // Keep the catalog density when scaling: mass goes with the cube of the factor, taken
    // from the size the catalog gives its mass for.
    const double k = out.info.scale_to > 0 ? load.scale_to / out.info.scale_to : r.scale;
    mo.mass = out.info.mass_kg * std::pow(k, 3);
  }
  out.mass = compute_mass_properties(r.mesh, mo);
  if (out.mass.status == MassStatus::kFailed) throw Error(out.info.file + ": no mass properties: " + out.mass.message);
  out.info.mass_kg = out.mass.mass;
  out.info.dimensions = r.mesh.bounding_box().sizes();
  out.mesh = std::move(r.mesh);
  out.report = r.report;
  out.warnings = std::move(r.warnings);
  out.T_object_file = r.T_mesh_file;
  return out;
}

ResolvedObject object_from_mesh(TriMesh mesh, const std::string& name, double density, double friction,
                                double mass) {
  ResolvedObject out;
  out.info.name = name;
  out.info.friction = friction;
  MassOptions mo;
  mo.density = density;
  mo.mass = mass;
  out.mass = compute_mass_properties(mesh, mo);
  if (out.mass.status == MassStatus::kFailed) throw Error(name + ": no mass properties: " + out.mass.message);
  out.info.mass_kg = out.mass.mass;
  out.info.dimensions = mesh.bounding_box().sizes();
  out.mesh = std::move(mesh);
  return out;
}

}  // namespace tg::geometry
