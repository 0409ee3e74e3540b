#include "tactigrasp/quality/convex_hull.hpp"

#include <cfloat>
#include <climits>
#include <cmath>
#include <functional>
#include <queue>
#include <tuple>

#include "quality/hull_engine.hpp"
#include "tactigrasp/core/error.hpp"
#include "tactigrasp/core/rng.hpp"

namespace tg::quality {

const char* to_string(HullStatus s) {
  switch (s) {
    case HullStatus::ok: return "ok";
    case HullStatus::lower_dimensional: return "lower_dimensional";
    case HullStatus::invalid_input: return "invalid_input";
    case HullStatus::failed: return "failed";
  }
  return "unknown";
}

void HullOptions::validate() const {
  if (!(distance_tolerance >= 0.0) || !std::isfinite(distance_tolerance))
    throw Error("hull options: distance_tolerance must be finite and >= 0");
  if (!(dimension_tolerance >= 0.0) || !(dimension_tolerance < 1.0))
    throw Error("hull options: dimension_tolerance must be in [0, 1)");
  if (max_joggles < 0 || max_joggles > 10)
    throw Error("hull options: max_joggles must be in [0, 10]");
}

namespace {

// The input scaled by an exact power of two so that max |coordinate| is in [1, 2): the
// hull is then immune to overflow and underflow, and results scale back exactly.
struct Prepared {
  std::string problem;
  std::vector<double> data;
  int exponent = 0;
  double max_abs = 0.0;  // of the scaled data
  double tol = 0.0;      // scaled distance tolerance
};

template <int D>
Prepared prepare(const double* p, std::size_t n, const HullOptions& o) {
  Prepared r;
  try {
    o.validate();
  } catch (const Error& e) {
    r.problem = e.what();
    return r;
  }
  if (n == 0) {
    r.problem = "no points";
    return r;
  }
  if (n > static_cast<std::size_t>(INT_MAX / D)) {
    r.problem = "too many points";
    return r;
  }
  double m = 0.0;
  for (std::size_t i = 0; i < D * n; ++i) {
    if (!std::isfinite(p[i])) {
      r.problem = "coordinate " + std::to_string(i % D) + " of point " +
                  std::to_string(i / D) + " is NaN or infinite";
      return r;
    }
    m = std::max(m, std::abs(p[i]));
  }
  r.exponent = m > 0.0 ? std::ilogb(m) : 0;
  r.data.resize(D * n);
  for (std::size_t i = 0; i < D * n; ++i) r.data[i] = std::ldexp(p[i], -r.exponent);
  r.max_abs = std::ldexp(m, -r.exponent);
  r.tol = o.distance_tolerance > 0.0 ? std::ldexp(o.distance_tolerance, -r.exponent)
                                     : 100.0 * D * DBL_EPSILON * r.max_abs;
  return r;
}

// Runs `attempt(points, tol)` on the input, then on joggled copies while it reports a
// numerical failure. Returns the number of joggles used, or -1 if every attempt failed.
template <int D, class Attempt>
int with_joggle(const double* pts, std::size_t n, const HullOptions& o, double max_abs,
                double tol, Attempt&& attempt) {
  if (attempt(pts, tol)) return 0;
  std::vector<double> copy(pts, pts + D * n);
  double scale = 1e-11;
  for (int j = 1; j <= o.max_joggles; ++j, scale *= 100.0) {
    Rng rng(0x9e3779b97f4a7c15ULL + static_cast<std::uint64_t>(j));
    const double amp = scale * max_abs;
    for (std::size_t i = 0; i < copy.size(); ++i) copy[i] = pts[i] + amp * rng.uniform(-1.0, 1.0);
    // The tolerance stays at roundoff level: the joggle's job is to lift near-coplanar
    // points clear of it (as Qhull's QJ).
    if (attempt(copy.data(), tol)) return j;
  }
  return -1;
}

template <int D>
HullFacet<D> export_facet(const typename detail::HullEngine<D>::Facet& f) {
  HullFacet<D> h;
  h.vertices = f.v;
  for (int k = 0; k < D; ++k) h.normal[k] = f.n[k];
  h.offset = f.b;
  return h;
}

// Inserts `apex` through its visible facet `fid` and hands the points that were outside
// the removed facets to the new ones (a point no new facet sees is inside the hull now).
// Returns false on a numerical failure.
template <int D>
bool insert_point(detail::HullEngine<D>& h, int apex, int fid, std::vector<int>& pending) {
  if (!h.insert(apex, fid)) return false;
  const auto& F = h.facets();
  pending.clear();
  for (int v : h.visible())
    for (int i = F[v].head; i >= 0; i = h.next_outside(i))
      if (i != apex) pending.push_back(i);
  h.release_visible();
  h.set_candidates(h.new_facets());
  for (int i : pending) h.assign(i);
  return true;
}

template <int D>
bool quickhull(detail::HullEngine<D>& h, int n) {
  const auto& F = h.facets();
  const std::vector<int> initial = h.alive_facets();
  h.set_candidates(initial);
  for (int i = 0; i < n; ++i)
    if (!h.vertex_flags()[i]) h.assign(i);
  std::vector<int> stack, pending;
  for (int fid : initial)
    if (F[fid].has_outside()) stack.push_back(fid);
  while (!stack.empty()) {
    const int fid = stack.back();
    stack.pop_back();
    if (!F[fid].alive || !F[fid].has_outside()) continue;
    if (!insert_point(h, F[fid].far, fid, pending)) return false;
    for (int nf : h.new_facets())
      if (F[nf].has_outside()) stack.push_back(nf);
  }
  return true;
}

// One engine per thread and dimension, reused across hulls: evaluating many grasps then
// allocates nothing after the first (fresh pages cost as much as the hull on small sets).
// Buffers over kKeepBytes are freed after the run.
constexpr std::size_t kKeepBytes = std::size_t{128} << 20;

template <int D>
detail::HullEngine<D>& workspace() {
  static thread_local detail::HullEngine<D> engine;
  return engine;
}

constexpr double factorial(int d) { return d <= 1 ? 1.0 : d * factorial(d - 1); }

// The frame both searches share: check and scale the input, build the initial simplex,
// report lower-dimensional input, and rerun on joggled copies while `search(h, p, t, why)`
// reports a numerical failure. Scales the common fields of `r` back to input units and
// returns the scaling exponent (or INT_MIN when `r` is final: bad input or failure).
template <int D, class Result, class Search>
int run_search(const double* points, std::size_t n, const HullOptions& options, Result& r,
               Search&& search) {
  const Prepared pre = prepare<D>(points, n, options);
  if (!pre.problem.empty()) {
    r.message = pre.problem;
    return INT_MIN;
  }
  std::string why;
  const int ni = static_cast<int>(n);
  const int joggles = with_joggle<D>(pre.data.data(), n, options, pre.max_abs, pre.tol,
                                     [&](const double* p, double t) {
    detail::HullEngine<D>& h = workspace<D>();
    h.reset(p, ni, t);
    const int dim = h.init(options.dimension_tolerance * pre.max_abs);
    if (dim < 0) {
      why = "degenerate initial simplex";
      return false;
    }
    r.affine_dimension = dim;
    r.tolerance = t;
    if (dim < D) {
      r.status = HullStatus::lower_dimensional;
      r.message = "the points span an affine subspace of dimension " + std::to_string(dim);
      return true;
    }
    return search(h, p, t, why);
  });
  if (workspace<D>().footprint() > kKeepBytes) workspace<D>().release();
  if (joggles < 0) {
    r = Result{};
    r.status = HullStatus::failed;
    r.tolerance = std::ldexp(pre.tol, pre.exponent);
    r.message = "numerical failure after joggling: " + why;
    return INT_MIN;
  }
  r.joggles = joggles;
  r.tolerance = std::ldexp(r.tolerance, pre.exponent);
  r.origin_distance = std::ldexp(r.origin_distance, pre.exponent);
  return pre.exponent;
}

}  // namespace

template <int D>
HullResult<D> convex_hull(const double* points, std::size_t n, const HullOptions& options) {
  HullResult<D> r;
  const int ni = static_cast<int>(n);
  const int e = run_search<D>(points, n, options, r,
                              [&](detail::HullEngine<D>& h, const double*, double, std::string& why) {
    if (!quickhull(h, ni)) {
      why = h.failure();
      return false;
    }
    r.status = HullStatus::ok;
    r.facets.clear();
    r.vertices.clear();
    r.volume = 0.0;
    r.origin_distance = std::numeric_limits<double>::infinity();
    r.facet_count = 0;
    for (int fid = 0; fid < static_cast<int>(h.facets().size()); ++fid) {
      const auto& f = h.facets()[fid];
      if (!f.alive) continue;
      ++r.facet_count;
      r.volume += h.cone_det(fid);
      r.origin_distance = std::min(r.origin_distance, f.b);
      if (options.keep_facets) r.facets.push_back(export_facet<D>(f));
    }
    r.volume /= factorial(D);
    // Inserted points can be buried by later insertions: take vertices from the facets.
    std::vector<char> on(n, 0);
    for (const auto& f : h.facets())
      if (f.alive)
        for (int v : f.v) on[v] = 1;
    for (int i = 0; i < ni; ++i)
      if (on[i]) r.vertices.push_back(i);
    return true;
  });
  if (e == INT_MIN) return r;
  r.volume = std::ldexp(r.volume, D * e);
  for (auto& f : r.facets) f.offset = std::ldexp(f.offset, e);
  return r;
}

template <int D>
NearestFacetResult<D> nearest_facet(const double* points, std::size_t n,
                                    const HullOptions& options) {
  NearestFacetResult<D> r;
  const int ni = static_cast<int>(n);
  const int e = run_search<D>(points, n, options, r,
                              [&](detail::HullEngine<D>& h, const double* p, double t, std::string& why) {
    const auto& F = h.facets();
    using Item = std::tuple<double, int, std::uint32_t>;
    std::priority_queue<Item, std::vector<Item>, std::greater<Item>> heap;
    for (int fid : h.alive_facets()) heap.emplace(F[fid].b, fid, F[fid].gen);
    // Support queries scan every point not yet a vertex: with n <= a few thousand that is
    // cheaper than partitioning the points over the new facets after each insertion.
    std::vector<int> live;
    for (int i = 0; i < ni; ++i)
      if (!h.vertex_flags()[i]) live.push_back(i);
    std::size_t built = heap.size(), inserted = 0;
    while (!heap.empty()) {
      const auto [b, fid, gen] = heap.top();
      heap.pop();
      const auto& f = F[fid];
      if (!f.alive || f.gen != gen) continue;
      // Support query along the facet normal: a point beyond the facet means it is not a
      // hull facet yet.
      int apex = -1;
      std::size_t at = 0;
      double best = f.b + t;
      for (std::size_t q = 0; q < live.size(); ++q) {
        const double* x = p + static_cast<std::ptrdiff_t>(D) * live[q];
        double s = 0.0;
        for (int k = 0; k < D; ++k) s += f.n[k] * x[k];
        if (s > best) {
          best = s;
          apex = live[q];
          at = q;
        }
      }
      if (apex < 0) {
        r.status = HullStatus::ok;
        r.origin_distance = f.b;
        r.facet = export_facet<D>(f);
        r.facets_built = built;
        r.insertions = inserted;
        return true;
      }
      if (!h.insert(apex, fid)) {
        why = h.failure();
        return false;
      }
      h.release_visible();
      live[at] = live.back();
      live.pop_back();
      ++inserted;
      built += h.new_facets().size();
      for (int nf : h.new_facets()) heap.emplace(F[nf].b, nf, F[nf].gen);
    }
    return false;
  });
  if (e == INT_MIN) return r;
  r.facet.offset = std::ldexp(r.facet.offset, e);
  return r;
}

#define TG_INSTANTIATE_HULL(D)                                                          \
  template HullResult<D> convex_hull<D>(const double*, std::size_t, const HullOptions&); \
  template NearestFacetResult<D> nearest_facet<D>(const double*, std::size_t,           \
                                                  const HullOptions&);
TG_INSTANTIATE_HULL(3)
TG_INSTANTIATE_HULL(4)
TG_INSTANTIATE_HULL(5)
TG_INSTANTIATE_HULL(6)
#undef TG_INSTANTIATE_HULL

}  // namespace tg::quality
