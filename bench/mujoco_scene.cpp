#include "mujoco_scene.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/convex_hull_3.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <limits>
#include <memory>
#include <sstream>

#include "tactigrasp/core/error.hpp"
#include "tactigrasp/core/rng.hpp"
#include "tactigrasp/geometry/mass_properties.hpp"

namespace tg::crosscheck {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using HullMesh = CGAL::Surface_mesh<Kernel::Point_3>;

// A convex hull as its volume and outward face planes (n . x <= d inside).
struct Hull {
  double volume = 0;
  std::vector<Vec3> normal;
  std::vector<double> offset;
  Eigen::AlignedBox3d box;
  bool contains(const Vec3& p) const {
    if (!box.contains(p)) return false;
    for (std::size_t i = 0; i < normal.size(); ++i)
      if (normal[i].dot(p) > offset[i]) return false;
    return true;
  }
};

Hull hull_of(const std::vector<Vec3>& points) {
  Hull h;
  std::vector<Kernel::Point_3> pts;
  pts.reserve(points.size());
  for (const Vec3& p : points) pts.emplace_back(p.x(), p.y(), p.z());
  HullMesh sm;
  CGAL::convex_hull_3(pts.begin(), pts.end(), sm);
  if (sm.number_of_faces() < 4) return h;  // flat or degenerate: no volume
  h.volume = CGAL::Polygon_mesh_processing::volume(sm);
  for (const auto f : sm.faces()) {
    std::vector<Vec3> v;
    for (const auto u : sm.vertices_around_face(sm.halfedge(f))) {
      const auto& p = sm.point(u);
      v.emplace_back(p.x(), p.y(), p.z());
    }
    const Vec3 n = (v[1] - v[0]).cross(v[2] - v[0]).normalized();
    h.normal.push_back(n);
    h.offset.push_back(n.dot(v[0]) + 1e-12);
  }
  for (const Vec3& p : points) h.box.extend(p);
  return h;
}

// The mesh's interior on a grid: cell (i, j, k) is inside if its centre is (z-ray parity
// along its column).
struct Grid {
  Vec3 origin = Vec3::Zero();
  double cell = 0;
  int nx = 0, ny = 0, nz = 0;
  std::vector<char> inside;
  Vec3 centre(int i, int j, int k) const { return origin + cell * Vec3(i + 0.5, j + 0.5, k + 0.5); }
  char& at(int i, int j, int k) { return inside[(static_cast<std::size_t>(i) * ny + j) * nz + k]; }
};

Grid interior(const geometry::TriMesh& mesh, double max_cell) {
  const auto box = mesh.bounding_box();
  Grid g;
  g.cell = std::min(max_cell, box.sizes().maxCoeff() / 40.0);
  // Half a cell of margin; the columns are offset by an irrational fraction of a cell so
  // that no ray runs through a vertex or an edge of a regular mesh.
  g.origin = box.min() - Vec3::Constant(0.5 * g.cell) + Vec3(0.1234567, 0.2345678, 0) * g.cell;
  g.nx = static_cast<int>(std::ceil(box.sizes().x() / g.cell)) + 1;
  g.ny = static_cast<int>(std::ceil(box.sizes().y() / g.cell)) + 1;
  g.nz = static_cast<int>(std::ceil(box.sizes().z() / g.cell)) + 1;
  g.inside.assign(static_cast<std::size_t>(g.nx) * g.ny * g.nz, 0);
  // Faces binned by the columns their xy bounding box covers.
  std::vector<std::vector<int>> column_faces(static_cast<std::size_t>(g.nx) * g.ny);
  for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
    Eigen::AlignedBox2d b;
    for (int v : mesh.faces[f]) b.extend(mesh.vertices[v].head<2>());
    const int i0 = std::max(0, static_cast<int>(std::floor((b.min().x() - g.origin.x()) / g.cell - 0.5)));
    const int i1 = std::min(g.nx - 1, static_cast<int>(std::ceil((b.max().x() - g.origin.x()) / g.cell - 0.5)));
    const int j0 = std::max(0, static_cast<int>(std::floor((b.min().y() - g.origin.y()) / g.cell - 0.5)));
    const int j1 = std::min(g.ny - 1, static_cast<int>(std::ceil((b.max().y() - g.origin.y()) / g.cell - 0.5)));
    for (int i = i0; i <= i1; ++i)
      for (int j = j0; j <= j1; ++j) column_faces[static_cast<std::size_t>(i) * g.ny + j].push_back(static_cast<int>(f));
  }
  std::vector<double> hits;
  for (int i = 0; i < g.nx; ++i)
    for (int j = 0; j < g.ny; ++j) {
      const Vec3 c = g.centre(i, j, 0);
      hits.clear();
      for (int f : column_faces[static_cast<std::size_t>(i) * g.ny + j]) {
        const Vec3& a = mesh.vertices[mesh.faces[f][0]];
        const Vec3& b = mesh.vertices[mesh.faces[f][1]];
        const Vec3& d = mesh.vertices[mesh.faces[f][2]];
        // Barycentric coordinates of the column in the face's xy projection.
        const double det = (b.x() - a.x()) * (d.y() - a.y()) - (d.x() - a.x()) * (b.y() - a.y());
        if (std::abs(det) < 1e-18) continue;
        const double u = ((c.x() - a.x()) * (d.y() - a.y()) - (d.x() - a.x()) * (c.y() - a.y())) / det;
        const double v = ((b.x() - a.x()) * (c.y() - a.y()) - (c.x() - a.x()) * (b.y() - a.y())) / det;
        if (u < 0 || v < 0 || u + v > 1) continue;
        hits.push_back(a.z() + u * (b.z() - a.z()) + v * (d.z() - a.z()));
      }
      std::sort(hits.begin(), hits.end());
      for (std::size_t h = 0; h + 1 < hits.size(); h += 2)
        for (int k = 0; k < g.nz; ++k) {
          const double z = g.centre(i, j, k).z();
          if (z > hits[h] && z < hits[h + 1]) g.at(i, j, k) = 1;
        }
    }
  return g;
}

