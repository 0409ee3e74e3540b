// Real meshes from Debian's libcgal-dev data (extracted into the build tree; skipped when
// the tarball is absent): each either loads as a valid mesh or fails with a clear error.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>

#include "tactigrasp/core/error.hpp"
#include "tactigrasp/geometry/mass_properties.hpp"
#include "tactigrasp/geometry/mesh_io.hpp"

using namespace tg::geometry;
namespace fs = std::filesystem;

namespace {

const char* kTarball = "/usr/share/doc/libcgal-dev/data.tar.gz";

struct Case {
  const char* file;
  enum { kClosed, kOpen, kRejected } expect;
  const char* error;  // substring for kRejected
};

fs::path data_dir() {
  const fs::path dir = fs::path(TG_BINARY_DIR) / "cgal-data";
  return dir / "data" / "meshes";
}

bool extract(const std::vector<Case>& cases) {
  if (!fs::exists(kTarball)) return false;
  const fs::path dir = fs::path(TG_BINARY_DIR) / "cgal-data";
  bool all = true;
  for (const Case& c : cases) all &= fs::exists(data_dir() / c.file);
  if (all) return true;
  fs::create_directories(dir);
  std::string cmd = "tar -xzf " + std::string(kTarball) + " -C '" + dir.string() + "'";
  for (const Case& c : cases) cmd += std::string(" data/meshes/") + c.file;
  return std::system(cmd.c_str()) == 0;
}

const std::vector<Case> kCases = {
    {"bunny00.off", Case::kClosed, ""},
    {"elephant.off", Case::kClosed, ""},
    {"cow.off", Case::kClosed, ""},         // one duplicate vertex and a pinch vertex repaired
    {"torus_quad.off", Case::kClosed, ""},  // quads
    {"cube-ouvert.off", Case::kOpen, ""},
    {"blobby_3cc.off", Case::kOpen, ""},
    {"degtri_sliding.off", Case::kOpen, ""},  // flat, degenerate triangles
    {"diplodocus.off", Case::kRejected, "non-manifold edges"},
    {"b9.ply", Case::kRejected, "mesh is empty"},  // a point cloud
};

}  // namespace

class RealMesh : public ::testing::TestWithParam<Case> {
 protected:
  static void SetUpTestSuite() { available_ = extract(kCases); }
  static bool available_;
};
bool RealMesh::available_ = false;

TEST_P(RealMesh, LoadsOrFailsClearly) {
  if (!available_) GTEST_SKIP() << kTarball << " not available";
  const Case& c = GetParam();
  const std::string path = (data_dir() / c.file).string();
  if (c.expect == Case::kRejected) {
    try {
      load_mesh(path);
      FAIL() << "expected an error";
    } catch (const tg::Error& e) {
      const std::string msg = e.what();
      EXPECT_EQ(msg.rfind(path + ": ", 0), 0u) << msg;
      EXPECT_NE(msg.find(c.error), std::string::npos) << msg;
    }
    return;
  }
  const MeshLoadResult r = load_mesh(path, {.scale_to = 0.15, .recentre = true});
  EXPECT_TRUE(r.report.manifold);
  EXPECT_EQ(r.report.degenerate_faces, 0u);
  EXPECT_NEAR(r.mesh.bounding_box().sizes().maxCoeff(), 0.15, 1e-9);
  const MassProperties mp = compute_mass_properties(r.mesh);
  if (c.expect == Case::kClosed) {
    EXPECT_TRUE(r.report.closed) << describe(r.report);
    EXPECT_EQ(mp.status, MassStatus::kSolid);
    EXPECT_TRUE(mp.center_of_mass.isZero(1e-9));
  } else {
    EXPECT_FALSE(r.report.closed);
    EXPECT_GT(r.report.boundary_edges, 0u);
    EXPECT_NE(mp.status, MassStatus::kFailed) << mp.message;
    bool said_open = false;
    for (const auto& w : r.warnings) said_open |= w.rfind("mesh is open", 0) == 0;
    EXPECT_TRUE(said_open);
  }
}

INSTANTIATE_TEST_SUITE_P(Cgal, RealMesh, ::testing::ValuesIn(kCases), [](const auto& info) {
  std::string n = info.param.file;
  for (char& ch : n)
    if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
  return n;
});
