// The committed objects in models/objects/ are what the generator makes, and sound.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "geometry/fixtures.hpp"
#include "tactigrasp/core/error.hpp"
#include "tactigrasp/core/units.hpp"
#include "tactigrasp/geometry/families.hpp"
#include "tactigrasp/geometry/mass_properties.hpp"
#include "tactigrasp/geometry/objects.hpp"
#include "tactigrasp/geometry/solid_ops.hpp"

using namespace tg;
using namespace tg::geometry;
namespace fs = std::filesystem;

namespace {
const fs::path kModels = fs::path(TG_SOURCE_DIR) / "models" / "objects";

const std::vector<GeneratedObject>& generated() {
  static const std::vector<GeneratedObject> objects = generate_objects(1);
  return objects;
}
}  // namespace

TEST(Objects, RegeneratingGivesTheCommittedBytes) {
  if (!fs::exists(kModels / "objects.yaml")) GTEST_SKIP() << "no models/objects/objects.yaml";
  const auto dir = tg::test::scratch_dir();
  const auto files = write_objects(generated(), 1, dir.string());
  ASSERT_EQ(files.size(), 10u);
  for (const auto& f : files) {
    const fs::path name = fs::path(f).filename();
    EXPECT_EQ(tg::test::read_file(f), tg::test::read_file(kModels / name)) << name << " differs from the committed file";
  }
}

TEST(Objects, AllClosedOutwardAndPlausible) {
  const auto& objs = generated();
  ASSERT_EQ(objs.size(), 9u);
  // Independent volume estimates: exact for the box, the inscribed-polygon factor for
  // lathes, and loose analytic envelopes elsewhere.
  const double k96 = 96 / (2 * kPi) * std::sin(2 * kPi / 96);
  const std::map<std::string, std::pair<double, double>> volume_range{
      {"box", {0.060 * 0.158 * 0.210 * (1 - 1e-6), 0.060 * 0.158 * 0.210 * (1 + 1e-6)}},
      {"cylinder", {k96 * kPi * 0.035 * 0.035 * 0.12 * (1 - 1e-4), k96 * kPi * 0.035 * 0.035 * 0.12 * (1 + 1e-4)}},
      {"sphere", {0.99 * 4.0 / 3 * kPi * std::pow(0.035, 3), 4.0 / 3 * kPi * std::pow(0.035, 3)}},
      // Snapple: between the neck cylinder and the full 65 x 200 mm cylinder.
      {"snapple_bottle", {kPi * 0.0325 * 0.0325 * 0.125, kPi * 0.0325 * 0.0325 * 0.200}},
      // Cup walls: 3 mm over a 34 mm mean radius and 95 mm, plus a 4 mm floor (+-25 %).
      {"cup", {0.75 * (2 * kPi * 0.034 * 0.095 * 0.003 + kPi * 0.026 * 0.026 * 0.004),
               1.25 * (2 * kPi * 0.034 * 0.095 * 0.003 + kPi * 0.026 * 0.026 * 0.004)}},
      {"mug", {2 * kPi * 0.038 * 0.090 * 0.006, 1.6 * 2 * kPi * 0.038 * 0.095 * 0.006 + kPi * 0.041 * 0.041 * 0.008}},
      {"rock", {0.6 * 4.0 / 3 * kPi * 0.055 * 0.045 * 0.035, 1.4 * 4.0 / 3 * kPi * 0.055 * 0.045 * 0.035}},
      {"detergent_bottle", {0.7 * 0.150 * 0.090 * 0.2, 0.185 * 0.090 * 0.28}},
      {"wine_glass", {1e-5, 1e-4}},
  };
  for (const auto& o : objs) {
    SCOPED_TRACE(o.info.name);
    const MeshReport r = analyze_mesh(o.mesh);
    EXPECT_TRUE(r.closed) << describe(r);
    EXPECT_EQ(r.num_components, 1u);
    EXPECT_EQ(r.degenerate_faces, 0u);
    EXPECT_FALSE(self_intersects(o.mesh));
    EXPECT_LE(o.mesh.num_faces(), 10000u);
    const MassProperties mp = compute_mass_properties(o.mesh, {.mass = o.info.mass_kg});
    ASSERT_EQ(mp.status, MassStatus::kSolid);
    const auto [lo, hi] = volume_range.at(o.info.name);
    EXPECT_GE(mp.volume, lo);
    EXPECT_LE(mp.volume, hi);
    // Standing on the table, footprint centred on z.
    const auto box = o.mesh.bounding_box();
    EXPECT_NEAR(box.min().z(), 0, 1e-9);
    EXPECT_GT(o.info.mass_kg, 0.03);
    EXPECT_LT(o.info.mass_kg, 2.0);
    // Realistic: density between a cardboard box of crackers and glass.
    EXPECT_GT(mp.density, 100);
    EXPECT_LT(mp.density, 3000);
  }
}