// Deterministic k-means (k-means++ seeding from `seed`, then Lloyd): the centroids.
std::vector<Vec3> kmeans(const std::vector<Vec3>& pts, int k, int iterations, std::uint64_t seed) {
  Rng rng(seed);
  std::vector<Vec3> c{pts[rng.below(pts.size())]};
  std::vector<double> d2(pts.size(), std::numeric_limits<double>::infinity());
  while (static_cast<int>(c.size()) < k) {
    double total = 0;
    for (std::size_t i = 0; i < pts.size(); ++i) total += d2[i] = std::min(d2[i], (pts[i] - c.back()).squaredNorm());
    if (!(total > 0)) break;
    double pick = rng.uniform() * total;
    std::size_t i = 0;
    for (; i + 1 < pts.size() && (pick -= d2[i]) > 0; ++i) {
    }
    c.push_back(pts[i]);
  }
  std::vector<Vec3> sum(c.size());
  std::vector<int> count(c.size());
  for (int it = 0; it < iterations; ++it) {
    std::fill(sum.begin(), sum.end(), Vec3::Zero());
    std::fill(count.begin(), count.end(), 0);
    for (const Vec3& p : pts) {
      std::size_t best = 0;
      for (std::size_t j = 1; j < c.size(); ++j)
        if ((p - c[j]).squaredNorm() < (p - c[best]).squaredNorm()) best = j;
      sum[best] += p;
      ++count[best];
    }
    for (std::size_t j = 0; j < c.size(); ++j)
      if (count[j]) c[j] = sum[j] / count[j];
  }
  return c;
}

std::size_t nearest(const std::vector<Vec3>& c, const Vec3& p) {
  std::size_t best = 0;
  for (std::size_t j = 1; j < c.size(); ++j)
    if ((p - c[j]).squaredNorm() < (p - c[best]).squaredNorm()) best = j;
  return best;
}

