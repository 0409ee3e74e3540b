// Patch fitting (Sec. 4.4, Eq. 8): the fits recover known quadrics (sphere,
// cylinder, saddle) from noisy samples and, under a robust loss, with 20 % outliers; the
// closed-form fit agrees with Ceres on clean data; PCA frames are right-handed and
// outward; patch files round-trip and bad ones fail with the field named.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "tactigrasp/core/error.hpp"
#include "tactigrasp/core/rng.hpp"
#include "tactigrasp/planning/patches.hpp"
#include "test_files.hpp"

using namespace tg;
using planning::Patch;
using planning::PatchFitOptions;
using planning::RobustLoss;

namespace {

// A fixed, generic frame: the clouds are generated in it so no test relies on axis alignment.
Pose test_frame() { return make_pose_rpy(Vec3(0.1, -0.2, 0.3), 0.4, -0.7, 1.1); }

struct Cloud {
  std::vector<Vec3> points, pad_normals;  // test-frame coordinates
  std::vector<bool> outlier;
};

// Points of a surface given as a unit outward normal field and a point map over (u, v) in
// [-h_u, h_u] x [-h_v, h_v]; noise along the normal; a fraction of gross outliers
// (5-15 mm off the surface, either side).
template <class Surface>
Cloud sample(const Surface& s, double hu, double hv, int n, double noise, double outlier_fraction, std::uint64_t seed) {
  Rng rng(seed);
  Cloud c;
  const Pose T = test_frame();
  for (int i = 0; i < n; ++i) {
    const double u = rng.uniform(-hu, hu), v = rng.uniform(-hv, hv);
    const Vec3 p = s.point(u, v), nrm = s.normal(u, v);
    const bool out = rng.uniform() < outlier_fraction;
    const double off = out ? (rng.uniform() < 0.5 ? -1 : 1) * rng.uniform(0.005, 0.015) : rng.normal(0, noise);
    c.points.push_back(T * (p + off * nrm));
    c.pad_normals.push_back(-(T.linear() * nrm));  // the pads face the object
    c.outlier.push_back(out);
  }
  return c;
}

struct Sphere {  // centre at the origin, cap around +z
  double r;
  Vec3 point(double u, double v) const { return normal(u, v) * r; }
  Vec3 normal(double u, double v) const { return Vec3(u / r, v / r, 1.0).normalized(); }
  double distance(const Vec3& p) const { return p.norm() - r; }
};

struct Cylinder {  // axis along x, patch around +z
  double r;
  Vec3 point(double u, double v) const { return Vec3(u, r * std::sin(v / r), r * std::cos(v / r)); }
  Vec3 normal(double /*u*/, double v) const { return Vec3(0, std::sin(v / r), std::cos(v / r)); }
  double distance(const Vec3& p) const { return std::hypot(p.y(), p.z()) - r; }
};

struct Saddle {  // z = k (u^2 - v^2)
  double k;
  Vec3 point(double u, double v) const { return Vec3(u, v, k * (u * u - v * v)); }
  Vec3 normal(double u, double v) const { return Vec3(-2 * k * u, 2 * k * v, 1).normalized(); }
  // Vertical distance: close to the normal distance on this gentle saddle.
  double distance(const Vec3& p) const { return p.z() - k * (p.x() * p.x() - p.y() * p.y()); }
};

// RMS distance to the true surface of the fitted patch at the clean cloud's (u, v):
// the fitted surface point above each sample, measured by the surface's own distance.
template <class Surface>
double surface_error(const Patch& p, const Surface& s, double hu, double hv) {
  const Pose T_surface_ref = test_frame().inverse();
  double sum = 0;
  int n = 0;
  for (int i = 0; i <= 10; ++i)
    for (int j = 0; j <= 10; ++j) {
      const Vec3 truth = test_frame() * s.point(-hu + 2 * hu * i / 10, -hv + 2 * hv * j / 10);
      const Vec3 q = p.T_ref_patch.inverse() * truth;
      const Vec3 on_patch = p.T_ref_patch * Vec3(q.x(), q.y(), planning::quadric_height(p.coefficients, q.x(), q.y()));
      const double d = s.distance(T_surface_ref * on_patch);
      sum += d * d;
      ++n;
    }
  return std::sqrt(sum / n);
}

void expect_frame_ok(const Patch& p, const Vec3& outward) {
  const Eigen::Matrix3d R = p.T_ref_patch.linear();
  EXPECT_NEAR((R.transpose() * R - Eigen::Matrix3d::Identity()).norm(), 0.0, 1e-9);
  EXPECT_NEAR(R.determinant(), 1.0, 1e-9);
  EXPECT_GT(R.col(2).dot(outward), 0.95);
}

Patch fit(const Cloud& c, PatchFitOptions o = {}) { return planning::fit_patch("t", "link", c.points, c.pad_normals, o); }

}  // namespace