TEST(Objects, RockDependsOnTheSeedOnly) {
  const auto a = generate_objects(7), b = generate_objects(7), c = generate_objects(8);
  auto rock = [](const std::vector<GeneratedObject>& v) { return format_mesh(v[4].mesh, "off", {6}); };
  ASSERT_EQ(a[4].info.name, "rock");
  EXPECT_EQ(rock(a), rock(b));
  EXPECT_NE(rock(a), rock(c));
  EXPECT_EQ(format_mesh(a[0].mesh, "off"), format_mesh(c[0].mesh, "off"));  // others are fixed
}

TEST(Objects, CatalogLoadsAndResolves) {
  if (!fs::exists(kModels / "objects.yaml")) GTEST_SKIP() << "no models/objects/objects.yaml";
  const std::string yaml = (kModels / "objects.yaml").string();
  const ObjectCatalog cat = load_object_catalog(yaml);
  ASSERT_EQ(cat.objects.size(), 9u);
  for (const char* n : {"snapple_bottle", "box", "detergent_bottle", "cup", "rock"}) EXPECT_NE(cat.find(n), nullptr) << n;
  EXPECT_DOUBLE_EQ(cat.find("rock")->friction, 1.5);

  ResolveOptions o;
  o.catalog_path = yaml;
  const ResolvedObject mug = resolve_object("mug", o);
  EXPECT_TRUE(mug.from_catalog);
  EXPECT_TRUE(mug.warnings.empty());
  EXPECT_NEAR(mug.mass.mass, cat.find("mug")->mass_kg, 1e-12);
  EXPECT_TRUE(mug.T_object_file.isIdentity());

  // --scale-to: largest side L, centre of mass at the origin, mass with the cube.
  o.scale_to = 0.12;
  const ResolvedObject scaled = resolve_object("mug", o);
  EXPECT_NEAR(scaled.mesh.bounding_box().sizes().maxCoeff(), 0.12, 1e-12);
  EXPECT_TRUE(scaled.mass.center_of_mass.isZero(1e-12));
  const double s = 0.12 / mug.mesh.bounding_box().sizes().maxCoeff();
  EXPECT_NEAR(scaled.mass.mass, mug.mass.mass * s * s * s, 1e-9);
  for (std::size_t i = 0; i < mug.mesh.num_vertices(); i += 97) {
    const Eigen::Vector4d q = scaled.T_object_file * mug.mesh.vertices[i].homogeneous();
    EXPECT_TRUE(q.head<3>().isApprox(scaled.mesh.vertices[i], 1e-12));
  }

  // A plain file: default friction, mass from the default density.
  o.scale_to = 0;
  const ResolvedObject file = resolve_object((kModels / "box.off").string(), o);
  EXPECT_FALSE(file.from_catalog);
  EXPECT_DOUBLE_EQ(file.info.friction, 1.0);
  EXPECT_NEAR(file.mass.mass, 1000 * 0.060 * 0.158 * 0.210, 1e-9);

  try {
    resolve_object("teapot", o);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("'teapot' is neither a mesh file nor an object in the catalog"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("snapple_bottle"), std::string::npos);
  }
}

// The error of loading `text` as DIR/objects.yaml (empty: none).
std::string catalog_error(const std::filesystem::path& dir, const std::string& text) {
  const std::string p = tg::test::write_file(dir / "objects.yaml", text);
  try {
    load_object_catalog(p);
  } catch (const Error& e) {
    return e.what();
  }
  return {};
}

TEST(Objects, CatalogErrorsNameFileAndField) {
  const auto dir = tg::test::scratch_dir();
  auto error_of = [&](const std::string& text) { return catalog_error(dir, text); };
  const std::string p = (dir / "objects.yaml").string();
  EXPECT_NE(error_of("objects:\n  - name: a\n    file: a.off\n").find(p + ": missing field 'objects[0].mass_kg'"),
            std::string::npos);
  EXPECT_NE(error_of("objects:\n  - name: a\n    file: a.off\n    mass_kg: heavy\n").find("objects[0].mass_kg"),
            std::string::npos);
  EXPECT_NE(error_of("objects:\n  - {name: a, file: a.off, mass_kg: -1}\n").find("positive mass"), std::string::npos);
  EXPECT_NE(error_of("objects:\n  - {name: a, file: a.off, mass_kg: 1}\n  - {name: a, file: b.off, mass_kg: 1}\n")
                .find("duplicate object name"),
            std::string::npos);
  EXPECT_NE(error_of("things: []\n").find("missing field 'objects'"), std::string::npos);
}

