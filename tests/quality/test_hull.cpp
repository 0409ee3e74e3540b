// Convex hull and epsilon-only search against analytic polytopes, brute force, and
// CGAL's d-dimensional triangulation.
#include <gtest/gtest.h>

// CGAL's d-dimensional kernel trips GCC's -Warray-bounds inside Eigen (false positive).
#pragma GCC diagnostic ignored "-Warray-bounds"
#include <CGAL/Epick_d.h>
#include <CGAL/Triangulation.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <numeric>
#include <set>
#include <thread>

#include "tactigrasp/core/rng.hpp"
#include "tactigrasp/quality/convex_hull.hpp"
#include "tactigrasp/quality/wrench_set.hpp"

using namespace tg::quality;

namespace {

template <int D>
using Points = Eigen::Matrix<double, D, Eigen::Dynamic>;

template <int D>
Points<D> gaussian(int n, tg::Rng& rng) {
  Points<D> p(D, n);
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < D; ++k) p(k, i) = rng.normal();
  return p;
}

template <int D>
std::set<std::array<int, D>> facet_set(const HullResult<D>& h) {
  std::set<std::array<int, D>> s;
  for (const auto& f : h.facets) s.insert(f.vertices);
  return s;
}

constexpr double factorial(int d) { return d <= 1 ? 1.0 : d * factorial(d - 1); }

// Oracle: CGAL's triangulation of the points. Its infinite full cells are the hull
// facets; the volume is the sum of the finite simplices.
template <int D>
struct CgalHull {
  std::set<std::array<int, D>> facets;
  double volume = 0.0;
  double origin_distance = std::numeric_limits<double>::infinity();  // conditioned facets
  bool all_conditioned = true;
};

template <int D>
CgalHull<D> cgal_hull(const Points<D>& p) {
  using K = CGAL::Epick_d<CGAL::Dimension_tag<D>>;
  using T = CGAL::Triangulation<K>;
  using Point = typename T::Point;
  T t(D);
  std::map<std::array<double, D>, int> index;
  for (int i = 0; i < p.cols(); ++i) {
    std::array<double, D> c;
    for (int k = 0; k < D; ++k) c[k] = p(k, i);
    index.emplace(c, i);
    t.insert(Point(c.begin(), c.end()));
  }
  auto id = [&](const Point& q) {
    std::array<double, D> c;
    for (int k = 0; k < D; ++k) c[k] = q[k];
    return index.at(c);
  };
  CgalHull<D> out;
  for (auto c = t.full_cells_begin(); c != t.full_cells_end(); ++c) {
    if (t.is_infinite(c)) {
      std::array<int, D> f;
      Eigen::Matrix<double, D, D> m;
      int k = 0;
      for (int j = 0; j <= D; ++j) {
        auto v = c->vertex(j);
        if (t.is_infinite(v)) continue;
        f[k] = id(v->point());
        m.col(k) = p.col(f[k]);
        ++k;
      }
      std::sort(f.begin(), f.end());
      out.facets.insert(f);
      // Facet plane through the D vertices: the edge matrix's right singular vector of the
      // smallest singular value (an LU kernel's rank threshold misreads thin facets).
      Eigen::Matrix<double, D, D> e = Eigen::Matrix<double, D, D>::Zero();
      for (int j = 1; j < D; ++j) e.row(j - 1) = (m.col(j) - m.col(0)).transpose();
      const Eigen::Matrix<double, D, 1> nrm =
          Eigen::JacobiSVD<Eigen::Matrix<double, D, D>>(e, Eigen::ComputeFullV).matrixV().col(D - 1);
      double b = nrm.dot(m.col(0));
      const Eigen::Matrix<double, D, 1> centroid = p.rowwise().mean();
      if (nrm.dot(centroid) > b) b = -b;
      // A cell through nearly coplanar points (rounded copies of coplanar ones) is exact
      // for CGAL, but its plane is not computable in doubles: only conditioned facets count.
      const auto sv = Eigen::JacobiSVD<Eigen::Matrix<double, D, D>>(e).singularValues();
      if (!(sv(D - 2) > 1e-8 * sv(0))) {
        out.all_conditioned = false;
        continue;
      }
      out.origin_distance = std::min(out.origin_distance, b);
    } else {
      Eigen::Matrix<double, D, D> m;
      for (int j = 1; j <= D; ++j)
        m.col(j - 1) = Eigen::Map<const Eigen::Matrix<double, D, 1>>(&c->vertex(j)->point()[0]) -
                       Eigen::Map<const Eigen::Matrix<double, D, 1>>(&c->vertex(0)->point()[0]);
      out.volume += std::abs(m.determinant()) / factorial(D);
    }
  }
  return out;
}

