// Eq. 6, the exact index and Algorithm 3 on hand-made and random data.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "tactigrasp/core/error.hpp"
#include "tactigrasp/core/rng.hpp"
#include "tactigrasp/experience/adjustment.hpp"
#include "tactigrasp/experience/distance.hpp"

namespace tg::experience {
namespace {

GraspSignature sig(std::vector<Vec3> points, double spread, std::vector<int> pads = {}) {
  GraspSignature s;
  s.points = std::move(points);
  s.pads = pads.empty() ? std::vector<int>(s.points.size(), 0) : std::move(pads);
  s.selected = Eigen::VectorXd::Constant(1, spread);
  return s;
}

TEST(GraspDistance, HandComputedCases) {
  // A = {0, (10 mm, 0, 0)}, B = {0}: A->B mean 5 mm, B->A 0; spreads differ by 0.1 rad.
  const auto a = sig({Vec3(0, 0, 0), Vec3(0.01, 0, 0)}, 0.2);
  const auto b = sig({Vec3(0, 0, 0)}, 0.1);
  EXPECT_NEAR(grasp_distance(a, b), 0.5 * 0.005 + 0.5 * 0.0 + 0.1 * 0.1, 1e-15);
  EXPECT_DOUBLE_EQ(grasp_distance(a, b), grasp_distance(b, a));
  // 3-4-5: A = {(0,0,0), (0,0.04,0)}, B = {(0.03,0,0)}: A->B (0.03 + 0.05)/2, B->A 0.03.
  const auto c = sig({Vec3(0, 0, 0), Vec3(0, 0.04, 0)}, 0);
  const auto d = sig({Vec3(0.03, 0, 0)}, 0);
  EXPECT_NEAR(grasp_distance(c, d), 0.5 * 0.04 + 0.5 * 0.03, 1e-15);
  // alpha scales only the selected DOFs.
  DistanceOptions o;
  o.alpha = 1.0;
  EXPECT_NEAR(grasp_distance(a, b, o), 0.5 * 0.005 + 0.1, 1e-15);
  EXPECT_EQ(grasp_distance(a, a), 0.0);
  // Either set empty: the original's constant, whatever the spreads.
  EXPECT_EQ(grasp_distance(a, sig({}, 3.0)), 999999.99);
  EXPECT_EQ(grasp_distance(sig({}, 0.0), sig({}, 0.0)), 999999.99);
  EXPECT_THROW(grasp_distance(a, GraspSignature{{Vec3::Zero()}, {0}, Eigen::VectorXd::Zero(2)}), tg::Error);
}

// Eq. 6 as written: two nearest-point loops on Eigen vectors, summed in the text's order.
double textbook_distance(const GraspSignature& a, const GraspSignature& b, double alpha) {
  auto mean_nearest = [](const std::vector<Vec3>& p, const std::vector<Vec3>& q) {
    double sum = 0;
    for (const Vec3& x : p) {
      double best = std::numeric_limits<double>::infinity();
      for (const Vec3& y : q) best = std::min(best, (x - y).squaredNorm());
      sum += std::sqrt(best);
    }
    return sum / static_cast<double>(p.size());
  };
  return 0.5 * mean_nearest(a.points, b.points) + 0.5 * mean_nearest(b.points, a.points) +
         alpha * (a.selected - b.selected).norm();
}

// Random grasps: 4 pads in separate regions, 0-4 points each, a few spreads, some empty.
std::vector<GraspSignature> random_signatures(int n, std::uint64_t seed) {
  std::vector<GraspSignature> out;
  const Vec3 centres[4] = {{0, 0, 0.05}, {0.06, 0.02, 0.1}, {-0.06, 0.02, 0.1}, {0, -0.06, 0.1}};
  for (int i = 0; i < n; ++i) {
    Rng rng = Rng::for_item(seed, i);
    GraspSignature s;
    const Vec3 shift(rng.uniform(-0.02, 0.02), rng.uniform(-0.02, 0.02), rng.uniform(-0.01, 0.01));
    if (rng.uniform() > 0.03)
      for (int p = 0; p < 4; ++p) {
        const int m = static_cast<int>(rng.below(5));
        for (int j = 0; j < m; ++j) {
          s.points.push_back(centres[p] + shift + Vec3(rng.uniform(-0.01, 0.01), rng.uniform(-0.01, 0.01), 0));
          s.pads.push_back(p);
        }
      }
    s.selected = Eigen::VectorXd::Constant(1, 0.5 + 0.0872665 * static_cast<double>(rng.below(3)));
    out.push_back(std::move(s));
  }
  return out;
}

TEST(GraspDistance, BitIdenticalToTheTextbookEvaluation) {
  const auto a = random_signatures(300, 3), b = random_signatures(300, 4);
  int compared = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i].points.empty() || b[i].points.empty()) continue;
    EXPECT_EQ(grasp_distance(a[i], b[i]), textbook_distance(a[i], b[i], 0.1)) << i;
    ++compared;
  }
  EXPECT_GT(compared, 250);
}

