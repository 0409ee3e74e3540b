#include "tactigrasp/collision/world.hpp"

#include <fcl/fcl.h>

#include <cmath>
#include <limits>

#include "collision/clearance.hpp"
#include "tactigrasp/collision/shape_distance.hpp"
#include "tactigrasp/core/error.hpp"

namespace tg::collision {

const char* body_name(Body b) { return b == Body::object ? "object" : "table"; }

void WorldOptions::validate() const {
  if (!(contact_margin >= 0) || !std::isfinite(contact_margin))
    throw Error("collision::WorldOptions: contact_margin must be a finite number >= 0");
  if (max_contacts < 1) throw Error("collision::WorldOptions: max_contacts must be >= 1");
}

namespace {

using Bvh = fcl::BVHModel<fcl::OBBRSSd>;

std::shared_ptr<Bvh> make_bvh(const std::vector<Vec3>& vertices,
                              const std::vector<std::array<int, 3>>& faces) {
  auto bvh = std::make_shared<Bvh>();
  std::vector<fcl::Triangle> tris;
  tris.reserve(faces.size());
  for (const auto& f : faces) tris.emplace_back(f[0], f[1], f[2]);
  bvh->beginModel(static_cast<int>(faces.size()), static_cast<int>(vertices.size()));
  bvh->addSubModel(vertices, tris);
  bvh->endModel();
  return bvh;
}

// Vertices pushed out along their area-weighted normals: a mesh link grown by `margin`
// (exact on flat faces, approximate at edges, which is all contacts() needs).
std::vector<Vec3> grown_vertices(const geometry::TriMesh& m, double margin) {
  std::vector<Vec3> normals(m.vertices.size(), Vec3::Zero());
  for (const auto& f : m.faces) {
    const Vec3 n = (m.vertices[f[1]] - m.vertices[f[0]]).cross(m.vertices[f[2]] - m.vertices[f[0]]);
    for (int i : f) normals[i] += n;
  }
  std::vector<Vec3> out = m.vertices;
  for (std::size_t i = 0; i < out.size(); ++i)
    if (normals[i].norm() > 0) out[i] += margin * normals[i].normalized();
  return out;
}

std::shared_ptr<fcl::CollisionGeometryd> make_geometry(const hand::Shape& s, double grow) {
  switch (s.type) {
    case hand::Shape::Type::box:
      return std::make_shared<fcl::Boxd>(s.box_size + Vec3::Constant(2 * grow));
    case hand::Shape::Type::sphere:
      return std::make_shared<fcl::Sphered>(s.radius + grow);
    case hand::Shape::Type::cylinder:
      return std::make_shared<fcl::Cylinderd>(s.radius + grow, s.length + 2 * grow);
    case hand::Shape::Type::mesh:
      return make_bvh(grow > 0 ? grown_vertices(s.mesh, grow) : s.mesh.vertices, s.mesh.faces);
  }
  return nullptr;
}

// A shape's bounding box in the shape frame (FCL's cylinders run along z): what the
// clearance bounds see of it.
Pose bounding_box(const hand::Shape& s, Vec3* half) {
  Pose T = Pose::Identity();
  switch (s.type) {
    case hand::Shape::Type::box: *half = 0.5 * s.box_size; break;
    case hand::Shape::Type::sphere: *half = Vec3::Constant(s.radius); break;
    case hand::Shape::Type::cylinder: *half = Vec3(s.radius, s.radius, 0.5 * s.length); break;
    case hand::Shape::Type::mesh: {
      const auto bb = s.mesh.bounding_box();
      *half = 0.5 * bb.sizes();
      T.translation() = bb.center();
      break;
    }
  }
  return T;
}

// Clearances a bound must exceed before FCL's answer is taken from it: 10 um, ten times
// the GJK/MPR tolerance FCL's narrow phase uses (1e-6), so a certified shape is one FCL
// finds apart too. Bounds are searched up to kBoundReach, about four default Barrett steps
// (bench_autograsp, homer full: 1.10 ms per grasp at 4 cm, 1.15 ms at 2 cm, 1.28 ms at
// 5 mm: a farther reach re-uses a bound over more steps but costs more search).
constexpr double kClearGap = 1e-5;
constexpr double kBoundReach = 0.04;
constexpr double kRetry = 1e-3;  // see certified_clear

// "Clear of a body by `clearance` with the bounding box at (R, centre)", in the world frame.
struct Certificate {
  bool valid = false;
  Mat3 R = Mat3::Identity();
  Vec3 centre = Vec3::Zero();
  double clearance = 0.0;
};

struct LinkShape {
  hand::Shape shape;
  std::unique_ptr<fcl::CollisionObjectd> exact, grown;
  Pose T_shape_box = Pose::Identity();
  Vec3 half = Vec3::Zero();
  Pose T_world_box = Pose::Identity();
  mutable Certificate cert[2];  // indexed by Body
};

}  // namespace

struct World::Impl {
  WorldOptions options;
  geometry::TriMesh mesh;
  Pose T_world_object = Pose::Identity();
  std::shared_ptr<Bvh> object_bvh;
  std::unique_ptr<fcl::CollisionObjectd> object;
  std::unique_ptr<fcl::CollisionObjectd> table;
  Vec3 table_normal = Vec3::UnitZ();
  double table_offset = 0.0;
  std::vector<std::vector<LinkShape>> links;
  std::vector<Pose> link_poses;
  mutable QueryCounts counts;