// Brute force: every D-subset whose plane has all points on one side is a facet.
template <int D>
CgalHull<D> brute_hull(const Points<D>& p) {
  CgalHull<D> out;
  const int n = static_cast<int>(p.cols());
  const Eigen::Matrix<double, D, 1> centroid = p.rowwise().mean();
  std::vector<int> sel(D);
  std::vector<bool> mask(n, false);
  std::fill(mask.begin(), mask.begin() + D, true);
  do {
    int k = 0;
    for (int i = 0; i < n; ++i)
      if (mask[i]) sel[k++] = i;
    Eigen::Matrix<double, D - 1, D> e;
    for (int j = 1; j < D; ++j) e.row(j - 1) = (p.col(sel[j]) - p.col(sel[0])).transpose();
    Eigen::Matrix<double, D, 1> nrm = e.fullPivLu().kernel().col(0).normalized();
    double b = nrm.dot(p.col(sel[0]));
    if (nrm.dot(centroid) > b) {
      nrm = -nrm;
      b = -b;
    }
    bool support = true;
    for (int i = 0; i < n && support; ++i) support = nrm.dot(p.col(i)) <= b + 1e-12;
    if (support) {
      std::array<int, D> f;
      std::copy(sel.begin(), sel.end(), f.begin());
      out.facets.insert(f);
      // Cone from the centroid over the facet.
      Eigen::Matrix<double, D, D> m;
      for (int j = 0; j < D; ++j) m.col(j) = p.col(sel[j]) - centroid;
      out.volume += std::abs(m.determinant()) / factorial(D);
      out.origin_distance = std::min(out.origin_distance, b);
    }
  } while (std::prev_permutation(mask.begin(), mask.end()));
  return out;
}

template <int D>
Points<D> hypercube() {
  Points<D> p(D, 1 << D);
  for (int i = 0; i < (1 << D); ++i)
    for (int k = 0; k < D; ++k) p(k, i) = (i >> k & 1) ? 1.0 : -1.0;
  return p;
}

double rel(double a, double b) { return std::abs(a - b) / std::max(std::abs(b), 1e-300); }

}  // namespace

TEST(ConvexHull, Hypercube6) {
  const auto r = convex_hull<6>(hypercube<6>());
  ASSERT_EQ(r.status, HullStatus::ok) << r.message;
  EXPECT_EQ(r.affine_dimension, 6);
  EXPECT_NEAR(r.volume, 64.0, 1e-12);
  EXPECT_NEAR(r.origin_distance, 1.0, 1e-14);
  EXPECT_EQ(r.vertices.size(), 64u);
  const auto e = nearest_facet<6>(hypercube<6>());
  ASSERT_EQ(e.status, HullStatus::ok);
  EXPECT_NEAR(e.origin_distance, 1.0, 1e-14);
  EXPECT_NEAR(e.facet.normal.cwiseAbs().maxCoeff(), 1.0, 1e-12);
}