TEST(SignatureIndex, EqualsBruteForceOnRandomData) {
  const auto entries = random_signatures(3000, 7);
  const auto queries = random_signatures(60, 99);
  for (int leaf : {1, 16}) {
    const SignatureIndex index(entries, {}, leaf);
    IndexStats stats;
    for (const auto& q : queries)
      for (int k : {1, 5, 20}) {
        const auto fast = index.knn(q, k, &stats);
        const auto slow = brute_force_knn(entries, q, k);
        ASSERT_EQ(fast.size(), slow.size());
        for (std::size_t i = 0; i < fast.size(); ++i) {
          EXPECT_EQ(fast[i].index, slow[i].index) << "leaf " << leaf << " k " << k << " rank " << i;
          EXPECT_EQ(fast[i].distance, slow[i].distance);
        }
      }
    // The bounds prune: with one entry per leaf, far fewer exact distances than brute force's
    // (k = 1, 5, 20: 3 x entries x queries).
    if (leaf == 1) {
      EXPECT_LT(stats.distances_computed, static_cast<long>(entries.size() * queries.size() * 3 / 4));
    }
  }
  // A search advanced step by step: its lower bound on the k-sum never exceeds the true sum
  // and never decreases, and it ends at that sum.
  const SignatureIndex index(entries);
  for (const auto& q : queries) {
    const auto slow = brute_force_knn(entries, q, 5);
    double sum = 0;
    for (const auto& n : slow) sum += n.distance;
    SignatureIndex::Search search(index, q, 5);
    double previous = 0;
    int steps = 0;
    while (!search.done()) {
      const double bound = search.lower_sum();
      EXPECT_LE(bound, sum * (1 + 1e-12));
      EXPECT_GE(bound, previous * (1 - 1e-12));
      previous = bound;
      search.step();
      ++steps;
    }
    EXPECT_GT(steps, 1);
    EXPECT_EQ(search.lower_sum(), sum);
    const auto fast = search.result();
    ASSERT_EQ(fast.size(), slow.size());
    for (std::size_t i = 0; i < fast.size(); ++i) EXPECT_EQ(fast[i].index, slow[i].index);
  }
  EXPECT_THROW(SignatureIndex::Search(index, queries[0], 5).result(), tg::Error);
  // Duplicates (ties) come in index order, like brute force.
  std::vector<GraspSignature> dup(50, entries[3]);
  const SignatureIndex di(dup);
  const auto r = di.knn(entries[3], 10);
  for (int i = 0; i < 10; ++i) EXPECT_EQ(r[i].index, i);
  // More neighbours asked than entries.
  EXPECT_EQ(SignatureIndex(std::vector<GraspSignature>(entries.begin(), entries.begin() + 3)).knn(queries[0], 20).size(),
            3u);
}

// Every answer of `index` equals brute force's over `entries`, ties and all.
void expect_brute_force(const SignatureIndex& index, const std::vector<GraspSignature>& entries,
                        const GraspSignature& q, int k, const char* what) {
  const auto fast = index.knn(q, k);
  const auto slow = brute_force_knn(entries, q, k, index.options());
  ASSERT_EQ(fast.size(), slow.size()) << what;
  for (std::size_t i = 0; i < fast.size(); ++i) {
    EXPECT_EQ(fast[i].index, slow[i].index) << what << " k " << k << " rank " << i;
    EXPECT_EQ(fast[i].distance, slow[i].distance) << what << " k " << k << " rank " << i;
  }
}