TEST(Patches, SphereCapFromNoisySamples) {
  const Sphere s{0.05};
  const Cloud c = sample(s, 0.015, 0.015, 200, 2e-4, 0.0, 1);
  const Patch p = fit(c);
  ASSERT_EQ(p.status, planning::PatchStatus::ok);
  expect_frame_ok(p, test_frame().linear() * Vec3::UnitZ());
  // z = -(x^2 + y^2) / 2R near the pole.
  EXPECT_NEAR(p.coefficients[0], -1 / (2 * s.r), 0.15 / (2 * s.r));
  EXPECT_NEAR(p.coefficients[2], -1 / (2 * s.r), 0.15 / (2 * s.r));
  EXPECT_NEAR(p.coefficients[1], 0.0, 0.15 / (2 * s.r));
  EXPECT_LT(surface_error(p, s, 0.015, 0.015), 2e-4);
  EXPECT_NEAR(p.rms, 2e-4, 5e-5);  // the noise level
  EXPECT_EQ(p.outliers, 0);
}

TEST(Patches, CylinderAxisIsTheFirstPrincipalDirection) {
  const Cylinder s{0.03};
  const Cloud c = sample(s, 0.03, 0.012, 200, 2e-4, 0.0, 2);  // longer along the axis
  const Patch p = fit(c);
  ASSERT_EQ(p.status, planning::PatchStatus::ok);
  expect_frame_ok(p, test_frame().linear() * Vec3::UnitZ());
  EXPECT_GT(std::abs(p.T_ref_patch.linear().col(0).dot(test_frame().linear() * Vec3::UnitX())), 0.99);
  EXPECT_NEAR(p.coefficients[0], 0.0, 0.1 / (2 * s.r));
  EXPECT_NEAR(p.coefficients[2], -1 / (2 * s.r), 0.15 / (2 * s.r));
  EXPECT_LT(surface_error(p, s, 0.03, 0.012), 2e-4);
}

TEST(Patches, SaddleFromNoisySamples) {
  const Saddle s{4.0};
  const Cloud c = sample(s, 0.02, 0.02, 300, 2e-4, 0.0, 3);
  const Patch p = fit(c);
  ASSERT_EQ(p.status, planning::PatchStatus::ok);
  // A saddle: the Hessian [[2 a20, a11], [a11, 2 a02]] has determinant -4 k^2 whatever the
  // in-plane rotation of the frame.
  const double det = 4 * p.coefficients[0] * p.coefficients[2] - p.coefficients[1] * p.coefficients[1];
  EXPECT_NEAR(det, -4 * s.k * s.k, 0.1 * 4 * s.k * s.k);
  EXPECT_LT(surface_error(p, s, 0.02, 0.02), 2e-4);
}