std::string num(double v) {
  std::ostringstream s;
  s << std::setprecision(17) << v;
  return s.str();
}
std::string vec3(const Vec3& v) { return num(v.x()) + " " + num(v.y()) + " " + num(v.z()); }
std::string quat(const Mat3& R) {
  const Eigen::Quaterniond q(R);
  return num(q.w()) + " " + num(q.x()) + " " + num(q.y()) + " " + num(q.z());
}
std::string pose_attrs(const Pose& T) {
  return "pos=\"" + vec3(T.translation()) + "\" quat=\"" + quat(T.linear()) + "\"";
}
std::string inertial(double mass, const Vec3& com, const Mat3& I) {
  return "<inertial pos=\"" + vec3(com) + "\" mass=\"" + num(mass) + "\" fullinertia=\"" + num(I(0, 0)) + " " +
         num(I(1, 1)) + " " + num(I(2, 2)) + " " + num(I(0, 1)) + " " + num(I(0, 2)) + " " + num(I(1, 2)) + "\"/>\n";
}

// Collision classes (contype / conaffinity bits): fingers touch the object and the table,
// the palm only the object (as in ODE, where palm and table are both immovable), links
// never each other.
constexpr int kFinger = 1, kObject = 2, kTable = 4, kPalm = 8;

[[noreturn]] void mujoco_error(const char* msg) { throw Error(std::string("MuJoCo: ") + msg); }

}  // namespace

void DecompositionOptions::validate() const {
  if (pieces < 1) throw Error("decomposition options: pieces must be >= 1");
  if (!(convex_tolerance >= 0)) throw Error("decomposition options: convex_tolerance must be >= 0");
  if (!(max_cell > 0)) throw Error("decomposition options: max_cell must be > 0 (m)");
  if (iterations < 0) throw Error("decomposition options: iterations must be >= 0");
}

void MujocoContact::validate(double time_step) const {
  if (!(time_constant >= 2 * time_step)) throw Error("MuJoCo contact: time_constant must be >= 2 time steps (s)");
  if (!(impratio >= 1)) throw Error("MuJoCo contact: impratio must be >= 1");
  if (noslip_iterations < 0) throw Error("MuJoCo contact: noslip_iterations must be >= 0");
}

ConvexPieces convex_pieces(const geometry::TriMesh& mesh, const DecompositionOptions& opt) {
  opt.validate();
  if (mesh.empty()) throw Error("convex pieces: the mesh has no faces");
  ConvexPieces out;
  Vec3 centroid;
  Mat3 unit;
  geometry::solid_integrals(mesh, out.mesh_volume, centroid, unit);
  if (!(out.mesh_volume > 0)) throw Error("convex pieces: the mesh encloses no volume (open or inward)");
  Grid g = interior(mesh, opt.max_cell);
  out.grid = g.cell;
  const Hull whole = hull_of(mesh.vertices);
  std::vector<Hull> hulls;
  if (whole.volume <= (1 + opt.convex_tolerance) * out.mesh_volume) {
    out.convex = true;
    out.pieces.push_back(mesh.vertices);
    hulls.push_back(whole);
  } else {
    std::vector<Vec3> cells;
    for (int i = 0; i < g.nx; ++i)
      for (int j = 0; j < g.ny; ++j)
        for (int k = 0; k < g.nz; ++k)
          if (g.at(i, j, k)) cells.push_back(g.centre(i, j, k));
    if (cells.empty()) throw Error("convex pieces: no grid cell inside the mesh (too thin for the grid)");
    const std::vector<Vec3> c = kmeans(cells, opt.pieces, opt.iterations, opt.seed);
    std::vector<std::vector<Vec3>> pts(c.size());
    for (const Vec3& p : cells) pts[nearest(c, p)].push_back(p);
    for (const Vec3& v : mesh.vertices) pts[nearest(c, v)].push_back(v);
    for (const auto& f : mesh.faces) {
      const Vec3 m = (mesh.vertices[f[0]] + mesh.vertices[f[1]] + mesh.vertices[f[2]]) / 3.0;
      pts[nearest(c, m)].push_back(m);
    }
    for (auto& p : pts) {
      if (p.size() < 4) continue;
      Hull h = hull_of(p);
      if (!(h.volume > 1e-9)) continue;  // under 1 mm^3: flat, MuJoCo rejects it
      out.pieces.push_back(std::move(p));
      hulls.push_back(std::move(h));
    }
  }
  for (const Hull& h : hulls) out.hull_sum += h.volume;
  const double cell_volume = g.cell * g.cell * g.cell;
  for (int i = 0; i < g.nx; ++i)
    for (int j = 0; j < g.ny; ++j)
      for (int k = 0; k < g.nz; ++k) {
        const Vec3 p = g.centre(i, j, k);
        const bool in_mesh = g.at(i, j, k);
        const bool in_hull = std::any_of(hulls.begin(), hulls.end(), [&](const Hull& h) { return h.contains(p); });
        out.grid_mesh += in_mesh * cell_volume;
        out.grid_union += in_hull * cell_volume;
        out.grid_outside += (in_hull && !in_mesh) * cell_volume;
        out.grid_missed += (in_mesh && !in_hull) * cell_volume;
      }
  return out;
}

