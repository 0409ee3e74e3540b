#include "tactigrasp/learning/store.hpp"

#include <sqlite3.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "tactigrasp/core/error.hpp"

namespace tg::learning {
namespace {

using json = nlohmann::json;

// A prepared statement that finalizes itself.
class Stmt {
 public:
  Stmt(sqlite3* db, const std::string& sql, const std::string& path) : db_(db), path_(path) {
    if (sqlite3_prepare_v2(db, sql.c_str(), -1, &s_, nullptr) != SQLITE_OK)
      throw Error(path + ": SQLite: " + sqlite3_errmsg(db) + " (in: " + sql + ")");
  }
  ~Stmt() { sqlite3_finalize(s_); }
  Stmt(const Stmt&) = delete;
  Stmt& operator=(const Stmt&) = delete;
  Stmt& bind(int i, int v) { return check(sqlite3_bind_int(s_, i, v)); }
  Stmt& bind(int i, double v) { return check(sqlite3_bind_double(s_, i, v)); }
  Stmt& bind(int i, const std::string& v) { return check(sqlite3_bind_text(s_, i, v.c_str(), -1, SQLITE_TRANSIENT)); }
  bool step() {
    const int rc = sqlite3_step(s_);
    if (rc == SQLITE_ROW) return true;
    if (rc == SQLITE_DONE) return false;
    throw Error(path_ + ": SQLite: " + sqlite3_errmsg(db_));
  }
  void reset() {
    sqlite3_reset(s_);
    sqlite3_clear_bindings(s_);
  }
  int integer(int c) const { return sqlite3_column_int(s_, c); }
  double real(int c) const { return sqlite3_column_double(s_, c); }
  std::string text(int c) const {
    const unsigned char* t = sqlite3_column_text(s_, c);
    return t ? reinterpret_cast<const char*>(t) : "";
  }

 private:
  Stmt& check(int rc) {
    if (rc != SQLITE_OK) throw Error(path_ + ": SQLite bind: " + sqlite3_errmsg(db_));
    return *this;
  }
  sqlite3* db_;
  sqlite3_stmt* s_ = nullptr;
  const std::string& path_;
};

json vec_json(const Eigen::VectorXd& v) { return std::vector<double>(v.data(), v.data() + v.size()); }

Eigen::VectorXd json_vec(const json& j) {
  const auto v = j.get<std::vector<double>>();
  return Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
}

json palm_json(const Pose& T) {
  const Eigen::Quaterniond q(T.rotation());
  const Vec3 t = T.translation();
  return {t.x(), t.y(), t.z(), q.x(), q.y(), q.z(), q.w()};
}

Pose json_palm(const json& j) {
  const auto v = j.get<std::vector<double>>();
  if (v.size() != 7) throw Error("palm: expected 7 numbers");
  Pose T = Pose::Identity();
  T.linear() = Eigen::Quaterniond(v[6], v[3], v[4], v[5]).normalized().toRotationMatrix();
  T.translation() = Vec3(v[0], v[1], v[2]);
  return T;
}

json contacts_json(const std::vector<sim::TactileContact>& cs) {
  json a = json::array();
  for (const auto& c : cs) {
    const auto& q = c.orientation;
    a.push_back({c.cell, c.pad, c.link, c.position.x(), c.position.y(), c.position.z(), q.x(), q.y(), q.z(), q.w(), c.force});
  }
  return a;
}

std::vector<sim::TactileContact> json_contacts(const json& a) {
  std::vector<sim::TactileContact> cs;
  for (const auto& e : a) {
    sim::TactileContact c;
    c.cell = e[0].get<int>();
    c.pad = e[1].get<int>();
    c.link = e[2].get<int>();
    c.position = Vec3(e[3].get<double>(), e[4].get<double>(), e[5].get<double>());
    c.orientation = Eigen::Quaterniond(e[9].get<double>(), e[6].get<double>(), e[7].get<double>(), e[8].get<double>());
    c.force = e[10].get<double>();
    cs.push_back(c);
  }
  return cs;
}

}  // namespace

GraspStore::GraspStore(const std::string& path, bool create) : path_(path) {
  if (!create && !std::filesystem::is_regular_file(path)) throw Error(path + ": no such dataset file");
  const int flags = SQLITE_OPEN_READWRITE | (create ? SQLITE_OPEN_CREATE : 0);
  if (sqlite3_open_v2(path.c_str(), &db_, flags, nullptr) != SQLITE_OK) {
    const std::string msg = db_ ? sqlite3_errmsg(db_) : "out of memory";
    sqlite3_close(db_);
    db_ = nullptr;
    throw Error(path + ": cannot open the dataset: " + msg);
  }
  sqlite3_busy_timeout(db_, 10000);
  try {
    exec(
        "CREATE TABLE IF NOT EXISTS metadata(key TEXT PRIMARY KEY, value TEXT);"
        "CREATE TABLE IF NOT EXISTS objects(id INTEGER PRIMARY KEY, name TEXT UNIQUE, family TEXT, source TEXT,"
        " mass_kg REAL, size_x REAL, size_y REAL, size_z REAL, attempts INTEGER, grasps INTEGER,"
        " rejected_pads INTEGER, rejected_failed INTEGER, seconds REAL);"
        "CREATE TABLE IF NOT EXISTS grasps(object_id INTEGER, grasp_index INTEGER, attempt INTEGER, palm TEXT,"
        " dofs TEXT, joints TEXT, frame TEXT, contacts TEXT, pads INTEGER, epsilon REAL, volume REAL,"
        " label INTEGER, PRIMARY KEY (object_id, grasp_index));");
  } catch (const Error&) {
    sqlite3_close(db_);
    db_ = nullptr;
    throw Error(path + ": not a tactigrasp dataset (SQLite file expected)");
  }
}

GraspStore::~GraspStore() { sqlite3_close(db_); }

void GraspStore::exec(const std::string& sql) const {
  char* err = nullptr;
  if (sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &err) != SQLITE_OK) {
    const std::string msg = err ? err : "unknown error";
    sqlite3_free(err);
    throw Error(path_ + ": SQLite: " + msg);
  }
}

