#include "physics/ode_scene.hpp"

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <limits>
#include <mutex>
#include <string>

#include "tactigrasp/core/error.hpp"

namespace tg::physics::detail {
namespace {

[[noreturn]] void throwing_handler(int num, const char* msg, va_list ap) {
  char text[512];
  std::vsnprintf(text, sizeof text, msg, ap);
  throw OdeFailure("ODE error " + std::to_string(num) + ": " + text);
}

// ODE's informational messages (e.g. dMassCheck's) go to stderr by default; the caller
// learns about real problems through the status instead.
void quiet_handler(int, const char*, va_list) {}

void to_ode(const Mat3& R, dMatrix3 out) {
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) out[4 * i + j] = R(i, j);
    out[4 * i + 3] = 0;
  }
}

Mat3 from_ode(const dReal* R) {
  Mat3 m;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) m(i, j) = R[4 * i + j];
  return m;
}

Vec3 vec(const dReal* v) { return Vec3(v[0], v[1], v[2]); }

LinkPrimitive primitive_of(const hand::Shape& s) {
  LinkPrimitive p;
  p.type = s.type;
  p.size = s.box_size;
  p.radius = s.radius;
  p.length = s.length;
  p.T_link_prim = s.T_link_shape;
  if (s.type == hand::Shape::Type::mesh) {
    const auto box = s.mesh.bounding_box();
    p.type = hand::Shape::Type::box;
    p.size = box.sizes();
    p.T_link_prim = s.T_link_shape * Eigen::Translation3d(box.center());
  }
  return p;
}

// Keeps the deepest contact, then repeatedly the point farthest from those kept. ODE's
// trimesh-plane collider returns the first penetrating vertices in triangle order, which
// can all lie on one side of the footprint and topple the object; for the links, a few
// spread-out points hold a patch as well as many and cost the solver far fewer rows.
int cull_contacts(dContactGeom* c, int n, int keep) {
  if (n <= keep) return n;
  int deepest = 0;
  for (int i = 1; i < n; ++i)
    if (c[i].depth > c[deepest].depth) deepest = i;
  std::swap(c[0], c[deepest]);
  std::vector<double> dist(n, std::numeric_limits<double>::infinity());
  for (int k = 1; k < keep; ++k) {
    const Vec3 last = vec(c[k - 1].pos);
    int best = k;
    for (int i = k; i < n; ++i) {
      dist[i] = std::min(dist[i], (vec(c[i].pos) - last).squaredNorm());
      if (dist[i] > dist[best]) best = i;
    }
    std::swap(c[k], c[best]);
    std::swap(dist[k], dist[best]);
  }
  return keep;
}

bool finite(const dReal* v) { return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]); }

}  // namespace

}  // namespace tg::physics::detail

namespace tg::physics {

double LinkPrimitive::volume() const {
  switch (type) {
    case hand::Shape::Type::cylinder: return M_PI * radius * radius * length;
    case hand::Shape::Type::sphere: return 4.0 / 3.0 * M_PI * radius * radius * radius;
    default: return size.prod();
  }
}

// ODE's mass functions compute the bodies, so that the ODE scene's bodies are exactly these.
std::vector<LinkBody> lift_link_bodies(const hand::HandModel& hand, double link_density) {
  std::vector<LinkBody> bodies(hand.links.size());
  for (std::size_t l = 0; l < hand.links.size(); ++l) {
    const auto& link = hand.links[l];
    LinkBody& body = bodies[l];
    double volume = 0;
    for (const auto& s : link.collision) {
      body.primitives.push_back(detail::primitive_of(s));
      volume += body.primitives.back().volume();
    }
    body.mass = link.mass > 0 ? link.mass : std::max(link_density * volume, 1e-3);
    dMass total;
    dMassSetZero(&total);
    if (volume <= 0) {
      dMassSetSphereTotal(&total, body.mass, 0.01);
    } else {
      for (const auto& p : body.primitives) {
        dMass pm;
        const double m = body.mass * p.volume() / volume;
        switch (p.type) {
          case hand::Shape::Type::cylinder: dMassSetCylinderTotal(&pm, m, 3, p.radius, p.length); break;
          case hand::Shape::Type::sphere: dMassSetSphereTotal(&pm, m, p.radius); break;
          default: dMassSetBoxTotal(&pm, m, p.size.x(), p.size.y(), p.size.z()); break;
        }
        dMatrix3 Rp;
        detail::to_ode(p.T_link_prim.linear(), Rp);
        dMassRotate(&pm, Rp);
        const Vec3 t = p.T_link_prim.translation();
        dMassTranslate(&pm, t.x(), t.y(), t.z());
        dMassAdd(&total, &pm);
      }
    }
    const Vec3 c(total.c[0], total.c[1], total.c[2]);
    dMassTranslate(&total, -c.x(), -c.y(), -c.z());
    body.center_of_mass = c;
    body.inertia = detail::from_ode(total.I);
  }
  return bodies;
}

}  // namespace tg::physics