std::string lift_mjcf(const hand::HandModel& hand, const physics::LiftObject& object, const ConvexPieces& pieces,
                      const Pose& T_world_palm, const physics::LiftOptions& opt, const MujocoContact& mc) {
  mc.validate(opt.time_step);
  std::ostringstream x;
  const bool torsion = opt.torsion > 0;
  const std::string contact = "solref=\"" + num(mc.time_constant) + " 1\" friction=\"" + num(opt.mu) + " " +
                              num(opt.torsion) + " 0\" condim=\"" + (torsion ? "4" : "3") + "\"";
  x << "<mujoco model=\"lift\">\n"
    << "<compiler angle=\"radian\" inertiafromgeom=\"false\"/>\n"
    << "<option timestep=\"" << num(opt.time_step) << "\" gravity=\"0 0 " << num(-opt.gravity)
    << "\" integrator=\"implicit\" cone=\"elliptic\" impratio=\"" << num(mc.impratio) << "\" noslip_iterations=\"" << mc.noslip_iterations << "\" solver=\"Newton\" iterations=\"100\" tolerance=\"1e-10\">\n"
    << "<flag multiccd=\"enable\"/>\n</option>\n"
    << "<size njmax=\"800\" nconmax=\"250\"/>\n<asset>\n";
  for (std::size_t p = 0; p < pieces.pieces.size(); ++p) {
    x << "<mesh name=\"piece" << p << "\" vertex=\"";
    for (const Vec3& v : pieces.pieces[p]) x << vec3(v) << ' ';
    x << "\"/>\n";
  }
  x << "</asset>\n<worldbody>\n";
  if (opt.table)
    x << "<geom name=\"table\" type=\"plane\" size=\"10 10 0.1\" pos=\"0 0 " << num(opt.table_height)
      << "\" contype=\"" << kTable << "\" conaffinity=\"" << (kFinger | kObject) << "\" priority=\"1\" friction=\""
      << num(opt.table_mu) << " 0 0\" condim=\"3\" solref=\"" << num(mc.time_constant) << " 1\"/>\n";
  x << "<body name=\"object\" " << pose_attrs(object.T_world_object) << ">\n<freejoint/>\n"
    << inertial(object.mass.mass, object.mass.center_of_mass, object.mass.inertia);
  for (std::size_t p = 0; p < pieces.pieces.size(); ++p)
    x << "<geom type=\"mesh\" mesh=\"piece" << p << "\" contype=\"" << kObject << "\" conaffinity=\""
      << (kFinger | kTable | kPalm) << "\" " << contact << "/>\n";
  x << "</body>\n";

  const std::vector<physics::LinkBody> bodies = physics::lift_link_bodies(hand, opt.link_density);
  // Links in depth-first order from the palm; a child body sits at its joint's origin.
  auto emit = [&](auto&& self, int link) -> void {
    const physics::LinkBody& b = bodies[link];
    x << inertial(b.mass, b.center_of_mass, b.inertia);
    const bool palm = link == hand.palm_link;
    for (const auto& p : b.primitives) {
      x << "<geom " << pose_attrs(p.T_link_prim) << " contype=\"" << (palm ? kPalm : kFinger) << "\" conaffinity=\""
        << (palm ? kObject : (kObject | kTable)) << "\" " << contact;
      switch (p.type) {
        case hand::Shape::Type::cylinder: x << " type=\"cylinder\" size=\"" << num(p.radius) << ' ' << num(p.length / 2); break;
        case hand::Shape::Type::sphere: x << " type=\"sphere\" size=\"" << num(p.radius); break;
        default: x << " type=\"box\" size=\"" << vec3(p.size / 2); break;
      }
      x << "\"/>\n";
    }
    for (int j = 0; j < hand.num_joints(); ++j) {
      const auto& J = hand.joints[j];
      if (J.parent_link != link) continue;
      // The drive's rotor turns (slides) at the commanded velocity; the link rides on it
      // through the drive joint, whose friction loss (the limit) is ODE's motor row.
      const std::string type = J.type == hand::Joint::Type::prismatic ? "slide" : "hinge";
      x << "<body name=\"" << J.name << "_rotor\" " << pose_attrs(J.T_parent_joint) << ">\n"
        << "<joint name=\"" << J.name << "\" type=\"" << type << "\" axis=\"" << vec3(J.axis)
        << "\" limited=\"false\" range=\"" << num(J.lower) << ' ' << num(J.upper) << "\" armature=\""
        << num(kRotorArmature) << "\"/>\n<inertial pos=\"0 0 0\" mass=\"1e-6\" diaginertia=\"1e-12 1e-12 1e-12\"/>\n"
        << "<body name=\"" << hand.links[J.child_link].name << "\">\n"
        << "<joint name=\"" << J.name << "_drive\" type=\"" << type << "\" axis=\"" << vec3(J.axis)
        << "\" limited=\"false\" solreffriction=\"" << num(2 * opt.time_step) << " 1\" solimpfriction=\"0.99 0.99 0.001\"/>\n";
      self(self, J.child_link);
      x << "</body>\n</body>\n";
    }
  };
  x << "<body name=\"" << hand.links[hand.palm_link].name << "\" " << pose_attrs(T_world_palm) << ">\n"
    << "<joint name=\"palm_free\" type=\"free\" armature=\"" << num(kPalmArmature) << "\"/>\n";
  emit(emit, hand.palm_link);
  x << "</body>\n</worldbody>\n<actuator>\n";
  for (const auto& J : hand.joints)
    x << "<general joint=\"" << J.name << "_drive\" gaintype=\"fixed\" gainprm=\"0\" biastype=\"affine\" forcelimited=\"true\" "
      << "forcerange=\"-1 1\" ctrllimited=\"false\"/>\n";
  x << "</actuator>\n</mujoco>\n";
  return x.str();
}