TEST(ConvexHull, HypercubeWithCoplanarDuplicateAndInteriorPoints) {
  tg::Rng rng(7);
  Points<6> base = hypercube<6>();
  Points<6> p(6, 64 + 300);
  p.leftCols(64) = base;
  for (int i = 64; i < p.cols(); ++i) {
    const int kind = i % 3;
    for (int k = 0; k < 6; ++k) p(k, i) = rng.uniform(-1.0, 1.0);
    if (kind == 0) p(rng.below(6), i) = rng.uniform() < 0.5 ? -1.0 : 1.0;  // on a facet
    if (kind == 1) p.col(i) = base.col(static_cast<Eigen::Index>(rng.below(64)));  // duplicate
    if (kind == 2) p.col(i) *= 0.999;  // interior
  }
  const auto r = convex_hull<6>(p);
  ASSERT_EQ(r.status, HullStatus::ok) << r.message;
  EXPECT_NEAR(r.volume, 64.0, 1e-10);
  EXPECT_NEAR(r.origin_distance, 1.0, 1e-12);
  EXPECT_NEAR(nearest_facet<6>(p).origin_distance, 1.0, 1e-12);
}

TEST(ConvexHull, RegularSimplex6) {
  // e_1..e_7 in R^7 lie in the hyperplane sum = 1; express them in an orthonormal basis
  // of that hyperplane centred at their centroid: a regular simplex with edge sqrt(2).
  Eigen::Matrix<double, 7, 7> q = Eigen::Matrix<double, 7, 7>::Identity();
  q.col(0) = Eigen::Matrix<double, 7, 1>::Constant(1.0);
  Eigen::HouseholderQR<Eigen::Matrix<double, 7, 7>> qr(q);
  const Eigen::Matrix<double, 7, 7> Q = qr.householderQ();
  Points<6> p(6, 7);
  for (int i = 0; i < 7; ++i) {
    Eigen::Matrix<double, 7, 1> x = Eigen::Matrix<double, 7, 1>::Unit(i);
    x.array() -= 1.0 / 7.0;
    p.col(i) = (Q.transpose() * x).tail<6>();
  }
  const double d = 6;
  const double edge = std::sqrt(2.0);
  const double volume = std::pow(edge, d) / factorial(6) * std::sqrt((d + 1) / std::pow(2.0, d));
  const double inradius = edge / std::sqrt(2.0 * d * (d + 1));
  const auto r = convex_hull<6>(p);
  ASSERT_EQ(r.status, HullStatus::ok) << r.message;
  EXPECT_EQ(r.facets.size(), 7u);
  EXPECT_LT(rel(r.volume, volume), 1e-12);
  EXPECT_LT(rel(r.origin_distance, inradius), 1e-12);
  EXPECT_LT(rel(nearest_facet<6>(p).origin_distance, inradius), 1e-12);
}

TEST(ConvexHull, CrossPolytope6) {
  Points<6> p(6, 12);
  p.setZero();
  for (int k = 0; k < 6; ++k) {
    p(k, 2 * k) = 1.0;
    p(k, 2 * k + 1) = -1.0;
  }
  const auto r = convex_hull<6>(p);
  ASSERT_EQ(r.status, HullStatus::ok) << r.message;
  EXPECT_EQ(r.facets.size(), 64u);
  EXPECT_LT(rel(r.volume, 64.0 / 720.0), 1e-12);
  EXPECT_LT(rel(r.origin_distance, 1.0 / std::sqrt(6.0)), 1e-12);
  EXPECT_LT(rel(nearest_facet<6>(p).origin_distance, 1.0 / std::sqrt(6.0)), 1e-12);
}

TEST(ConvexHull, RandomSetsMatchCgal6) {
  tg::Rng rng(42);
  for (int n : {8, 10, 16, 30, 60, 100}) {
    for (int rep = 0; rep < 3; ++rep) {
      const Points<6> p = gaussian<6>(n, rng);
      const auto r = convex_hull<6>(p);
      ASSERT_EQ(r.status, HullStatus::ok) << r.message;
      const auto c = cgal_hull<6>(p);
      EXPECT_LT(rel(r.volume, c.volume), 1e-9) << "n = " << n;
      EXPECT_EQ(facet_set<6>(r), c.facets) << "n = " << n;
      EXPECT_EQ(r.facet_count, c.facets.size());
      EXPECT_LT(std::abs(r.origin_distance - c.origin_distance), 1e-9 * std::abs(c.origin_distance) + 1e-13);
    }
  }
}