TEST(Objects, CatalogFamilyEntriesScalesAndIncludes) {
  if (!fs::exists(kModels / "objects.yaml")) GTEST_SKIP() << "no models/objects/objects.yaml";
  const auto dir = tg::test::scratch_dir();
  const std::string box = (kModels / "box.off").string();
  const std::string p = tg::test::write_file(
      dir / "objects.yaml", "include: [" + (kModels / "objects.yaml").string() +
                                "]\nobjects:\n"
                                "  - {name: jar_a, family: jar, seed: 7, index: 2}\n"
                                "  - {name: jar_b, family: jar, seed: 7, index: 2, mass_kg: 0.5}\n"
                                "  - {name: small_box, file: " + box + ", scale_to: 0.105, mass_kg: 0.2}\n");
  const ObjectCatalog cat = load_object_catalog(p);
  ASSERT_EQ(cat.objects.size(), 3u + 9u);  // its own, then the included catalog's
  EXPECT_EQ(cat.objects[0].name, "jar_a");
  EXPECT_NE(cat.find("mug"), nullptr);
  ResolveOptions o;
  o.catalog_path = p;

  // A family entry is the family's object: same mesh, the family's mass unless given.
  const GeneratedObject jar = make_family_object("jar", 7, 2);
  const ResolvedObject a = resolve_object("jar_a", o);
  ASSERT_EQ(a.mesh.num_vertices(), jar.mesh.num_vertices());
  EXPECT_TRUE(a.mesh.vertices[5].isApprox(jar.mesh.vertices[5], 0));
  EXPECT_NEAR(a.mass.mass, jar.info.mass_kg, 1e-12);
  EXPECT_NEAR(resolve_object("jar_b", o).mass.mass, 0.5, 1e-12);

  // scale_to: the box (210 mm) at half size; mass_kg is the scaled object's, and a caller's
  // scale_to keeps the density from there.
  const ResolvedObject s = resolve_object("small_box", o);
  EXPECT_NEAR(s.mesh.bounding_box().sizes().maxCoeff(), 0.105, 1e-12);
  EXPECT_NEAR(s.mesh.bounding_box().sizes().minCoeff(), 0.030, 1e-9);
  EXPECT_NEAR(s.mass.mass, 0.2, 1e-12);
  EXPECT_TRUE(s.mass.center_of_mass.isZero(1e-12));
  o.scale_to = 0.21;
  EXPECT_NEAR(resolve_object("small_box", o).mass.mass, 1.6, 1e-9);
  o.scale_to = 0;

  // An included catalog's objects resolve as in their own catalog.
  EXPECT_NEAR(resolve_object("mug", o).mass.mass, cat.find("mug")->mass_kg, 1e-12);
}

TEST(Objects, CatalogFamilyAndIncludeErrorsNameTheField) {
  const auto dir = tg::test::scratch_dir();
  auto error_of = [&](const std::string& text) { return catalog_error(dir, text); };
  EXPECT_NE(error_of("objects:\n  - {name: a, family: teapot}\n").find("objects[0].family"), std::string::npos);
  EXPECT_NE(error_of("objects:\n  - {name: a, family: teapot}\n").find("known: bottle"), std::string::npos);
  EXPECT_NE(error_of("objects:\n  - {name: a, family: jar, file: a.off, mass_kg: 1}\n").find("either `file`"),
            std::string::npos);
  EXPECT_NE(error_of("objects:\n  - {name: a, family: jar, scale_to: 0.1}\n").find("objects[0].scale_to"),
            std::string::npos);
  EXPECT_NE(error_of("objects:\n  - {name: a, file: a.off, mass_kg: 1, scale_to: -1}\n").find("positive length"),
            std::string::npos);
  EXPECT_NE(error_of("include: [missing.yaml]\nobjects: []\n").find("include[0]"), std::string::npos);
  EXPECT_NE(error_of("include: [objects.yaml]\nobjects: []\n").find("includes itself"), std::string::npos);
  EXPECT_NE(error_of("include: [" + (kModels / "objects.yaml").string() + "]\nobjects:\n  - {name: mug, family: jar}\n")
                .find("duplicate object name"),
            std::string::npos);

  // A catalog file that is not there: named with the catalog and the field when loaded.
  const std::string p = tg::test::write_file(dir / "objects.yaml", "objects:\n  - {name: a, file: gone.off, mass_kg: 1}\n");
  ResolveOptions o;
  o.catalog_path = p;
  try {
    resolve_object("a", o);
    FAIL();
  } catch (const Error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find(p + ": object 'a': file: no mesh at"), std::string::npos) << m;
  }
}