MujocoScene::MujocoScene(const hand::HandModel& hand, const physics::LiftObject& object, const ConvexPieces& pieces,
                         const Pose& T_world_palm, const Eigen::VectorXd& q0, const physics::LiftOptions& options,
                         const MujocoContact& contact)
    : hand_(hand), opt_(options) {
  mju_user_error = &mujoco_error;
  const std::string xml = lift_mjcf(hand, object, pieces, T_world_palm, options, contact);
  auto vfs = std::make_unique<mjVFS>();
  mj_defaultVFS(vfs.get());
  const char* name = "lift.xml";
  if (mj_makeEmptyFileVFS(vfs.get(), name, static_cast<int>(xml.size())) != 0)
    throw Error("MuJoCo: cannot make the model's in-memory file");
  const int f = mj_findFileVFS(vfs.get(), name);
  std::copy(xml.begin(), xml.end(), static_cast<char*>(vfs->filedata[f]));
  char err[1000] = "";
  m_ = mj_loadXML(name, vfs.get(), err, sizeof err);
  mj_deleteVFS(vfs.get());
  if (!m_) throw Error(std::string("MuJoCo: the generated lift scene does not compile: ") + err);
  d_ = mj_makeData(m_);
  link_body_.resize(hand.links.size());
  body_link_.assign(static_cast<std::size_t>(m_->nbody), -1);
  for (std::size_t l = 0; l < hand.links.size(); ++l) {
    link_body_[l] = mj_name2id(m_, mjOBJ_BODY, hand.links[l].name.c_str());
    body_link_[static_cast<std::size_t>(link_body_[l])] = static_cast<int>(l);
  }
  object_body_ = mj_name2id(m_, mjOBJ_BODY, "object");
  joint_id_.resize(hand.joints.size());
  drive_dof_.resize(hand.joints.size());
  drive_qpos_.resize(hand.joints.size());
  for (std::size_t j = 0; j < hand.joints.size(); ++j) {
    joint_id_[j] = mj_name2id(m_, mjOBJ_JOINT, hand.joints[j].name.c_str());
    const int drive = mj_name2id(m_, mjOBJ_JOINT, (hand.joints[j].name + "_drive").c_str());
    drive_dof_[j] = m_->jnt_dofadr[drive];
    drive_qpos_[j] = m_->jnt_qposadr[drive];
    d_->qpos[m_->jnt_qposadr[joint_id_[j]]] = q0[static_cast<Eigen::Index>(j)];
  }
  mj_forward(m_, d_);
  link_normal_.assign(hand.links.size(), 0.0);
  rotor_rate_.assign(hand.joints.size(), 0.0);
}

