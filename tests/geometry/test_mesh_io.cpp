// Mesh I/O round trips and every class of bad mesh (fixtures written by the tests).
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>

#include "geometry/fixtures.hpp"
#include "tactigrasp/core/error.hpp"
#include "tactigrasp/core/units.hpp"
#include "tactigrasp/geometry/mass_properties.hpp"
#include "tactigrasp/geometry/mesh_io.hpp"
#include "tactigrasp/geometry/primitives.hpp"

using namespace tg;
using namespace tg::geometry;
using tg::test::as_lists;
using tg::test::off_text;
using tg::test::scratch_dir;
using tg::test::write_file;

namespace {

// The error message of load_mesh(path), or "" if it loads.
std::string load_error(const std::string& path, const MeshLoadOptions& o = {}) {
  try {
    load_mesh(path, o);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

bool has_warning(const MeshLoadResult& r, const std::string& text) {
  for (const auto& w : r.warnings)
    if (w.find(text) != std::string::npos) return true;
  return false;
}

std::string joined(const std::vector<std::string>& w) {
  std::string s;
  for (const auto& x : w) s += x + "\n";
  return s;
}

// Cube corners with bit 0 = +x, bit 1 = +y, bit 2 = +z, and its six outward quads.
const std::vector<Vec3> kCube = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}, {0, 0, 1}, {1, 0, 1}, {0, 1, 1}, {1, 1, 1}};
const std::vector<std::vector<int>> kCubeQuads = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                                                  {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};

}  // namespace

class RoundTrip : public ::testing::TestWithParam<std::string> {};

TEST_P(RoundTrip, WriteThenReadGivesTheSameSolid) {
  const auto dir = scratch_dir();
  const TriMesh m = make_sphere(0.05, 2);
  const std::string path = (dir / ("sphere." + GetParam())).string();
  save_mesh(m, path);
  const MeshLoadResult r = load_mesh(path);
  EXPECT_TRUE(r.warnings.empty()) << joined(r.warnings);
  EXPECT_TRUE(r.report.closed);
  EXPECT_EQ(r.mesh.num_faces(), m.num_faces());
  EXPECT_EQ(r.mesh.num_vertices(), m.num_vertices());
  EXPECT_NEAR(r.report.signed_volume, signed_volume(m), 1e-8 * signed_volume(m));  // 9 decimals
  // Writing is byte-stable.
  EXPECT_EQ(format_mesh(m, GetParam()), tg::test::read_file(path));
}

INSTANTIATE_TEST_SUITE_P(Formats, RoundTrip, ::testing::Values("off", "obj", "ply", "stl"));

TEST(MeshLoad, FileErrorsNameTheFile) {
  const auto dir = scratch_dir();
  const std::string missing = (dir / "missing.off").string();
  EXPECT_NE(load_error(missing).find(missing + ": no such mesh file"), std::string::npos);
  const std::string xyz = write_file(dir / "points.xyz", "0 0 0\n");
  EXPECT_NE(load_error(xyz).find("unsupported mesh format '.xyz'"), std::string::npos);
  const std::string garbage = write_file(dir / "garbage.off", "OFF\nthis is not a mesh\n");
  EXPECT_NE(load_error(garbage).find(garbage + ": cannot parse"), std::string::npos) << load_error(garbage);
  const std::string truncated = write_file(dir / "truncated.off", "OFF\n8 12 0\n0 0 0\n1 0 0\n");
  EXPECT_NE(load_error(truncated).find(truncated), std::string::npos);
  EXPECT_FALSE(load_error(truncated).empty());
}

// Found by fuzz/fuzz_mesh: CGAL's reader indexed the (empty) element list of this header,
TEST(MeshLoad, PlyHeadersCgalWouldMisreadAreRejected) {
  const std::string p = write_file(scratch_dir() / "property_first.ply",
                                   "ply\nformat ascii 1.0\nproperty float x\nelement vertex 1\nend_header\n0\n");
  EXPECT_NE(load_error(p).find(p + ": cannot parse as ply: PLY header: 'property' before any 'element'"), std::string::npos)
      << load_error(p);
  // and one with an integer coordinate: CGAL's reader dereferenced a null float property.
  const std::string q = write_file(scratch_dir() / "int_coordinate.ply",
                                   "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty int32 y\n"
                                   "property float z\nend_header\n0 0 0\n");
  EXPECT_NE(load_error(q).find(q + ": cannot parse as ply: PLY header: vertex property 'y' is 'int32' (expected float or double)"),
            std::string::npos)
      << load_error(q);
}

