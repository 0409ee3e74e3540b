// The _tactigrasp extension module: errors, wrench-space quality, hands and objects.
#include <cmath>
#include <cstdio>
#include <cstring>

#include "bindings.hpp"
#include "tactigrasp/core/data_dir.hpp"
#include "tactigrasp/core/error.hpp"
#include "tactigrasp/geometry/trimesh.hpp"
#include "tactigrasp/quality/quality.hpp"
#include "tactigrasp/sim/scene.hpp"

namespace tg::python {

namespace fs = std::filesystem;

fs::path& data_hint() {
  static fs::path hint;
  return hint;
}

fs::path shipped(const std::string& relative) { return data_path(relative, data_hint()); }

void require_exists(const std::string& path, const std::string& what) {
  if (!fs::exists(path)) {
    PyErr_SetObject(PyExc_FileNotFoundError,
                    py::make_tuple(ENOENT, what + ": no such file or directory: " + path, path).ptr());
    throw py::error_already_set();
  }
}

void check_array(const Array& a, const std::string& name, std::initializer_list<py::ssize_t> shape) {
  auto describe = [&] {
    std::string s = "(";
    for (std::size_t i = 0; i < shape.size(); ++i)
      s += (i ? ", " : "") + (shape.begin()[i] < 0 ? std::string("N") : std::to_string(shape.begin()[i]));
    return s + (shape.size() == 1 ? ",)" : ")");
  };
  std::string got = "(";
  for (py::ssize_t i = 0; i < a.ndim(); ++i) got += (i ? ", " : "") + std::to_string(a.shape(i));
  got += a.ndim() == 1 ? ",)" : ")";
  bool ok = a.ndim() == static_cast<py::ssize_t>(shape.size());
  for (py::ssize_t i = 0; ok && i < a.ndim(); ++i) ok = shape.begin()[i] < 0 || a.shape(i) == shape.begin()[i];
  if (!ok) throw py::value_error(name + ": expected an array of shape " + describe() + ", got " + got);
  const double* d = a.data();
  for (py::ssize_t i = 0; i < a.size(); ++i)
    if (!std::isfinite(d[i])) throw py::value_error(name + ": expected finite numbers, found " + std::to_string(d[i]));
}

py::object to_python(const nlohmann::json& j) { return py::module_::import("json").attr("loads")(j.dump()); }

nlohmann::json to_json(const py::handle& v, const std::string& name) {
  if (v.is_none()) return nullptr;
  if (py::isinstance<py::bool_>(v)) return v.cast<bool>();
  if (py::isinstance<py::int_>(v)) return v.cast<long long>();
  if (py::isinstance<py::float_>(v)) return v.cast<double>();
  if (py::isinstance<py::str>(v)) return v.cast<std::string>();
  if (py::isinstance<py::dict>(v)) {
    nlohmann::json j = nlohmann::json::object();
    for (const auto& [k, x] : v.cast<py::dict>()) j[py::str(k).cast<std::string>()] = to_json(x, name);
    return j;
  }
  if (py::isinstance<py::list>(v) || py::isinstance<py::tuple>(v) || py::isinstance<py::array>(v)) {
    nlohmann::json j = nlohmann::json::array();
    for (const auto& x : v) j.push_back(to_json(x, name));
    return j;
  }
  if (py::hasattr(v, "item")) return to_json(v.attr("item")(), name);  // numpy scalars
  throw py::value_error(name + ": unsupported value " + py::repr(v).cast<std::string>() +
                        " (expected a bool, number, string or list)");
}

py::array view(const double* data, std::vector<py::ssize_t> shape, py::handle owner) {
  py::array a(py::dtype::of<double>(), shape, data, owner);
  py::detail::array_proxy(a.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return a;
}

py::array matrix(const Pose& T) {
  py::array_t<double> out({4, 4});
  auto m = out.mutable_unchecked<2>();
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) m(i, j) = T.matrix()(i, j);
  return out;
}

namespace {

// tg::Error is bad input (a file, a field, a value): ValueError with the library's message.
void translate_errors() {
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const Error& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    }
  });
}

