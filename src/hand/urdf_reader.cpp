#include "hand/urdf_reader.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <urdf_parser/urdf_parser.h>

#include "tactigrasp/core/error.hpp"

namespace tg::hand::detail {
namespace {

bool finite(const urdf::Vector3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

Pose to_pose(const urdf::Pose& p, const std::string& where) {
  const auto& q = p.rotation;
  if (!finite(p.position) || !std::isfinite(q.x) || !std::isfinite(q.y) || !std::isfinite(q.z) ||
      !std::isfinite(q.w))
    throw Error(where + ": <origin> is not finite");
  Pose T = Pose::Identity();
  T.translation() = Vec3(p.position.x, p.position.y, p.position.z);
  T.linear() = Eigen::Quaterniond(q.w, q.x, q.y, q.z).normalized().toRotationMatrix();
  return T;
}

Shape to_shape(const urdf::Collision& c, const std::string& where) {
  Shape s;
  s.T_link_shape = to_pose(c.origin, where);
  if (!c.geometry) throw Error(where + ": <collision> without <geometry>");
  const auto positive = [&](double v, const char* what) {
    if (!(std::isfinite(v) && v > 0)) throw Error(where + ": " + what + " must be a positive length");
  };
  switch (c.geometry->type) {
    case urdf::Geometry::BOX: {
      const auto& d = static_cast<const urdf::Box&>(*c.geometry).dim;
      s.type = Shape::Type::box;
      s.box_size = Vec3(d.x, d.y, d.z);
      for (int i = 0; i < 3; ++i) positive(s.box_size[i], "<box size>");
      break;
    }
    case urdf::Geometry::CYLINDER: {
      const auto& g = static_cast<const urdf::Cylinder&>(*c.geometry);
      s.type = Shape::Type::cylinder;
      s.radius = g.radius;
      s.length = g.length;
      positive(s.radius, "<cylinder radius>");
      positive(s.length, "<cylinder length>");
      break;
    }
    case urdf::Geometry::SPHERE:
      s.type = Shape::Type::sphere;
      s.radius = static_cast<const urdf::Sphere&>(*c.geometry).radius;
      positive(s.radius, "<sphere radius>");
      break;
    case urdf::Geometry::MESH:
      throw Error(where + ": <mesh> collision geometry is not supported yet; use boxes, cylinders or spheres");
  }
  return s;
}

/// Per link of the URDF text: how many <collision> elements and whether an <inertial>.
/// urdfdom logs and then drops a link's elements it cannot parse (a NaN size, a bad mass)
/// yet returns a model, so load() compares its result with this count.
struct ElementCount {
  int collisions = 0;
  bool inertial = false;
};

std::map<std::string, ElementCount> count_link_elements(std::string xml) {
  for (auto c = xml.find("<!--"); c != std::string::npos; c = xml.find("<!--", c)) {
    const auto end = xml.find("-->", c);
    xml.erase(c, end == std::string::npos ? std::string::npos : end + 3 - c);
  }
  const auto is_tag = [&](std::size_t at, const std::string& tag) {
    if (xml.compare(at, tag.size(), tag) != 0) return false;
    const char next = at + tag.size() < xml.size() ? xml[at + tag.size()] : '\0';
    return next == '>' || next == '/' || std::isspace(static_cast<unsigned char>(next));
  };
  std::map<std::string, ElementCount> out;
  for (auto at = xml.find("<link"); at != std::string::npos; at = xml.find("<link", at + 1)) {
    if (!is_tag(at, "<link")) continue;
    const auto tag_end = xml.find('>', at);
    if (tag_end == std::string::npos) break;
    const std::string tag = xml.substr(at, tag_end - at);
    const auto n = tag.find("name=");
    if (n == std::string::npos || n + 6 > tag.size()) continue;
    const char quote = tag[n + 5];
    const auto n_end = tag.find(quote, n + 6);
    if (n_end == std::string::npos) continue;
    ElementCount& count = out[tag.substr(n + 6, n_end - n - 6)];
    if (tag.back() == '/') continue;  // <link name="x"/>
    const auto close = xml.find("</link>", tag_end);
    for (auto c = xml.find('<', tag_end); c != std::string::npos && c < close; c = xml.find('<', c + 1)) {
      if (is_tag(c, "<collision")) ++count.collisions;
      if (is_tag(c, "<inertial")) count.inertial = true;
    }
  }
  return out;
}

class Reader {
 public:
  Reader(const urdf::ModelInterface& model, std::string file, std::map<std::string, ElementCount> counts)
      : model_(model), file_(std::move(file)), counts_(std::move(counts)) {}

  UrdfContents read() {
    out_.robot_name = model_.getName();
    const auto root = model_.getRoot();
    if (!root) throw Error(file_ + ": no root link");
    out_.root_link = root->name;
    visit(*root, -1);
    for (std::size_t j = 0; j < out_.joints.size(); ++j) resolve_mimic(j);
    return std::move(out_);
  }

 private:
  void visit(const urdf::Link& l, int parent_joint) {
    Link link;
    link.name = l.name;
    link.parent_joint = parent_joint;
    const std::string where = file_ + ": link '" + l.name + "'";
    const ElementCount& expected = counts_[l.name];
    if (static_cast<int>(l.collision_array.size()) != expected.collisions || (expected.inertial && !l.inertial))
      throw Error(where + ": urdfdom could not read its <inertial> or <collision> elements (see the message above)");
    for (const auto& c : l.collision_array)
      if (c) link.collision.push_back(to_shape(*c, where));
    if (l.inertial) {
      link.mass = l.inertial->mass;
      if (!(std::isfinite(link.mass) && link.mass >= 0)) throw Error(where + ": <mass> must be >= 0");
    }
    const int index = static_cast<int>(out_.links.size());
    out_.links.push_back(std::move(link));
    // Children by joint name, so the order does not depend on urdfdom's containers.
    std::vector<urdf::JointSharedPtr> children(l.child_joints.begin(), l.child_joints.end());
    std::sort(children.begin(), children.end(), [](const auto& a, const auto& b) { return a->name < b->name; });
    for (const auto& j : children) {
      add_joint(*j, index);
      visit(*model_.getLink(j->child_link_name), static_cast<int>(out_.joints.size()) - 1);
    }
  }

  void add_joint(const urdf::Joint& j, int parent_link) {
    const std::string where = file_ + ": joint '" + j.name + "'";
    Joint joint;
    joint.name = j.name;
    switch (j.type) {
      case urdf::Joint::REVOLUTE: joint.type = Joint::Type::revolute; break;
      case urdf::Joint::PRISMATIC: joint.type = Joint::Type::prismatic; break;
      default:
        throw Error(where + ": only revolute and prismatic joints are supported (merge fixed links into "
                    "their parent, give continuous joints limits)");
    }
    joint.parent_link = parent_link;
    joint.child_link = static_cast<int>(out_.links.size());
    joint.T_parent_joint = to_pose(j.parent_to_joint_origin_transform, where);
    if (!finite(j.axis)) throw Error(where + ": <axis> is not finite");
    joint.axis = Vec3(j.axis.x, j.axis.y, j.axis.z);
    if (joint.axis.norm() < 1e-9) throw Error(where + ": <axis> is zero");
    joint.axis.normalize();
    if (!j.limits) throw Error(where + ": missing <limit>");
    joint.lower = j.limits->lower;
    joint.upper = j.limits->upper;
    if (!(std::isfinite(joint.lower) && std::isfinite(joint.upper) && joint.lower <= joint.upper))
      throw Error(where + ": <limit> needs finite lower <= upper, got " + std::to_string(joint.lower) + " .. " +
                  std::to_string(joint.upper));
    out_.joints.push_back(joint);
    Mimic m;
    if (j.mimic) {
      mimic_names_.push_back(j.mimic->joint_name);
      m.multiplier = j.mimic->multiplier;
      m.offset = j.mimic->offset;
      if (!std::isfinite(m.multiplier) || !std::isfinite(m.offset))
        throw Error(where + ": <mimic> multiplier and offset must be finite");
    } else {
      mimic_names_.emplace_back();
    }
    out_.mimics.push_back(m);
  }

  void resolve_mimic(std::size_t j) {
    const std::string& name = mimic_names_[j];
    if (name.empty()) return;
    for (std::size_t k = 0; k < out_.joints.size(); ++k)
      if (out_.joints[k].name == name) {
        if (k == j) throw Error(file_ + ": joint '" + name + "': <mimic> names the joint itself");
        out_.mimics[j].leader = static_cast<int>(k);
        return;
      }
    throw Error(file_ + ": joint '" + out_.joints[j].name + "': <mimic joint='" + name +
                "'> names no movable joint of the hand");
  }

  const urdf::ModelInterface& model_;
  std::string file_;
  std::map<std::string, ElementCount> counts_;
  UrdfContents out_;
  std::vector<std::string> mimic_names_;
};

}  // namespace

UrdfContents read_urdf(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw Error(path + ": cannot open URDF file");
  std::stringstream ss;
  ss << in.rdbuf();
  // urdfdom explains its own failures on stderr; we add which file failed.
  const urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(ss.str());
  if (!model) throw Error(path + ": invalid URDF (urdfdom could not parse it; see the message above)");
  return Reader(*model, path, count_link_elements(ss.str())).read();
}

}  // namespace tg::hand::detail