TEST(ConvexHull, CospherialAndGridSetsMatchCgal3) {
  tg::Rng rng(3);
  Points<3> sphere(3, 500);
  for (int i = 0; i < sphere.cols(); ++i) sphere.col(i) = gaussian<3>(1, rng).col(0).normalized();
  const auto r = convex_hull<3>(sphere);
  ASSERT_EQ(r.status, HullStatus::ok);
  const auto c = cgal_hull<3>(sphere);
  EXPECT_LT(rel(r.volume, c.volume), 1e-9);
  EXPECT_EQ(facet_set<3>(r), c.facets);
  // A 5x5x5 grid: every boundary point is coplanar with many others.
  Points<3> grid(3, 125);
  for (int i = 0; i < 125; ++i) grid.col(i) << i % 5, (i / 5) % 5, i / 25;
  const auto g = convex_hull<3>(grid);
  ASSERT_EQ(g.status, HullStatus::ok);
  EXPECT_NEAR(g.volume, 64.0, 1e-12);
  EXPECT_EQ(g.vertices.size(), 8u);  // coplanar boundary points are absorbed
}

TEST(ConvexHull, TinySetsMatchBruteForce) {
  tg::Rng rng(11);
  for (int rep = 0; rep < 20; ++rep) {
    const Points<6> p = gaussian<6>(7 + rep % 5, rng);
    const auto r = convex_hull<6>(p);
    const auto b = brute_hull<6>(p);
    ASSERT_EQ(r.status, HullStatus::ok);
    EXPECT_EQ(facet_set<6>(r), b.facets);
    EXPECT_LT(rel(r.volume, b.volume), 1e-9);
    EXPECT_LT(std::abs(r.origin_distance - b.origin_distance), 1e-12);
  }
  for (int rep = 0; rep < 20; ++rep) {
    const Points<3> p = gaussian<3>(5 + rep, rng);
    const auto r = convex_hull<3>(p);
    const auto b = brute_hull<3>(p);
    ASSERT_EQ(r.status, HullStatus::ok);
    EXPECT_EQ(facet_set<3>(r), b.facets);
    EXPECT_LT(rel(r.volume, b.volume), 1e-9);
  }
}

TEST(ConvexHull, LowerDimensionalInputs) {
  tg::Rng rng(5);
  // Random points in a 4-D affine subspace of R^6.
  Eigen::Matrix<double, 6, 4> basis = Eigen::Matrix<double, 6, 4>::Random();
  Points<6> flat = basis * gaussian<4>(50, rng);
  flat.colwise() += Eigen::Matrix<double, 6, 1>::Constant(0.3);
  for (const auto& [pts, dim] : std::vector<std::pair<Points<6>, int>>{
           {flat, 4},
           {Points<6>::Constant(6, 10, 2.5), 0},
           {Points<6>::Zero(6, 3), 0},
           {gaussian<6>(3, rng), 2},
           {gaussian<6>(6, rng), 5},
       }) {
    const auto r = convex_hull<6>(pts);
    EXPECT_EQ(r.status, HullStatus::lower_dimensional);
    EXPECT_EQ(r.affine_dimension, dim);
    EXPECT_EQ(r.volume, 0.0);
    EXPECT_EQ(r.origin_distance, 0.0);
    const auto e = nearest_facet<6>(pts);
    EXPECT_EQ(e.status, HullStatus::lower_dimensional);
    EXPECT_EQ(e.affine_dimension, dim);
  }
}

