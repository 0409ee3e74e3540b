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
  /// Seed of the noise (only used when noise_stddev > 0). The same seed gives the same
  /// noise on every call: a dataset should seed each grasp (e.g. Rng::for_item).
  std::uint64_t noise_seed = 0;
  /// A sub-region centre counts for a cell when, in the cell frame, it lies over the
  /// cell's face and between `normal_tolerance` above the face and the cell's depth plus
  /// `normal_tolerance` below it (metres; the contact plane is tangent to the object, the
  /// pad may curve away from it). Default 1.5 mm.
  double normal_tolerance = 1.5e-3;
  SoftContactOptions soft;       ///< ellipse and normal-force model
  void validate() const;         ///< throws tg::Error naming the field
};

/// One reading per tactile cell, newtons, indexed like HandModel::cells. Readings are
/// >= 0; with noise, readings at or below the activation threshold are 0.
struct TactileFrame {
  std::vector<double> forces;
  double total() const;
  /// Sum of the readings of the cells of pad `pad` of `hand`.
  double pad_total(const hand::HandModel& hand, int pad) const;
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

/// The hand's cells prepared for repeated simulation (cell frames, face half-extents,
/// cells grouped by link, the sub-region grid). Build once per hand and options; it keeps
/// a pointer to the hand, which must outlive it. simulate() is read-only, so one sensor
/// can be shared by threads. Measured: about 8 us CPU per Barrett grasp of ~12 contacts
/// with the 10 x 10 grid (bench/tactile.cpp).
class TactileSensor {
 public:
  /// Validates the options (tg::Error naming the field).
  explicit TactileSensor(const hand::HandModel& hand, const TactileOptions& options = {});
  /// Algorithm 4 with the kinematics of the grasp (hand.forward_kinematics(joints)).
  TactileFrame simulate(const hand::Kinematics& k, const Pose& T_world_palm,
                        const std::vector<SoftContact>& contacts) const;
  TactileFrame simulate(const Eigen::VectorXd& joints, const Pose& T_world_palm,
                        const std::vector<SoftContact>& contacts) const;
  const TactileOptions& options() const { return options_; }
  const hand::HandModel& hand() const { return *hand_; }

 private:
  struct Cell {
    Pose T_cell_link;
    double half_u = 0, half_v = 0, depth = 0;
    Vec3 centre_link = Vec3::Zero();
    double reach = 0;  // half diagonal of the face
  };
  struct Sample {
    double x, y, weight;  // in units of (a, b); weights sum to 1
  };
  const hand::HandModel* hand_;
  TactileOptions options_;
  std::vector<Cell> cells_;                 // like hand.cells
  std::vector<std::vector<int>> link_cells_;  // per link
  std::vector<Sample> samples_;             // the grid x grid sub-regions inside the unit ellipse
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
/// Builds a SurfaceIndex of the object and a TactileSensor on every call (O(mesh size));
/// loops over many grasps should use the overload below.
TactileReading read_tactile(const hand::HandModel& hand, const collision::World& world,
                            const AutograspResult& grasp, const TactileOptions& options = {});

/// The same with a prepared sensor and object index (the index of the object mesh in the
/// object frame; T_world_object places it, as World::object_pose()).
TactileReading read_tactile(const TactileSensor& sensor, const geometry::SurfaceIndex& object,
                            const Pose& T_world_object, const AutograspResult& grasp);

/// Number of pads with at least one reading above `activation_threshold`.
int pads_in_contact(const hand::HandModel& hand, const TactileFrame& frame, double activation_threshold = 1e-5);

}  // namespace tg::sim
