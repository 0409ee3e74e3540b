#include "tactigrasp/geometry/families.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>

#include "geometry/internal.hpp"
#include "tactigrasp/core/error.hpp"
#include "tactigrasp/core/rng.hpp"
#include "tactigrasp/core/units.hpp"
#include "tactigrasp/geometry/mass_properties.hpp"
#include "tactigrasp/geometry/primitives.hpp"
#include "tactigrasp/geometry/solid_ops.hpp"
#include "tactigrasp/geometry/topology.hpp"

namespace tg::geometry {
namespace {

using namespace internal;

constexpr double kMaxStep = 0.006;  // profile spacing, m: local surface fits need vertices near contacts
constexpr int kSegments = 56;

// Inserts points so consecutive profile points are at most kMaxStep apart.
Profile refine(const Profile& p) {
  Profile out{p.front()};
  for (std::size_t i = 1; i < p.size(); ++i) {
    const ProfilePoint a = p[i - 1], b = p[i];
    const int n = std::max(1, static_cast<int>(std::ceil(std::hypot(b.r - a.r, b.z - a.z) / kMaxStep)));
    for (int k = 1; k < n; ++k) out.push_back({a.r + (b.r - a.r) * k / n, a.z + (b.z - a.z) * k / n});
    out.push_back(b);
  }
  return out;
}

TriMesh lathe(const Profile& p) { return make_lathe(refine(p), kSegments); }

// A lathe whose cross-section is `loop` (counter-clockwise about +z, unit size) scaled by
// the profile's r instead of the unit circle.
TriMesh sweep(const Profile& profile, const std::vector<Vec3>& loop) {
  const Profile p = refine(profile);
  std::vector<std::vector<Vec3>> rings;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (i == 0 || i + 1 == p.size()) {
      rings.push_back({Vec3(0, 0, p[i].z)});
      continue;
    }
    std::vector<Vec3> ring;
    for (const Vec3& q : loop) ring.emplace_back(p[i].r * q.x(), p[i].r * q.y(), p[i].z);
    rings.push_back(std::move(ring));
  }
  return make_ring_surface(rings);
}

// Open container: the outer wall (bottom edge upward to the rim; r > wall everywhere
// above the floor), a rounded rim, the inner wall `wall` inside it down to the floor.
TriMesh vessel(const Profile& outer, double wall, double floor) {
  Profile p{{0, 0}};
  p.insert(p.end(), outer.begin(), outer.end());
  const ProfilePoint rim = outer.back();
  arc(p, rim.r - wall / 2, rim.z, wall / 2, 0, kPi, 6);
  for (auto it = outer.rbegin() + 1; it != outer.rend() && it->z > floor; ++it) p.push_back({it->r - wall, it->z});
  p.push_back({p.back().r, floor});
  p.push_back({0, floor});
  return lathe(p);
}

// Outer wall r(z) sampled at kMaxStep from z0 to z1.
Profile wall_profile(const std::function<double(double)>& r, double z0, double z1) {
  Profile p;
  const int n = std::max(2, static_cast<int>(std::ceil((z1 - z0) / kMaxStep)));
  for (int i = 0; i <= n; ++i) {
    const double z = z0 + (z1 - z0) * i / n;
    p.push_back({r(z), z});
  }
  return p;
}

// A handle: half an ellipse out of the wall at x = x0 between heights z0 and z1 (its
// ends inside the solid, so the union adds no hole), tube semi-axes (a, b).
TriMesh handle(double x0, double z0, double z1, double reach, double a, double b) {
  std::vector<Vec3> path;
  for (int i = 0; i <= 24; ++i) {
    const double t = kPi * i / 24;
    path.emplace_back(x0 + reach * std::sin(t), 0, (z0 + z1) / 2 - (z1 - z0) / 2 * std::cos(t));
  }
  return make_tube(path, Vec3::UnitY(), a, b, 16);
}

struct Family {
  const char* name;
  const char* material;
  double density;  // kg/m^3 of the solid (containers: with their contents)
  std::function<TriMesh(Rng&)> make;
};

TriMesh bottle(Rng& g) {
  const double R = g.uniform(0.025, 0.045), H = g.uniform(0.10, 0.15), rn = g.uniform(0.010, 0.016);
  const double top = H + g.uniform(0.03, 0.05);
  Profile p{{0, 0}, {R - 0.003, 0}};
  arc(p, R - 0.003, 0.003, 0.003, -kPi / 2, 0, 4);
  p.push_back({R, H});
  ease(p, rn, top, 12);
  p.push_back({rn, top + g.uniform(0.02, 0.04)});
  p.push_back({0, p.back().z});
  return lathe(p);
}

TriMesh box(Rng& g) {
  const double sz = g.uniform(0.06, 0.24), sy = g.uniform(0.06, 0.20), sx = g.uniform(0.04, 0.10);  // z first, as draw3
  const Vec3 size(sx, sy, sz);
  TriMesh m = make_grid_box(size, kMaxStep * 1.5);
  translate(m, {0, 0, size.z() / 2});
  return m;
}

TriMesh cylinder(Rng& g) {
  const double r = g.uniform(0.02, 0.05), h = g.uniform(0.06, 0.22);
  return lathe({{0, 0}, {r, 0}, {r, h}, {0, h}});
}

TriMesh cup(Rng& g) {
  const double rb = g.uniform(0.022, 0.035), rt = rb + g.uniform(0.005, 0.02), h = g.uniform(0.07, 0.12);
  return vessel(wall_profile([&](double z) { return rb + (rt - rb) * z / h; }, 0, h), 0.003, 0.004);
}

TriMesh mug(Rng& g) {
  const double r = g.uniform(0.035, 0.045), h = g.uniform(0.08, 0.11), wall = 0.006;
  const TriMesh body = vessel(wall_profile([&](double) { return r; }, 0, h), wall, 0.008);
  return mesh_union(body, handle(r - wall / 2, 0.25 * h, 0.8 * h, g.uniform(0.022, 0.032), 0.006, 0.008));
}

TriMesh vase(Rng& g) {
  const double r0 = g.uniform(0.03, 0.045), amp = g.uniform(0.2, 0.4) * r0, h = g.uniform(0.12, 0.25);
  const double phase = g.uniform(0, kPi), waves = g.uniform(0.8, 1.5);
  const auto r = [&](double z) { return r0 + amp * std::sin(phase + 2 * kPi * waves * z / h); };
  return vessel(wall_profile(r, 0, h), 0.004, 0.008);
}

TriMesh wine_glass(Rng& g) {
  const double foot = g.uniform(0.030, 0.040), stem = g.uniform(0.04, 0.08), rb = g.uniform(0.035, 0.045),
               hb = g.uniform(0.08, 0.12);
  Profile p{{0, 0}, {foot, 0}, {foot, 0.003}, {0.012, 0.006}, {0.0045, 0.011}, {0.004, 0.011 + stem}};
  const double z0 = p.back().z + 0.007;
  glass_bowl(
      p,
      [&](double u) {
        const double rr = u <= 0.55 ? 0.008 + (rb - 0.008) * std::sin(kPi / 2 * u / 0.55)
                                    : rb - 0.16 * rb * std::pow((u - 0.55) / 0.45, 2);
        return ProfilePoint{rr, z0 + hb * u};
      },
      z0);
  return lathe(p);
}

TriMesh cone(Rng& g) {
  const double rb = g.uniform(0.03, 0.05), rt = rb * g.uniform(0.05, 0.6), h = g.uniform(0.06, 0.15);
  return lathe({{0, 0}, {rb, 0}, {rt, h}, {0, h}});
}

TriMesh ellipsoid(Rng& g) {
  TriMesh m = make_ellipsoid({g.uniform(0.025, 0.06), g.uniform(0.025, 0.06), g.uniform(0.03, 0.08)}, 4);
  translate(m, {0, 0, -m.bounding_box().min().z()});
  return m;
}

TriMesh rock(Rng& g) {
  const double rz = g.uniform(0.022, 0.04), ry = g.uniform(0.03, 0.05), rx = g.uniform(0.035, 0.06);  // z first, as draw3
  const Vec3 radii(rx, ry, rz);
  return make_rock(g, radii);
}

TriMesh bowl(Rng& g) {
  const double rt = g.uniform(0.05, 0.08), rb = rt * g.uniform(0.4, 0.6), h = g.uniform(0.04, 0.08);
  return vessel(wall_profile([&](double z) { return rb + (rt - rb) * std::sqrt(z / h); }, 0, h), 0.004, 0.006);
}

TriMesh can(Rng& g) {
  const double r = g.uniform(0.025, 0.045), h = g.uniform(0.06, 0.16);
  return lathe({{0, 0}, {r - 0.004, 0}, {r, 0.004}, {r, h - 0.004}, {r - 0.002, h}, {0, h}});
}

TriMesh jug(Rng& g) {
  const double r = g.uniform(0.04, 0.055), hb = g.uniform(0.10, 0.16), rn = g.uniform(0.018, 0.025);
  Profile p{{0, 0}, {r, 0}, {r, hb}};
  ease(p, rn, hb + g.uniform(0.03, 0.05), 10);
  p.push_back({rn, p.back().z + 0.02});
  p.push_back({0, p.back().z});
  return mesh_union(lathe(p), handle(r - 0.006, 0.3 * hb, 0.9 * hb, g.uniform(0.03, 0.04), 0.007, 0.010));
}

// Regular n-gon cross-section (edges subdivided), n in 3..8.
TriMesh prism(Rng& g) {
  const int n = 3 + static_cast<int>(g.below(6));
  const double R = g.uniform(0.03, 0.05), h = g.uniform(0.06, 0.20);
  const int per_edge = 8;
  std::vector<Vec3> loop;
  for (int k = 0; k < n; ++k) {
    const double t0 = 2 * kPi * k / n, t1 = 2 * kPi * (k + 1) / n;
    const Vec3 a(std::cos(t0), std::sin(t0), 0), b(std::cos(t1), std::sin(t1), 0);
    for (int j = 0; j < per_edge; ++j) loop.push_back(a + (b - a) * j / per_edge);
  }
  return sweep({{0, 0}, {R, 0}, {R, h}, {0, h}}, loop);
}

TriMesh jar(Rng& g) {
  const double r = g.uniform(0.035, 0.06), h = g.uniform(0.07, 0.14), lid = g.uniform(0.012, 0.025);
  const double hb = h - lid;
  return lathe({{0, 0}, {r - 0.003, 0}, {r, 0.003}, {r, hb}, {r - 0.004, hb}, {r - 0.004, hb + 0.004},
                {r + 0.002, hb + 0.004}, {r + 0.002, h}, {0, h}});
}

TriMesh spool(Rng& g) {
  const double rf = g.uniform(0.03, 0.05), rc = rf * g.uniform(0.5, 0.75), t = g.uniform(0.01, 0.02),
               h = g.uniform(0.06, 0.14);
  return lathe({{0, 0}, {rf, 0}, {rf, t}, {rc, t}, {rc, h - t}, {rf, h - t}, {rf, h}, {0, h}});
}

// Flattened bottle: a superelliptic cross-section (semi-axes ax, ratio * ax), shoulder, neck.
TriMesh flask(Rng& g) {
  const double ax = g.uniform(0.035, 0.06), ratio = g.uniform(0.4, 0.7), e = g.uniform(2.5, 4.0);
  const double H = g.uniform(0.08, 0.16), rn = g.uniform(0.010, 0.015);
  Profile p{{0, 0}, {ax, 0}, {ax, H}};
  ease(p, rn, H + g.uniform(0.02, 0.04), 8);
  p.push_back({rn, p.back().z + 0.02});
  p.push_back({0, p.back().z});
  return sweep(p, superellipse(1, ratio, e, 0, 0, 64));
}

const std::vector<Family>& families() {
  static const std::vector<Family> list{
      {"bottle", "glass, full", 900, bottle},   {"box", "cardboard, filled", 250, box},
      {"cylinder", "wood", 700, cylinder},      {"cup", "plastic", 1050, cup},
      {"mug", "ceramic", 2000, mug},            {"vase", "ceramic", 2000, vase},
      {"wine_glass", "glass", 2500, wine_glass}, {"cone", "wood", 700, cone},
      {"ellipsoid", "wood", 700, ellipsoid},    {"rock", "stone", 2600, rock},
      {"bowl", "ceramic", 2000, bowl},          {"can", "steel, full", 950, can},
      {"jug", "plastic, part full", 600, jug},  {"prism", "wood", 700, prism},
      {"jar", "glass, full", 1000, jar},        {"spool", "wood", 700, spool},
      {"flask", "plastic, full", 900, flask},
  };
  return list;
}

}  // namespace