MujocoScene::~MujocoScene() {
  if (d_) mj_deleteData(d_);
  if (m_) mj_deleteModel(m_);
}

void MujocoScene::step() {
  // The rotor is the drive's reference, not a body that moves the link: a new rotor velocity
  // leaves the joint's own rate (rotor plus drive joint) as it was.
  for (std::size_t j = 0; j < rotor_rate_.size(); ++j) {
    mjtNum& rotor = d_->qvel[m_->jnt_dofadr[joint_id_[j]]];
    d_->qvel[drive_dof_[j]] -= rotor_rate_[j] - rotor;
    rotor = rotor_rate_[j];
  }
  mj_step(m_, d_);
  // mj_step leaves the poses and velocities of the state it started from; the protocol reads
  // the new state (the contacts and their forces stay those of the step).
  mj_kinematics(m_, d_);
  mj_comPos(m_, d_);
  mj_comVel(m_, d_);
  std::fill(link_normal_.begin(), link_normal_.end(), 0.0);
  hand_contacts_ = 0;
  for (int i = 0; i < d_->ncon; ++i) {
    const mjContact& c = d_->contact[i];
    const int b1 = m_->geom_bodyid[c.geom1], b2 = m_->geom_bodyid[c.geom2];
    const int other = b1 == object_body_ ? b2 : (b2 == object_body_ ? b1 : -1);
    if (other < 0 || body_link_[static_cast<std::size_t>(other)] < 0) continue;
    mjtNum f[6];
    mj_contactForce(m_, d_, i, f);
    link_normal_[static_cast<std::size_t>(body_link_[static_cast<std::size_t>(other)])] += std::abs(f[0]);
    ++hand_contacts_;
  }
}

double MujocoScene::joint_value(int j) const {
  return d_->qpos[m_->jnt_qposadr[joint_id_[j]]] + d_->qpos[drive_qpos_[j]];
}
double MujocoScene::joint_rate(int j) const { return d_->qvel[m_->jnt_dofadr[joint_id_[j]]] + d_->qvel[drive_dof_[j]]; }

double MujocoScene::joint_effort(int j) const {
  double f = d_->actuator_force[j];
  for (int i = 0; i < d_->nefc; ++i)
    if (d_->efc_type[i] == mjCNSTR_FRICTION_DOF && d_->efc_id[i] == drive_dof_[j]) f += d_->efc_force[i];
  return f;
}

void MujocoScene::set_drive(int j, double velocity, double limit, double cfm) {
  mjtNum* bias = m_->actuator_biasprm + mjNBIAS * j;
  m_->actuator_forcerange[2 * j] = -limit;
  m_->actuator_forcerange[2 * j + 1] = limit;
  if (cfm > 0) {
    // ODE's softened row: the force (velocity - rate') / cfm (a spring and damper with the
    // stop mapping), implicit in the new rate, clamped to the limit; the rotor stands still.
    rotor_rate_[j] = 0;
    m_->dof_frictionloss[drive_dof_[j]] = 0;
    bias[0] = velocity / cfm;
    bias[2] = -1.0 / cfm;
    return;
  }
  // A stiff row: the rotor turns at `velocity`, the drive joint's friction loss holds the
  // link to it with at most `limit`, in the same solve as the contacts.
  rotor_rate_[j] = velocity;
  m_->dof_frictionloss[drive_dof_[j]] = limit;
  bias[0] = bias[2] = 0;
}

