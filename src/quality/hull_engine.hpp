#pragma once
// Incremental simplicial convex hull in D dimensions, shared by the full Quickhull
// (Barber, Dobkin & Huhdanpaa 1996) and the expanding-polytope epsilon search.
//
// Robustness scheme: a point counts as beyond a facet only when it is more than `tol`
// above it, so duplicate, near-duplicate and coplanar points are absorbed consistently
// and exactly coplanar facets come out triangulated (as Qhull's "Qt"). Hyperplanes come
// from elimination, or for new facets from the two normals at their horizon ridge when
// that is exact to roundoff, and are oriented by an interior point (the centroid of the
// initial simplex) that stays strictly inside for the whole run. Every topological
// invariant of an insertion (a hole in the visible region, a sub-ridge not shared by
// exactly two new facets, a degenerate new facet) is checked; on violation the insertion
// reports failure and the caller restarts on joggled input.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <queue>
#include <vector>

namespace tg::quality::detail {

template <int D>
class HullEngine {
  static_assert(D >= 3, "the engine links sub-ridges of D-2 >= 1 vertices");

 public:
  struct Facet {
    std::array<double, D> n{};
    double b = 0.0;           // outward unit normal n, plane n.x = b
    std::array<int, D> v{};   // vertex point indices, ascending
    std::array<int, D> nb{};  // nb[i]: facet across the ridge without v[i]
    std::uint32_t gen = 0;
    bool alive = false;
    int far = -1;             // farthest outside point (Quickhull mode)
    double far_d = 0.0;
    int head = -1, tail = -1;  // outside points, a list threaded through next_
    bool has_outside() const { return head >= 0; }
  };

  /// Starts a new hull on `pts` (n points of D contiguous doubles, which must outlive the
  /// run). The buffers keep their capacity, so an engine reused for many hulls allocates
  /// (and page-faults) only while it grows.
  void reset(const double* pts, int n, double tol) {
    p_ = pts;
    n_ = n;
    tol_ = tol;
    double m = 0.0;
    for (int i = 0; i < D * n; ++i) m = std::max(m, std::abs(pts[i]));
    residual_ = kResidual * m;
    f_.clear();
    marks_.clear();
    free_.clear();
    visible_.clear();
    new_.clear();
    vertex_.assign(static_cast<std::size_t>(n), 0);
    next_.assign(static_cast<std::size_t>(n), -1);
    stamp_ = hstamp_ = 0;
    failure_ = "";
  }

  /// Bytes held by the buffers that grow with the hull's facet count.
  std::size_t footprint() const {
    return f_.capacity() * sizeof(Facet) + marks_.capacity() * sizeof(Marks) +
           packed_.capacity() * sizeof(Packed) + links_.capacity() * sizeof(Link) +
           cands_.capacity() * sizeof(Candidate) + table_.capacity() * sizeof(int);
  }

  /// Frees every buffer (an engine kept for reuse holds at most what one hull needs).
  void release() { *this = HullEngine(); }

  double tol() const { return tol_; }
  const std::vector<Facet>& facets() const { return f_; }
  const double* point(int i) const { return p_ + static_cast<std::ptrdiff_t>(D) * i; }

  double dist(const Facet& f, int i) const {
    const double* x = point(i);
    double s = -f.b;
    for (int k = 0; k < D; ++k) s += f.n[k] * x[k];
    return s;
  }