  bool overlaps(const fcl::CollisionObjectd& a, const fcl::CollisionObjectd& b) const {
    ++counts.collide;
    fcl::CollisionRequestd req;
    fcl::CollisionResultd res;
    return fcl::collide(&a, &b, req, res) > 0;
  }

  // Is shape s provably more than `need` away from body b? First from its certificate
  // (the clearance proven at an earlier pose minus how far the box moved since), else
  // from a new bound at the current pose, which becomes the certificate. Right after a
  // failed bound (a touching or nearly touching shape) no new one is tried until the box
  // has moved kRetry: near contact FCL answers anyway.
  bool certified_clear(const LinkShape& s, Body b, double need) const {
    if (!options.certify) return false;
    Certificate& c = s.cert[static_cast<int>(b)];
    const Mat3 R = s.T_world_box.linear();
    const Vec3 centre = s.T_world_box.translation();
    if (c.valid) {
      const double moved = box_displacement(s.half, c.R, c.centre, R, centre);
      if (c.clearance - moved > need) {
        ++counts.certified;
        return true;
      }
      if (c.clearance <= need && moved < kRetry) return false;
    }
    double clearance;
    if (b == Body::table) {
      clearance = box_halfspace_clearance(table_normal, table_offset, {R, centre, s.half});
    } else {
      ++counts.bounds;
      const OrientedBox in_object{T_world_object.linear().transpose() * R, T_world_object.inverse() * centre,
                                  s.half};
      clearance = box_mesh_clearance(*object_bvh, mesh, in_object, kBoundReach, need);
    }
    c = {true, R, centre, clearance};
    if (clearance <= need) return false;
    ++counts.certified;
    return true;
  }

