#pragma once
// Shared by the binding files: the Python-side holders of library objects, array checks
// and conversions. The bindings only bind arguments to library calls; every computation is
// the library's, so Python and the command line give the same numbers.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <filesystem>
#include <memory>
#include <mutex>
#include <optional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "tactigrasp/core/pose.hpp"
#include "tactigrasp/experience/database.hpp"
#include "tactigrasp/geometry/objects.hpp"
#include "tactigrasp/hand/hand_model.hpp"
#include "tactigrasp/quality/quality.hpp"
#include "tactigrasp/sim/autograsp.hpp"
#include "tactigrasp/sim/placement.hpp"
#include "tactigrasp/sim/scene.hpp"
#include "tactigrasp/sim/tactile.hpp"

namespace tg::python {

namespace py = pybind11;

/// A float64 array, C order (converted from any numeric input).
using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

/// The data directory the package was imported from (set by __init__.py), the hint of
/// tg::data_path: $TACTIGRASP_DATA_DIR still comes first.
std::filesystem::path& data_hint();
std::filesystem::path shipped(const std::string& relative);

/// Raises FileNotFoundError naming `what` and the path when nothing is at `path`.
void require_exists(const std::string& path, const std::string& what);

/// ValueError unless `a` has `ndim` dimensions, the given sizes (-1: any) and finite values.
void check_array(const Array& a, const std::string& name, std::initializer_list<py::ssize_t> shape);

/// A JSON value as the Python object json.loads gives (floats round-trip exactly).
py::object to_python(const nlohmann::json& j);
/// A Python value of plain types (dict, list, str, bool, int, float, None) as JSON.
nlohmann::json to_json(const py::handle& value, const std::string& name);

/// A read-only array over memory that `owner` keeps alive (no copy).
py::array view(const double* data, std::vector<py::ssize_t> shape, py::handle owner);
py::array matrix(const Pose& T);  ///< 4 x 4, a copy

/// A wrench-space quality; with the measure's value and the friction used for a grasp.
struct Quality {
  quality::QualityResult result;
  std::optional<std::string> measure;
  std::optional<double> value, mu;
};

struct Hand {
  std::shared_ptr<const hand::HandModel> model;
  std::string directory;
};

struct Object {
  std::shared_ptr<const geometry::ResolvedObject> resolved;
};

/// A tactile-experience database as read (Scene.plan warm-starts from it, ExperienceDB.query).
struct ExperienceDB {
  std::shared_ptr<const experience::ExperienceData> data;
  std::string path;
};

/// A scene and the hand it points to; the sensor is read-only and shared by copies.
/// `mutex` serialises calls that move the scene's collision world (or its copies).
/// `copies` are the extra threads' scenes of grasp_batch, kept between calls: copying a
/// scene builds a new collision world (docs/results/python-bindings.md).
struct Scene {
  std::shared_ptr<const hand::HandModel> hand;
  std::string hand_directory;
  std::shared_ptr<sim::Scene> scene;
  std::shared_ptr<const sim::TactileSensor> sensor;
  std::shared_ptr<std::mutex> mutex = std::make_shared<std::mutex>();
  std::shared_ptr<std::vector<std::unique_ptr<sim::Scene>>> copies =
      std::make_shared<std::vector<std::unique_ptr<sim::Scene>>>();
};

/// An executed grasp: where it started (object frame), the autograsp result (world frame),
/// the object's pose and the pads' reading, as `tactigrasp grasp` reports them.
struct Grasp {
  std::shared_ptr<const hand::HandModel> hand;
  std::shared_ptr<const geometry::ResolvedObject> object;
  sim::GraspSpec start;
  sim::AutograspResult result;
  Pose T_world_object = Pose::Identity();
  std::optional<sim::Table> table;  ///< the scene's, for the viewer page
  sim::TactileReading tactile;
};

void bind_core(py::module_& m);   // errors, quality, hands and objects, progress
void bind_scene(py::module_& m);  // Scene, Grasp, planning, lift
void bind_learning(py::module_& m);  // StabilityModel, ExperienceDB, run

}  // namespace tg::python