TEST(ConvexHull, InvalidInputs) {
  Points<6> p = hypercube<6>();
  EXPECT_EQ(convex_hull<6>(Points<6>(6, 0)).status, HullStatus::invalid_input);
  p(3, 17) = std::numeric_limits<double>::quiet_NaN();
  const auto r = convex_hull<6>(p);
  EXPECT_EQ(r.status, HullStatus::invalid_input);
  EXPECT_NE(r.message.find("point 17"), std::string::npos) << r.message;
  p(3, 17) = std::numeric_limits<double>::infinity();
  EXPECT_EQ(nearest_facet<6>(p).status, HullStatus::invalid_input);
  HullOptions bad;
  bad.distance_tolerance = -1.0;
  EXPECT_EQ(convex_hull<6>(hypercube<6>(), bad).status, HullStatus::invalid_input);
}

TEST(ConvexHull, ExtremeMagnitudesScaleExactly) {
  for (double s : {1e-200, 1e-20, 3.7, 1e20, 1e200}) {
    const Points<6> p = hypercube<6>() * s;
    const auto r = convex_hull<6>(p);
    ASSERT_EQ(r.status, HullStatus::ok) << s;
    EXPECT_LT(rel(r.origin_distance, s), 1e-13);
    const double v = 64.0 * std::pow(s, 6);
    if (std::isfinite(v) && v > 0.0) {
      EXPECT_LT(rel(r.volume, v), 1e-12);
    } else {
      EXPECT_FALSE(std::isnan(r.volume));
    }
  }
}

TEST(ConvexHull, PermutationInvarianceAndScaling) {
  tg::Rng rng(9);
  const Points<6> p = gaussian<6>(60, rng);
  const auto r = convex_hull<6>(p);
  std::vector<int> perm(60);
  std::iota(perm.begin(), perm.end(), 0);
  for (int i = 59; i > 0; --i) std::swap(perm[i], perm[rng.below(i + 1)]);
  Points<6> q(6, 60);
  for (int i = 0; i < 60; ++i) q.col(i) = p.col(perm[i]);
  const auto rq = convex_hull<6>(q);
  EXPECT_LT(rel(rq.volume, r.volume), 1e-12);
  EXPECT_LT(rel(rq.origin_distance, r.origin_distance), 1e-12);
  std::set<std::array<int, 6>> mapped;
  for (const auto& f : rq.facets) {
    std::array<int, 6> g;
    for (int k = 0; k < 6; ++k) g[k] = perm[f.vertices[k]];
    std::sort(g.begin(), g.end());
    mapped.insert(g);
  }
  EXPECT_EQ(mapped, facet_set<6>(r));
  const double s = 1.7;
  const auto rs = convex_hull<6>(Points<6>(p * s));
  EXPECT_LT(rel(rs.volume, r.volume * std::pow(s, 6)), 1e-12);
  EXPECT_LT(rel(rs.origin_distance, r.origin_distance * s), 1e-12);
}

TEST(NearestFacet, EqualsFullHullOnRandomSets) {
  tg::Rng rng(1234);
  int outside = 0;
  for (int rep = 0; rep < 1500; ++rep) {
    const int n = 8 + static_cast<int>(rng.below(60));
    Points<6> p = gaussian<6>(n, rng);
    p.colwise() += gaussian<6>(1, rng).col(0) * rng.uniform(0.0, 1.2);  // some miss the origin
    const auto full = convex_hull<6>(p);
    const auto e = nearest_facet<6>(p);
    ASSERT_EQ(full.status, HullStatus::ok);
    ASSERT_EQ(e.status, HullStatus::ok);
    if (full.origin_distance > full.tolerance) {
      EXPECT_LT(rel(e.origin_distance, full.origin_distance), 1e-9) << "rep " << rep;
    } else {
      ++outside;
      EXPECT_LE(e.origin_distance, e.tolerance) << "rep " << rep;
    }
  }
  EXPECT_GT(outside, 100);
  EXPECT_LT(outside, 1400);
}

TEST(NearestFacet, EqualsFullHullIn3D) {
  tg::Rng rng(77);
  for (int rep = 0; rep < 500; ++rep) {
    const Points<3> p = gaussian<3>(4 + static_cast<int>(rng.below(200)), rng);
    const auto full = convex_hull<3>(p);
    const auto e = nearest_facet<3>(p);
    ASSERT_EQ(full.status, HullStatus::ok);
    if (full.origin_distance > full.tolerance)
      EXPECT_LT(rel(e.origin_distance, full.origin_distance), 1e-9);
    else
      EXPECT_LE(e.origin_distance, e.tolerance);
  }
}