  /// Picks a large initial simplex greedily (each vertex farthest from the affine hull
  /// of the previous ones). Returns the affine dimension found (D when full), treating
  /// residuals <= dim_tol as zero. When D, builds the simplex's D+1 facets.
  int init(double dim_tol) {
    std::array<int, D + 1> s{};
    double best = -1.0;
    for (int k = 0; k < D; ++k) {
      int lo = 0, hi = 0;
      for (int i = 1; i < n_; ++i) {
        if (point(i)[k] < point(lo)[k]) lo = i;
        if (point(i)[k] > point(hi)[k]) hi = i;
      }
      if (point(hi)[k] - point(lo)[k] > best) {
        best = point(hi)[k] - point(lo)[k];
        s[0] = lo;
        s[1] = hi;
      }
    }
    std::array<std::array<double, D>, D> basis{};
    auto residual = [&](int i, int m, std::array<double, D>& r) {
      for (int k = 0; k < D; ++k) r[k] = point(i)[k] - point(s[0])[k];
      for (int pass = 0; pass < 2; ++pass) {  // twice: Gram-Schmidt loses orthogonality
        for (int j = 0; j < m; ++j) {
          double d = 0.0;
          for (int k = 0; k < D; ++k) d += r[k] * basis[j][k];
          for (int k = 0; k < D; ++k) r[k] -= d * basis[j][k];
        }
      }
      double nn = 0.0;
      for (int k = 0; k < D; ++k) nn += r[k] * r[k];
      return std::sqrt(nn);
    };
    for (int m = 0; m < D; ++m) {
      std::array<double, D> r{};
      int arg = -1;
      double far = -1.0;
      for (int i = 0; i < n_; ++i) {
        const double d = residual(i, m, r);
        if (d > far) {
          far = d;
          arg = i;
        }
      }
      if (!(far > dim_tol)) return m;
      residual(arg, m, r);
      for (int k = 0; k < D; ++k) basis[m][k] = r[k] / far;
      s[m + 1] = arg;
    }
    for (int k = 0; k < D; ++k) {
      centre_[k] = 0.0;
      for (int j = 0; j <= D; ++j) centre_[k] += point(s[j])[k];
      centre_[k] /= (D + 1);
    }
    std::array<int, D + 1> order = s;
    std::sort(order.begin(), order.end());
    // Facet i omits order[i]; its ridge without order[j] is shared with facet j.
    for (int i = 0; i <= D; ++i) {
      std::array<int, D> v{}, nb{};
      for (int j = 0, c = 0; j <= D; ++j) {
        if (j == i) continue;
        v[c] = order[j];
        nb[c] = j;
        ++c;
      }
      const int id = alloc();
      f_[id].v = v;
      f_[id].nb = nb;
      if (!plane(f_[id])) return -1;
    }
    for (int j = 0; j <= D; ++j) is_vertex_(order[j]);
    return D;
  }

