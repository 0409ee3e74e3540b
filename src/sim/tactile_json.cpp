#include "tactigrasp/sim/tactile_json.hpp"

#include "tactigrasp/core/error.hpp"
#include "tactigrasp/core/json.hpp"

namespace tg::sim {

using json = nlohmann::json;

json tactile_contacts_json(const std::vector<TactileContact>& cs) {
  json a = json::array();
  for (const auto& c : cs) {
    const auto& q = c.orientation;
    a.push_back({c.cell, c.pad, c.link, c.position.x(), c.position.y(), c.position.z(), q.x(), q.y(), q.z(), q.w(),
                 c.force});
  }
  return a;
}

std::vector<TactileContact> json_tactile_contacts(const json& a) {
  std::vector<TactileContact> cs;
  if (!a.is_array()) throw Error("contacts: expected an array of contacts");
  for (const auto& e : a) {
    const Eigen::VectorXd v = json_vector(e, "contacts");
    if (v.size() != 11) throw Error("contacts: expected 11 numbers per contact");
    TactileContact c;
    c.cell = json_int(e[0], "contacts: cell");
    c.pad = json_int(e[1], "contacts: pad");
    c.link = json_int(e[2], "contacts: link");
    c.position = Vec3(v[3], v[4], v[5]);
    c.orientation = Eigen::Quaterniond(v[9], v[6], v[7], v[8]);
    c.force = v[10];
    cs.push_back(c);
  }
  return cs;
}

}  // namespace tg::sim