const std::vector<std::string>& family_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    for (const Family& f : families()) n.push_back(f.name);
    return n;
  }();
  return names;
}

GeneratedObject make_family_object(const std::string& family, std::uint64_t seed, int index) {
  const auto& list = families();
  const auto it = std::find_if(list.begin(), list.end(), [&](const Family& f) { return family == f.name; });
  if (it == list.end()) {
    std::string known;
    for (const Family& f : list) known += (known.empty() ? "" : ", ") + std::string(f.name);
    throw Error("unknown object family '" + family + "' (known: " + known + ")");
  }
  if (index < 0) throw Error("object family " + family + ": index must be >= 0");
  Rng rng = Rng::for_item(seed, (static_cast<std::uint64_t>(it - list.begin()) << 20) + static_cast<std::uint64_t>(index));
  GeneratedObject g;
  g.mesh = canonical_order(it->make(rng));
  const MeshReport report = analyze_mesh(g.mesh);
  if (!report.closed || report.signed_volume <= 0)
    throw Error("family object " + family + " #" + std::to_string(index) + " is not closed and outward: " +
                describe(report));
  char name[96];
  std::snprintf(name, sizeof name, "%s_%03d", it->name, index);
  g.info.name = name;
  g.info.file = g.info.name + ".off";
  g.info.material = it->material;
  g.info.friction = 1.0;
  g.info.dimensions = g.mesh.bounding_box().sizes();
  g.info.mass_kg = it->density * compute_mass_properties(g.mesh).volume;
  g.info.description = std::string(it->name) + " family object (seeded)";
  return g;
}

}  // namespace tg::geometry