  /// Inserts point `apex` that lies beyond facet `seed`. Returns false on a topological
  /// inconsistency (the hull is then unusable). New facet ids are in new_facets().
  bool insert(int apex, int seed) {
    ++stamp_;
    visible_.clear();
    visible_.push_back(seed);
    marks_[seed].visible = stamp_;
    apex_dist(seed, apex);
    for (std::size_t q = 0; q < visible_.size(); ++q) {
      const Facet& f = f_[visible_[q]];
      for (int i = 0; i < D; ++i) {
        Marks& m = marks_[f.nb[i]];
        if (m.tested == stamp_) continue;
        if (apex_dist(f.nb[i], apex) > tol_) {
          m.visible = stamp_;
          visible_.push_back(f.nb[i]);
        }
      }
    }
    new_.clear();
    links_.clear();
    // New facets on the horizon ridges. A non-visible facet enclosed by visible ones means
    // the apex is coplanar with it within roundoff: it joins the visible region (if the
    // apex is at most kCoplanar * tol below it) and the horizon is rebuilt.
    for (int grown = 0;; ++grown) {
      ++hstamp_;
      cands_.clear();
      int grow = -1;
      for (std::size_t q = 0; q < visible_.size() && grow < 0; ++q) {
        const int fid = visible_[q];
        for (int i = 0; i < D; ++i) {
          const int gid = f_[fid].nb[i];
          if (marks_[gid].visible == stamp_) continue;
          Candidate& cand = cands_.emplace_back();
          cand.from = fid;
          cand.across = gid;
          // Horizon ridge: f's vertices without v[i], plus the apex, sorted.
          int c = 0;
          cand.apex_slot = -1;
          for (int k = 0; k < D; ++k) {
            if (k == i) continue;
            const int w = f_[fid].v[k];
            if (cand.apex_slot < 0 && apex < w) {
              cand.apex_slot = c;
              cand.f.v[c++] = apex;
            }
            cand.f.v[c++] = w;
          }
          if (cand.apex_slot < 0) {
            cand.apex_slot = c;
            cand.f.v[c++] = apex;
          }
          if (!rotated_plane(cand.f, fid, gid, apex) && !plane(cand.f))
            return fail("degenerate new facet");
          if (++horizon_count(gid) == D) {
            grow = gid;
            break;
          }
        }
      }
      if (grow < 0) break;
      if (grown >= kMaxGrow || !(apex_dist(grow, apex) > -kCoplanar * tol_))
        return fail("a degenerate horizon");
      marks_[grow].visible = stamp_;
      marks_[grow].tested = stamp_;
      visible_.push_back(grow);
    }
    for (const Candidate& cand : cands_) {
      const int nid = alloc();
      Facet& nf = f_[nid];
      nf.v = cand.f.v;
      nf.n = cand.f.n;
      nf.b = cand.f.b;
      nf.nb[cand.apex_slot] = cand.across;
      Facet& g = f_[cand.across];
      int back = -1;
      for (int k = 0; k < D; ++k) {
        if (g.nb[k] == cand.from) {
          if (back >= 0) return fail("facets adjacent twice");
          back = k;
        }
      }
      if (back < 0) return fail("broken adjacency");
      g.nb[back] = nid;
      new_.push_back(nid);
      // Sub-ridge t is the horizon ridge (nf.v without the apex, ascending) without its
      // vertex t; consecutive keys differ in one entry.
      std::array<int, D - 1> ridge;
      for (int j = 0, m = 0; j < D; ++j)
        if (j != cand.apex_slot) ridge[m++] = nf.v[j];
      Link l;
      l.facet = nid;
      for (int k = 0; k < D - 2; ++k) l.key[k] = ridge[k + 1];
      for (int t = 0; t < D - 1; ++t) {
        if (t > 0) l.key[t - 1] = ridge[t - 1];
        l.slot = t < cand.apex_slot ? t : t + 1;
        links_.push_back(l);
      }
    }
    // Pair up the new facets across their sub-ridges (hash on the D-2 vertex ids); each
    // sub-ridge must be shared by exactly two new facets.
    std::size_t cap = 16;
    while (cap < 2 * links_.size()) cap <<= 1;
    table_.assign(cap, -1);
    std::size_t matched = 0;
    for (int q = 0; q < static_cast<int>(links_.size()); ++q) {
      std::uint64_t hsh = 0x9e3779b97f4a7c15ULL;
      for (int k : links_[q].key) hsh = (hsh ^ static_cast<std::uint64_t>(k)) * 0xff51afd7ed558ccdULL;
      std::size_t at = (hsh ^ (hsh >> 29)) & (cap - 1);
      for (;; at = (at + 1) & (cap - 1)) {
        const int e = table_[at];
        if (e < 0) {
          table_[at] = q;
          break;
        }
        Link& o = links_[e];
        if (!same_key(o.key, links_[q].key)) continue;
        if (o.slot < 0) return fail("a sub-ridge shared by three new facets");
        f_[o.facet].nb[o.slot] = links_[q].facet;
        f_[links_[q].facet].nb[links_[q].slot] = o.facet;
        o.slot = -1;
        ++matched;
        break;
      }
    }
    if (2 * matched != links_.size()) return fail("an unmatched sub-ridge");
    is_vertex_(apex);
    return true;
  }

  /// Frees the facets made invisible by the last insert().
  void release_visible() {
    for (int fid : visible_) {
      Facet& f = f_[fid];
      f.alive = false;
      ++f.gen;
      f.head = f.tail = -1;
      f.far = -1;
      free_.push_back(fid);
    }
  }

  /// Why the last failing insert() or init() failed.
  const char* failure() const { return failure_; }

  const std::vector<int>& visible() const { return visible_; }
  const std::vector<int>& new_facets() const { return new_; }
  const std::vector<char>& vertex_flags() const { return vertex_; }
  const std::array<double, D>& centre() const { return centre_; }

  /// Makes `ids` the facets that assign() tries, in this order. Their planes are packed
  /// contiguously: assign() is the hot loop of Quickhull.
  void set_candidates(const std::vector<int>& ids) {
    packed_.resize(ids.size());
    for (std::size_t q = 0; q < ids.size(); ++q) {
      const Facet& f = f_[ids[q]];
      for (int k = 0; k < D; ++k) packed_[q].n[k] = f.n[k];
      packed_[q].b = f.b;
      packed_[q].id = ids[q];
    }
  }

  /// Appends point i to the outside list of the first candidate facet it lies beyond (none:
  /// the point is inside).
  void assign(int i) {
    const double* x = point(i);
    for (const Packed& c : packed_) {
      double d = -c.b;  // as dist()
      for (int k = 0; k < D; ++k) d += c.n[k] * x[k];
      if (d > tol_) {
        Facet& f = f_[c.id];
        next_[i] = -1;
        if (f.tail < 0)
          f.head = i;
        else
          next_[f.tail] = i;
        f.tail = i;
        if (d > f.far_d || f.far < 0) {
          f.far = i;
          f.far_d = d;
        }
        return;
      }
    }
  }