// Friction-cone sets from contacts on box faces: contacts on one face share their force
// set, so the wrenches are full of exact coplanarities.
TEST(ConvexHull, DegenerateBoxFrictionConeSetsMatchCgal) {
  const Eigen::Vector3d half(0.05, 0.03, 0.02);
  for (int contacts : {25, 50}) {
    std::vector<Contact> cs;
    for (int i = 0; i < contacts; ++i) {
      const double z = 1.0 - (2.0 * i + 1.0) / contacts;
      const double phi = i * std::numbers::pi * (3.0 - std::sqrt(5.0));
      const Eigen::Vector3d d(std::sqrt(1 - z * z) * std::cos(phi),
                              std::sqrt(1 - z * z) * std::sin(phi), z);
      Eigen::Index k;
      d.cwiseQuotient(half).cwiseAbs().maxCoeff(&k);
      Contact c;
      c.position = d * (half[k] / std::abs(d[k]));
      c.normal = Eigen::Vector3d::Unit(k) * (d[k] > 0 ? 1.0 : -1.0);
      cs.push_back(c);
    }
    WrenchOptions o;
    o.torque_scale = half.norm();
    const WrenchSet w = build_wrench_set(cs, o).wrenches;
    const auto r = convex_hull<6>(w);
    ASSERT_EQ(r.status, HullStatus::ok) << r.message;
    const auto c = cgal_hull<6>(w);
    EXPECT_LT(rel(r.volume, c.volume), r.joggles == 0 ? 1e-9 : 1e-8) << contacts;
    const auto e = nearest_facet<6>(w);
    ASSERT_EQ(e.status, HullStatus::ok);
    EXPECT_LT(rel(e.origin_distance, r.origin_distance), r.joggles == 0 ? 1e-9 : 1e-8);
  }
}

namespace {

enum class Kind { sphere, box, ellipsoid, cloud };

// The benchmark's set kinds at random: friction-cone wrenches (8 edges, mu = 1) of
// contacts at random directions on a sphere about its centre (all wrenches cospherical),
// a box (exact coplanarities) and an ellipsoid, and Gaussian clouds.
Points<6> kind_set(Kind kind, int contacts, tg::Rng& rng) {
  if (kind == Kind::cloud) return gaussian<6>(8 * contacts, rng);
  const Eigen::Vector3d half(0.05, 0.03, 0.02);
  std::vector<Contact> cs;
  for (int i = 0; i < contacts; ++i) {
    const Eigen::Vector3d d =
        Eigen::Vector3d(rng.normal(), rng.normal(), rng.normal()).normalized();
    Contact c;
    if (kind == Kind::sphere) {
      c.position = 0.04 * d;
      c.normal = d;
    } else if (kind == Kind::ellipsoid) {
      c.position = d.cwiseProduct(half);
      c.normal = d.cwiseQuotient(half).normalized();
    } else {
      Eigen::Index k;
      d.cwiseQuotient(half).cwiseAbs().maxCoeff(&k);
      c.position = d * (half[k] / std::abs(d[k]));
      c.normal = Eigen::Vector3d::Unit(k) * (d[k] > 0 ? 1.0 : -1.0);
    }
    cs.push_back(c);
  }
  WrenchOptions o;
  o.torque_scale = kind == Kind::sphere ? 0.04 : half.norm();
  return build_wrench_set(cs, o).wrenches;
}

}  // namespace