TEST(MeshLoad, PlyCountsTheFileCannotHoldAreRejected) {
  // CGAL's reader reads as many list entries as a face claims, one by one (7.8 GB and no end
  // within a minute for these files).
  const std::string header = "element vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                             "element face 1\nproperty list uint int vertex_indices\nend_header\n";
  const std::string ascii = write_file(scratch_dir() / "long_list.ply", "ply\nformat ascii 1.0\n" + header +
                                                                          "0 0 0\n1 0 0\n0 1 0\n2000000000 0 1 2\n");
  EXPECT_NE(load_error(ascii).find(ascii + ": cannot parse as ply: element 'face' 0: list 'vertex_indices' claims "
                                           "2000000000 entries, more than the 7 bytes left in the file can hold"),
            std::string::npos)
      << load_error(ascii);
  // The same in binary, both byte orders; with a count of 3 the file loads.
  auto binary = [&](const std::string& name, bool big_endian, std::uint32_t count) {
    std::string body;
    auto put = [&](const void* p, int n) {
      std::string b(static_cast<const char*>(p), n);
      if (big_endian) std::reverse(b.begin(), b.end());
      body += b;
    };
    const float xyz[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    for (float f : xyz) put(&f, 4);
    put(&count, 4);
    for (std::int32_t i : {0, 1, 2}) put(&i, 4);
    return write_file(scratch_dir() / name, std::string("ply\nformat ") + (big_endian ? "binary_big_endian" : "binary_little_endian") +
                                                " 1.0\n" + header + body);
  };
  for (bool big_endian : {false, true}) {
    const std::string bad = binary(big_endian ? "long_list_be.ply" : "long_list_le.ply", big_endian, 2000000000u);
    EXPECT_NE(load_error(bad).find(bad + ": cannot parse as ply: element 'face' 0: list 'vertex_indices' claims "
                                         "2000000000 entries, more than the 12 bytes left in the file can hold"),
              std::string::npos)
        << load_error(bad);
    EXPECT_EQ(load_mesh(binary(big_endian ? "triangle_be.ply" : "triangle_le.ply", big_endian, 3)).mesh.faces.size(), 1u);
  }
  const std::string many = write_file(scratch_dir() / "many_vertices.ply",
                                      "ply\nformat ascii 1.0\nelement vertex 2000000000\nproperty float x\n"
                                      "property float y\nproperty float z\nend_header\n0 0 0\n");
  EXPECT_NE(load_error(many).find(many + ": cannot parse as ply: element 'vertex' claims 2000000000 entries"),
            std::string::npos)
      << load_error(many);
}

TEST(MeshLoad, OffNumbersCgalWouldMiscastOrOverallocateAreRejected) {
  const auto dir = scratch_dir();
  auto expect_error = [&](const std::string& name, const std::string& text, const std::string& problem) {
    const std::string p = write_file(dir / name, text);
    EXPECT_NE(load_error(p).find(p + ": cannot parse as off: " + problem), std::string::npos) << load_error(p);
  };
  const std::string triangle = "0 0 0\n1 0 0\n0 1 0\n";
  // CGAL's scanner cast an index of 1.67e73 to size_t (undefined; found by fuzzing).
  expect_error("huge_index.off", "OFF\n# a comment\n3 1 0\n" + triangle + "3 0 1 1.66667e73\n",
               "face 0 has the vertex index 1.66667e+73 (expected a non-negative integer)");
  expect_error("negative_size.off", "OFF 3 1 0\n" + triangle + "-3 0 1 2\n",
               "face 0 has -3 vertices (expected a non-negative integer)");
  // A size the line does not hold: CGAL would allocate it first.
  expect_error("long_face.off", "OFF 3 1 0\n" + triangle + "1e15 0 1 2\n",
               "face 0 lists 1e+15 vertices but its line holds 3 numbers after the count");
  // Counts the file cannot hold: CGAL would allocate them first (48 GB here).
  expect_error("many_vertices.off", "OFF\n2000000000 1 0\n", "the header claims 2000000000 vertices");
  // A colour after the indices, counts on the header line, comments and blank lines: read as before.
  const std::string ok = write_file(dir / "coloured.off",
                                    "COFF 4 2 0 # counts here\n0 0 0\n\n1 0 0\n# between\n0 1 0\n0 0 1\n"
                                    "3 0 2 1 0.5 0.5 0.5 1\n3 0 1 3\n");
  EXPECT_EQ(load_mesh(ok).mesh.faces.size(), 2u);
}

TEST(MeshLoad, EmptyMeshIsRejected) {
  const auto dir = scratch_dir();
  const std::string p = write_file(dir / "empty.off", "OFF\n0 0 0\n");
  const std::string e = load_error(p);
  EXPECT_NE(e.find(p), std::string::npos) << e;
  EXPECT_TRUE(e.find("empty") != std::string::npos || e.find("cannot parse") != std::string::npos) << e;
  const std::string q = write_file(dir / "points.off", "OFF\n3 0 0\n0 0 0\n1 0 0\n0 1 0\n");
  EXPECT_NE(load_error(q).find(q), std::string::npos);
}

TEST(MeshLoad, OutOfRangeIndexIsRejected) {
  const auto dir = scratch_dir();
  const std::string p = write_file(dir / "bad_index.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n");
  const std::string e = load_error(p);
  EXPECT_NE(e.find(p), std::string::npos) << e;
  EXPECT_TRUE(e.find("refers to vertex 7") != std::string::npos || e.find("cannot parse") != std::string::npos) << e;
  // The soup-level check gives the precise message whatever the reader does.
  PolygonSoup soup{{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {{0, 1, 7}}};
  try {
    repair_polygon_soup(soup, "soup");
    FAIL();
  } catch (const Error& err) {
    EXPECT_STREQ(err.what(), "soup: face 0 refers to vertex 7 but the mesh has only 3 vertices");
  }
}

TEST(MeshLoad, NonFiniteCoordinatesAreRejected) {
  const auto dir = scratch_dir();
  // Binary PLY passes NaN through CGAL's reader (text parsers and STL's point map do not):
  // a tetrahedron with a NaN coordinate.
  std::string bin =
      "ply\nformat binary_little_endian 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
      "property float z\nelement face 4\nproperty list uchar int vertex_indices\nend_header\n";
  const float xyz[12] = {0, 0, 0, 1, 0, 0, 0, std::numeric_limits<float>::quiet_NaN(), 0, 0, 0, 1};
  bin.append(reinterpret_cast<const char*>(xyz), sizeof xyz);
  const int tris[4][3] = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  for (const auto& t : tris) {
    bin.push_back(3);
    bin.append(reinterpret_cast<const char*>(t), sizeof t);
  }
  const std::string p = write_file(dir / "nan.ply", bin);
  const std::string e = load_error(p);
  EXPECT_NE(e.find(p), std::string::npos) << e;
  EXPECT_NE(e.find("non-finite coordinate"), std::string::npos) << e;
  EXPECT_NE(e.find("vertex 2 has a non-finite coordinate (0, nan, 0)"), std::string::npos) << e;
  // Unreferenced non-finite vertices are simply dropped.
  PolygonSoup soup{{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {NAN, 0, INFINITY}},
                   {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}}};
  const MeshLoadResult r = repair_polygon_soup(soup, "soup");
  EXPECT_TRUE(r.report.closed);
  EXPECT_TRUE(has_warning(r, "removed 1 unreferenced vertex")) << joined(r.warnings);
}

TEST(MeshLoad, DuplicateVerticesAreMerged) {
  const auto dir = scratch_dir();
  // A box as a soup: each triangle has its own three vertices, some off by 1e-12.
  const TriMesh box = make_box({0.1, 0.2, 0.3});
  std::vector<Vec3> v;
  std::vector<std::vector<int>> f;
  for (const auto& t : box.faces) {
    std::vector<int> ids;
    for (int k : t) {
      ids.push_back(static_cast<int>(v.size()));
      v.push_back(box.vertices[k] + Vec3::Constant(1e-12 * (v.size() % 3)));
    }
    f.push_back(ids);
  }
  const std::string p = write_file(dir / "soup.off", off_text(v, f));
  const MeshLoadResult r = load_mesh(p);
  EXPECT_TRUE(has_warning(r, "merged 28 duplicate vertices")) << joined(r.warnings);
  EXPECT_EQ(r.warnings.size(), 1u) << joined(r.warnings);
  EXPECT_TRUE(r.report.closed);
  EXPECT_EQ(r.mesh.num_vertices(), 8u);
  EXPECT_NEAR(r.report.signed_volume, 0.006, 1e-12);
  // Strict mode rejects instead, naming the file.
  const std::string e = load_error(p, {.repair = false});
  EXPECT_NE(e.find(p + ": merged 28 duplicate vertices"), std::string::npos) << e;
  EXPECT_NE(e.find("(repair is off)"), std::string::npos);
}

TEST(MeshLoad, PolygonsAreTriangulated) {
  const auto dir = scratch_dir();
  const MeshLoadResult r = load_mesh(write_file(dir / "cube.off", off_text(kCube, kCubeQuads)));
  EXPECT_EQ(r.mesh.num_faces(), 12u);
  EXPECT_TRUE(r.report.closed);
  EXPECT_NEAR(r.report.signed_volume, 1.0, 1e-12);
  EXPECT_TRUE(has_warning(r, "triangulated 6 polygons (0 non-planar) into 12 triangles")) << joined(r.warnings);

  // A prism with hexagonal caps, one of them non-planar (every other vertex lifted), and
  // a non-convex (L-shaped) planar polygon as the other cap of an L prism.
  std::vector<Vec3> v;
  for (int k = 0; k < 6; ++k) v.emplace_back(std::cos(k * kPi / 3), std::sin(k * kPi / 3), 0);
  for (int k = 0; k < 6; ++k) v.emplace_back(std::cos(k * kPi / 3), std::sin(k * kPi / 3), 1 + 0.1 * (k % 2));
  std::vector<std::vector<int>> f{{5, 4, 3, 2, 1, 0}, {6, 7, 8, 9, 10, 11}};
  for (int k = 0; k < 6; ++k) f.push_back({k, (k + 1) % 6, 6 + (k + 1) % 6, 6 + k});
  std::string obj;
  char line[128];
  for (const Vec3& p : v) {
    std::snprintf(line, sizeof line, "v %.17g %.17g %.17g\n", p.x(), p.y(), p.z());
    obj += line;
  }
  for (const auto& poly : f) {
    std::snprintf(line, sizeof line, "f %d %d %d %d\n", poly[0] + 1, poly[1] + 1, poly[2] + 1, poly[3] + 1);
    if (poly.size() == 6)
      std::snprintf(line, sizeof line, "f %d %d %d %d %d %d\n", poly[0] + 1, poly[1] + 1, poly[2] + 1, poly[3] + 1,
                    poly[4] + 1, poly[5] + 1);
    obj += line;
  }
  const MeshLoadResult h = load_mesh(write_file(dir / "hex.obj", obj));
  EXPECT_TRUE(h.report.closed) << describe(h.report);
  EXPECT_EQ(h.mesh.num_faces(), 4u + 4u + 12u);
  EXPECT_TRUE(has_warning(h, "(1 non-planar)")) << joined(h.warnings);
  EXPECT_GT(h.report.signed_volume, 0);

  const std::vector<Vec3> L{{0, 0, 0}, {2, 0, 0}, {2, 1, 0}, {1, 1, 0}, {1, 2, 0}, {0, 2, 0},
                            {0, 0, 1}, {2, 0, 1}, {2, 1, 1}, {1, 1, 1}, {1, 2, 1}, {0, 2, 1}};
  std::vector<std::vector<int>> lf{{5, 4, 3, 2, 1, 0}, {6, 7, 8, 9, 10, 11}};
  for (int k = 0; k < 6; ++k) lf.push_back({k, (k + 1) % 6, 6 + (k + 1) % 6, 6 + k});
  const MeshLoadResult l = load_mesh(write_file(dir / "L.off", off_text(L, lf)));
  EXPECT_TRUE(l.report.closed) << describe(l.report);
  EXPECT_NEAR(l.report.signed_volume, 3.0, 1e-12);  // a fan over the reflex corner would not give 3
}

TEST(MeshLoad, ZeroAreaFacesAreRemovedWithoutOpeningHoles) {
  const auto dir = scratch_dir();
  // Cube triangles with a needle: the edge (0, 3) of the bottom gets a midpoint m used by
  // one side (split in two) and by a flat face (0, 3, m); plus one face (1, 1, 5).
  TriMesh cube = make_box({1, 1, 1});
  std::vector<Vec3> v = cube.vertices;
  const int m = static_cast<int>(v.size());
  v.push_back((v[0] + v[3]) / 2);
  std::vector<std::vector<int>> f;
  bool split = false;
  for (const auto& t : cube.faces) {
    // The bottom quad's triangles are {0,2,3} and {0,3,1}; replace {0,2,3} by halves at m.
    if (!split && t == std::array<int, 3>{0, 2, 3}) {
      f.push_back({0, 2, m});
      f.push_back({m, 2, 3});
      split = true;
    } else {
      f.push_back({t[0], t[1], t[2]});
    }
  }
  ASSERT_TRUE(split);
  f.push_back({3, 0, m});  // needle, with the orientation that fits its neighbours
  f.push_back({1, 1, 5});
  const MeshLoadResult r = load_mesh(write_file(dir / "needle.off", off_text(v, f)));
  EXPECT_TRUE(has_warning(r, "removed 2 zero-area faces (split 1 neighbouring face to keep the surface closed)"))
      << joined(r.warnings);
  EXPECT_TRUE(r.report.closed) << describe(r.report);
  EXPECT_NEAR(r.report.signed_volume, 1.0, 1e-12);
  EXPECT_EQ(r.report.degenerate_faces, 0u);
}

TEST(MeshLoad, OrientationIsMadeConsistentAndOutward) {
  const auto dir = scratch_dir();
  TriMesh box = make_box({1, 2, 3});
  auto f = as_lists(box);
  std::swap(f[2][1], f[2][2]);
  std::swap(f[7][1], f[7][2]);
  const MeshLoadResult r = load_mesh(write_file(dir / "flipped.off", off_text(box.vertices, f)));
  EXPECT_TRUE(has_warning(r, "flipped 2 faces in 1 component")) << joined(r.warnings);
  EXPECT_NEAR(r.report.signed_volume, 6.0, 1e-12);

  for (auto& t : f) std::swap(t[1], t[2]);  // now mostly inward
  const MeshLoadResult inv = load_mesh(write_file(dir / "inward.off", off_text(box.vertices, f)));
  EXPECT_TRUE(has_warning(inv, "reversed 1 closed component to face outward")) << joined(inv.warnings);
  EXPECT_NEAR(inv.report.signed_volume, 6.0, 1e-12);
  EXPECT_TRUE(inv.report.closed);
}

TEST(MeshLoad, NestedShellBecomesACavity) {
  const auto dir = scratch_dir();
  TriMesh outer = make_box({2, 2, 2}), inner = make_box({1, 1, 1});
  std::vector<Vec3> v = outer.vertices;
  v.insert(v.end(), inner.vertices.begin(), inner.vertices.end());
  auto f = as_lists(outer);
  for (auto t : inner.faces) f.push_back({t[0] + 8, t[1] + 8, t[2] + 8});  // outward: wrong for a cavity
  const MeshLoadResult r = load_mesh(write_file(dir / "hollow.off", off_text(v, f)));
  EXPECT_TRUE(has_warning(r, "reversed 1 closed component")) << joined(r.warnings);
  EXPECT_EQ(r.report.num_components, 2u);
  EXPECT_NEAR(compute_mass_properties(r.mesh).volume, 7.0, 1e-12);
}

TEST(MeshLoad, OpenBoundaryIsKeptAndReported) {
  const auto dir = scratch_dir();
  TriMesh box = make_box({1, 1, 1});
  auto f = as_lists(box);
  f.erase(f.begin() + 2, f.begin() + 4);  // one side quad
  const MeshLoadResult r = load_mesh(write_file(dir / "open.off", off_text(box.vertices, f)));
  ASSERT_EQ(r.warnings.size(), 1u) << joined(r.warnings);
  EXPECT_EQ(r.warnings[0], "mesh is open: 4 boundary edges in 1 loop; kept as is (mass properties use a fallback)");
  EXPECT_FALSE(r.report.closed);
  EXPECT_EQ(r.mesh.num_faces(), 10u);
  EXPECT_EQ(compute_mass_properties(r.mesh).status, MassStatus::kConvexHull);
}

TEST(MeshLoad, NonManifoldEdgeIsRejected) {
  const auto dir = scratch_dir();
  // Three fins on the edge (0, 1).
  const std::vector<Vec3> v{{0, 0, 0}, {1, 0, 0}, {0.5, 1, 0}, {0.5, -1, 0}, {0.5, 0, 1}};
  const std::string p = write_file(dir / "fins.off", off_text(v, {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}}));
  const std::string e = load_error(p);
  EXPECT_NE(e.find(p + ": 1 non-manifold edge (three or more faces on one edge), the first between vertex 0 (0, 0, 0) and vertex 1 (1, 0, 0)"),
            std::string::npos) << e;
}