void MujocoScene::track_palm(const Pose& target) {
  const Pose current = palm_pose();
  const double h = opt_.time_step;
  const int dof = m_->jnt_dofadr[m_->body_jntadr[link_body_[hand_.palm_link]]];
  const Vec3 v = (target.translation() - current.translation()) / h;
  // A free joint's angular velocity is in the body frame.
  const Eigen::AngleAxisd err(current.linear().transpose() * target.linear());
  const Vec3 w = err.axis() * (err.angle() / h);
  for (int k = 0; k < 3; ++k) {
    d_->qvel[dof + k] = v[k];
    d_->qvel[dof + 3 + k] = w[k];
  }
}

namespace {
Pose body_pose(const mjData* d, int b) {
  Pose T = Pose::Identity();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) T.linear()(r, c) = d->xmat[9 * b + 3 * r + c];
    T.translation()[r] = d->xpos[3 * b + r];
  }
  return T;
}
}  // namespace

Pose MujocoScene::palm_pose() const { return body_pose(d_, link_body_[hand_.palm_link]); }
Pose MujocoScene::object_pose() const { return body_pose(d_, object_body_); }
Vec3 MujocoScene::object_com() const {
  return Vec3(d_->xipos[3 * object_body_], d_->xipos[3 * object_body_ + 1], d_->xipos[3 * object_body_ + 2]);
}

bool MujocoScene::healthy(double max_speed) const {
  for (int i = 0; i < m_->nq; ++i)
    if (!std::isfinite(d_->qpos[i])) return false;
  for (int b = 1; b < m_->nbody; ++b) {
    mjtNum v[6];
    mj_objectVelocity(m_, d_, mjOBJ_BODY, b, v, 0);
    if (!std::isfinite(v[0] + v[1] + v[2] + v[3] + v[4] + v[5])) return false;
    if (Vec3(v[3], v[4], v[5]).norm() > max_speed || Vec3(v[0], v[1], v[2]).norm() > 100.0 * max_speed) return false;
  }
  return true;
}

double MujocoScene::object_specific_energy() const {
  mjtNum v[6];
  mj_objectVelocity(m_, d_, mjOBJ_BODY, object_body_, v, 1);  // at the centre of mass, inertial axes
  const Vec3 w(v[0], v[1], v[2]);
  const Vec3 I(m_->body_inertia[3 * object_body_], m_->body_inertia[3 * object_body_ + 1],
               m_->body_inertia[3 * object_body_ + 2]);
  return 0.5 * Vec3(v[3], v[4], v[5]).squaredNorm() + 0.5 * w.dot(I.cwiseProduct(w)) / m_->body_mass[object_body_];
}

physics::LiftResult run_mujoco_lift_test(const hand::HandModel& hand, const physics::LiftObject& object,
                                         const ConvexPieces& pieces, const Pose& T_world_palm,
                                         const hand::HandState& state, const physics::LiftOptions& options,
                                         const MujocoContact& contact) {
  options.validate();
  const auto start = std::chrono::steady_clock::now();
  physics::LiftResult r;
  const Eigen::VectorXd q0 = hand.joint_values(state);
  MujocoScene scene(hand, object, pieces, T_world_palm, q0, options, contact);
  try {
    physics::run_lift_protocol(hand, scene, T_world_palm, q0, options, r);
  } catch (const Error& e) {
    r.status = physics::LiftStatus::ode_error;
    r.end_reason = physics::LiftEnd::stopped;
    r.message = e.what();
    r.score = 0;
    r.fell = true;
  }
  for (int w = 0; w < mjNWARNING; ++w)
    if (scene.data()->warning[w].number > 0 && r.status == physics::LiftStatus::ok) {
      r.status = physics::LiftStatus::ode_error;
      r.message = "MuJoCo warning " + std::to_string(w) + " (" + std::to_string(scene.data()->warning[w].number) +
                  " times); the run's verdict was: " + r.message;
    }
  r.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

}  // namespace tg::crosscheck