TEST(Patches, RobustLossesRejectTwentyPercentOutliers) {
  const Sphere s{0.05};
  const Cloud c = sample(s, 0.015, 0.015, 300, 2e-4, 0.2, 4);
  int injected = 0;
  for (bool o : c.outlier) injected += o;
  ASSERT_GT(injected, 40);
  PatchFitOptions plain;
  plain.loss = RobustLoss::none;
  const double plain_error = surface_error(fit(c, plain), s, 0.015, 0.015);
  for (RobustLoss loss : {RobustLoss::huber, RobustLoss::cauchy, RobustLoss::soft_l1}) {
    PatchFitOptions o;
    o.loss = loss;
    o.loss_scale = 5e-4;
    const Patch p = fit(c, o);
    const double e = surface_error(p, s, 0.015, 0.015);
    EXPECT_LT(e, 1e-3) << planning::to_string(loss);
    EXPECT_LT(e, 0.5 * plain_error) << planning::to_string(loss);
    EXPECT_NEAR(p.outliers, injected, 0.1 * injected) << planning::to_string(loss);
    EXPECT_LT(p.rms, 5e-4) << planning::to_string(loss);
    EXPECT_GT(p.rms_all, p.rms) << planning::to_string(loss);
  }
}

TEST(Patches, ClosedFormAgreesWithCeresOnCleanData) {
  Rng rng(5);
  planning::Quadric truth;
  truth << 3.0, -1.5, 7.0, 0.2, -0.1, 0.004;
  std::vector<Vec3> pts;
  for (int i = 0; i < 50; ++i) {
    const double x = rng.uniform(-0.02, 0.02), y = rng.uniform(-0.02, 0.02);
    pts.emplace_back(x, y, planning::quadric_height(truth, x, y));
  }
  const planning::Quadric linear = planning::fit_quadric_linear(pts);
  EXPECT_LT((linear - truth).norm(), 1e-8);
  for (double ridge : {0.0, 1e-3}) {
    PatchFitOptions o;
    o.loss = RobustLoss::none;
    o.ridge = ridge;
    const planning::QuadricFit f = planning::fit_quadric(pts, o);
    EXPECT_LT((f.coefficients - planning::fit_quadric_linear(pts, ridge)).norm(), 1e-7) << ridge;
  }
  // Under a robust loss clean data are all inliers: the same fit.
  PatchFitOptions huber;
  huber.ridge = 0;
  EXPECT_LT((planning::fit_quadric(pts, huber).coefficients - truth).norm(), 1e-7);
}

TEST(Patches, PcaFramesAreRightHandedAndOutward) {
  Rng rng(6);
  for (int trial = 0; trial < 20; ++trial) {
    const Pose T = make_pose_rpy(Vec3(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)), rng.uniform(-3, 3),
                                 rng.uniform(-1.5, 1.5), rng.uniform(-3, 3));
    std::vector<Vec3> pts;
    for (int i = 0; i < 30; ++i) pts.push_back(T * Vec3(rng.uniform(-0.03, 0.03), rng.uniform(-0.01, 0.01), rng.normal(0, 1e-4)));
    const Vec3 outward = (trial % 2 ? 1.0 : -1.0) * (T.linear() * Vec3::UnitZ());
    const Pose F = planning::pca_frame(pts, outward + 0.3 * (T.linear() * Vec3::UnitX()));
    EXPECT_NEAR(F.linear().determinant(), 1.0, 1e-9);
    EXPECT_GT(F.linear().col(2).dot(outward), 0.99);
    EXPECT_GT(std::abs(F.linear().col(0).dot(T.linear() * Vec3::UnitX())), 0.99);  // the long axis
  }
}

TEST(Patches, MeshCoversTheExtentWithOutwardNormals) {
  const Sphere s{0.05};
  const Cloud c = sample(s, 0.015, 0.015, 100, 0.0, 0.0, 7);
  PatchFitOptions o;
  const Patch p = fit(c, o);
  const geometry::TriMesh m = planning::patch_mesh(p, o);
  ASSERT_EQ(m.num_faces(), static_cast<std::size_t>(2 * o.mesh_cells * o.mesh_cells));
  const Vec3 outward = test_frame().linear() * Vec3::UnitZ();
  for (std::size_t f = 0; f < m.num_faces(); ++f) EXPECT_GT(m.face_normal(f).dot(outward), 0.5);
  const Pose T_patch_ref = p.T_ref_patch.inverse();
  for (const auto& q : c.points) {  // every point lies inside the meshed extent
    const Vec3 l = T_patch_ref * q;
    EXPECT_GT(l.x(), p.extent[0] - 1e-12);
    EXPECT_LT(l.y(), p.extent[3] + 1e-12);
  }
  EXPECT_EQ(planning::fit_patch("few", "l", {Vec3::Zero(), Vec3::UnitX()}, {Vec3::UnitZ(), Vec3::UnitZ()}).status,
            planning::PatchStatus::too_few_points);
}