Hand load_hand(const std::string& name_or_dir) {
  // A path (it exists, or has a slash) or a shipped hand's name.
  const bool path = fs::exists(name_or_dir) || name_or_dir.find('/') != std::string::npos;
  std::string dir = name_or_dir;
  if (!path) {
    const fs::path hands = shipped("models/hands");
    dir = (hands / name_or_dir).string();
    if (!fs::is_directory(dir)) {
      std::string names;
      for (const auto& e : fs::directory_iterator(hands))
        if (e.is_directory()) names += (names.empty() ? "" : ", ") + e.path().filename().string();
      require_exists(dir, "hand '" + name_or_dir + "' (not a directory, nor a shipped hand: " + names + ")");
    }
  }
  require_exists(dir, "hand directory");
  if (!fs::is_directory(dir)) throw py::value_error(dir + ": a hand is a directory (hand.yaml and its URDF)");
  py::gil_scoped_release release;
  return {std::make_shared<const hand::HandModel>(hand::HandModel::load(dir)), fs::absolute(dir).string()};
}

Object load_object(const std::string& name_or_path, std::optional<double> scale_to) {
  // As geometry::resolve_object: an existing file, or anything with a slash or an
  // extension, is a mesh file; otherwise a catalog name.
  const bool path = fs::exists(name_or_path) || name_or_path.find('/') != std::string::npos ||
                    fs::path(name_or_path).has_extension();
  if (path) require_exists(name_or_path, "mesh file");
  if (scale_to && !(*scale_to > 0 && std::isfinite(*scale_to)))
    throw py::value_error("scale_to: expected a length > 0 in metres, got " + std::to_string(*scale_to));
  geometry::ResolveOptions ro;
  ro.catalog_path = shipped("models/objects/objects.yaml").string();
  ro.scale_to = scale_to.value_or(0.0);
  ro.recentre = scale_to.has_value();
  py::gil_scoped_release release;
  return {sim::load_object(name_or_path, ro)};
}

Object object_from_arrays(const Array& V, const py::array_t<long long, py::array::c_style | py::array::forcecast>& F,
                          std::optional<double> mass, double density, double friction, const std::string& name) {
  check_array(V, "V", {-1, 3});
  if (F.ndim() != 2 || F.shape(1) != 3)
    throw py::value_error("F: expected an integer array of shape (M, 3), got " + std::to_string(F.ndim()) +
                          " dimensions");
  if (V.shape(0) < 4 || F.shape(0) < 4)
    throw py::value_error("V, F: an empty or degenerate mesh (" + std::to_string(V.shape(0)) + " vertices, " +
                          std::to_string(F.shape(0)) + " faces; a closed solid needs at least 4 of each)");
  if (mass && !(*mass > 0 && std::isfinite(*mass))) throw py::value_error("mass: expected kg > 0");
  if (!(density > 0 && std::isfinite(density))) throw py::value_error("density: expected kg/m^3 > 0");
  if (!(friction >= 0 && std::isfinite(friction))) throw py::value_error("friction: expected a coefficient >= 0");
  geometry::TriMesh mesh;
  const double* v = V.data();
  for (py::ssize_t i = 0; i < V.shape(0); ++i) mesh.vertices.emplace_back(v[3 * i], v[3 * i + 1], v[3 * i + 2]);
  const long long* f = F.data();
  const auto n = static_cast<long long>(V.shape(0));
  for (py::ssize_t i = 0; i < F.shape(0); ++i) {
    std::array<int, 3> face{};
    for (int k = 0; k < 3; ++k) {
      const long long idx = f[3 * i + k];
      if (idx < 0 || idx >= n)
        throw py::value_error("F: face " + std::to_string(i) + " names vertex " + std::to_string(idx) +
                              " (expected 0 to " + std::to_string(n - 1) + ")");
      face[k] = static_cast<int>(idx);
    }
    mesh.faces.push_back(face);
  }
  py::gil_scoped_release release;
  return {std::make_shared<const geometry::ResolvedObject>(
      geometry::object_from_mesh(std::move(mesh), name, density, friction, mass.value_or(0.0)))};
}

}  // namespace