// The epsilon-only search against the full hull and CGAL on every benchmark kind, plain
// and made degenerate: duplicated wrenches, and the set shifted so that the origin is
// near or beyond the boundary (no force closure).
TEST(NearestFacet, MatchesFullHullAndCgalOnEveryBenchmarkKind) {
  tg::Rng rng(31);
  int closure = 0, open = 0;
  for (Kind kind : {Kind::sphere, Kind::box, Kind::ellipsoid, Kind::cloud}) {
    for (int rep = 0; rep < 24; ++rep) {
      Points<6> p = kind_set(kind, 3 + static_cast<int>(rng.below(10)), rng);
      if (rep % 3 == 1) {  // duplicates
        Points<6> q(6, p.cols() + p.cols() / 2);
        q << p, p.leftCols(p.cols() / 2);
        p = q;
      } else if (rep % 3 == 2) {  // the origin moved towards (or past) the boundary
        p.colwise() -= p.col(0) * rng.uniform(0.3, 1.5);
      }
      const auto full = convex_hull<6>(p);
      const auto e = nearest_facet<6>(p);
      ASSERT_EQ(full.status, e.status) << full.message << " / " << e.message;
      if (full.status != HullStatus::ok) continue;
      const auto c = cgal_hull<6>(p);
      const double tol = full.joggles == 0 && e.joggles == 0 ? 1e-9 : 1e-7;
      if (full.origin_distance > full.tolerance) {
        ++closure;
        EXPECT_LT(rel(e.origin_distance, full.origin_distance), tol) << int(kind) << " " << rep;
        if (c.all_conditioned)
          EXPECT_LT(rel(e.origin_distance, c.origin_distance), tol) << int(kind) << " " << rep;
        else  // every conditioned CGAL facet still bounds epsilon from above
          EXPECT_LE(e.origin_distance, c.origin_distance * (1 + tol)) << int(kind) << " " << rep;
        // The facet found supports every point (epsilon <= its offset), and the support
        // function is >= epsilon in every direction (the ball of radius epsilon is inside).
        auto support = [&](const Eigen::Matrix<double, 6, 1>& u) {
          double h = -std::numeric_limits<double>::infinity();
          for (int i = 0; i < p.cols(); ++i) h = std::max(h, u.dot(p.col(i)));
          return h;
        };
        EXPECT_LE(support(e.facet.normal), e.facet.offset + 10 * e.tolerance);
        for (int k = 0; k < 200; ++k) {
          const Eigen::Matrix<double, 6, 1> u = gaussian<6>(1, rng).col(0).normalized();
          EXPECT_GE(support(u), e.origin_distance - 10 * e.tolerance);
        }
      } else {
        ++open;
        EXPECT_LE(e.origin_distance, e.tolerance) << int(kind) << " " << rep;
      }
    }
  }
  EXPECT_GT(closure, 40);
  EXPECT_GT(open, 8);
}

// The engine is reused between calls on one thread (its buffers are kept): a hull must not
// depend on what was computed before it, nor on another thread computing at the same time.
TEST(ConvexHull, ReusedEngineGivesIdenticalResults) {
  tg::Rng rng(5);
  const Points<6> a = kind_set(Kind::sphere, 12, rng);
  const Points<6> b = gaussian<6>(400, rng);
  const auto a1 = convex_hull<6>(a);
  const auto e1 = nearest_facet<6>(a);
  const auto b1 = convex_hull<6>(b);
  ASSERT_EQ(a1.status, HullStatus::ok);
  ASSERT_EQ(b1.status, HullStatus::ok);
  const auto a2 = convex_hull<6>(a);
  const auto e2 = nearest_facet<6>(a);
  EXPECT_EQ(a2.volume, a1.volume);
  EXPECT_EQ(a2.origin_distance, a1.origin_distance);
  EXPECT_EQ(facet_set<6>(a2), facet_set<6>(a1));
  EXPECT_EQ(e2.origin_distance, e1.origin_distance);
  EXPECT_EQ(e2.facet.vertices, e1.facet.vertices);
  HullResult<6> t1, t2;
  std::thread other([&] { t2 = convex_hull<6>(b); });
  t1 = convex_hull<6>(a);
  other.join();
  EXPECT_EQ(t1.volume, a1.volume);
  EXPECT_EQ(t2.volume, b1.volume);
  EXPECT_EQ(facet_set<6>(t2), facet_set<6>(b1));
}
