#pragma once
// The dataset's SQLite file. Schema (version 2):
//
//   metadata(key TEXT PRIMARY KEY, value TEXT)
//     schema_version, spec (DatasetSpec::to_json), hand, created_utc
//   objects(id INTEGER PRIMARY KEY, name TEXT UNIQUE, family TEXT, source TEXT,
//           mass_kg REAL, size_x REAL, size_y REAL, size_z REAL,
//           attempts INTEGER, grasps INTEGER, rejected_pads INTEGER, rejected_failed INTEGER,
//           seconds REAL)                       -- one row per finished object
//   grasps(object_id INTEGER, grasp_index INTEGER, attempt INTEGER,
//          palm TEXT,        -- JSON [x, y, z, qx, qy, qz, qw]: T_object_palm
//          dofs TEXT,        -- JSON array, one per hand DOF
//          joints TEXT,      -- JSON array, one per joint
//          frame TEXT,       -- JSON array, one force (N) per tactile cell
//          contacts TEXT,    -- JSON [[cell, pad, link, x, y, z, qx, qy, qz, qw, force], ...]
//          pads INTEGER, epsilon REAL, volume REAL, label INTEGER,   -- label: +1 / -1
//          sampler TEXT,     -- 'random' or 'planned' (GraspSampler)
//          planned_grasp INTEGER,  -- planned: index among the object's planned grasps; random: -1
//          start_palm TEXT,  -- JSON [x, y, z, qx, qy, qz, qw]: palm start pose, object frame
//          start_dofs TEXT,  -- JSON array: the pre-shape
//          pose_error TEXT,  -- JSON [x, y, z, roll, pitch, theta] (m, rad) of the object
//          PRIMARY KEY (object_id, grasp_index))
//
// A version 1 file (no sampler .. pose_error) gains those columns when opened: its grasps
// read as random ones with no start (empty dofs) and no pose error.
//
// An object's row and all its grasps are written in one transaction, so an interrupted
// run leaves only whole objects and a rerun continues with the missing ones.
#include <map>
#include <set>
#include <string>
#include <vector>

#include "tactigrasp/learning/dataset.hpp"

struct sqlite3;

namespace tg::learning {

struct ObjectRow {
  int id = -1;
  std::string name, family, source;
  double mass_kg = 0;
  Vec3 size = Vec3::Zero();
  int attempts = 0, grasps = 0, rejected_pads = 0, rejected_failed = 0;
  double seconds = 0;
};

class GraspStore {
 public:
  /// Opens (creating if needed) the file; tg::Error names it on failure.
  explicit GraspStore(const std::string& path, bool create = true);
  ~GraspStore();
  GraspStore(const GraspStore&) = delete;
  GraspStore& operator=(const GraspStore&) = delete;

  std::map<std::string, std::string> metadata() const;
  void set_metadata(const std::map<std::string, std::string>& pairs);  ///< in one transaction
  std::set<int> finished_objects() const;
  std::vector<ObjectRow> objects() const;
  /// One transaction: the object's row and its grasps.
  void insert_object(const ObjectRow& object, const std::vector<GraspRecord>& grasps);
  /// Every grasp, ordered by (object_id, grasp_index), with object and family names.
  std::vector<GraspRecord> grasps() const;
  std::size_t count_grasps() const;
  std::size_t count_stable() const;
  const std::string& path() const { return path_; }

 private:
  void exec(const std::string& sql) const;
  sqlite3* db_ = nullptr;
  std::string path_;
};

}  // namespace tg::learning
