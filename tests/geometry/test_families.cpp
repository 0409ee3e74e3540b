// Object families: every family's objects are closed, outward, of positive volume and
// in the graspable size range, and a seed always gives the same mesh.
#include <gtest/gtest.h>

#include <set>

#include "tactigrasp/core/error.hpp"
#include "tactigrasp/geometry/families.hpp"
#include "tactigrasp/geometry/mass_properties.hpp"
#include "tactigrasp/geometry/topology.hpp"

using namespace tg;
using namespace tg::geometry;

TEST(Families, AtLeastFifteenDistinctNames) {
  const auto& names = family_names();
  EXPECT_GE(names.size(), 15u);
  EXPECT_EQ(std::set<std::string>(names.begin(), names.end()).size(), names.size());
}

TEST(Families, EveryFamilyClosedOutwardAndInSizeRange) {
  for (const std::string& family : family_names()) {
    for (int i = 0; i < 3; ++i) {
      SCOPED_TRACE(family + " #" + std::to_string(i));
      const GeneratedObject g = make_family_object(family, 7, i);
      const MeshReport r = analyze_mesh(g.mesh);
      EXPECT_TRUE(r.closed) << describe(r);
      EXPECT_EQ(r.num_components, 1u);
      EXPECT_EQ(r.degenerate_faces, 0u);
      const MassProperties mp = compute_mass_properties(g.mesh);
      EXPECT_EQ(mp.status, MassStatus::kSolid);
      EXPECT_GT(mp.volume, 0);
      // The volume is at most the bounding box's and a fair share of it (no sliver).
      const Eigen::AlignedBox3d box = g.mesh.bounding_box();
      EXPECT_LE(mp.volume, box.volume() * (1 + 1e-9));
      EXPECT_GT(mp.volume, 0.02 * box.volume());
      EXPECT_GE(box.sizes().maxCoeff(), 0.040);
      EXPECT_LE(box.sizes().maxCoeff(), 0.250);
      EXPECT_NEAR(box.min().z(), 0.0, 1e-9);  // stands on z = 0
      EXPECT_NEAR(box.center().x(), 0.0, 0.02);
      EXPECT_NEAR(box.center().y(), 0.0, 0.02);
      EXPECT_GT(g.info.mass_kg, 0.01);
      EXPECT_LT(g.info.mass_kg, 5.0);
      EXPECT_EQ(g.info.name.rfind(family + "_", 0), 0u);
    }
  }
}

TEST(Families, SameSeedSameMeshOtherSeedOtherMesh) {
  for (const std::string& family : family_names()) {
    SCOPED_TRACE(family);
    const GeneratedObject a = make_family_object(family, 3, 5), b = make_family_object(family, 3, 5);
    ASSERT_EQ(a.mesh.vertices.size(), b.mesh.vertices.size());
    EXPECT_EQ(a.mesh.faces, b.mesh.faces);
    for (std::size_t v = 0; v < a.mesh.vertices.size(); ++v) ASSERT_EQ(a.mesh.vertices[v], b.mesh.vertices[v]);
    const GeneratedObject c = make_family_object(family, 4, 5);
    EXPECT_NE(a.mesh.bounding_box().sizes(), c.mesh.bounding_box().sizes());
  }
}

TEST(Families, UnknownFamilyNamesTheKnownOnes) {
  try {
    make_family_object("teapot", 1, 0);
    FAIL() << "expected tg::Error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("bottle"), std::string::npos);
  }
  EXPECT_THROW(make_family_object("box", 1, -1), Error);
}
