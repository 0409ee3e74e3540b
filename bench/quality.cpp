// Grasp-quality benchmarks: the in-house hull (full epsilon + volume, and epsilon only)
// against Qhull (libqhull_r, "Qt", the same epsilon and volume; a bench-only baseline the
// library never links) and CGAL's d-dimensional triangulation, on the same wrench sets.
//
// Sets: friction-cone wrench sets of 24..800 wrenches (8-edge point contacts, mu = 1,
// torques about the centre over rho) from contacts spread over a sphere, a box and an
// ellipsoid, and Gaussian random clouds of the same sizes.
//   bench_quality --benchmark_filter='/96$'        one size, every method
//   bench_quality --benchmark_filter='Sphere'     one shape
#include <benchmark/benchmark.h>

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Warray-bounds"
#include <CGAL/Epick_d.h>
#include <CGAL/Triangulation.h>
#pragma GCC diagnostic pop

extern "C" {
#include <libqhull_r/qhull_ra.h>
}

#include <cmath>
#include <cstdio>
#include <map>
#include <numbers>
#include <stdexcept>

#include "tactigrasp/core/rng.hpp"
#include "tactigrasp/quality/quality.hpp"

namespace {

using namespace tg::quality;
using tg::Vec3;

enum Shape { sphere, box, ellipsoid, cloud };

// Contacts at Fibonacci-spiral directions (deterministic, spread over the body).
WrenchSet make_set(Shape shape, int wrenches) {
  if (shape == cloud) {
    tg::Rng rng(static_cast<std::uint64_t>(wrenches));
    WrenchSet w(6, wrenches);
    for (int i = 0; i < wrenches; ++i)
      for (int k = 0; k < 6; ++k) w(k, i) = rng.normal();
    return w;
  }
  const int contacts = wrenches / 8;
  const Vec3 half(0.05, 0.03, 0.02);  // box half-extents / ellipsoid semi-axes (m)
  std::vector<Contact> cs;
  std::vector<Vec3> extremes;
  for (int i = 0; i < contacts; ++i) {
    const double z = 1.0 - (2.0 * i + 1.0) / contacts;
    const double phi = i * std::numbers::pi * (3.0 - std::sqrt(5.0));
    const Vec3 d(std::sqrt(1 - z * z) * std::cos(phi), std::sqrt(1 - z * z) * std::sin(phi), z);
    Contact c;
    c.mu = 1.0;
    if (shape == sphere) {
      c.normal = d;
      c.position = 0.04 * d;
    } else if (shape == ellipsoid) {
      c.position = d.cwiseProduct(half);
      c.normal = d.cwiseQuotient(half).normalized();
    } else {  // box: the ray d hits the face of largest |d_k| / half_k
      Eigen::Index k;
      d.cwiseQuotient(half).cwiseAbs().maxCoeff(&k);
      c.position = d * (half[k] / std::abs(d[k]));
      c.normal = Vec3::Unit(k) * (d[k] > 0 ? 1.0 : -1.0);
    }
    cs.push_back(c);
  }
  WrenchOptions o;
  o.torque_scale = shape == sphere ? 0.04 : half.norm();
  WrenchSetResult r = build_wrench_set(cs, o);
  if (r.status != WrenchStatus::ok) throw std::runtime_error(r.message);
  return r.wrenches;
}

const WrenchSet& cached(Shape shape, int n) {
  static std::map<std::pair<int, int>, WrenchSet> sets;  // bench-local cache
  auto it = sets.find({shape, n});
  if (it == sets.end()) it = sets.emplace(std::make_pair(int(shape), n), make_set(shape, n)).first;
  return it->second;
}

struct Figures {
  double epsilon = 0.0, volume = 0.0;
  std::size_t facets = 0;
};

Figures run_qhull(const WrenchSet& w) {
  qhT qh_qh;
  qhT* qh = &qh_qh;
  QHULL_LIB_CHECK
  qh_zero(qh, stderr);
  char options[] = "qhull Qt";
  std::vector<coordT> pts(w.data(), w.data() + w.size());
  Figures f;
  const int exitcode = qh_new_qhull(qh, 6, static_cast<int>(w.cols()), pts.data(), False,
                                    options, nullptr, stderr);
  if (exitcode == 0) {
    facetT* facet;
    double eps = std::numeric_limits<double>::infinity();
    FORALLfacets {
      eps = std::min(eps, -facet->offset);  // qhull: normal . x + offset = 0, outward
      ++f.facets;
    }
    qh_getarea(qh, qh->facet_list);
    f.epsilon = eps > 0 ? eps : 0.0;
    f.volume = qh->totvol;
  }
  qh_freeqhull(qh, !qh_ALL);
  int curlong, totlong;
  qh_memfreeshort(qh, &curlong, &totlong);
  return f;
}

Figures run_cgal(const WrenchSet& w) {
  using K = CGAL::Epick_d<CGAL::Dimension_tag<6>>;
  using T = CGAL::Triangulation<K>;
  T t(6);
  std::vector<T::Point> pts;
  for (Eigen::Index i = 0; i < w.cols(); ++i) pts.emplace_back(w.col(i).data(), w.col(i).data() + 6);
  t.insert(pts.begin(), pts.end());
  Figures f;
  for (auto c = t.full_cells_begin(); c != t.full_cells_end(); ++c) {
    if (t.is_infinite(c)) {
      ++f.facets;
      continue;
    }
    Eigen::Matrix<double, 6, 6> m;
    for (int j = 1; j <= 6; ++j)
      for (int k = 0; k < 6; ++k) m(k, j - 1) = c->vertex(j)->point()[k] - c->vertex(0)->point()[k];
    f.volume += std::abs(m.determinant()) / 720.0;
  }
  return f;
}

void report(benchmark::State& state, const Figures& f) {
  state.counters["epsilon"] = f.epsilon;
  state.counters["volume"] = f.volume;
  state.counters["facets"] = static_cast<double>(f.facets);
}

void BM_tactigrasp_full(benchmark::State& state, Shape shape) {
  const WrenchSet& w = cached(shape, static_cast<int>(state.range(0)));
  QualityResult r;
  for (auto _ : state) benchmark::DoNotOptimize(r = evaluate(w));
  report(state, {r.epsilon, r.volume, r.facets});
}

void BM_tactigrasp_epsilon_only(benchmark::State& state, Shape shape) {
  const WrenchSet& w = cached(shape, static_cast<int>(state.range(0)));
  QualityOptions o;
  o.epsilon_only = true;
  QualityResult r;
  for (auto _ : state) benchmark::DoNotOptimize(r = evaluate(w, o));
  report(state, {r.epsilon, 0.0, r.facets});
}

void BM_qhull_Qt(benchmark::State& state, Shape shape) {
  const WrenchSet& w = cached(shape, static_cast<int>(state.range(0)));
  Figures f;
  for (auto _ : state) benchmark::DoNotOptimize(f = run_qhull(w));
  report(state, f);
}

void BM_cgal_triangulation(benchmark::State& state, Shape shape) {
  const WrenchSet& w = cached(shape, static_cast<int>(state.range(0)));
  Figures f;
  for (auto _ : state) benchmark::DoNotOptimize(f = run_cgal(w));
  report(state, f);
}

void sizes(benchmark::internal::Benchmark* b) {
  for (int n : {24, 48, 96, 200, 400, 800}) b->Arg(n);
  b->Unit(benchmark::kMillisecond);
}

#define TG_QUALITY_BENCH(shape)                                                        \
  BENCHMARK_CAPTURE(BM_tactigrasp_full, shape, shape)->Apply(sizes);                   \
  BENCHMARK_CAPTURE(BM_tactigrasp_epsilon_only, shape, shape)->Apply(sizes);           \
  BENCHMARK_CAPTURE(BM_qhull_Qt, shape, shape)->Apply(sizes);                          \
  BENCHMARK_CAPTURE(BM_cgal_triangulation, shape, shape)->Apply(sizes);

TG_QUALITY_BENCH(sphere)
TG_QUALITY_BENCH(box)
TG_QUALITY_BENCH(ellipsoid)
TG_QUALITY_BENCH(cloud)

}  // namespace

BENCHMARK_MAIN();