TEST(MeshLoad, NonManifoldVertexIsSplit) {
  const auto dir = scratch_dir();
  // Two cubes touching at one vertex.
  TriMesh b1 = make_box({1, 1, 1}), b2 = make_box({1, 1, 1});
  b1.transform(make_pose({0.5, 0.5, 0.5}));
  b2.transform(make_pose({-0.5, -0.5, -0.5}));  // the two cubes share the origin only
  std::vector<Vec3> v = b1.vertices;
  auto f = as_lists(b1);
  int origin_in_b2 = -1;
  for (int i = 0; i < 8; ++i)
    if (b2.vertices[i].isZero()) origin_in_b2 = i;
  ASSERT_GE(origin_in_b2, 0);
  std::vector<int> map(8);
  for (int i = 0; i < 8; ++i) {
    if (i == origin_in_b2) {
      map[i] = 0;  // b1's vertex 0 is the origin too
    } else {
      map[i] = static_cast<int>(v.size());
      v.push_back(b2.vertices[i]);
    }
  }
  ASSERT_TRUE(b1.vertices[0].isZero());
  for (const auto& t : b2.faces) f.push_back({map[t[0]], map[t[1]], map[t[2]]});
  const MeshLoadResult r = load_mesh(write_file(dir / "pinch.off", off_text(v, f)));
  EXPECT_TRUE(has_warning(r, "split 1 non-manifold vertex")) << joined(r.warnings);
  EXPECT_TRUE(r.report.closed) << describe(r.report);
  EXPECT_EQ(r.report.num_components, 2u);
  EXPECT_NEAR(r.report.signed_volume, 2.0, 1e-12);
}