namespace tg::physics::detail {

void ensure_ode_ready() {
  static std::once_flag once;
  std::call_once(once, [] {
    dInitODE2(0);
    dSetErrorHandler(&throwing_handler);
    dSetDebugHandler(&throwing_handler);
    dSetMessageHandler(&quiet_handler);
  });
  thread_local const bool allocated = dAllocateODEDataForThread(dAllocateMaskAll) != 0;
  if (!allocated) throw OdeFailure("dAllocateODEDataForThread failed");
}

OdeScene::OdeScene(const hand::HandModel& hand, const LiftObject& object, const Pose& T_world_palm,
                   const Eigen::VectorXd& q, const LiftOptions& options)
    : hand_(hand), opt_(options) {
  try {
    build(object, T_world_palm, q);
  } catch (...) {
    destroy();  // the destructor does not run for a constructor that throws
    throw;
  }
}

void OdeScene::build(const LiftObject& object, const Pose& T_world_palm, const Eigen::VectorXd& q) {
  const hand::HandModel& hand = hand_;
  const auto& mp = object.mass;
  dMass object_mass;
  dMassSetParameters(&object_mass, mp.mass, 0, 0, 0, mp.inertia(0, 0), mp.inertia(1, 1), mp.inertia(2, 2),
                     mp.inertia(0, 1), mp.inertia(0, 2), mp.inertia(1, 2));
  if (!(mp.mass > 0) || !std::isfinite(mp.mass) || !mp.inertia.allFinite() || !dMassCheck(&object_mass))
    throw Error("lift test: the object's mass properties are invalid (mass " + std::to_string(mp.mass) +
                " kg, status " + geometry::to_string(mp.status) + "): need a positive mass and inertia");
  if (object.mesh.empty()) throw Error("lift test: the object mesh has no faces");

  world_ = dWorldCreate();
  dWorldSetGravity(world_, 0, 0, -opt_.gravity);
  dWorldSetERP(world_, opt_.erp);
  dWorldSetCFM(world_, opt_.cfm);
  dWorldSetQuickStepNumIterations(world_, opt_.iterations);
  dWorldSetContactSurfaceLayer(world_, opt_.surface_layer);
  // With auto-disable the kinematic palm's island falls asleep and never moves.
  dWorldSetAutoDisableFlag(world_, 0);
  space_ = dSimpleSpaceCreate(nullptr);
  contact_group_ = dJointGroupCreate(0);

  const double h = opt_.time_step, kp = opt_.contact_stiffness, kd = opt_.contact_damping;
  // Without dContactApprox1 ODE reads mu as a force bound in newtons, not a coefficient.
  finger_surface_.mode = dContactApprox1 | dContactSoftERP | dContactSoftCFM;
  finger_surface_.mu = opt_.mu;
  finger_surface_.soft_erp = h * kp / (h * kp + kd);
  finger_surface_.soft_cfm = 1.0 / (h * kp + kd);
  table_surface_ = finger_surface_;
  table_surface_.mu = opt_.table_mu;
  if (opt_.torsion > 0) {
    // Soft finger: only spin about the normal is resisted (rho, rho2 stay 0).
    // dContactAxisDep is the same bit as dContactMu2, so mu2 must be set as well.
    finger_surface_.mode |= dContactRolling | dContactAxisDep;
    finger_surface_.mu2 = opt_.mu;
    finger_surface_.rhoN = opt_.torsion;
  }

  auto tag = [this](dGeomID g, GeomKind kind, int link) {
    tags_.push_back(std::make_unique<GeomTag>(GeomTag{kind, link}));
    dGeomSetData(g, tags_.back().get());
  };

  if (opt_.table) tag(dCreatePlane(space_, 0, 0, 1, opt_.table_height), GeomKind::table, -1);

  // Object: ODE wants the body frame at the centre of mass, so the mesh is shifted by -COM.
  object_com_local_ = mp.center_of_mass;
  mesh_vertices_.reserve(object.mesh.num_vertices() * 3);
  for (const Vec3& v : object.mesh.vertices)
    for (int k = 0; k < 3; ++k) mesh_vertices_.push_back(v[k] - object_com_local_[k]);
  mesh_indices_.reserve(object.mesh.num_faces() * 3);
  for (const auto& f : object.mesh.faces) mesh_indices_.insert(mesh_indices_.end(), f.begin(), f.end());
  mesh_data_ = dGeomTriMeshDataCreate();
  dGeomTriMeshDataBuildDouble(mesh_data_, mesh_vertices_.data(), 3 * sizeof(double),
                              static_cast<int>(object.mesh.num_vertices()), mesh_indices_.data(),
                              static_cast<int>(mesh_indices_.size()), 3 * sizeof(int));
  dGeomID object_geom = dCreateTriMesh(space_, mesh_data_, nullptr, nullptr, nullptr);
  tag(object_geom, GeomKind::object, -1);
  object_body_ = dBodyCreate(world_);
  dBodySetMass(object_body_, &object_mass);
  dGeomSetBody(object_geom, object_body_);
  const Vec3 com_world = object.T_world_object * object_com_local_;
  dMatrix3 R;
  to_ode(object.T_world_object.linear(), R);
  dBodySetPosition(object_body_, com_world.x(), com_world.y(), com_world.z());
  dBodySetRotation(object_body_, R);

  // Hand links: each body's frame is its link frame moved to the link's centre of mass.
  const hand::Kinematics k = hand.forward_kinematics(q);
  const int num_links = static_cast<int>(hand.links.size());
  link_bodies_.resize(num_links);
  link_com_.resize(num_links);
  const std::vector<LinkBody> bodies = lift_link_bodies(hand, opt_.link_density);
  for (int l = 0; l < num_links; ++l) {
    const LinkBody& lb = bodies[l];
    const Mat3& I = lb.inertia;
    dMass total;
    dMassSetParameters(&total, lb.mass, 0, 0, 0, I(0, 0), I(1, 1), I(2, 2), I(0, 1), I(0, 2), I(1, 2));
    const Vec3 c = lb.center_of_mass;
    link_com_[l] = c;
    dBodyID body = dBodyCreate(world_);
    dBodySetMass(body, &total);
    // After the mass: dBodySetMass silently makes a kinematic body dynamic again.
    if (l == hand.palm_link) dBodySetKinematic(body);
    const Pose T_world_link = T_world_palm * k.T_palm_link[l];
    const Vec3 pos = T_world_link * c;
    to_ode(T_world_link.linear(), R);
    dBodySetPosition(body, pos.x(), pos.y(), pos.z());
    dBodySetRotation(body, R);
    link_bodies_[l] = body;
    for (const auto& p : lb.primitives) {
      dGeomID g = nullptr;
      switch (p.type) {
        case hand::Shape::Type::cylinder: g = dCreateCylinder(space_, p.radius, p.length); break;
        case hand::Shape::Type::sphere: g = dCreateSphere(space_, p.radius); break;
        default: g = dCreateBox(space_, p.size.x(), p.size.y(), p.size.z()); break;
      }
      tag(g, GeomKind::link, l);
      dGeomSetBody(g, body);
      const Vec3 off = p.T_link_prim.translation() - c;
      dGeomSetOffsetPosition(g, off.x(), off.y(), off.z());
      dMatrix3 Rp;
      to_ode(p.T_link_prim.linear(), Rp);
      dGeomSetOffsetRotation(g, Rp);
    }
  }

  // Joints at the executed configuration, so ODE's zero angle is q0.
  joints_.resize(hand.joints.size());
  joint_feedback_.resize(hand.joints.size());
  effort_frames_.resize(hand.joints.size());
  for (std::size_t j = 0; j < hand.joints.size(); ++j) {
    const auto& J = hand.joints[j];
    JointDrive& d = joints_[j];
    d.joint = static_cast<int>(j);
    d.prismatic = J.type == hand::Joint::Type::prismatic;
    d.q0 = q[j];
    const Pose T_world_joint = T_world_palm * k.T_palm_joint[j];
    const Vec3 axis = T_world_joint.linear() * J.axis;
    const Vec3 anchor = T_world_joint.translation();
    // Child first: ODE's angle and position are body1's motion relative to body2. No stops:
    // the drive keeps the joint in its range (set_drive).
    if (d.prismatic) {
      d.id = dJointCreateSlider(world_, nullptr);
      dJointAttach(d.id, link_bodies_[J.child_link], link_bodies_[J.parent_link]);
      dJointSetSliderAxis(d.id, axis.x(), axis.y(), axis.z());
    } else {
      d.id = dJointCreateHinge(world_, nullptr);
      dJointAttach(d.id, link_bodies_[J.child_link], link_bodies_[J.parent_link]);
      dJointSetHingeAnchor(d.id, anchor.x(), anchor.y(), anchor.z());
      dJointSetHingeAxis(d.id, axis.x(), axis.y(), axis.z());
    }
    dJointSetFeedback(d.id, &joint_feedback_[j]);
    set_drive(static_cast<int>(j), 0.0, 0.0, 0.0);
  }

  const std::size_t link_geoms = tags_.size();
  contact_feedback_.resize(link_geoms * static_cast<std::size_t>(opt_.link_contacts));
  contact_link_.resize(contact_feedback_.size());
  contact_normal_.resize(contact_feedback_.size());
  buffer_.resize(static_cast<std::size_t>(std::max(opt_.table_contact_buffer, opt_.link_contact_buffer)));
  link_normal_.assign(num_links, 0.0);
}

OdeScene::~OdeScene() { destroy(); }

void OdeScene::destroy() {
  if (contact_group_) dJointGroupDestroy(contact_group_);
  if (space_) dSpaceDestroy(space_);
  if (world_) dWorldDestroy(world_);
  if (mesh_data_) dGeomTriMeshDataDestroy(mesh_data_);
  contact_group_ = nullptr;
  space_ = nullptr;
  world_ = nullptr;
  mesh_data_ = nullptr;
}

void OdeScene::near_callback(void* data, dGeomID a, dGeomID b) {
  static_cast<OdeScene*>(data)->collide_pair(a, b);
}

void OdeScene::collide_pair(dGeomID a, dGeomID b) {
  const auto* ta = static_cast<const GeomTag*>(dGeomGetData(a));
  const auto* tb = static_cast<const GeomTag*>(dGeomGetData(b));
  if (ta->kind == GeomKind::link && tb->kind == GeomKind::link) return;  // no self-collision
  if (tb->kind == GeomKind::object || (tb->kind == GeomKind::table && ta->kind == GeomKind::link)) {
    std::swap(a, b);
    std::swap(ta, tb);
  }
  // Now (object, link), (object, table) or (link, table).
  const bool table = tb->kind == GeomKind::table;
  const int link = ta->kind == GeomKind::link ? ta->link : tb->link;
  if (table && ta->kind == GeomKind::link && ta->link == hand_.palm_link) return;  // both immovable
  const bool object_table = table && ta->kind == GeomKind::object;
  const int cap = object_table ? opt_.table_contact_buffer : opt_.link_contact_buffer;
  int n = dCollide(a, b, cap, buffer_.data(), sizeof(dContactGeom));
  n = cull_contacts(buffer_.data(), n, object_table ? opt_.table_contacts : opt_.link_contacts);
  for (int i = 0; i < n; ++i) add_contact(buffer_[i], a, b, table, link);
}

void OdeScene::add_contact(const dContactGeom& g, dGeomID a, dGeomID b, bool table, int link) {
  dContact c{};
  c.surface = table ? table_surface_ : finger_surface_;
  c.geom = g;
  dJointID j = dJointCreateContact(world_, contact_group_, &c);
  dJointAttach(j, dGeomGetBody(a), dGeomGetBody(b));
  if (!table && hand_contacts_ < static_cast<int>(contact_feedback_.size())) {
    // a is the object here, so feedback f1 is the force on the object.
    dJointSetFeedback(j, &contact_feedback_[hand_contacts_]);
    contact_link_[hand_contacts_] = link;
    contact_normal_[hand_contacts_] = vec(g.normal);
    ++hand_contacts_;
  }
}

void OdeScene::step() {
  for (std::size_t j = 0; j < joints_.size(); ++j) {
    const JointDrive& d = joints_[j];
    EffortFrame& f = effort_frames_[j];
    dVector3 v;
    if (d.prismatic) {
      dJointGetSliderAxis(d.id, v);
      f.axis = vec(v);
    } else {
      dJointGetHingeAxis(d.id, v);
      f.axis = vec(v);
      dJointGetHingeAnchor(d.id, v);
      f.anchor = vec(v);
      f.com = vec(dBodyGetPosition(dJointGetBody(d.id, 0)));
    }
  }
  hand_contacts_ = 0;
  dSpaceCollide(space_, this, &near_callback);
  if (opt_.exact_solver)
    dWorldStep(world_, opt_.time_step);
  else
    dWorldQuickStep(world_, opt_.time_step);
  std::fill(link_normal_.begin(), link_normal_.end(), 0.0);
  for (int i = 0; i < hand_contacts_; ++i)
    link_normal_[contact_link_[i]] += std::abs(vec(contact_feedback_[i].f1).dot(contact_normal_[i]));
  dJointGroupEmpty(contact_group_);
}

double OdeScene::joint_value(int j) const {
  const JointDrive& d = joints_[j];
  return d.q0 + (d.prismatic ? dJointGetSliderPosition(d.id) : dJointGetHingeAngle(d.id));
}

double OdeScene::joint_rate(int j) const {
  const JointDrive& d = joints_[j];
  return d.prismatic ? dJointGetSliderPositionRate(d.id) : dJointGetHingeAngleRate(d.id);
}

double OdeScene::joint_effort(int j) const {
  const dJointFeedback& fb = joint_feedback_[j];
  const EffortFrame& f = effort_frames_[j];
  if (joints_[j].prismatic) return f.axis.dot(vec(fb.f1));
  // Torque on the child about the joint axis through the anchor.
  return f.axis.dot(vec(fb.t1) + (f.com - f.anchor).cross(vec(fb.f1)));
}

void OdeScene::set_drive(int j, double velocity, double limit, double cfm) {
  const JointDrive& d = joints_[j];
  auto set = d.prismatic ? &dJointSetSliderParam : &dJointSetHingeParam;
  set(d.id, dParamVel, velocity);
  set(d.id, dParamFMax, limit);
  set(d.id, dParamCFM, cfm > 0 ? cfm : opt_.cfm);
}

Pose OdeScene::body_pose(dBodyID b) {
  Pose T = Pose::Identity();
  T.linear() = from_ode(dBodyGetRotation(b));
  T.translation() = vec(dBodyGetPosition(b));
  return T;
}

Pose OdeScene::link_pose(int link) const {
  return body_pose(link_bodies_[link]) * Eigen::Translation3d(-link_com_[link]);
}

Pose OdeScene::palm_pose() const { return link_pose(hand_.palm_link); }

Pose OdeScene::object_pose() const { return body_pose(object_body_) * Eigen::Translation3d(-object_com_local_); }

Vec3 OdeScene::object_com() const { return vec(dBodyGetPosition(object_body_)); }

void OdeScene::track_palm(const Pose& T_world_palm_target) {
  dBodyID palm = link_bodies_[hand_.palm_link];
  const Pose target = T_world_palm_target * Eigen::Translation3d(link_com_[hand_.palm_link]);
  const Pose current = body_pose(palm);
  const double h = opt_.time_step;
  const Vec3 v = (target.translation() - current.translation()) / h;
  const Eigen::AngleAxisd err(target.linear() * current.linear().transpose());
  const Vec3 w = err.axis() * (err.angle() / h);
  dBodySetLinearVel(palm, v.x(), v.y(), v.z());
  dBodySetAngularVel(palm, w.x(), w.y(), w.z());
}

double OdeScene::object_specific_energy() const {
  dMass m;
  dBodyGetMass(object_body_, &m);
  const Vec3 v = vec(dBodyGetLinearVel(object_body_));
  const Vec3 w = vec(dBodyGetAngularVel(object_body_));
  // ODE's inertia is about the body frame (the centre of mass); rotate w into it.
  const Vec3 wb = from_ode(dBodyGetRotation(object_body_)).transpose() * w;
  const Mat3 I = from_ode(m.I);
  return 0.5 * v.squaredNorm() + 0.5 * wb.dot(I * wb) / m.mass;
}

bool OdeScene::healthy(double max_speed) const {
  auto ok = [max_speed](dBodyID b) {
    const dReal* p = dBodyGetPosition(b);
    const dReal* v = dBodyGetLinearVel(b);
    const dReal* w = dBodyGetAngularVel(b);
    if (!finite(p) || !finite(v) || !finite(w)) return false;
    // 100 rad/s per m/s: a body spinning that fast is as broken as one flying off.
    return vec(v).norm() <= max_speed && vec(w).norm() <= 100.0 * max_speed;
  };
  if (!ok(object_body_)) return false;
  return std::all_of(link_bodies_.begin(), link_bodies_.end(), ok);
}

}  // namespace tg::physics::detail
