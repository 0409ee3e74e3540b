// Scene, Grasp, planning and the lift test: sim::request_start, sim::execute_grasp,
// sim::read_tactile, sim::evaluate_grasp, planning::plan_in_scene, physics::run_lift_test_isolated.
#include <omp.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <sstream>

#include "bindings.hpp"
#include "tactigrasp/core/error.hpp"
#include "tactigrasp/experiments/lift_batch.hpp"
#include "tactigrasp/physics/lift_json.hpp"
#include "tactigrasp/physics/lift_test.hpp"
#include "tactigrasp/physics/lift_yaml.hpp"
#include "tactigrasp/pipeline/warm_start.hpp"
#include "tactigrasp/planning/scene_plan.hpp"
#include "tactigrasp/quality/measure.hpp"
#include "tactigrasp/sim/grasp_quality.hpp"
#include "tactigrasp/sim/grasp_request.hpp"
#include "tactigrasp/viz/pages.hpp"

namespace tg::python {

namespace {

struct Planned {
  std::shared_ptr<const hand::HandModel> hand;
  planning::PlannedGrasp grasp;
};

struct Plan {
  std::shared_ptr<const hand::HandModel> hand;
  planning::ScenePlan plan;
  planning::PlanMode mode;
};

struct Lift {
  physics::LiftResult result;
  physics::LiftOptions options;
};

py::dict dof_dict(const hand::HandModel& h, const Eigen::VectorXd& v) {
  py::dict d;
  for (int i = 0; i < h.num_dofs(); ++i) d[py::str(h.dofs[i].name)] = v[i];
  return d;
}

py::array vector_array(const Eigen::VectorXd& v) { return py::array_t<double>(v.size(), v.data()); }

Vec3 vec3(const py::object& v, const std::string& name) {
  const Array a = Array::ensure(v);
  if (!a) throw py::value_error(name + ": expected three numbers");
  check_array(a, name, {3});
  return {a.data()[0], a.data()[1], a.data()[2]};
}

// The request of the start options (approach direction, roll, spread, grasp file).
sim::GraspRequest request_of(const Scene& s, const py::object& approach_dir, double roll,
                             std::optional<double> spread, const py::object& grasp_file) {
  sim::GraspRequest r;
  r.object = s.scene->object().info.name.empty() ? "object" : s.scene->object().info.name;
  if (!grasp_file.is_none()) {
    r.grasp = py::str(grasp_file).cast<std::string>();
    require_exists(r.grasp, "grasp_file");
  }
  if (!approach_dir.is_none()) r.approach_dir = vec3(approach_dir, "approach_dir");
  if (!std::isfinite(roll)) throw py::value_error("roll: expected a finite angle in rad");
  r.roll = roll;
  r.spread = spread;
  return r;
}

// The grasp's start as request_start gives it from the options, or, for a grasp object,
// its grasp-file text read back as the command line reads the file.
sim::GraspSpec start_of(const Scene& s, const py::object& approach_dir, double roll, std::optional<double> spread,
                        const py::object& grasp_file) {
  std::string yaml;
  if (py::isinstance<Grasp>(grasp_file)) yaml = sim::grasp_to_yaml(grasp_file.cast<const Grasp&>().start, *s.hand);
  if (py::isinstance<Planned>(grasp_file)) yaml = grasp_file.cast<const Planned&>().grasp.yaml;
  if (!yaml.empty()) {
    if (!approach_dir.is_none() || spread || roll != 0)
      throw py::value_error("grasp_file: a grasp gives the palm pose and DOFs; drop approach_dir, roll and spread");
    return sim::parse_grasp_yaml(yaml, *s.hand, "grasp_file");
  }
  return sim::request_start(request_of(s, approach_dir, roll, spread, grasp_file), *s.scene);
}

// One grasp as `tactigrasp grasp` executes and reads it (the caller holds the scene).
Grasp execute(const Scene& s, sim::Scene& scene, const sim::GraspSpec& start, bool approach) {
  Grasp g{s.hand, scene.object_ptr(), start, {}, scene.object_pose(), scene.table(), {}};
  sim::AutograspOptions opt;
  opt.approach = approach;
  g.result = sim::execute_grasp(scene, start, opt);
  g.tactile = sim::read_tactile(*s.sensor, scene.surface(), scene.object_pose(), g.result);
  return g;
}

Scene make_scene(const Hand& hand, const Object& obj, bool table) {
  Scene s;
  s.hand = hand.model;
  s.hand_directory = hand.directory;
  s.scene = std::make_shared<sim::Scene>(table ? sim::Scene::on_table(*hand.model, obj.resolved)
                                               : sim::Scene::free_space(*hand.model, obj.resolved));
  s.sensor = std::make_shared<const sim::TactileSensor>(*hand.model);
  return s;
}

const Grasp& own_grasp(const Scene& s, const py::object& grasp) {
  if (!py::isinstance<Grasp>(grasp)) throw py::value_error("grasp: expected a tactigrasp.Grasp (Scene.grasp)");
  const Grasp& g = grasp.cast<const Grasp&>();
  if (g.object != s.scene->object_ptr() || g.hand != s.hand)
    throw py::value_error("grasp: executed in another scene (its hand or object differs)");
  return g;
}

Quality grasp_quality(const Scene& s, const py::object& grasp, const std::string& contact_model,
                      std::optional<double> mu, const std::string& measure) {
  const Grasp& g = own_grasp(s, grasp);
  sim::GraspQualityOptions qo;
  if (contact_model == "point") qo.model = quality::ContactModel::point;
  else if (contact_model == "soft") qo.model = quality::ContactModel::soft;
  else throw py::value_error("contact_model: '" + contact_model + "' (expected point or soft)");
  qo.mu = mu;
  qo.validate();
  const quality::MeasureRegistry measures = quality::MeasureRegistry::builtin();
  const quality::Measure& m = measures.get(measure, "measure");
  if (m.over_pose_errors)
    throw py::value_error("measure: '" + measure + "' is taken over pose errors of the object, a planner measure "
                          "(Scene.plan), not one of an executed grasp");
  py::gil_scoped_release release;
  std::lock_guard lock(*s.mutex);
  const sim::GraspQualityReport r = sim::evaluate_grasp(*s.scene, g.result, qo);
  return {r.quality, measure, m.value(r.quality), r.mu};
}

std::vector<Grasp> grasp_batch(const Scene& s, const Array& dirs, const std::optional<Array>& rolls,
                               const std::optional<Array>& spreads, int threads, bool approach) {
  check_array(dirs, "approach_dirs", {-1, 3});
  const py::ssize_t n = dirs.shape(0);
  if (rolls) check_array(*rolls, "rolls", {n});
  if (spreads) check_array(*spreads, "spreads", {n});
  if (threads < 0) throw py::value_error("threads: expected >= 0 (0: the OpenMP default)");
  // Every start first (they throw for bad directions or spreads), then the grasps in parallel.
  std::vector<sim::GraspSpec> starts;
  for (py::ssize_t i = 0; i < n; ++i) {
    const double* d = dirs.data() + 3 * i;
    starts.push_back(start_of(s, py::make_tuple(d[0], d[1], d[2]), rolls ? rolls->data()[i] : 0.0,
                              spreads ? std::optional(spreads->data()[i]) : std::nullopt, py::none()));
  }
  std::vector<Grasp> out(static_cast<std::size_t>(n));
  std::exception_ptr error;  // an exception must not leave the parallel region
  {
    py::gil_scoped_release release;
    std::lock_guard lock(*s.mutex);
    const int team = threads > 0 ? threads : omp_get_max_threads();
    auto& copies = *s.copies;
    if (copies.size() + 1 < static_cast<std::size_t>(team)) copies.resize(team - 1);
#pragma omp parallel num_threads(team)
    {
      // Thread 0 grasps in the scene itself, the others each in their own copy (its own
      // collision world), made once and kept for later calls.
      const int t = omp_get_thread_num();
      if (t > 0 && !copies[t - 1]) copies[t - 1] = std::make_unique<sim::Scene>(*s.scene);
      sim::Scene& scene = t == 0 ? *s.scene : *copies[t - 1];
#pragma omp barrier  // the copies read the scene's world before thread 0 moves it
#pragma omp for schedule(dynamic)
      for (py::ssize_t i = 0; i < n; ++i) {
        try {
          out[i] = execute(s, scene, starts[i], approach);
        } catch (...) {
#pragma omp critical(tactigrasp_batch_error)
          if (!error) error = std::current_exception();
        }
      }
    }
  }
  if (error) std::rethrow_exception(error);
  return out;
}

physics::LiftOptions lift_options(const Scene& s, std::uint64_t seed, const py::kwargs& kwargs) {
  physics::LiftOptions lo;
  lo.mu = s.scene->friction();  // as `tactigrasp lift`: the object's friction unless mu is given
  lo.seed = seed;
  physics::lift_options_schema().from_json(to_json(kwargs, "lift options"), lo, "lift options");
  lo.validate();
  return lo;
}

Lift lift(const Scene& s, const py::object& grasp, std::uint64_t seed, const py::kwargs& kwargs) {
  const Grasp& g = own_grasp(s, grasp);
  const physics::LiftOptions lo = lift_options(s, seed, kwargs);
  if (lo.table && !s.scene->table())
    throw py::value_error("lift: the scene has no table; the lift test lifts the object off one "
                          "(Scene(hand, obj, table=True), or table=False to start with the object in the hand)");
  if (!experiments::liftable(g.result))
    throw py::value_error(std::string("lift: the grasp is not executed (autograsp ") +
                          sim::status_name(g.result.status) + ": " + g.result.message + "); nothing to lift");
  const auto& obj = *g.object;
  const physics::LiftObject object{obj.mesh, obj.mass, g.T_world_object};
  py::gil_scoped_release release;
  return {physics::run_lift_test_isolated(*s.hand, object, g.result.T_world_palm, g.result.state, lo), lo};
}

Plan plan(const Scene& s, const std::string& mode, const std::string& algorithm, int max_evaluations,
          std::uint64_t seed, const py::object& from_grasp, double target_epsilon, const std::string& measure,
          int starts, int num_best, int threads, double max_seconds, const py::object& approach_dir, double roll,
          std::optional<double> spread, bool approach, const py::object& experience, int k_starts) {
  planning::ScenePlanOptions o;
  o.mode = planning::plan_mode_from_string(mode);
  o.measure = measure;
  o.approach = approach;
  o.starts = starts;
  o.planner.algorithm = algorithm;
  o.planner.max_evaluations = max_evaluations;
  o.planner.seed = seed;
  o.planner.target_epsilon = target_epsilon;
  o.planner.num_best = num_best;
  o.planner.threads = threads;
  o.planner.max_seconds = max_seconds;
  o.planner.validate();
  if (o.mode == planning::PlanMode::global && !(from_grasp.is_none() && approach_dir.is_none()))
    throw py::value_error("mode 'global' samples approach directions itself; drop from_grasp and approach_dir");
  const sim::GraspSpec reference = start_of(s, approach_dir, roll, spread, from_grasp);
  if (experience.is_none()) {
    py::gil_scoped_release release;
    std::lock_guard lock(*s.mutex);
    return {s.hand, planning::plan_in_scene(*s.scene, reference, o), o.mode};
  }
  // As `tactigrasp plan --experience DB --from-grasp G`: the failed grasp executed and read,
  // then starts from the database's nearest stable grasps moved by their adjustments.
  if (!py::isinstance<ExperienceDB>(experience))
    throw py::value_error("experience: expected a tactigrasp.ExperienceDB (ExperienceDB.open)");
  if (from_grasp.is_none()) throw py::value_error("experience: needs from_grasp (the failed grasp)");
  const ExperienceDB& db = experience.cast<const ExperienceDB&>();
  pipeline::ExperiencePlanOptions eo;
  eo.k_starts = k_starts;
  eo.plan = o;
  eo.validate();
  py::gil_scoped_release release;
  const experience::ExperienceIndex index =
      pipeline::replanning_index(*db.data, db.path, *s.hand, s.scene->object().info.name);
  std::lock_guard lock(*s.mutex);
  return {s.hand, pipeline::plan_from_experience(*s.scene, index, reference, eo).plan, o.mode};
}

// The C++ side of bench/python_bindings.py: what Scene.grasp does (the start from the
// request, the grasp, the pads' reading) `repeat` times in C++; mean seconds per grasp.
double bench_grasp(const Scene& s, const py::object& approach_dir, int repeat) {
  const sim::GraspRequest request = request_of(s, approach_dir, 0.0, std::nullopt, py::none());
  py::gil_scoped_release release;
  std::lock_guard lock(*s.mutex);
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < repeat; ++i) (void)execute(s, *s.scene, sim::request_start(request, *s.scene), true);
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() / std::max(1, repeat);
}

}  // namespace