  /// The point after i in its facet's outside list, or -1.
  int next_outside(int i) const { return next_[i]; }

  /// |det(v_1 - c, ..., v_D - c)| for the facet's vertices v and the interior point c:
  /// D! times the volume of the cone from c over the facet (Gaussian elimination with
  /// partial pivoting).
  double cone_det(int fid) const {
    double m[D][D];
    double* a[D];  // rows, swapped by pointer
    for (int j = 0; j < D; ++j) {
      const double* x = point(f_[fid].v[j]);
      for (int k = 0; k < D; ++k) m[j][k] = x[k] - centre_[k];
      a[j] = m[j];
    }
    double det = 1.0;
    for (int r = 0; r < D; ++r) {
      int br = r;
      for (int i = r + 1; i < D; ++i)
        if (std::abs(a[i][r]) > std::abs(a[br][r])) br = i;
      std::swap(a[r], a[br]);
      const double p = a[r][r];
      if (p == 0.0) return 0.0;
      det *= p;
      const double inv = 1.0 / p;
      for (int i = r + 1; i < D; ++i) {
        const double m = a[i][r] * inv;
        for (int k = r + 1; k < D; ++k) a[i][k] -= m * a[r][k];
      }
    }
    return std::abs(det);
  }

  std::vector<int> alive_facets() const {
    std::vector<int> out;
    for (int i = 0; i < static_cast<int>(f_.size()); ++i)
      if (f_[i].alive) out.push_back(i);
    return out;
  }

 private:
  // Per-insertion marks, kept apart from the facets so the visibility walk stays in cache.
  struct Marks {
    std::uint32_t visible = 0;  // visible in insertion `visible`
    std::uint32_t tested = 0;   // visibility tested in insertion `tested`
    std::uint32_t counted = 0;  // `horizon` is valid in horizon attempt `counted`
    int horizon = 0;            // ridges this facet shares with the visible region
    double d = 0.0;             // distance of the apex above the facet, when tested
  };

  // The plane and vertices of a facet, without the bookkeeping (cheap to build).
  struct Plane {
    std::array<double, D> n{};
    double b = 0.0;
    std::array<int, D> v{};
  };
  struct Candidate {
    Plane f;
    int apex_slot = -1;
    int from = -1;    // the visible facet of the horizon ridge
    int across = -1;  // the non-visible facet of the horizon ridge
  };
  static constexpr int kMaxGrow = 64;
  static constexpr double kCoplanar = 1000.0;
  // Largest vertex residual accepted from rotated_plane(), relative to max |coordinate|:
  // about what elimination leaves.
  static constexpr double kResidual = 1.0 * D * std::numeric_limits<double>::epsilon();

  struct Packed {
    double n[D];
    double b;
    int id;
  };

  struct Link {
    std::array<int, D - 2> key;
    int facet;
    int slot;
  };

  static bool same_key(const std::array<int, D - 2>& a, const std::array<int, D - 2>& b) {
    for (int k = 0; k < D - 2; ++k)
      if (a[k] != b[k]) return false;
    return true;
  }

  bool fail(const char* why) {
    failure_ = why;
    return false;
  }

  int alloc() {
    int id;
    if (!free_.empty()) {
      id = free_.back();
      free_.pop_back();
    } else {
      id = static_cast<int>(f_.size());
      f_.emplace_back();
      marks_.emplace_back();
    }
    Facet& f = f_[id];
    f.alive = true;
    f.far = -1;
    f.far_d = 0.0;
    f.head = f.tail = -1;
    marks_[id] = Marks{};
    return id;
  }

  double apex_dist(int fid, int apex) {
    Marks& m = marks_[fid];
    if (m.tested != stamp_) {
      m.tested = stamp_;
      m.d = dist(f_[fid], apex);
    }
    return m.d;
  }

