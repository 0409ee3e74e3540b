#pragma once
// Hand adjustment from tactile experience (paper Sec. 4.3, Algorithms 1 and 3) and the
// decision of the pipeline (Fig. 2, Sec. 5.2.2): close enough to a stable grasp, adjust
// from experience, or explore the local geometry.
//
// An adjustment Adj = <p, o, s>: the palm motion T_current_goal (position p, orientation o
// as a quaternion) in the CURRENT palm frame, and s, the change of the selected DOFs
// (Barrett: spread). In the database each perturbed grasp stores the Adj that brings it
// back to its stable grasp, relative to the object (so applying it returns the stable
// pose exactly), and s = stable value - perturbed value (the paper's "-s(G_i^l)").
#include <Eigen/Geometry>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "tactigrasp/collision/world.hpp"
#include "tactigrasp/experience/distance.hpp"
#include "tactigrasp/hand/hand_model.hpp"
#include "tactigrasp/sim/adjustment.hpp"

namespace tg::experience {

struct Adjustment {
  Pose motion = Pose::Identity();  ///< T_current_goal: goal palm pose in the current palm frame
  Eigen::VectorXd selected;        ///< change of the selected DOF values (rad)
  bool is_identity() const;
};

/// The stable grasps' signatures and, per stable grasp, its local experience (Algorithm 2's
/// output): signatures and the Adj of each perturbed grasp, each with an exact index.
struct LocalExperience {
  std::vector<GraspSignature> signatures;
  std::vector<Adjustment> adjustments;  ///< one per signature
};

class ExperienceIndex {
 public:
  /// `local_of(i)` gives stable grasp i's local experience; each is read once, so a caller
  /// can generate them one at a time (databases larger than their source in memory).
  /// Throws tg::Error when a local experience has not one adjustment per signature.
  ExperienceIndex(std::span<const GraspSignature> stable, const std::function<LocalExperience(std::size_t)>& local_of,
                  const DistanceOptions& distance = {}, int leaf_size = 32);
  const SignatureIndex& stable() const { return stable_; }
  const SignatureIndex& local(int i) const { return local_index_[i]; }
  Adjustment local_adjustment(int stable, int entry) const;
  std::size_t local_size() const;  ///< perturbed grasps in all
  std::size_t memory_bytes() const;  ///< heap bytes held by the indices and adjustments
  const DistanceOptions& distance() const { return stable_.options(); }

 private:
  SignatureIndex stable_;
  std::vector<SignatureIndex> local_index_;
  // Per stable grasp, per entry: the motion's rotation (column-major) and translation, then
  // the selected DOF change.
  std::vector<std::vector<double>> local_adj_;
  int selected_size_ = 0;
};

enum class Decision { close_enough, adjust, explore };
const char* to_string(Decision d);

struct AdjustOptions {
  int k = 20;            ///< stable neighbours (Algorithm 1 line 1; original default 20)
  int local = 5;         ///< nearest local entries summed and averaged (Algorithm 1 lines 8, 12)
  double t1 = 0.010;     ///< metres (Eq. 6): a stable grasp this close -> close enough
  double t2 = 0.030;     ///< metres: nothing in the experience this close -> explore
  bool brute_force = false;  ///< search without the index (tests, benchmarks)
  void validate() const;     ///< throws tg::Error naming the field
};

struct LocalMatch {
  int entry = -1;
  double distance = 0;
};

struct AdjustResult {
  Decision decision = Decision::adjust;
  std::vector<Neighbour> stable;   ///< the k nearest stable grasps (ascending)
  std::vector<double> reference;   ///< per stable neighbour: sum of its `local` nearest distances
                                   ///< (infinity: the index proved it larger than the smallest)
  int chosen = -1;                 ///< stable grasp of the smallest sum (index into the stable set)
  std::vector<LocalMatch> matches; ///< its `local` nearest entries, ascending
  int used = 0;                    ///< Algorithm 3's M
  double nearest_local = 0;        ///< nearest entry of the chosen neighbourhood
  Adjustment adjustment;           ///< Algorithm 3's output (identity when used == 0)
  IndexStats stats;                ///< work of the local searches (none with brute_force)
};

/// Algorithm 3 on entries ranked by distance: M = the last i with dist_i <= stable_distance
/// (the distance of their stable grasp to Gx); identity when M = 0; otherwise the mean of
/// their Adj weighted by 1/dist_i (Eq. 7).
Adjustment weighted_transformation(const std::vector<double>& distances, const std::vector<Adjustment>& adjustments,
                                   double stable_distance, int* used = nullptr);

/// Algorithm 1 plus the decision. The decision: the nearest stable grasp within t1 ->
/// close_enough; nothing (stable neighbours or the chosen neighbourhood's nearest entry)
/// within t2 -> explore; otherwise adjust. The adjustment is computed in every case (empty database:
/// tg::Error), except for a query without tactile contacts: explore, identity, chosen -1.
AdjustResult compute_adjustment(const ExperienceIndex& index, const GraspSignature& gx, const AdjustOptions& options = {});

/// A stable neighbour of Gx (Algorithm 1 line 1) with the adjustment its own local
/// experience proposes: lines 4-8 and 12 on that neighbourhood alone, i.e. what
/// compute_adjustment returns when that neighbour is the one chosen.
struct NeighbourAdjustment {
  Neighbour stable;                 ///< index into the stable set, Eq. 6 distance to Gx
  std::vector<LocalMatch> matches;  ///< its `local` nearest entries, ascending (none: no local experience)
  int used = 0;                     ///< Algorithm 3's M
  Adjustment adjustment;            ///< identity when used == 0
};

/// The options.k nearest stable grasps to gx (ascending), each with its adjustment
/// (options.local entries, Algorithm 3). Empty when gx has no tactile contact (nothing
/// locates it); tg::Error for an empty database or invalid options.
std::vector<NeighbourAdjustment> neighbour_adjustments(const ExperienceIndex& index, const GraspSignature& gx,
                                                       const AdjustOptions& options = {});

/// The DOF values to close with after an adjustment: `dofs` with the selected DOFs moved by
/// the adjustment's change and clamped to their limits.
Eigen::VectorXd adjusted_dofs(const hand::HandModel& hand, const std::vector<int>& selected_dofs,
                              const Eigen::VectorXd& dofs, const Adjustment& adjustment);

/// Applies an adjustment from the current palm pose (Sec. 4.6, sim::execute_adjustment):
/// goal T_world_palm * motion, the selected DOFs changed, opened, guarded approach, closed.
sim::AutograspResult apply_adjustment(const hand::HandModel& hand, collision::World& world,
                                      const std::vector<int>& selected_dofs, const Pose& T_world_palm,
                                      const Eigen::VectorXd& dofs, const Adjustment& adjustment,
                                      const sim::AdjustmentOptions& options = {});

/// The hand's selected DOFs of Eq. 6 (the DOFs that do not close; Barrett: spread).
std::vector<int> selected_dofs(const hand::HandModel& hand);
/// Their values in a DOF vector.
Eigen::VectorXd selected_values(const std::vector<int>& selected_dofs, const Eigen::VectorXd& dofs);

}  // namespace tg::experience