void bind_core(py::module_& m) {
  translate_errors();
  m.def("_set_data_dir", [](const std::string& dir) { data_hint() = dir; },
        "Sets the data directory hint (called by __init__.py; $TACTIGRASP_DATA_DIR still comes first).");
  m.def("data_dir", [] { return data_dir(data_hint()).string(); },
        "The data directory in use: $TACTIGRASP_DATA_DIR if set, else the share/tactigrasp next to the package.");

  py::class_<Quality>(m, "Quality", "A wrench-space quality (Ferrari-Canny epsilon, GWS volume).")
      .def_property_readonly("status", [](const Quality& q) { return quality::to_string(q.result.status); },
                             "ok, not_force_closure, lower_dimensional, too_large or invalid_input.")
      .def_property_readonly("epsilon", [](const Quality& q) { return q.result.epsilon; },
                             "Radius of the largest origin-centred ball in the GWS (0 without force closure).")
      .def_property_readonly(
          "volume",
          [](const Quality& q) { return q.result.volume_computed ? std::optional(q.result.volume) : std::nullopt; },
          "GWS volume, None when not computed (epsilon_only).")
      .def_property_readonly("facets", [](const Quality& q) { return q.result.facets; }, "Hull facets.")
      .def_property_readonly("points", [](const Quality& q) { return q.result.points; }, "Wrenches.")
      .def_property_readonly("message", [](const Quality& q) { return q.result.message; })
      .def_readonly("measure", &Quality::measure, "The measure named in Scene.quality (None for wrench sets).")
      .def_readonly("value", &Quality::value, "That measure's value.")
      .def_readonly("mu", &Quality::mu, "The friction coefficient used (None for wrench sets).")
      .def("__repr__", [](const Quality& q) {
        return std::string("<tactigrasp.Quality ") + quality::to_string(q.result.status) +
               ": epsilon " + std::to_string(q.result.epsilon) + ", volume " +
               (q.result.volume_computed ? std::to_string(q.result.volume) : std::string("None")) + ">";
      });

  m.def(
      "evaluate_wrenches",
      [](const Array& W, bool epsilon_only) {
        check_array(W, "W", {-1, 6});
        // (N, 6) in C order is the library's 6 x N column-major wrench set.
        const quality::WrenchSet w = Eigen::Map<const quality::WrenchSet>(W.data(), 6, W.shape(0));
        quality::QualityOptions o;
        o.epsilon_only = epsilon_only;
        py::gil_scoped_release release;
        return Quality{quality::evaluate(w, o), {}, {}, {}};
      },
      py::arg("W"), py::arg("epsilon_only") = false,
      "Epsilon and volume of the wrench space spanned by the rows of W (N, 6): force, torque.");

  py::class_<Hand>(m, "Hand", "A hand model: URDF kinematics, DOFs, tactile pads (load_hand).")
      .def_property_readonly("name", [](const Hand& h) { return h.model->name; }, "The hand's name.")
      .def_property_readonly("directory", [](const Hand& h) { return h.directory; }, "The hand directory loaded.")
      .def_property_readonly(
          "dofs",
          [](const Hand& h) {
            std::vector<std::string> names;
            for (const auto& d : h.model->dofs) names.push_back(d.name);
            return names;
          },
          "DOF names, in the order of every DOF vector.")
      .def_property_readonly(
          "dof_limits",
          [](const Hand& h) {
            py::dict d;
            for (const auto& dof : h.model->dofs) d[py::str(dof.name)] = py::make_tuple(dof.lower, dof.upper);
            return d;
          },
          "{dof: (lower, upper)}, rad or m.")
      .def_property_readonly(
          "default_dofs",
          [](const Hand& h) {
            const Eigen::VectorXd d = h.model->default_dofs();
            return py::array_t<double>(d.size(), d.data());
          },
          "The open pre-shape's DOF values.")
      .def_property_readonly(
          "links",
          [](const Hand& h) {
            std::vector<std::string> names;
            for (const auto& l : h.model->links) names.push_back(l.name);
            return names;
          },
          "Link names; links[0] is the palm.")
      .def_property_readonly(
          "pads",
          [](const Hand& h) {
            std::vector<std::string> names;
            for (const auto& p : h.model->pads) names.push_back(p.name);
            return names;
          },
          "Tactile pad names.")
      .def_property_readonly(
          "cell_pads",
          [](const Hand& h) {
            py::array_t<int> out(static_cast<py::ssize_t>(h.model->cells.size()));
            auto o = out.mutable_unchecked<1>();
            for (std::size_t c = 0; c < h.model->cells.size(); ++c) o(c) = h.model->cells[c].pad;
            return out;
          },
          "The pad index of each tactile cell (Grasp.tactile order).")
      .def_property_readonly(
          "cell_poses",
          [](const Hand& h) {
            const auto& cells = h.model->cells;
            py::array_t<double> out({static_cast<py::ssize_t>(cells.size()), py::ssize_t{4}, py::ssize_t{4}});
            auto o = out.mutable_unchecked<3>();
            for (std::size_t c = 0; c < cells.size(); ++c)
              for (int i = 0; i < 4; ++i)
                for (int j = 0; j < 4; ++j) o(c, i, j) = cells[c].T_link_cell.matrix()(i, j);
            return out;
          },
          "(cells, 4, 4) pose of each cell's sensing face in its link frame (z: the outward normal).")
      .def("__repr__", [](const Hand& h) {
        return "<tactigrasp.Hand " + h.model->name + ": " + std::to_string(h.model->num_dofs()) + " DOFs, " +
               std::to_string(h.model->cells.size()) + " tactile cells>";
      });

  py::class_<Object>(m, "Object", "An object: mesh (object frame), mass properties, friction (load_object).")
      .def_property_readonly("name", [](const Object& o) { return o.resolved->info.name; })
      .def_property_readonly("file", [](const Object& o) { return o.resolved->info.file; }, "Mesh file ('' in memory).")
      .def_property_readonly("mass", [](const Object& o) { return o.resolved->mass.mass; }, "kg.")
      .def_property_readonly("friction", [](const Object& o) { return o.resolved->info.friction; },
                             "Coulomb coefficient (catalog entry, or the default 1.0).")
      .def_property_readonly(
          "center_of_mass",
          [](const Object& o) {
            const Vec3& c = o.resolved->mass.center_of_mass;
            return py::array_t<double>(3, c.data());
          },
          "Object frame, m.")
      .def_property_readonly(
          "vertices",
          [](py::object self) {
            const auto& v = self.cast<const Object&>().resolved->mesh.vertices;
            // Vec3 is three packed doubles: the vertex vector is an (N, 3) C-order array.
            static_assert(sizeof(Vec3) == 3 * sizeof(double));
            return view(v.empty() ? nullptr : v.front().data(), {static_cast<py::ssize_t>(v.size()), 3}, self);
          },
          "(N, 3) read-only view of the mesh vertices (object frame, m), no copy.")
      .def_property_readonly(
          "faces",
          [](const Object& o) {
            const auto& f = o.resolved->mesh.faces;
            py::array_t<int> out({static_cast<py::ssize_t>(f.size()), py::ssize_t{3}});
            std::memcpy(out.mutable_data(), f.data(), f.size() * sizeof(f[0]));
            return out;
          },
          "(M, 3) vertex indices per triangle.")
      .def_property_readonly("warnings", [](const Object& o) { return o.resolved->warnings; },
                             "Repairs and notices from loading.")
      .def("__repr__", [](const Object& o) {
        char mass[32];
        std::snprintf(mass, sizeof mass, "%.4g", o.resolved->mass.mass);
        return "<tactigrasp.Object " + o.resolved->info.name + ": " + std::to_string(o.resolved->mesh.num_faces()) +
               " triangles, " + mass + " kg>";
      });

  m.def("load_hand", &load_hand, py::arg("name_or_dir"),
        "A shipped hand by name (e.g. 'barrett_bh8_280') or a hand directory (hand.yaml + URDF).");
  m.def("load_object", &load_object, py::arg("name_or_path"), py::arg("scale_to") = py::none(),
        "A catalog object by name (e.g. 'cup') or a mesh file (OFF, OBJ, PLY, STL); scale_to (m) scales the "
        "largest bounding-box side to it and recentres at the centre of mass.");
  m.def("object_from_arrays", &object_from_arrays, py::arg("V"), py::arg("F"), py::kw_only(),
        py::arg("mass") = py::none(), py::arg("density") = 1000.0, py::arg("friction") = 1.0,
        py::arg("name") = "mesh",
        "An object from vertices V (N, 3), m, and triangles F (M, 3), outward; mass (kg) or density (kg/m^3).");
}

}  // namespace tg::python

PYBIND11_MODULE(_tactigrasp, m) {
  m.doc() = "tactigrasp's library calls (see the tactigrasp package for the documented interface)";
  tg::python::bind_core(m);
  tg::python::bind_scene(m);
  tg::python::bind_learning(m);
}