TEST(Patches, JsonRoundTripAndErrorsNameTheField) {
  const Cloud c = sample(Sphere{0.05}, 0.015, 0.015, 50, 1e-4, 0.0, 8);
  planning::PatchSet set;
  set.hand = "barrett";
  set.dofs = Eigen::Vector4d(0.3, 0, 0, 0);
  set.dof_names = {"spread", "f1", "f2", "f3"};
  set.has_table = true;
  set.table_normal = Vec3(0, -1, 0);
  set.table_offset = 0.12;
  set.patches.push_back(fit(c));
  const nlohmann::json j = planning::patch_set_to_json(set);
  const planning::PatchSet back = planning::patch_set_from_json(j);
  ASSERT_EQ(back.patches.size(), 1u);
  EXPECT_LT((back.patches[0].coefficients - set.patches[0].coefficients).norm(), 1e-12);
  EXPECT_LT((back.patches[0].T_ref_patch.matrix() - set.patches[0].T_ref_patch.matrix()).norm(), 1e-9);
  EXPECT_EQ(back.patches[0].points.size(), c.points.size());
  EXPECT_TRUE(back.has_table);
  EXPECT_DOUBLE_EQ(back.table_offset, 0.12);
  EXPECT_DOUBLE_EQ(back.dofs[0], 0.3);

  auto expect_error = [](nlohmann::json bad, const std::string& field) {
    try {
      planning::patch_set_from_json(bad, "p.json");
      ADD_FAILURE() << "no error for " << field;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("p.json"), std::string::npos) << e.what();
    }
  };
  nlohmann::json bad = j;
  bad["patches"][0]["coefficients"].erase("a11");
  expect_error(bad, "patches[0].coefficients.a11");
  bad = j;
  bad["patches"][0]["points"][3] = {1, "x", 2};
  expect_error(bad, "patches[0].points[3][1]");
  bad = j;
  bad["current"]["palm"]["orientation_xyzw"] = {0, 0, 0};
  expect_error(bad, "current.palm.orientation_xyzw");
  bad = j;
  bad["format"] = "mesh";
  expect_error(bad, "format");
  bad = j;
  bad["fit"]["loss"] = "tukey";
  expect_error(bad, "fit.loss");
  // Integer fields: a value outside int or with a fraction is an error, not a cast.
  bad = j;
  bad["fit"]["mesh_cells"] = 1e300;
  expect_error(bad, "fit.mesh_cells");
  bad = j;
  bad["patches"][0]["outliers"] = 0.5;
  expect_error(bad, "patches[0].outliers");
  EXPECT_THROW(planning::load_patch_set("/nonexistent/p.json"), Error);
  // Found by fuzz/fuzz_patches: a number beyond double's range is nlohmann's out_of_range,
  // not a parse_error, and escaped the reader.
  const std::string huge = test::temp_file("planning", "huge.json");
  std::ofstream(huge) << R"({"format": "tactigrasp-patches", "version": 1e999})";
  try {
    planning::load_patch_set(huge);
    ADD_FAILURE() << "no error for 1e999";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(huge + ": not valid JSON"), std::string::npos) << e.what();
  }
}

TEST(Patches, OptionsValidateNameTheField) {
  auto message = [](PatchFitOptions o) {
    try {
      o.validate();
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  PatchFitOptions o;
  o.loss_scale = 0;
  EXPECT_NE(message(o).find("loss_scale"), std::string::npos);
  o = {};
  o.min_points = 5;
  EXPECT_NE(message(o).find("min_points"), std::string::npos);
  o = {};
  o.mesh_cells = 0;
  EXPECT_NE(message(o).find("mesh_cells"), std::string::npos);
  EXPECT_THROW(planning::robust_loss_from_string("l2"), Error);
  EXPECT_EQ(planning::robust_loss_from_string("soft_l1"), RobustLoss::soft_l1);
}
