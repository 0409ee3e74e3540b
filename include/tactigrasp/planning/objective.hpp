#pragma once
// The planner's objective: set the pre-shape, approach to contact, autograsp, evaluate
// the wrench-space quality. An energy to MINIMISE, in GraspIt!'s units:
//
//   force closure          E = -s m, m the quality measure named by
//                          ObjectiveOptions::measure and s its energy_scale
//                          (quality::Measure); the built-in measures give
//                          E = -100 eps            (epsilon)
//                          E = -30 v               (volume)
//                          E = -(100 eps + 30 v)   (graspit: GraspIt!'s
//                                                   autograsp-quality energy)
//   no force closure       E = contact energy >= 0 (GraspIt!'s contact energy of the
//                          pre-grasp state, the pre-shaped hand where the approach
//                          stopped, as its guided autograsp energy: mean over the
//                          virtual contacts of
//                          |d| + 50 (1 - n.d^), d in mm from the contact to the nearest
//                          object surface point, n its outward normal)
//   pre-grasp collision    E = infeasible_energy (default 1e4): the palm start pose or the
//                          pre-shape overlaps the object (autograsp in_collision_at_start).
//                          A penalty rather than an NLopt constraint: most of the
//                          algorithms offered take no constraints, and SA/random share it.
//
// So every force-closure state beats every other and the search is not blind on the
// epsilon = 0 plateau. A robust measure (quality::Measure::over_pose_errors, e.g.
// robust_epsilon) scores a state whose nominal execution is in force closure by
// E = -s r, r the statistic (sim::RobustnessOptions) over the grasp executed again at each of
// the N pose errors drawn at construction, the object displaced about its centre of mass
// by sim::apply_pose_error as the closed loop displaces it, the palm starting where it was
// planned on the nominal object; a sample not in force closure counts 0. The grasp is executed exactly as `tactigrasp grasp --grasp G.yaml`
// executes a grasp file: the object at the world origin, no table, the default World and
// AutograspOptions (guarded approach on), point contacts with the object's friction and
// the default friction cone, L1 wrench space.
#include <optional>
#include <vector>

#include "tactigrasp/collision/world.hpp"
#include "tactigrasp/geometry/trimesh.hpp"
#include "tactigrasp/hand/hand_model.hpp"
#include "tactigrasp/quality/measure.hpp"
#include "tactigrasp/quality/quality.hpp"
#include "tactigrasp/sim/autograsp.hpp"
#include "tactigrasp/sim/placement.hpp"
#include "tactigrasp/sim/robustness.hpp"

namespace tg::planning {

struct ObjectiveOptions {
  /// The quality maximised: a name in the measure registry given to the Objective
  /// (built-in: epsilon, volume, graspit, robust_epsilon).
  std::string measure = "epsilon";
  /// The pose errors and statistic of a robust measure (unused by the others).
  sim::RobustnessOptions robustness;
  /// The object's nominal pose in the world the pose errors are expressed in (x, y in the
  /// table plane, theta about the table normal); only its rotation matters. Identity: the
  /// object frame.
  Pose T_world_object = Pose::Identity();
  double mu = 1.0;                      ///< friction (the CLI passes the object's)
  int cone_edges = quality::WrenchOptions{}.cone_edges;
  sim::AutograspOptions autograsp;      ///< default: as `tactigrasp grasp`
  double infeasible_energy = 1e4;       ///< pre-grasp collision
  /// Object surface points (area-weighted, fixed seed) for the contact energy's nearest
  /// point; their spacing bounds its error (2,000 on a 10 cm object: about 4 mm).
  int surface_samples = 2000;
  /// Torque scale rho of the wrench space (metres); 0: the largest centre-to-vertex distance
  /// of the object mesh (sim::object_wrench_options). Set it when the mesh is only part
  /// of the object (planning on reconstructed patches).
  double torque_scale = 0.0;
  /// Optional table: the half-space {x : table_normal . x <= table_offset} in the object
  /// frame (as collision::World::set_table). It blocks the hand like the object does.
  bool use_table = false;
  Vec3 table_normal = Vec3::UnitZ();
  double table_offset = 0.0;
  void validate() const;  ///< throws tg::Error naming the field
};

enum class EvaluationStatus { force_closure, no_force_closure, infeasible };
const char* to_string(EvaluationStatus s);

struct Evaluation {
  EvaluationStatus status = EvaluationStatus::infeasible;
  double energy = 0.0;          ///< minimised (see the file comment)
  double epsilon = 0.0;
  double volume = 0.0;          ///< valid when volume_computed
  bool volume_computed = false;
  double contact_energy = 0.0;  ///< GraspIt! contact energy of the pre-grasp state (not
                                ///< computed for force-closure states: 0)
  sim::AutograspStatus grasp_status = sim::AutograspStatus::ok;
  int contacts = 0;             ///< on the object
  /// Robust measures, force-closure states: the statistic over the pose errors.
  std::optional<double> robust;
};

/// Holds references to the hand and the mesh: both must outlive it. Thread-safe: the
/// state that changes lives in the World each thread passes in.
class Objective {
 public:
  /// Throws tg::Error for invalid options or a measure not in `measures`.
  Objective(const hand::HandModel& hand, const geometry::TriMesh& object, const Vec3& center_of_mass,
            ObjectiveOptions options = {},
            const quality::MeasureRegistry& measures = quality::MeasureRegistry::builtin());

  /// A World for this objective (the object at the origin, default options, the table if
  /// use_table): one per thread.
  collision::World make_world() const;

  /// Executes the grasp (palm start pose in the object frame, pre-shape DOFs) in `world`.
  /// `full`: epsilon and volume from the whole hull; otherwise only what the measure needs
  /// (epsilon alone unless Measure::needs_volume: much faster).
  Evaluation evaluate(const sim::GraspSpec& grasp, collision::World& world, bool full = false) const;

  /// The robust measure's pose errors (empty for other measures), drawn once.
  const std::vector<sim::PoseError>& pose_errors() const { return pose_errors_; }
  /// The measure at each of pose_errors(): the grasp executed on the displaced object
  /// (0 where it is not in force closure). `world` is left with the object at the origin.
  std::vector<double> sample_values(const sim::GraspSpec& grasp, collision::World& world) const;

  /// GraspIt!'s contact energy (mm) of the hand at palm pose T_object_palm with kinematics k.
  double contact_energy(const Pose& T_object_palm, const hand::Kinematics& k) const;

  const hand::HandModel& hand() const { return hand_; }
  const geometry::TriMesh& object() const { return object_; }
  const Vec3& center_of_mass() const { return com_; }
  const ObjectiveOptions& options() const { return options_; }

 private:
  const hand::HandModel& hand_;
  const geometry::TriMesh& object_;
  Vec3 com_;
  ObjectiveOptions options_;
  // The grasp executed on the object where `world` holds it, and its quality.
  struct Execution {
    sim::AutograspResult grasp;
    quality::QualityResult quality;
  };
  Execution execute(const sim::GraspSpec& grasp, collision::World& world, bool full) const;

  quality::Measure measure_;
  quality::WrenchOptions wrench_options_;
  std::vector<sim::PoseError> pose_errors_;
  std::vector<Pose> displaced_;  ///< per pose error: the object's pose in its nominal frame
  Eigen::Matrix3Xd samples_;  ///< surface points for the contact energy
  Eigen::Matrix3Xd sample_normals_;
};

}  // namespace tg::planning
