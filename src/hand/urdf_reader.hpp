#pragma once
// Internal: the URDF part of HandModel::load (links, shapes, joints, limits, <mimic>).
#include <string>

#include "tactigrasp/hand/hand_model.hpp"

namespace tg::hand::detail {

/// A joint's <mimic>, unresolved: follows joint `leader` as q = multiplier * q_leader + offset.
struct Mimic {
  int leader = -1;  ///< joint index; -1: the joint is not a mimic joint
  double multiplier = 1.0, offset = 0.0;
};

struct UrdfContents {
  std::string robot_name;
  std::string root_link;
  std::vector<Link> links;    ///< depth-first from the root; joint j moves link j + 1
  std::vector<Joint> joints;  ///< dof, ratio and offset not yet set
  std::vector<Mimic> mimics;  ///< per joint
};

/// Parses `path`; every error is a tg::Error naming the file and the link or joint.
UrdfContents read_urdf(const std::string& path);

}  // namespace tg::hand::detail