TEST(MeshLoad, NonOrientableIsRejected) {
  const auto dir = scratch_dir();
  // Moebius strip: 8 quads around a circle with a half twist.
  const int n = 8;
  std::vector<Vec3> v;
  for (int i = 0; i < n; ++i) {
    const double t = 2 * kPi * i / n, w = 0.3;
    const Vec3 c(std::cos(t), std::sin(t), 0), radial = c, up(0, 0, 1);
    const Vec3 d = std::cos(t / 2) * radial + std::sin(t / 2) * up;
    v.push_back(c + w * d);
    v.push_back(c - w * d);
  }
  std::vector<std::vector<int>> f;
  for (int i = 0; i < n; ++i) {
    const int a = 2 * i, b = 2 * i + 1;
    const int c = i + 1 < n ? 2 * (i + 1) : 1, d = i + 1 < n ? 2 * (i + 1) + 1 : 0;  // twist at the seam
    f.push_back({a, b, d});
    f.push_back({a, d, c});
  }
  const std::string p = write_file(dir / "moebius.off", off_text(v, f));
  const std::string e = load_error(p);
  EXPECT_NE(e.find(p + ": component 0 is not orientable"), std::string::npos) << e;
}

TEST(MeshLoad, ShortFacesAreDropped) {
  PolygonSoup soup{{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}}, {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}, {0, 1}}};
  const MeshLoadResult r = repair_polygon_soup(soup, "soup");
  EXPECT_TRUE(has_warning(r, "dropped 1 face with fewer than 3 vertices")) << joined(r.warnings);
  EXPECT_TRUE(r.report.closed);
}

