#pragma once
// Simulated tactile pads (paper Appendix, Algorithm 4) and tactile contacts (Eq. 1).
//
// A grasp's contacts become soft contacts (sim/soft_contact.hpp: contact ellipse, normal
// force, Hertzian pressure); each ellipse is discretised into grid x grid sub-regions and
// each sub-region's share of the force is added to the tactile cell that contains it.
// The result is one force per cell of the hand (Barrett: 96, in HandModel::cells order).
// Activated cells then become tactile contacts in the palm frame (Eq. 1).
#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

#include "tactigrasp/collision/world.hpp"
#include "tactigrasp/hand/hand_model.hpp"
#include "tactigrasp/sim/autograsp.hpp"
#include "tactigrasp/sim/soft_contact.hpp"

namespace tg::sim {

struct TactileOptions {
  /// Sub-regions per ellipse axis (Algorithm 4: 10 x 10; the original code used 100).
  int grid = 10;
  /// Cells reading at most this force (newtons) are inactive (original code: 1e-5).
  double activation_threshold = 1e-5;
  /// Optional Gaussian noise on every cell reading (newtons, standard deviation; 0: off).
  double noise_stddev = 0.0;
  std::uint64_t noise_seed = 0;  ///< seed of the noise (only used when noise_stddev > 0)
  SoftContactOptions soft;       ///< ellipse and normal-force model
  void validate() const;         ///< throws tg::Error naming the field
};

/// One reading per tactile cell, newtons, indexed like HandModel::cells.
struct TactileFrame {
  std::vector<double> forces;
  double total() const;
};

/// Eq. 1: an activated cell as a contact in the palm frame.
struct TactileContact {
  int cell = -1;
  int pad = -1;
  int link = -1;
  Vec3 position = Vec3::Zero();                                  ///< cell centre, palm frame
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();  ///< cell frame, palm frame
  double force = 0.0;                                            ///< newtons
};

/// Everything the pads say about one executed grasp.
struct TactileReading {
  std::vector<SoftContact> soft_contacts;  ///< object contacts only, world frame
  TactileFrame frame;
  std::vector<TactileContact> contacts;    ///< activated cells (Eq. 1)
  int pads_in_contact = 0;                 ///< pads with at least one activated cell
};

/// Tactile frame of given soft contacts on a hand at joint values `joints` and palm pose
/// T_world_palm (Algorithm 4). Contact parts off every cell are lost, as on the real pads.
TactileFrame simulate_tactile(const hand::HandModel& hand, const Eigen::VectorXd& joints,
                              const Pose& T_world_palm, const std::vector<SoftContact>& contacts,
                              const TactileOptions& options = {});

/// Eq. 1: the cells of `frame` above the activation threshold as palm-frame contacts.
std::vector<TactileContact> tactile_contacts(const hand::HandModel& hand,
                                             const Eigen::VectorXd& joints,
                                             const TactileFrame& frame,
                                             double activation_threshold = 1e-5);

/// Soft contacts, frame and tactile contacts of a grasp executed by sim::autograsp in
/// `world` (which holds the object mesh and pose). Never throws for a valid grasp.
TactileReading read_tactile(const hand::HandModel& hand, const collision::World& world,
                            const AutograspResult& grasp, const TactileOptions& options = {});

}  // namespace tg::sim