TEST(SignatureIndex, SinglePrecisionBoundNeverRejectsANeighbour) {
  const auto base = random_signatures(400, 21);
  Rng rng(5);
  // Near-ties: copies of a few grasps moved by 1e-10..1e-7 m, below float's resolution at
  // these coordinates, so only the double evaluation orders them.
  std::vector<GraspSignature> ties;
  for (int i = 0; i < 600; ++i) {
    GraspSignature s = base[i % 6];
    const double scale = std::pow(10.0, -10 + 3 * rng.uniform());
    for (auto& p : s.points) p += scale * Vec3(rng.normal(), rng.normal(), rng.normal());
    ties.push_back(std::move(s));
  }
  // Duplicates and empty contact sets among them.
  for (int i = 0; i < 40; ++i) ties.push_back(base[3]);
  for (int i = 0; i < 10; ++i) ties.push_back(sig({}, 0.5));
  const SignatureIndex tie_index(ties, {}, 4);
  for (int q = 0; q < 6; ++q)
    for (int k : {1, 5, 20, 60}) {
      expect_brute_force(tie_index, ties, ties[q], k, "near-ties, the entry itself");
      GraspSignature moved = ties[q];
      for (auto& p : moved.points) p += 1e-9 * Vec3(rng.normal(), rng.normal(), rng.normal());
      expect_brute_force(tie_index, ties, moved, k, "near-ties, moved by 1e-9 m");
    }
  expect_brute_force(tie_index, ties, sig({}, 0.5), 5, "empty query");
  // Far from the origin (each contact rounds by up to 1e-4 m in float), beyond float's
  // range (no bound), far-away spreads, and grasps of many contacts (several query blocks,
  // counts not multiples of 4).
  auto shifted = [&](const std::vector<GraspSignature>& from, const Vec3& shift, double spread) {
    std::vector<GraspSignature> out = from;
    for (auto& s : out) {
      for (auto& p : s.points) p += shift;
      s.selected[0] += spread;
    }
    return out;
  };
  std::vector<GraspSignature> many;
  for (int i = 0; i < 300; ++i) {
    GraspSignature s = base[i];
    for (int j = 0, n = 1 + static_cast<int>(rng.below(40)); j < n; ++j) {
      s.points.push_back(Vec3(rng.uniform(-0.1, 0.1), rng.uniform(-0.1, 0.1), rng.uniform(0, 0.1)));
      s.pads.push_back(static_cast<int>(rng.below(4)));
    }
    many.push_back(std::move(s));
  }
  const std::vector<std::pair<const char*, std::vector<GraspSignature>>> sets = {
      {"1 km away", shifted(base, Vec3(1000, -2000, 500), 0)},
      {"near-ties 1 km away", shifted(ties, Vec3(1000, -2000, 500), 0)},
      {"beyond float's range", shifted(base, Vec3(1e16, 0, 0), 0)},
      {"far-away spreads", shifted(base, Vec3::Zero(), 1e6)},
      {"many contacts", many}};
  for (const auto& [what, entries] : sets) {
    const SignatureIndex index(entries, {}, 8);
    for (int q = 0; q < 30; ++q)
      for (int k : {1, 5, 20}) {
        expect_brute_force(index, entries, entries[(q * 37) % entries.size()], k, what);
        GraspSignature moved = entries[(q * 11) % entries.size()];
        for (auto& p : moved.points) p += 0.002 * Vec3(rng.normal(), rng.normal(), rng.normal());
        moved.selected[0] += (q % 3) * 0.05;
        expect_brute_force(index, entries, moved, k, what);
      }
  }
  // The bound does reject: of the entries a search considers, most never reach the double
  // evaluation (near a real database's perturbed grasps).
  IndexStats stats;
  const SignatureIndex index(base);
  for (int q = 0; q < 40; ++q) {
    GraspSignature moved = base[q];
    for (auto& p : moved.points) p += 0.001 * Vec3(rng.normal(), rng.normal(), rng.normal());
    index.knn(moved, 5, &stats);
  }
  EXPECT_LT(stats.exact_distances * 2, stats.distances_computed);
  EXPECT_LE(stats.completed_distances, stats.exact_distances);
}

TEST(WeightedTransformation, IdentityWhenNoEntryIsCloserThanItsStableGrasp) {
  Adjustment a;
  a.motion = make_pose(Vec3(0.01, 0, 0), Vec3::UnitZ(), 0.2);
  a.selected = Eigen::VectorXd::Constant(1, 0.05);
  int used = -1;
  const Adjustment id = weighted_transformation({0.02, 0.03}, {a, a}, 0.015, &used);
  EXPECT_EQ(used, 0);
  EXPECT_TRUE(id.is_identity());
  EXPECT_TRUE(id.motion.matrix().isIdentity(0.0));
  EXPECT_EQ(id.selected.size(), 1);
  EXPECT_EQ(id.selected[0], 0.0);
}