  void invalidate(Body b) {
    for (auto& shapes : links)
      for (auto& s : shapes) s.cert[static_cast<int>(b)].valid = false;
  }
};

World::World(const hand::HandModel& hand, const geometry::TriMesh& object, WorldOptions options)
    : impl_(std::make_unique<Impl>()) {
  options.validate();
  if (object.empty()) throw Error("collision::World: the object mesh has no faces");
  impl_->options = options;
  impl_->mesh = object;
  impl_->object_bvh = make_bvh(object.vertices, object.faces);
  impl_->object = std::make_unique<fcl::CollisionObjectd>(impl_->object_bvh);
  impl_->links.resize(hand.links.size());
  impl_->link_poses.assign(hand.links.size(), Pose::Identity());
  for (std::size_t l = 0; l < hand.links.size(); ++l) {
    for (const auto& s : hand.links[l].collision) {
      LinkShape ls;
      ls.shape = s;
      ls.exact = std::make_unique<fcl::CollisionObjectd>(make_geometry(s, 0.0));
      ls.grown = std::make_unique<fcl::CollisionObjectd>(make_geometry(s, options.contact_margin));
      ls.exact->setTransform(s.T_link_shape);
      ls.grown->setTransform(s.T_link_shape);
      ls.T_shape_box = bounding_box(s, &ls.half);
      ls.T_world_box = s.T_link_shape * ls.T_shape_box;
      impl_->links[l].push_back(std::move(ls));
    }
  }
}

World::~World() = default;
World::World(World&&) noexcept = default;
World& World::operator=(World&&) noexcept = default;

void World::set_table(const Vec3& normal, double offset) {
  const double n = normal.norm();
  if (!(n > 0) || !std::isfinite(offset)) throw Error("collision::World: invalid table plane");
  impl_->table = std::make_unique<fcl::CollisionObjectd>(
      std::make_shared<fcl::Halfspaced>(normal / n, offset / n));
  impl_->table_normal = normal / n;
  impl_->table_offset = offset / n;
  impl_->invalidate(Body::table);
}
void World::clear_table() {
  impl_->table.reset();
  impl_->invalidate(Body::table);
}
bool World::has_table() const { return impl_->table != nullptr; }

void World::set_object_pose(const Pose& T_world_object) {
  impl_->T_world_object = T_world_object;
  impl_->object->setTransform(T_world_object);
  impl_->invalidate(Body::object);
}
const Pose& World::object_pose() const { return impl_->T_world_object; }
const geometry::TriMesh& World::object() const { return impl_->mesh; }

void World::set_hand_pose(const Pose& T_world_palm, const hand::Kinematics& k) {
  for (std::size_t l = 0; l < impl_->links.size() && l < k.T_palm_link.size(); ++l)
    set_link_pose(static_cast<int>(l), T_world_palm * k.T_palm_link[l]);
}

void World::set_link_pose(int link, const Pose& T_world_link) {
  impl_->link_poses.at(link) = T_world_link;
  for (auto& s : impl_->links[link]) {
    const Pose T = T_world_link * s.shape.T_link_shape;
    s.exact->setTransform(T);
    s.grown->setTransform(T);
    s.T_world_box = T * s.T_shape_box;
  }
}

const Pose& World::link_pose(int link) const { return impl_->link_poses.at(link); }
int World::num_links() const { return static_cast<int>(impl_->links.size()); }
bool World::link_has_geometry(int link) const { return !impl_->links.at(link).empty(); }

std::optional<Body> World::link_collision(int link) const {
  for (const auto& s : impl_->links.at(link))
    if (!impl_->certified_clear(s, Body::object, kClearGap) && impl_->overlaps(*impl_->object, *s.exact))
      return Body::object;
  if (impl_->table)
    for (const auto& s : impl_->links[link])
      if (!impl_->certified_clear(s, Body::table, kClearGap) && impl_->overlaps(*impl_->table, *s.exact))
        return Body::table;
  return std::nullopt;
}

bool World::link_collides(int link) const { return link_collision(link).has_value(); }

bool World::any_collision() const {
  for (int l = 0; l < num_links(); ++l)
    if (link_collides(l)) return true;
  return false;
}

std::vector<ContactPoint> World::contacts(int link, bool grown) const {
  std::vector<ContactPoint> out;
  fcl::CollisionRequestd req(static_cast<std::size_t>(impl_->options.max_contacts), true);
  const auto& T = impl_->T_world_object;
  // A shape clear of a body by more than its growth's reach touches nothing there. Boxes and
  // cylinders grow by the margin per side, so their corners reach sqrt(3) (sqrt(2)) margins
  // beyond the exact shape; grown spheres and meshes reach one margin.
  const double need = kClearGap + (grown ? std::sqrt(3.0) * impl_->options.contact_margin : 0.0);
  for (const auto& s : impl_->links.at(link)) {
    const fcl::CollisionObjectd& obj = grown ? *s.grown : *s.exact;
    fcl::CollisionResultd res;
    if (!impl_->certified_clear(s, Body::object, need)) {
      ++impl_->counts.contacts;
      fcl::collide(impl_->object.get(), &obj, req, res);
    }
    for (std::size_t i = 0; i < res.numContacts(); ++i) {
      const auto& c = res.getContact(i);
      const int f = static_cast<int>(c.b1);
      if (f < 0 || f >= static_cast<int>(impl_->mesh.faces.size())) continue;
      const auto& t = impl_->mesh.faces[f];
      ContactPoint cp;
      cp.link = link;
      cp.body = Body::object;
      cp.triangle = f;
      // FCL's point lies somewhere in the overlap; the contact is where the object's
      // surface is, so snap it to the triangle.
      cp.point = closest_point_on_triangle(c.pos, T * impl_->mesh.vertices[t[0]],
                                           T * impl_->mesh.vertices[t[1]],
                                           T * impl_->mesh.vertices[t[2]]);
      cp.normal = T.linear() * impl_->mesh.face_normal(f);
      // FCL 0.7's sphere-triangle test reports the depth negated.
      cp.depth = std::abs(c.penetration_depth);
      out.push_back(cp);
    }
    if (impl_->table && !impl_->certified_clear(s, Body::table, need)) {
      fcl::CollisionResultd tres;
      ++impl_->counts.contacts;
      fcl::collide(impl_->table.get(), &obj, req, tres);
      const auto& hs = static_cast<const fcl::Halfspaced&>(*impl_->table->collisionGeometry());
      for (std::size_t i = 0; i < tres.numContacts(); ++i) {
        const auto& c = tres.getContact(i);
        ContactPoint cp;
        cp.link = link;
        cp.body = Body::table;
        cp.point = c.pos - (hs.n.dot(c.pos) - hs.d) * hs.n;
        cp.normal = hs.n;
        cp.depth = c.penetration_depth;
        out.push_back(cp);
      }
    }
  }
  return out;
}

DistanceResult World::distance(int link) const {
  DistanceResult best;
  best.distance = std::numeric_limits<double>::infinity();
  // FCL 0.7's mesh-shape distance can report a positive distance for overlapping shapes
  // and gives nearest points in the geometries' local frames: overlap is decided by
  // collide, and the link point is recomputed from the object point with the exact
  // link geometry.
  for (const auto& s : impl_->links.at(link))
    if (impl_->overlaps(*impl_->object, *s.exact)) {
      best.in_collision = true;
      best.distance = 0;
      return best;
    }
  fcl::DistanceRequestd req(true);
  for (const auto& s : impl_->links[link]) {
    fcl::DistanceResultd res;
    ++impl_->counts.distance;
    fcl::distance(impl_->object.get(), s.exact.get(), req, res);
    if (res.min_distance < best.distance) {
      best.distance = res.min_distance;
      best.point_object = impl_->T_world_object * res.nearest_points[0];
    }
  }
  if (std::isfinite(best.distance)) {
    Vec3 n;
    const double d = link_signed_distance(link, best.point_object, &n);
    best.point_link = best.point_object - d * n;
  }
  return best;
}

double World::link_signed_distance(int link, const Vec3& p_world, Vec3* normal_world) const {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& s : impl_->links.at(link)) {
    const Pose T = impl_->link_poses[link] * s.shape.T_link_shape;
    Vec3 n;
    const double d = shape_signed_distance(s.shape, T.inverse() * p_world, &n);
    if (d < best) {
      best = d;
      if (normal_world) *normal_world = T.linear() * n;
    }
  }
  return best;
}

const QueryCounts& World::counts() const { return impl_->counts; }
void World::reset_counts() { impl_->counts = {}; }
const WorldOptions& World::options() const { return impl_->options; }

}  // namespace tg::collision
