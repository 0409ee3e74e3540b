#pragma once
// Grasp contacts and their reduction to a few representative points per link-body pair.
#include <vector>

#include "tactigrasp/collision/world.hpp"
#include "tactigrasp/core/pose.hpp"

namespace tg::sim {

/// A contact between a hand link and the object (or the table), in the world frame.
struct Contact {
  int link = -1;
  collision::Body body = collision::Body::object;
  int triangle = -1;                ///< object face index; -1 for the table
  Vec3 point = Vec3::Zero();        ///< on the body's surface
  Vec3 object_normal = Vec3::UnitZ();  ///< the body's outward surface normal (unit)
  Vec3 link_normal = -Vec3::UnitZ();   ///< the link's outward surface normal nearest `point`
  double gap = 0.0;                 ///< signed distance from `point` to the link surface
};

struct ReduceOptions {
  /// Points closer than this to a kept point are merged into it (metres). Default 1 mm.
  double merge_distance = 1e-3;
  void validate() const;  ///< throws tg::Error
};

/// Reduces raw per-triangle contacts to at most five per (link, body) pair, as GraspIt!
/// merges the contacts of a patch: for each pair the candidates are, in this order, the
/// point of smallest gap, then the two extremes of the patch along its first principal
/// direction and the two along its second (PCA of the points); a candidate within
/// merge_distance of an already kept point is dropped. So a patch smaller than merge_distance gives one
/// contact, a line contact two, an area contact up to five spanning its extent. Every
/// kept contact is one of the input contacts (no averaging), so it lies on the surface.
/// Output order: by link, then body, then candidate order; deterministic.
std::vector<Contact> reduce_contacts(const std::vector<Contact>& raw, const ReduceOptions& options = {});

}  // namespace tg::sim
