#include "tactigrasp/learning/store.hpp"

#include <sqlite3.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "tactigrasp/core/error.hpp"
#include "tactigrasp/core/json.hpp"
#include "tactigrasp/core/sqlite.hpp"
#include "tactigrasp/sim/tactile_json.hpp"

namespace tg::learning {
using json = nlohmann::json;

GraspStore::GraspStore(const std::string& path, bool create) : path_(path) {
  db_ = sqlite_open(path, create, "dataset");
  try {
    exec(
        "CREATE TABLE IF NOT EXISTS metadata(key TEXT PRIMARY KEY, value TEXT);"
        "CREATE TABLE IF NOT EXISTS objects(id INTEGER PRIMARY KEY, name TEXT UNIQUE, family TEXT, source TEXT,"
        " mass_kg REAL, size_x REAL, size_y REAL, size_z REAL, attempts INTEGER, grasps INTEGER,"
        " rejected_pads INTEGER, rejected_failed INTEGER, seconds REAL);"
        "CREATE TABLE IF NOT EXISTS grasps(object_id INTEGER, grasp_index INTEGER, attempt INTEGER, palm TEXT,"
        " dofs TEXT, joints TEXT, frame TEXT, contacts TEXT, pads INTEGER, epsilon REAL, volume REAL,"
        " label INTEGER, PRIMARY KEY (object_id, grasp_index));");
    // Version 1 files (random grasps only) gain the columns of version 2 with the values
    // their grasps have: sampled at random, start unknown, no pose error.
    bool has_sampler = false;
    {
      SqliteStatement columns(db_, "SELECT name FROM pragma_table_info('grasps')", path_);
      while (columns.step()) has_sampler = has_sampler || columns.text(0) == "sampler";
    }
    if (!has_sampler)
      exec(
          "ALTER TABLE grasps ADD COLUMN sampler TEXT NOT NULL DEFAULT 'random';"
          "ALTER TABLE grasps ADD COLUMN planned_grasp INTEGER NOT NULL DEFAULT -1;"
          "ALTER TABLE grasps ADD COLUMN start_palm TEXT;"
          "ALTER TABLE grasps ADD COLUMN start_dofs TEXT;"
          "ALTER TABLE grasps ADD COLUMN pose_error TEXT;");
  } catch (const Error&) {
    sqlite3_close(db_);
    db_ = nullptr;
    throw Error(path + ": not a tactigrasp dataset (SQLite file expected)");
  }
}

namespace {

json pose_error_json(const sim::PoseError& e) { return {e.x, e.y, e.z, e.roll, e.pitch, e.theta}; }

sim::PoseError json_pose_error(const json& j) {
  const auto v = j.get<std::vector<double>>();
  if (v.size() != 6) throw Error("pose_error: expected [x, y, z, roll, pitch, theta]");
  return {v[0], v[1], v[2], v[3], v[4], v[5]};
}

}  // namespace

GraspStore::~GraspStore() { sqlite3_close(db_); }

void GraspStore::exec(const std::string& sql) const { sqlite_exec(db_, sql, path_); }

std::map<std::string, std::string> GraspStore::metadata() const { return sqlite_metadata(db_, path_); }

void GraspStore::set_metadata(const std::map<std::string, std::string>& pairs) {
  sqlite_set_metadata(db_, path_, pairs);
}

std::set<int> GraspStore::finished_objects() const {
  std::set<int> ids;
  SqliteStatement s(db_, "SELECT id FROM objects", path_);
  while (s.step()) ids.insert(s.integer(0));
  return ids;
}

std::vector<ObjectRow> GraspStore::objects() const {
  std::vector<ObjectRow> out;
  SqliteStatement s(db_,
         "SELECT id, name, family, source, mass_kg, size_x, size_y, size_z, attempts, grasps, rejected_pads,"
         " rejected_failed, seconds FROM objects ORDER BY id",
         path_);
  while (s.step()) {
    ObjectRow o;
    o.id = s.integer(0);
    o.name = s.text(1);
    o.family = s.text(2);
    o.source = s.text(3);
    o.mass_kg = s.real(4);
    o.size = Vec3(s.real(5), s.real(6), s.real(7));
    o.attempts = s.integer(8);
    o.grasps = s.integer(9);
    o.rejected_pads = s.integer(10);
    o.rejected_failed = s.integer(11);
    o.seconds = s.real(12);
    out.push_back(o);
  }
  return out;
}

void GraspStore::insert_object(const ObjectRow& o, const std::vector<GraspRecord>& grasps) {
  sqlite_transaction(db_, path_, [&] {
    SqliteStatement so(db_,
            "INSERT INTO objects(id, name, family, source, mass_kg, size_x, size_y, size_z, attempts, grasps,"
            " rejected_pads, rejected_failed, seconds) VALUES (?,?,?,?,?,?,?,?,?,?,?,?,?)",
            path_);
    so.bind(1, o.id).bind(2, o.name).bind(3, o.family).bind(4, o.source).bind(5, o.mass_kg);
    so.bind(6, o.size.x()).bind(7, o.size.y()).bind(8, o.size.z()).bind(9, o.attempts).bind(10, o.grasps);
    so.bind(11, o.rejected_pads).bind(12, o.rejected_failed).bind(13, o.seconds).step();
    SqliteStatement sg(db_,
            "INSERT INTO grasps(object_id, grasp_index, attempt, palm, dofs, joints, frame, contacts, pads, epsilon,"
            " volume, label, sampler, planned_grasp, start_palm, start_dofs, pose_error)"
            " VALUES (?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?)",
            path_);
    for (const GraspRecord& g : grasps) {
      sg.reset();
      sg.bind(1, o.id).bind(2, g.grasp_index).bind(3, g.attempt).bind(4, pose_array_json(g.T_object_palm).dump());
      sg.bind(5, vector_json(g.dofs).dump()).bind(6, vector_json(g.joints).dump()).bind(7, json(g.frame).dump());
      sg.bind(8, sim::tactile_contacts_json(g.contacts).dump()).bind(9, g.pads).bind(10, g.epsilon).bind(11, g.volume);
      sg.bind(12, g.label).bind(13, std::string(to_string(g.sampler))).bind(14, g.planned_grasp);
      sg.bind(15, pose_array_json(g.start.T_object_palm)).bind(16, vector_json(g.start.dofs));
      sg.bind(17, pose_error_json(g.pose_error)).step();
    }
  });
}

std::vector<GraspRecord> GraspStore::grasps() const {
  std::vector<GraspRecord> out;
  SqliteStatement s(db_,
         "SELECT g.object_id, o.name, o.family, g.grasp_index, g.attempt, g.palm, g.dofs, g.joints, g.frame,"
         " g.contacts, g.pads, g.epsilon, g.volume, g.label, g.sampler, g.planned_grasp, g.start_palm, g.start_dofs,"
         " g.pose_error FROM grasps g JOIN objects o ON o.id = g.object_id"
         " ORDER BY g.object_id, g.grasp_index",
         path_);
  while (s.step()) {
    GraspRecord g;
    g.object_id = s.integer(0);
    g.object = s.text(1);
    g.family = s.text(2);
    g.grasp_index = s.integer(3);
    g.attempt = s.integer(4);
    try {
      g.T_object_palm = json_pose_array(json::parse(s.text(5)), "palm");
      g.dofs = json_vector(json::parse(s.text(6)));
      g.joints = json_vector(json::parse(s.text(7)));
      g.frame = json::parse(s.text(8)).get<std::vector<double>>();
      g.contacts = sim::json_tactile_contacts(json::parse(s.text(9)));
      g.sampler = grasp_sampler_from_string(s.text(14), "sampler");
      if (!s.text(16).empty()) {  // a version 1 file's grasps have no start or pose error
        g.start.T_object_palm = json_pose_array(json::parse(s.text(16)), "start_palm");
        g.start.dofs = json_vector(json::parse(s.text(17)));
        g.pose_error = json_pose_error(json::parse(s.text(18)));
      }
    } catch (const std::exception& e) {
      throw Error(path_ + ": grasp (" + std::to_string(g.object_id) + ", " + std::to_string(g.grasp_index) +
                  "): malformed column: " + e.what());
    }
    g.pads = s.integer(10);
    g.epsilon = s.real(11);
    g.volume = s.real(12);
    g.label = s.integer(13);
    g.planned_grasp = s.integer(15);
    out.push_back(std::move(g));
  }
  return out;
}

std::size_t GraspStore::count_grasps() const {
  SqliteStatement s(db_, "SELECT COUNT(*) FROM grasps", path_);
  s.step();
  return static_cast<std::size_t>(s.integer(0));
}

std::size_t GraspStore::count_stable() const {
  SqliteStatement s(db_, "SELECT COUNT(*) FROM grasps WHERE label = 1", path_);
  s.step();
  return static_cast<std::size_t>(s.integer(0));
}

}  // namespace tg::learning