void bind_scene(py::module_& m) {
  py::class_<Grasp>(m, "Grasp", "An executed grasp (Scene.grasp): the autograsp result and the pads' reading.")
      .def_property_readonly("status", [](const Grasp& g) { return sim::status_name(g.result.status); },
                             "ok, no_contact, approach_missed, in_collision_at_start or failsafe.")
      .def_property_readonly("message", [](const Grasp& g) { return g.result.message; })
      .def_property_readonly("dofs", [](const Grasp& g) { return dof_dict(*g.hand, g.result.state.dofs); },
                             "{dof name: final value}, rad or m.")
      .def_property_readonly("dof_values", [](const Grasp& g) { return vector_array(g.result.state.dofs); },
                             "The final DOF values in Hand.dofs order.")
      .def_property_readonly("joints", [](const Grasp& g) { return vector_array(g.result.joints); },
                             "Final joint values.")
      .def_property_readonly(
          "contacts",
          [](const Grasp& g) {
            const auto qc = sim::quality_contacts(g.result.contacts, g.T_world_object, quality::Contact{});
            py::array_t<double> out({static_cast<py::ssize_t>(qc.size()), py::ssize_t{6}});
            auto o = out.mutable_unchecked<2>();
            for (std::size_t i = 0; i < qc.size(); ++i)
              for (int k = 0; k < 3; ++k) {
                o(i, k) = qc[i].position[k];
                o(i, 3 + k) = qc[i].normal[k];
              }
            return out;
          },
          "(K, 6): position and outward object normal of each object contact, object frame (m).")
      .def_property_readonly(
          "links_in_contact",
          [](const Grasp& g) {
            std::vector<std::string> names;
            for (int l : g.result.links_in_contact) names.push_back(g.hand->links[l].name);
            return names;
          },
          "Names of the links touching the object or the table.")
      .def_property_readonly(
          "tactile",
          [](py::object self) {
            const auto& f = self.cast<const Grasp&>().tactile.frame.forces;
            return view(f.data(), {static_cast<py::ssize_t>(f.size())}, self);
          },
          "Read-only view of the cell readings (N), one per tactile cell (Hand.cell_pads), no copy.")
      .def_property_readonly(
          "tactile_contacts",
          [](const Grasp& g) {
            const auto& c = g.tactile.contacts;
            py::array_t<double> out({static_cast<py::ssize_t>(c.size()), py::ssize_t{9}});
            auto o = out.mutable_unchecked<2>();
            for (std::size_t i = 0; i < c.size(); ++i) {
              const double row[9] = {double(c[i].cell), c[i].position.x(), c[i].position.y(), c[i].position.z(),
                                     c[i].orientation.x(), c[i].orientation.y(), c[i].orientation.z(),
                                     c[i].orientation.w(), c[i].force};
              for (int k = 0; k < 9; ++k) o(i, k) = row[k];
            }
            return out;
          },
          "(M, 9) activated cells (Eq. 1), palm frame: cell, x, y, z, qx, qy, qz, qw, force (N).")
      .def_property_readonly("pads_in_contact", [](const Grasp& g) { return g.tactile.pads_in_contact; })
      .def_property_readonly("palm_pose", [](const Grasp& g) { return matrix(g.result.T_world_palm); },
                             "4 x 4 final palm pose in the scene's world frame (free space: the object frame).")
      .def_property_readonly("start_palm_pose", [](const Grasp& g) { return matrix(g.start.T_object_palm); },
                             "4 x 4 palm pose before the approach, object frame.")
      .def_property_readonly("object_pose", [](const Grasp& g) { return matrix(g.T_world_object); },
                             "4 x 4 object pose in the world frame.")
      .def_property_readonly("approach_travel", [](const Grasp& g) { return g.result.approach_travel; }, "m.")
      .def_property_readonly("seconds", [](const Grasp& g) { return g.result.seconds; }, "Autograsp wall time.")
      .def("to_yaml", [](const Grasp& g) { return sim::grasp_to_yaml(g.start, *g.hand); },
           "The grasp-file text (start pose and DOFs) that `tactigrasp grasp --grasp FILE` replays.")
      .def(
          "to_html",
          [](const Grasp& g, const std::string& path, std::size_t max_triangles) {
            const sim::Scene scene(*g.hand, g.object, g.table, g.T_world_object);
            viz::ViewOptions options;
            options.max_triangles = max_triangles;
            viz::write_html(path, viz::grasp_page(scene, viz::grasp_state(scene, g.result), options),
                            {shipped("viewer").string()});
          },
          py::arg("path"), py::arg("max_triangles") = viz::ViewOptions{}.max_triangles,
          "Writes the grasp's 3-D page, as `tactigrasp view grasp` does: one self-contained HTML file (no server, "
          "no network) with the object, hand, contacts, friction cones, tactile cells and their legend, epsilon "
          "and volume. Objects above max_triangles are decimated for display.")
      .def("__repr__", [](const Grasp& g) {
        return std::string("<tactigrasp.Grasp ") + sim::status_name(g.result.status) + ": " +
               std::to_string(g.result.contacts.size()) + " contacts, " +
               std::to_string(g.tactile.pads_in_contact) + " pads in contact>";
      });

  py::class_<Planned>(m, "PlannedGrasp", "A grasp found by Scene.plan, re-evaluated from its grasp-file text.")
      .def_property_readonly("epsilon", [](const Planned& p) { return p.grasp.evaluation.epsilon; })
      .def_property_readonly("volume",
                             [](const Planned& p) {
                               const auto& e = p.grasp.evaluation;
                               return e.volume_computed ? std::optional(e.volume) : std::nullopt;
                             })
      .def_property_readonly("energy", [](const Planned& p) { return p.grasp.evaluation.energy; },
                             "The planner's energy (minimised).")
      .def_property_readonly("status", [](const Planned& p) { return planning::to_string(p.grasp.evaluation.status); },
                             "force_closure, no_force_closure or infeasible.")
      .def_property_readonly("grasp_status",
                             [](const Planned& p) { return sim::status_name(p.grasp.evaluation.grasp_status); })
      .def_property_readonly("contacts", [](const Planned& p) { return p.grasp.evaluation.contacts; })
      .def_property_readonly("dofs", [](const Planned& p) { return dof_dict(*p.hand, p.grasp.grasp.dofs); },
                             "Pre-shape DOF values.")
      .def_property_readonly("palm_pose", [](const Planned& p) { return matrix(p.grasp.grasp.T_object_palm); },
                             "4 x 4 palm start pose, object frame.")
      .def_property_readonly("x", [](const Planned& p) { return vector_array(p.grasp.x); },
                             "The search-space point (amplitudes, roll, pitch, yaw, x, y, z).")
      .def("to_yaml", [](const Planned& p) { return p.grasp.yaml; }, "Its grasp-file text (plan --out writes it).")
      .def("__repr__", [](const Planned& p) {
        return "<tactigrasp.PlannedGrasp epsilon " + std::to_string(p.grasp.evaluation.epsilon) + ">";
      });

  py::class_<Plan>(m, "PlanResult", "The result of Scene.plan.")
      .def_property_readonly("status", [](const Plan& p) { return planning::to_string(p.plan.result.status); },
                             "ok, below_target or no_force_closure.")
      .def_property_readonly("message", [](const Plan& p) { return p.plan.result.message; })
      .def_property_readonly("mode", [](const Plan& p) { return planning::to_string(p.mode); })
      .def_property_readonly("best",
                             [](const Plan& p) {
                               std::vector<Planned> out;
                               for (const auto& g : p.plan.result.best) out.push_back({p.hand, g});
                               return out;
                             },
                             "Distinct force-closure grasps, best first.")
      .def_property_readonly("evaluations", [](const Plan& p) { return p.plan.result.evaluations; })
      .def_property_readonly("seconds", [](const Plan& p) { return p.plan.result.seconds; })
      .def_property_readonly("evaluations_per_second", [](const Plan& p) { return p.plan.result.evaluations_per_second; })
      .def_property_readonly("starts", [](const Plan& p) { return p.plan.starts; })
      .def_property_readonly(
          "trace",
          [](const Plan& p) {
            const auto& t = p.plan.result.trace;
            py::array_t<double> out({static_cast<py::ssize_t>(t.size()), py::ssize_t{4}});
            auto o = out.mutable_unchecked<2>();
            for (std::size_t i = 0; i < t.size(); ++i) {
              o(i, 0) = static_cast<double>(t[i].evaluation);
              o(i, 1) = t[i].seconds;
              o(i, 2) = t[i].best_energy;
              o(i, 3) = t[i].best_epsilon;
            }
            return out;
          },
          "(T, 4) convergence trace: evaluation, seconds, best energy, best epsilon.")
      .def("__repr__", [](const Plan& p) {
        return std::string("<tactigrasp.PlanResult ") + planning::to_string(p.plan.result.status) + ": " +
               std::to_string(p.plan.result.evaluations) + " evaluations>";
      });

  py::class_<Lift>(m, "LiftResult", "The ODE lift-and-shake test of a grasp (Scene.lift).")
      .def_property_readonly("status", [](const Lift& l) { return physics::status_name(l.result.status); },
                             "ok, unstable_simulation, ode_error or crashed.")
      .def_property_readonly("message", [](const Lift& l) { return l.result.message; })
      .def_property_readonly("score", [](const Lift& l) { return l.result.score; },
                             "0 fell, 0.5 moved in the hand, 1 held.")
      .def_property_readonly("fell", [](const Lift& l) { return l.result.fell; })
      .def_property_readonly("moved", [](const Lift& l) { return l.result.moved; })
      .def_property_readonly("peak_slip_mm", [](const Lift& l) { return l.result.peak_slip_distance * 1e3; })
      .def_property_readonly("peak_slip_deg", [](const Lift& l) { return l.result.peak_slip_angle * 180.0 / M_PI; })
      .def_property_readonly("rise", [](const Lift& l) { return l.result.rise; }, "m.")
      .def_property_readonly("joint_limit", [](const Lift& l) { return vector_array(l.result.joint_limit); },
                             "Per joint (the order of Grasp.joints): the bound on its drive's torque (N m) or force (N).")
      .def_property_readonly("peak_joint_effort", [](const Lift& l) { return vector_array(l.result.peak_joint_effort); },
                             "Per joint: the largest torque (force) its feedback measured from the squeeze on.")
      .def_property_readonly("options", [](const Lift& l) { return to_python(physics::to_json(l.options)); },
                             "Every lift option as used (the lift JSON's options).")
      .def("as_dict", [](const Lift& l) { return to_python(physics::to_json(l.result)); },
           "The result as `tactigrasp lift --json` writes its \"lift\" object.")
      .def("__repr__", [](const Lift& l) {
        return std::string("<tactigrasp.LiftResult ") + physics::status_name(l.result.status) + ": score " +
               std::to_string(l.result.score) + ">";
      });

  py::class_<Scene>(m, "Scene", "A hand, an object, optionally a table on z = 0, and their collision world.")
      .def(py::init(&make_scene), py::arg("hand"), py::arg("obj"), py::arg("table") = false,
           "table=False: the world is the object frame; table=True: the object stands on z = 0 and the table blocks "
           "the hand.")
      .def_property_readonly("hand", [](const Scene& s) { return Hand{s.hand, s.hand_directory}; })
      .def_property_readonly("object", [](const Scene& s) { return Object{s.scene->object_ptr()}; })
      .def_property_readonly("table", [](const Scene& s) { return s.scene->table().has_value(); })
      .def_property_readonly("object_pose", [](const Scene& s) { return matrix(s.scene->nominal_object_pose()); },
                             "4 x 4 object pose in the world frame.")
      .def(
          "grasp",
          [](const Scene& s, const py::object& approach_dir, double roll, std::optional<double> spread,
             const py::object& grasp_file, bool approach) {
            const sim::GraspSpec start = start_of(s, approach_dir, roll, spread, grasp_file);
            py::gil_scoped_release release;
            std::lock_guard lock(*s.mutex);
            return execute(s, *s.scene, start, approach);
          },
          py::kw_only(), py::arg("approach_dir") = py::none(), py::arg("roll") = 0.0, py::arg("spread") = py::none(),
          py::arg("grasp_file") = py::none(), py::arg("approach") = true,
          "Places the palm outside the object on the ray from its centre of mass along approach_dir (default +x), "
          "rolled by roll (rad), the spread DOF at spread (rad; default the hand's), or at a grasp file's pose (a "
          "path, a Grasp or a PlannedGrasp), approaches to contact and closes (as `tactigrasp grasp`).")
      .def("grasp_batch", &grasp_batch, py::arg("approach_dirs"), py::arg("rolls") = py::none(),
           py::arg("spreads") = py::none(), py::kw_only(), py::arg("threads") = 0, py::arg("approach") = true,
           "Many grasps in one call, in parallel (threads; 0: the OpenMP default) with the GIL released: "
           "approach_dirs (N, 3), rolls (N,), spreads (N,). The same results as Scene.grasp one by one.")
      .def("quality", &grasp_quality, py::arg("grasp"), py::kw_only(), py::arg("contact_model") = "point",
           py::arg("mu") = py::none(), py::arg("measure") = "epsilon",
           "Wrench-space quality of a grasp of this scene (as `tactigrasp quality`): point contacts (8-edge cones) "
           "or soft contacts; mu default the object's friction; measure epsilon, volume or graspit.")
      .def("plan", &plan, py::kw_only(), py::arg("mode") = "local", py::arg("algorithm") = "LN_BOBYQA",
           py::arg("max_evaluations") = 2000, py::arg("seed") = 1, py::arg("from_grasp") = py::none(),
           py::arg("target_epsilon") = 0.0, py::arg("measure") = "epsilon", py::arg("starts") = 0,
           py::arg("num_best") = 5, py::arg("threads") = 0, py::arg("max_seconds") = 0.0,
           py::arg("approach_dir") = py::none(), py::arg("roll") = 0.0, py::arg("spread") = py::none(),
           py::arg("approach") = true, py::arg("experience") = py::none(), py::arg("k_starts") = 4,
           "Plans a grasp (as `tactigrasp plan`): mode local (around the start), warm (tight bounds around "
           "from_grasp) or global; the start is from_grasp (a path, Grasp or PlannedGrasp) or the palm from "
           "approach_dir, roll and spread. With experience (an ExperienceDB) and from_grasp a failed grasp: "
           "also from the k_starts nearest stable grasps (Eq. 6), each moved by the adjustment its local "
           "experience infers (Algorithm 1), as `plan --experience`.")
      .def("lift", &lift, py::arg("grasp"), py::kw_only(), py::arg("seed") = 1,
           "The ODE lift-and-shake test of a grasp of this scene (as `tactigrasp lift`, in a forked process); "
           "keyword arguments set any lift option by its schema name (`tactigrasp schema lift-options`), e.g. "
           "worm_lock=True, shake_deg=30; an unknown name raises ValueError.")
      .def("_bench_grasp", &bench_grasp, py::arg("approach_dir"), py::arg("repeat"),
           "Mean seconds of the same grasp in C++ (for bench/python_bindings.py).")
      .def("__repr__", [](const Scene& s) {
        return "<tactigrasp.Scene " + s.hand->name + " on " + s.scene->object().info.name +
               (s.scene->table() ? ", table>" : ">");
      });
}

}  // namespace tg::python