TEST(MeshLoad, ScaleUnitsAndRecentre) {
  const auto dir = scratch_dir();
  TriMesh box = make_box({10, 20, 40});
  box.transform(make_pose({100, 0, 0}));
  const std::string p = (dir / "box_mm.off").string();
  save_mesh(box, p);
  const MeshLoadResult mm = load_mesh(p, {.units = "mm"});
  EXPECT_NEAR(mm.mesh.bounding_box().sizes().z(), 0.040, 1e-12);
  const MeshLoadResult r = load_mesh(p, {.scale_to = 0.2, .recentre = true});
  EXPECT_NEAR(r.mesh.bounding_box().sizes().maxCoeff(), 0.2, 1e-12);
  EXPECT_TRUE(compute_mass_properties(r.mesh).center_of_mass.isZero(1e-12));
  EXPECT_NEAR(r.scale, 0.005, 1e-15);
  // T_mesh_file maps each file vertex onto the returned vertex.
  for (std::size_t i = 0; i < box.num_vertices(); ++i) {
    const Eigen::Vector4d q = r.T_mesh_file * box.vertices[i].homogeneous();
    EXPECT_TRUE(q.head<3>().isApprox(r.mesh.vertices[i], 1e-12));
  }
  EXPECT_THROW(load_mesh(p, {.units = "furlong"}), Error);
  EXPECT_THROW(load_mesh(p, {.scale = -1}), Error);
}
