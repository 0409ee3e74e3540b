#pragma once
// viz::Page: the scene document of a 3-D viewer page, and the page itself — one HTML file
// with three.js (Debian's libjs-three), its OrbitControls and the viewer script inlined, the
// scene as embedded JSON: it opens from disk with no server and no network.
//
// A page has layers (each a group of items the reader can toggle), a side panel of figures,
// an optional tactile legend and chart, and optional frames: a timeline whose steps replace
// the items of some layers or move them (a trial's states, a plan's best grasps, a lift's
// recorded object motion). Items are JSON objects (mesh, box, cylinder, sphere, points,
// lines; the format is in src/viz/web/viewer.js) made by the functions below. Lengths in
// metres, world frame z up, colours "#rrggbb".
#include <nlohmann/json.hpp>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "tactigrasp/core/pose.hpp"
#include "tactigrasp/geometry/trimesh.hpp"

namespace tg::viz {

using Figures = std::vector<std::pair<std::string, std::string>>;

struct Layer {
  std::string name;
  std::string colour;                            ///< its swatch in the panel, and the items' default
  bool visible = true;
  nlohmann::json items = nlohmann::json::array();
};

/// One timeline step: the layers it replaces (by name), the layers it moves (the pose of
/// the whole layer, world frame) and its own figures.
struct Frame {
  std::string label;
  Figures figures;
  nlohmann::json layers = nlohmann::json::object();
  nlohmann::json transforms = nlohmann::json::object();
};

/// A colour scale: stops (t in [0, 1], colour) over [min, max].
struct Legend {
  std::string title;
  std::string unit;
  double min = 0.0, max = 1.0;
  std::vector<std::pair<double, std::string>> stops;
  /// The colour of `value` (clamped to [min, max]), interpolated between the stops.
  std::string colour(double value) const;
};

/// The tactile force scale: white (no force) through yellow and orange to dark red at `max`.
Legend force_legend(double max_newtons);

struct Camera {
  Vec3 position = Vec3(0, -1, 0.3);
  Vec3 target = Vec3::Zero();
  Vec3 up = Vec3::UnitZ();
  /// Looking at the centre of a sphere of radius `radius` from direction `from` (toward the
  /// camera), far enough that the sphere fills about two thirds of the view.
  static Camera framing(const Vec3& centre, double radius, const Vec3& from = Vec3(0.35, -1.0, 0.45));
};

struct Page {
  std::string title;
  std::string subtitle;
  Figures figures;
  std::vector<std::string> notes;   ///< e.g. that a mesh was decimated for display
  std::vector<Layer> layers;
  std::vector<Frame> frames;
  std::string timeline_title = "Timeline";
  double fps = 2.0;                 ///< frames per second when playing
  int initial_frame = 0;
  std::optional<Legend> legend;
  nlohmann::json chart;             ///< null: none; else {title, xlabel, ylabel, series[{name, colour, x, y}]}
  Camera camera;

  const Layer& layer(const std::string& name) const;  ///< throws tg::Error if there is none
  nlohmann::json to_json() const;         ///< the document viewer.js draws
};

/// Where the page's scripts come from: `<data>/viewer` (three.min.js, OrbitControls.js,
/// viewer.js, viewer.css), or another folder with those files.
struct HtmlOptions {
  std::string assets;  ///< empty: tg::data_path("viewer")
};

/// The whole page. Throws tg::Error naming a missing script (three.js comes from Debian's
/// libjs-three: cmake/install-deps.sh installs it).
std::string render_html(const Page& page, const HtmlOptions& options = {});
/// render_html written to `path` (tg::Error naming the file when it cannot be written).
void write_html(const std::string& path, const Page& page, const HtmlOptions& options = {});

// ---- items --------------------------------------------------------------------------------
/// A triangle mesh at pose T_world_mesh; `flat`: faceted shading (decimated meshes).
nlohmann::json mesh_item(const geometry::TriMesh& mesh, const Pose& T_world_mesh, const std::string& colour = "",
                         double opacity = 1.0, bool flat = false);
nlohmann::json box_item(const Vec3& size, const Pose& T_world_box, const std::string& colour = "",
                        double opacity = 1.0);
/// A cylinder along its frame's z, centred at its frame's origin (as URDF's).
nlohmann::json cylinder_item(double radius, double length, const Pose& T_world_cylinder,
                             const std::string& colour = "", double opacity = 1.0);
nlohmann::json sphere_item(double radius, const Vec3& centre, const std::string& colour = "");
nlohmann::json points_item(std::span<const Vec3> points, const std::string& colour = "", double pixels = 5.0);
/// Line segments: segments[i] from .first to .second.
nlohmann::json lines_item(std::span<const std::pair<Vec3, Vec3>> segments, const std::string& colour = "");
/// A pose as the 16 row-major numbers items and frames carry.
nlohmann::json matrix_json(const Pose& T);

// ---- display meshes -------------------------------------------------------------------------
/// A mesh reduced for display by vertex clustering (vertices merged per cell of a uniform
/// grid, collapsed triangles dropped): the coarsest-to-finest grid whose result has at most
/// `max_faces` triangles. Every vertex of the result lies within one grid-cell diagonal
/// (`cell_size` * sqrt(3)) of a vertex of the input. A mesh already small enough is returned
/// as it is (decimated false).
struct DisplayMesh {
  geometry::TriMesh mesh;
  std::size_t input_faces = 0;
  bool decimated = false;
  double cell_size = 0.0;  ///< m; 0 when not decimated
  /// "decimated for display: 100000 -> 19870 triangles (vertex clustering, 1.2 mm grid)".
  std::string note(const std::string& what) const;
};
DisplayMesh display_mesh(const geometry::TriMesh& mesh, std::size_t max_faces);

}  // namespace tg::viz
