#pragma once
// SQLite and JSON plumbing shared by the files tactigrasp keeps in SQLite (the stability
// datasets of learning/store.hpp, the experience database of experience/database.hpp): a
// prepared statement whose errors name the file, and the JSON text forms of vectors, poses
// and tactile contacts that both write into their columns.
#include <sqlite3.h>

#include <Eigen/Core>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "tactigrasp/core/pose.hpp"
#include "tactigrasp/sim/tactile.hpp"

namespace tg::learning {

/// A prepared statement that finalizes itself; every failure throws tg::Error naming
/// `path` (which must outlive the statement).
class SqliteStatement {
 public:
  SqliteStatement(sqlite3* db, const std::string& sql, const std::string& path);
  ~SqliteStatement();
  SqliteStatement(const SqliteStatement&) = delete;
  SqliteStatement& operator=(const SqliteStatement&) = delete;
  SqliteStatement& bind(int i, int v);
  SqliteStatement& bind(int i, double v);
  SqliteStatement& bind(int i, const std::string& v);
  SqliteStatement& bind(int i, const nlohmann::json& v);  ///< as its compact text
  bool step();   ///< true: a row is ready; false: done
  void reset();  ///< for the next bind/step, bindings cleared
  int integer(int c) const;
  sqlite3_int64 integer64(int c) const;
  double real(int c) const;
  std::string text(int c) const;
  nlohmann::json parsed(int c) const;  ///< the column's text as JSON (tg::Error if malformed)

 private:
  SqliteStatement& check(int rc);
  sqlite3* db_;
  sqlite3_stmt* s_ = nullptr;
  const std::string& path_;
};

/// Opens (or with `create`, creates) the file read-write, with a busy timeout; `what`
/// names the kind of file in errors ("dataset", "experience database").
sqlite3* sqlite_open(const std::string& path, bool create, const std::string& what);
/// Runs SQL statements; tg::Error naming `path` on failure.
void sqlite_exec(sqlite3* db, const std::string& sql, const std::string& path);
/// The key/value pairs of a `metadata(key, value)` table, and one pair written.
std::map<std::string, std::string> sqlite_metadata(sqlite3* db, const std::string& path);
void sqlite_set_metadata(sqlite3* db, const std::string& path, const std::string& key, const std::string& value);

nlohmann::json vector_json(const Eigen::VectorXd& v);
Eigen::VectorXd json_vector(const nlohmann::json& j);
/// [x, y, z, qx, qy, qz, qw]; reading checks the count (`what` names the field in errors).
nlohmann::json pose_json(const Pose& T);
Pose json_pose(const nlohmann::json& j, const std::string& what = "pose");
/// [[cell, pad, link, x, y, z, qx, qy, qz, qw, force], ...] (Eq. 1 contacts, palm frame).
nlohmann::json contacts_json(const std::vector<sim::TactileContact>& contacts);
std::vector<sim::TactileContact> json_contacts(const nlohmann::json& a);

}  // namespace tg::learning