std::map<std::string, std::string> GraspStore::metadata() const {
  std::map<std::string, std::string> m;
  Stmt s(db_, "SELECT key, value FROM metadata", path_);
  while (s.step()) m[s.text(0)] = s.text(1);
  return m;
}

void GraspStore::set_metadata(const std::string& key, const std::string& value) {
  Stmt s(db_, "INSERT OR REPLACE INTO metadata(key, value) VALUES (?, ?)", path_);
  s.bind(1, key).bind(2, value).step();
}

std::set<int> GraspStore::finished_objects() const {
  std::set<int> ids;
  Stmt s(db_, "SELECT id FROM objects", path_);
  while (s.step()) ids.insert(s.integer(0));
  return ids;
}

std::vector<ObjectRow> GraspStore::objects() const {
  std::vector<ObjectRow> out;
  Stmt s(db_,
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
  exec("BEGIN IMMEDIATE");
  try {
    Stmt so(db_,
            "INSERT INTO objects(id, name, family, source, mass_kg, size_x, size_y, size_z, attempts, grasps,"
            " rejected_pads, rejected_failed, seconds) VALUES (?,?,?,?,?,?,?,?,?,?,?,?,?)",
            path_);
    so.bind(1, o.id).bind(2, o.name).bind(3, o.family).bind(4, o.source).bind(5, o.mass_kg);
    so.bind(6, o.size.x()).bind(7, o.size.y()).bind(8, o.size.z()).bind(9, o.attempts).bind(10, o.grasps);
    so.bind(11, o.rejected_pads).bind(12, o.rejected_failed).bind(13, o.seconds).step();
    Stmt sg(db_,
            "INSERT INTO grasps(object_id, grasp_index, attempt, palm, dofs, joints, frame, contacts, pads, epsilon,"
            " volume, label) VALUES (?,?,?,?,?,?,?,?,?,?,?,?)",
            path_);
    for (const GraspRecord& g : grasps) {
      sg.reset();
      sg.bind(1, o.id).bind(2, g.grasp_index).bind(3, g.attempt).bind(4, palm_json(g.T_object_palm).dump());
      sg.bind(5, vec_json(g.dofs).dump()).bind(6, vec_json(g.joints).dump()).bind(7, json(g.frame).dump());
      sg.bind(8, contacts_json(g.contacts).dump()).bind(9, g.pads).bind(10, g.epsilon).bind(11, g.volume);
      sg.bind(12, g.label).step();
    }
    exec("COMMIT");
  } catch (...) {
    exec("ROLLBACK");
    throw;
  }
}

std::vector<GraspRecord> GraspStore::grasps() const {
  std::vector<GraspRecord> out;
  Stmt s(db_,
         "SELECT g.object_id, o.name, o.family, g.grasp_index, g.attempt, g.palm, g.dofs, g.joints, g.frame,"
         " g.contacts, g.pads, g.epsilon, g.volume, g.label FROM grasps g JOIN objects o ON o.id = g.object_id"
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
      g.T_object_palm = json_palm(json::parse(s.text(5)));
      g.dofs = json_vec(json::parse(s.text(6)));
      g.joints = json_vec(json::parse(s.text(7)));
      g.frame = json::parse(s.text(8)).get<std::vector<double>>();
      g.contacts = json_contacts(json::parse(s.text(9)));
    } catch (const std::exception& e) {
      throw Error(path_ + ": grasp (" + std::to_string(g.object_id) + ", " + std::to_string(g.grasp_index) +
                  "): malformed column: " + e.what());
    }
    g.pads = s.integer(10);
    g.epsilon = s.real(11);
    g.volume = s.real(12);
    g.label = s.integer(13);
    out.push_back(std::move(g));
  }
  return out;
}

std::size_t GraspStore::count_grasps() const {
  Stmt s(db_, "SELECT COUNT(*) FROM grasps", path_);
  s.step();
  return static_cast<std::size_t>(s.integer(0));
}

std::size_t GraspStore::count_stable() const {
  Stmt s(db_, "SELECT COUNT(*) FROM grasps WHERE label = 1", path_);
  s.step();
  return static_cast<std::size_t>(s.integer(0));
}

}  // namespace tg::learning