  // The new facet through horizon ridge (visible `from`, hidden `across`) and the apex:
  // its normal lies in the span of the two old normals (both are orthogonal to the
  // ridge), d_from * n_across - d_across * n_from is the combination through the apex.
  // Cheaper than elimination; accepted only when every vertex lies on the plane to
  // roundoff, so errors cannot accumulate over generations. An apex within tol of
  // `across` (nearly coplanar facets, as on box wrench sets) goes to elimination: the
  // rotated normals there led to inconsistent horizons and joggling.
  bool rotated_plane(Plane& nf, int from, int across, int apex) {
    const double df = apex_dist(from, apex), dg = apex_dist(across, apex);
    if (!(df > tol_) || !(dg < -tol_)) return false;
    const Facet& f = f_[from];
    const Facet& g = f_[across];
    double n[D], nn = 0.0;
    for (int k = 0; k < D; ++k) {
      n[k] = df * g.n[k] - dg * f.n[k];
      nn += n[k] * n[k];
    }
    nn = std::sqrt(nn);
    if (!(nn > 0.0)) return false;
    const double inv = 1.0 / nn;
    double c = 0.0;
    for (int k = 0; k < D; ++k) {
      n[k] *= inv;
      c += n[k] * centre_[k];
    }
    const double b = (df * g.b - dg * f.b) * inv;
    if (!(b - c > tol_)) return false;
    for (int j = 0; j < D; ++j) {
      const double* x = point(nf.v[j]);
      double s = -b;
      for (int k = 0; k < D; ++k) s += n[k] * x[k];
      if (!(std::abs(s) <= residual_)) return false;
    }
    for (int k = 0; k < D; ++k) nf.n[k] = n[k];
    nf.b = b;
    return true;
  }

  int& horizon_count(int gid) {
    Marks& m = marks_[gid];
    if (m.counted != hstamp_) {
      m.counted = hstamp_;
      m.horizon = 0;
    }
    return m.horizon;
  }

  void is_vertex_(int i) { vertex_[i] = 1; }

  // Hyperplane through the facet's vertices: null vector of the (D-1) x D edge matrix by
  // elimination with pivoting over columns.
  template <class F>
  bool plane(F& f) const {
    double a[D - 1][D];
    const double* o = point(f.v[0]);
    for (int r = 0; r < D - 1; ++r) {
      const double* x = point(f.v[r + 1]);
      for (int k = 0; k < D; ++k) a[r][k] = x[k] - o[k];
    }
    int col[D];
    for (int k = 0; k < D; ++k) col[k] = k;
    for (int r = 0; r < D - 1; ++r) {
      // Pivot on the largest entry of row r (partial pivoting over columns).
      int bc = r;
      double bv = -1.0;
      for (int j = r; j < D; ++j) {
        const double v = std::abs(a[r][col[j]]);
        if (v > bv) {
          bv = v;
          bc = j;
        }
      }
      if (!(bv > 0.0)) return false;
      std::swap(col[r], col[bc]);
      const double p = a[r][col[r]];
      for (int i = r + 1; i < D - 1; ++i) {
        const double m = a[i][col[r]] / p;
        if (m == 0.0) continue;
        for (int j = r + 1; j < D; ++j) a[i][col[j]] -= m * a[r][col[j]];
      }
    }
    double x[D];
    x[col[D - 1]] = 1.0;
    for (int r = D - 2; r >= 0; --r) {
      double s = -a[r][col[D - 1]];
      for (int j = r + 1; j < D - 1; ++j) s -= a[r][col[j]] * x[col[j]];
      x[col[r]] = s / a[r][col[r]];
    }
    double nn = 0.0;
    for (int k = 0; k < D; ++k) nn += x[k] * x[k];
    nn = std::sqrt(nn);
    if (!std::isfinite(nn) || !(nn > 0.0)) return false;
    double b = 0.0, c = 0.0;
    for (int k = 0; k < D; ++k) {
      f.n[k] = x[k] / nn;
      b += f.n[k] * o[k];
      c += f.n[k] * centre_[k];
    }
    if (c > b) {
      for (int k = 0; k < D; ++k) f.n[k] = -f.n[k];
      b = -b;
      c = -c;
    }
    if (!(b - c > tol_)) return false;  // the interior point must be strictly inside
    f.b = b;
    return true;
  }

  const double* p_ = nullptr;
  int n_ = 0;
  double tol_ = 0.0;
  double residual_ = 0.0;
  std::array<double, D> centre_{};
  std::vector<Facet> f_;
  std::vector<Marks> marks_;
  std::vector<int> free_, visible_, new_;
  std::vector<Link> links_;
  std::vector<Candidate> cands_;
  std::vector<int> table_;
  std::vector<char> vertex_;
  std::vector<int> next_;  // outside-list successor of each point
  std::vector<Packed> packed_;
  std::uint32_t stamp_ = 0;
  std::uint32_t hstamp_ = 0;
  const char* failure_ = "";
};

}  // namespace tg::quality::detail