TEST(WeightedTransformation, InverseDistanceWeights) {
  Adjustment a, b;
  a.motion = make_pose(Vec3(0.03, 0, 0), Vec3::UnitZ(), 0.1);
  b.motion = make_pose(Vec3(0, 0.03, 0), Vec3::UnitZ(), 0.1);
  a.selected = Eigen::VectorXd::Constant(1, 0.3);
  b.selected = Eigen::VectorXd::Constant(1, 0.0);
  // A third entry farther than the stable grasp is not used (M = 2).
  int used = 0;
  const Adjustment w = weighted_transformation({0.01, 0.02, 0.05}, {a, b, b}, 0.03, &used);
  EXPECT_EQ(used, 2);
  // weights 1/0.01 : 1/0.02 = 2/3 : 1/3
  EXPECT_NEAR((w.motion.translation() - Vec3(0.02, 0.01, 0)).norm(), 0, 1e-15);
  EXPECT_NEAR(w.selected[0], 0.2, 1e-15);
  EXPECT_NEAR(rotation_angle(w.motion.inverse() * a.motion), 0, 1e-12);  // same rotation averaged
  // Turns by +-3.13 rad about z are 0.02 rad apart; their mean is the half turn, not the
  // identity that summing opposite-hemisphere quaternions would give.
  Adjustment c = a, e = a;
  c.motion = make_pose(Vec3::Zero(), Vec3::UnitZ(), 3.13);
  e.motion = make_pose(Vec3::Zero(), Vec3::UnitZ(), -3.13);
  const Adjustment v = weighted_transformation({0.01, 0.01}, {c, e}, 0.02);
  EXPECT_NEAR(rotation_angle(v.motion), M_PI, 1e-9);
  EXPECT_NEAR((v.motion.linear() * Vec3::UnitZ() - Vec3::UnitZ()).norm(), 0, 1e-9);
  // Distance 0: that entry alone.
  const Adjustment z = weighted_transformation({0.0, 0.01}, {b, a}, 0.02);
  EXPECT_NEAR((z.motion.translation() - b.motion.translation()).norm(), 0, 1e-15);
}

TEST(ComputeAdjustment, DecisionAndIndexMatchBruteForce) {
  const auto stable = random_signatures(30, 5);
  std::vector<LocalExperience> local;
  for (int s = 0; s < 30; ++s) {
    LocalExperience l;
    l.signatures = random_signatures(200, 1000 + s);
    for (int i = 0; i < 200; ++i) {
      Adjustment a;
      a.motion = make_pose(Vec3(0.001 * i, -0.0005 * s, 0), Vec3::UnitZ(), 0.001 * i);
      a.selected = Eigen::VectorXd::Constant(1, 0.001 * s);
      l.adjustments.push_back(a);
    }
    local.push_back(std::move(l));
  }
  const ExperienceIndex index(stable, [&](std::size_t i) { return local[i]; });
  // The index keeps every adjustment exactly.
  for (int st : {0, 17, 29})
    for (int e : {0, 1, 123, 199}) {
      const Adjustment kept = index.local_adjustment(st, e);
      EXPECT_EQ(kept.motion.matrix(), local[st].adjustments[e].motion.matrix()) << st << " " << e;
      EXPECT_EQ(kept.selected, local[st].adjustments[e].selected);
    }
  AdjustOptions fast, slow;
  slow.brute_force = true;
  for (const auto& q : random_signatures(20, 77)) {
    const auto a = compute_adjustment(index, q, fast);
    const auto b = compute_adjustment(index, q, slow);
    ASSERT_EQ(a.stable.size(), 20u);
    EXPECT_EQ(a.chosen, b.chosen);
    EXPECT_EQ(a.used, b.used);
    EXPECT_EQ(a.decision, b.decision);
    // Sums the index did not finish are provably larger than the chosen one.
    for (std::size_t i = 0; i < a.reference.size(); ++i)
      if (std::isfinite(a.reference[i])) EXPECT_EQ(a.reference[i], b.reference[i]);
      else EXPECT_GT(b.reference[i], *std::min_element(b.reference.begin(), b.reference.end()));
    EXPECT_EQ(a.nearest_local, b.nearest_local);
    EXPECT_TRUE(a.adjustment.motion.isApprox(b.adjustment.motion, 0));
  }
  // A query equal to a stable grasp: close enough, and identity (no local entry is closer
  // than distance 0 unless it is identical too).
  const auto r = compute_adjustment(index, stable[4]);
  EXPECT_EQ(r.decision, Decision::close_enough);
  EXPECT_EQ(r.stable.front().distance, 0.0);
  // A query far from everything: explore.
  const auto far = compute_adjustment(index, sig({Vec3(1, 1, 1)}, 0.5));
  EXPECT_EQ(far.decision, Decision::explore);
  // No tactile contact: nothing to locate the grasp by.
  const auto none = compute_adjustment(index, sig({}, 0.5));
  EXPECT_EQ(none.decision, Decision::explore);
  EXPECT_EQ(none.chosen, -1);
  EXPECT_TRUE(none.adjustment.is_identity());
  EXPECT_THROW(AdjustOptions{.k = 0}.validate(), tg::Error);
}

}  // namespace
}  // namespace tg::experience
