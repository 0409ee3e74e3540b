// The stability classifier and the tactile-experience database: learning::StabilityModel,
// experience::load_experience, make_index, signature, compute_adjustment.
#include <cmath>

#include "bindings.hpp"
#include "tactigrasp/core/json.hpp"
#include "tactigrasp/experience/adjustment.hpp"
#include "tactigrasp/experience/database.hpp"
#include "tactigrasp/experience/distance.hpp"
#include "tactigrasp/experiments/closed_loop_run.hpp"
#include "tactigrasp/learning/stability.hpp"

namespace tg::python {

namespace {

struct Model {
  std::shared_ptr<const learning::StabilityModel> model;
  std::string path;
};

struct Query {
  experience::AdjustResult result;
  std::vector<int> stable_ids;  ///< the database ids of result.stable
  std::vector<std::string> objects;
  std::optional<int> chosen_id;
  Pose T_object_goal = Pose::Identity();
};

Model load_model(const std::optional<std::string>& path) {
  const std::string dir = path ? *path : shipped("models/stability").string();
  require_exists(dir, "stability model");
  py::gil_scoped_release release;
  return {std::make_shared<const learning::StabilityModel>(learning::StabilityModel::load(dir)), dir};
}

ExperienceDB open_db(const std::string& path) {
  require_exists(path, "experience database");
  py::gil_scoped_release release;
  return {std::make_shared<const experience::ExperienceData>(experience::load_experience(path)), path};
}

const Grasp& as_grasp(const py::object& grasp) {
  if (!py::isinstance<Grasp>(grasp)) throw py::value_error("grasp: expected a tactigrasp.Grasp (Scene.grasp)");
  return grasp.cast<const Grasp&>();
}

// As `tactigrasp experience query`: the grasp's Eq. 1 contacts and selected DOFs against
// the stable grasps of every object (object=None) or of one.
Query query(const ExperienceDB& db, const py::object& grasp, int k, int local, const std::optional<std::string>& object) {
  const Grasp& g = as_grasp(grasp);
  const auto& data = *db.data;
  const auto& hand = *g.hand;
  if (!data.stable.empty() && data.stable[0].dofs.size() != static_cast<Eigen::Index>(hand.dofs.size()))
    throw py::value_error(db.path + ": built for another hand (DOF count differs from " + hand.name + ")");
  int object_id = -1;
  if (object) {
    for (const auto& o : data.objects)
      if (o.name == *object) object_id = o.id;
    if (object_id < 0) throw py::value_error("object: '" + *object + "' is not in " + db.path);
  }
  experience::AdjustOptions ao;
  ao.k = k;
  ao.local = local;
  ao.validate();
  py::gil_scoped_release release;
  const auto sel = experience::selected_dofs(hand);
  const experience::GraspSignature gx =
      experience::signature(g.tactile.contacts, experience::selected_values(sel, g.result.state.dofs));
  std::vector<int> ids;
  const experience::ExperienceIndex index = experience::make_index(data, object_id, &ids);
  Query q;
  q.result = experience::compute_adjustment(index, gx, ao);
  auto name_of = [&](int id) {
    for (const auto& o : data.objects)
      if (o.id == id) return o.name;
    return std::to_string(id);
  };
  for (const auto& n : q.result.stable) {
    const auto& s = data.stable[ids[n.index]];
    q.stable_ids.push_back(s.id);
    q.objects.push_back(name_of(s.object_id));
  }
  if (q.result.chosen >= 0) q.chosen_id = data.stable[ids[q.result.chosen]].id;
  q.T_object_goal = g.T_world_object.inverse() * g.result.T_world_palm * q.result.adjustment.motion;
  return q;
}

// A Python callable as a progress sink: called with the GIL; its first exception is kept
// (later counts are dropped) and raised when the library call returns.
struct Sink {
  py::object callback;
  std::exception_ptr error;
};

ProgressSink progress_sink(const std::shared_ptr<Sink>& sink) {
  if (sink->callback.is_none()) return {};
  return [sink](const std::string& label, std::uint64_t done, std::uint64_t total) {
    py::gil_scoped_acquire gil;
    if (sink->error) return;
    try {
      sink->callback(label, done, total);
    } catch (...) {
      sink->error = std::current_exception();
    }
  };
}

py::object run(const std::string& problem, const std::string& out, std::optional<int> trials,
               std::optional<std::uint64_t> seed, int jobs, const std::optional<std::string>& db,
               const std::optional<std::string>& model, const std::vector<std::string>& sets, bool fresh, bool plots,
               bool quiet, const std::string& build_id, const py::object& progress) {
  require_exists(problem, "problem file");
  if (db) require_exists(*db, "experience database");
  if (model) require_exists(*model, "stability model");
  if (trials && *trials < 1) throw py::value_error("trials: expected >= 1");
  if (seed && *seed < 1) throw py::value_error("seed: expected >= 1");
  experiments::ClosedLoopRunRequest r;
  r.problem = problem;
  r.sets = sets;
  r.out = out;
  r.db = db.value_or("");
  r.model = model.value_or("");
  r.default_hand = shipped("models/hands/barrett_bh8_280").string();
  r.default_catalog = shipped("models/objects/objects.yaml").string();
  r.default_model = shipped("models/stability").string();
  r.options.threads = jobs;
  r.options.progress = !quiet;
  r.options.trials_override = trials.value_or(0);
  r.options.seed_override = seed.value_or(0);
  r.build_id = build_id;
  r.fresh = fresh;
  r.plots = plots;
  const auto sink = std::make_shared<Sink>(Sink{progress, nullptr});
  r.options.progress_sink = progress_sink(sink);
  nlohmann::json results;
  {
    py::gil_scoped_release release;
    results = experiments::run_closed_loop_problem(r).results;
  }
  r.options.progress_sink = nullptr;
  if (sink->error) std::rethrow_exception(sink->error);
  return to_python(results);
}

}  // namespace

void bind_learning(py::module_& m) {
  m.def("_run", &run, py::arg("problem"), py::arg("out"), py::arg("trials"), py::arg("seed"), py::arg("jobs"),
        py::arg("db"), py::arg("model"), py::arg("sets"), py::arg("fresh"), py::arg("plots"), py::arg("quiet"),
        py::arg("build_id"), py::arg("progress"),
        "experiments::run_closed_loop_problem (tactigrasp.run is the documented interface).");

  py::class_<Model>(m, "StabilityModel", "The grasp-stability classifier: bag-of-words tactile feature and an SVM or boosted trees.")
      .def_static("load", &load_model, py::arg("path") = py::none(),
                  "A model folder (`tactigrasp stability train --out`); None: the shipped one.")
      .def_readonly("path", &Model::path)
      .def(
          "predict",
          [](const Model& m, const py::object& grasp) {
            const Grasp& g = as_grasp(grasp);
            m.model->check_hand(*g.hand);
            py::gil_scoped_release release;
            const learning::StabilityPrediction p = m.model->predict(g.tactile.contacts, g.result.joints);
            return std::make_tuple(p.stable, p.decision_value);
          },
          py::arg("grasp"),
          "(stable, decision_value) of an executed grasp from its tactile contacts (as `tactigrasp stability "
          "predict`); stable: decision_value above the model's threshold (0 unless training chose one).")
      .def("__repr__", [](const Model& m) { return "<tactigrasp.StabilityModel " + m.path + ">"; });

  py::class_<Query>(m, "ExperienceQuery", "Algorithms 1 and 3 for one grasp: neighbours, decision, adjustment.")
      .def_property_readonly("decision", [](const Query& q) { return experience::to_string(q.result.decision); },
                             "close_enough, adjust or explore.")
      .def_property_readonly(
          "distances",
          [](const Query& q) {
            py::array_t<double> out(static_cast<py::ssize_t>(q.result.stable.size()));
            auto o = out.mutable_unchecked<1>();
            for (std::size_t i = 0; i < q.result.stable.size(); ++i) o(i) = q.result.stable[i].distance;
            return out;
          },
          "Eq. 6 distances (m) of the k nearest stable grasps, ascending.")
      .def_readonly("stable_ids", &Query::stable_ids, "Their ids in the database.")
      .def_readonly("objects", &Query::objects, "Their objects.")
      .def_readonly("chosen", &Query::chosen_id, "The stable grasp whose local experience was used (None: none).")
      .def_property_readonly("used", [](const Query& q) { return q.result.used; }, "Algorithm 3's M.")
      .def_property_readonly("nearest_local", [](const Query& q) { return q.result.nearest_local; }, "m.")
      .def_property_readonly("motion", [](const Query& q) { return matrix(q.result.adjustment.motion); },
                             "4 x 4 adjustment: the goal palm pose in the current palm frame.")
      .def_property_readonly("goal_palm_pose", [](const Query& q) { return matrix(q.T_object_goal); },
                             "4 x 4 goal palm pose in the object frame.")
      .def_property_readonly(
          "selected_change",
          [](const Query& q) {
            const auto& v = q.result.adjustment.selected;
            return py::array_t<double>(v.size(), v.data());
          },
          "Change of the selected DOFs (Barrett: spread), rad.")
      .def_property_readonly("identity", [](const Query& q) { return q.result.adjustment.is_identity(); })
      .def("__repr__", [](const Query& q) {
        return std::string("<tactigrasp.ExperienceQuery ") + experience::to_string(q.result.decision) + ">";
      });

  py::class_<ExperienceDB>(m, "ExperienceDB", "A tactile-experience database (`tactigrasp experience build`).")
      .def_static("open", &open_db, py::arg("path"), "Opens an experience SQLite file.")
      .def_readonly("path", &ExperienceDB::path)
      .def_property_readonly(
          "objects",
          [](const ExperienceDB& db) {
            std::vector<std::string> names;
            for (const auto& o : db.data->objects) names.push_back(o.name);
            return names;
          })
      .def_property_readonly("stable_grasps", [](const ExperienceDB& db) { return db.data->stable.size(); })
      .def("query", &query, py::arg("grasp"), py::kw_only(), py::arg("k") = experience::AdjustOptions{}.k,
           py::arg("local") = experience::AdjustOptions{}.local, py::arg("object") = py::none(),
           "The k nearest stable grasps of an executed grasp and the adjustment from their local experience "
           "(Algorithms 1-3, as `tactigrasp experience query`); object: only that object's grasps.")
      .def("__repr__", [](const ExperienceDB& db) {
        return "<tactigrasp.ExperienceDB " + db.path + ": " + std::to_string(db.data->stable.size()) +
               " stable grasps>";
      });
}

}  // namespace tg::python
