// Tactile cells and virtual contacts of the shipped hands: counts, numbering, placement on
// the link surfaces (independent point-in-primitive test), normals pointing out.
#include <gtest/gtest.h>

#include <map>

#include "hand/hand_test_util.hpp"
#include "tactigrasp/core/units.hpp"
#include "test_models.hpp"

namespace tg::hand {
namespace {

using ::tg::test::barrett;

/// p on the surface of its link, and a step along n leaves the link while a step against
/// it enters: n points out of the link.
void expect_on_surface_pointing_out(const HandModel& h, int link, const Vec3& p, const Vec3& n,
                                    const std::string& what) {
  const Link& l = h.links[link];
  EXPECT_NEAR(test::link_distance(l, p), 0.0, 1e-6) << what;
  EXPECT_GT(test::link_distance(l, p + 5e-4 * n), 4e-4) << what;
  EXPECT_LT(test::link_distance(l, p - 5e-4 * n), 0.0) << what;
}

TEST(BarrettTactile, Has96CellsInFourPadsNumberedAsGraspIt) {
  const auto& h = barrett();
  ASSERT_EQ(h.cells.size(), 96u);
  ASSERT_EQ(h.pads.size(), 4u);
  const std::vector<std::string> names{"palm", "f1", "f2", "f3"};
  const std::vector<std::string> links{"palm", "f1_distal", "f2_distal", "f3_distal"};
  for (int p = 0; p < 4; ++p) {
    EXPECT_EQ(h.pads[p].name, names[p]);
    EXPECT_EQ(h.pads[p].link, h.link_index(links[p]));
    ASSERT_EQ(h.pads[p].cells.size(), 24u);
    for (int i = 0; i < 24; ++i) {
      const auto& c = h.cells[h.pads[p].cells[i]];
      EXPECT_EQ(c.index, 24 * p + i);
      EXPECT_EQ(c.pad, p);
      EXPECT_EQ(c.link, h.pads[p].link);
    }
  }
}

TEST(BarrettTactile, PalmRowsAre5775At11mmPitch) {
  const auto& h = barrett();
  std::map<double, std::vector<double>, std::greater<>> rows;  // y centre -> x centres
  for (int i = 0; i < 24; ++i) {
    const Vec3 c = h.cells[i].T_link_cell.translation();
    rows[std::round(c.y() * 1e5) / 1e5].push_back(c.x());
    EXPECT_NEAR(c.z(), 0.0, 1e-12);
    EXPECT_NEAR(h.cells[i].box.sizes().x(), mm(10), 1e-9);
    EXPECT_NEAR(h.cells[i].box.sizes().y(), mm(10), 1e-9);
  }
  ASSERT_EQ(rows.size(), 4u);
  const std::vector<double> row_y{16.5, 5.5, -5.5, -16.5};
  const std::vector<int> counts{5, 7, 7, 5};
  int r = 0;
  for (const auto& [y, xs] : rows) {
    EXPECT_NEAR(y, mm(row_y[r]), 1e-9);
    ASSERT_EQ(static_cast<int>(xs.size()), counts[r]);
    for (std::size_t i = 0; i < xs.size(); ++i)
      EXPECT_NEAR(xs[i], mm(11.0 * (static_cast<double>(i) - 0.5 * (counts[r] - 1))), 1e-9);
    ++r;
  }
  // Index order: row 0 is the +y row, left to right.
  EXPECT_NEAR(h.cells[0].T_link_cell.translation().x(), -mm(22), 1e-9);
  EXPECT_NEAR(h.cells[5].T_link_cell.translation().x(), -mm(33), 1e-9);
}

TEST(BarrettTactile, FingertipCellsAre8RowsBy3Columns) {
  const auto& h = barrett();
  const double row_lo[8] = {19.5, 25.5, 31.5, 37.5, 43.5, 49.5, 53, 55.75};
  const double row_hi[8] = {25, 31, 37, 43, 49, 52.5, 55.5, 57.5};
  const double col_lo[3] = {-7.5, -2.35, 2.85}, col_hi[3] = {-2.85, 2.35, 7.55};
  for (int p = 1; p < 4; ++p)
    for (int row = 0; row < 8; ++row)
      for (int col = 0; col < 3; ++col) {
        const auto& c = h.cells[24 * p + 3 * row + col];
        const Vec3 centre = c.T_link_cell.translation();
        EXPECT_NEAR(centre.x(), mm(0.5 * (row_lo[row] + row_hi[row])), 1e-9);
        EXPECT_NEAR(centre.z(), mm(0.5 * (col_lo[col] + col_hi[col])), 1e-9);
        EXPECT_TRUE(c.box.contains(centre));
        // The box spans the row's and the column's ranges.
        EXPECT_NEAR(c.box.min().z(), mm(col_lo[col]), 1e-9);
        EXPECT_NEAR(c.box.max().z(), mm(col_hi[col]), 1e-9);
      }
}

TEST(BarrettTactile, CellCentresLieOnTheLinkSurfaceWithOutwardNormals) {
  const auto& h = barrett();
  for (const auto& c : h.cells) {
    const Vec3 p = c.T_link_cell.translation(), n = c.T_link_cell.linear().col(2);
    EXPECT_NEAR(n.norm(), 1.0, 1e-12);
    EXPECT_TRUE(c.T_link_cell.linear().isUnitary(1e-12));
    EXPECT_GT(c.T_link_cell.linear().determinant(), 0);
    expect_on_surface_pointing_out(h, c.link, p, n, "cell " + std::to_string(c.index));
  }
  // Palm cells face the approach direction; fingertip cells the palmar side (+y of the
  // distal link), tilting toward the tip where the surface rounds.
  for (int i = 0; i < 24; ++i) EXPECT_TRUE(h.cells[i].T_link_cell.linear().col(2).isApprox(Vec3::UnitZ()));
  EXPECT_TRUE(h.cells[24].T_link_cell.linear().col(2).isApprox(Vec3::UnitY()));
  EXPECT_GT(h.cells[24 + 21].T_link_cell.linear().col(2).x(), 0.5);
}

TEST(BarrettTactile, CellPosesFollowTheFingers) {
  const auto& h = barrett();
  const auto open = h.forward_kinematics(h.joint_values(h.state_from_dofs(Eigen::Vector4d(0, 0, 0, 0))));
  const auto closed = h.forward_kinematics(h.joint_values(h.state_from_dofs(Eigen::Vector4d(0, 1.2, 1.2, 1.2))));
  for (int i = 0; i < 24; ++i) EXPECT_TRUE(h.cell_pose(open, i).isApprox(h.cell_pose(closed, i)));
  for (int p = 1; p < 4; ++p) {
    const int i = 24 * p + 4;
    const Pose a = h.cell_pose(open, i), b = h.cell_pose(closed, i);
    EXPECT_TRUE(a.isApprox(open.T_palm_link[h.cells[i].link] * h.cells[i].T_link_cell));
    // Open: the fingertip pads face up and inward; closed: they face the palm's axis.
    EXPECT_GT(a.linear().col(2).z(), 0.5);
    const Vec3 inward = -Vec3(b.translation().x(), b.translation().y(), 0).normalized();
    EXPECT_GT(b.linear().col(2).dot(inward), 0.5);
  }
}

TEST(BarrettVirtualContacts, SixteenOnTheSurfacesFacingOut) {
  const auto& h = barrett();
  ASSERT_EQ(h.virtual_contacts.size(), 16u);
  std::map<int, int> per_link;
  for (const auto& vc : h.virtual_contacts) {
    ++per_link[vc.link];
    expect_on_surface_pointing_out(h, vc.link, vc.point, vc.normal, h.links[vc.link].name);
  }
  EXPECT_EQ(per_link[0], 4);
  for (const std::string f : {"f1", "f2", "f3"}) {
    EXPECT_EQ(per_link[h.link_index(f + "_proximal")], 2);
    EXPECT_EQ(per_link[h.link_index(f + "_distal")], 2);
  }
}

TEST(BarrettGeometry, LinksStayWithinTheGraspItBoundingBoxes) {
  // Every shape's corners, moved into GraspIt!'s link frames (proximal: origin at the
  // distal axis; knuckle: at the flexion axis), lie inside the published boxes (+1 mm).
  const auto& h = barrett();
  struct Ref { std::string link; Vec3 shift, lo, hi; };
  const std::vector<Ref> refs{
      {"palm", Vec3::Zero(), Vec3(-44.5, -65.1, -78.7), Vec3(44.5, 44.4, 11.7)},
      {"f1_knuckle", Vec3(-50, 0, 0), Vec3(-62.3, -38.9, -12.3), Vec3(15, 15, 12.3)},
      {"f1_proximal", Vec3(-70, 0, 0), Vec3(-82.4, -12.5, -10.5), Vec3(9.5, 13.9, 10.5)},
      {"f1_distal", Vec3::Zero(), Vec3(-9.5, -9.5, -11.5), Vec3(59.0, 11.05, 11.5)}};
  for (const auto& r : refs) {
    Eigen::AlignedBox3d box;
    for (const auto& s : h.links[h.link_index(r.link)].collision) {
      const Vec3 half = s.type == Shape::Type::box ? Vec3(0.5 * s.box_size)
                                                   : Vec3(s.radius, s.radius, 0.5 * s.length);
      for (int c = 0; c < 8; ++c)
        box.extend(s.T_link_shape * Vec3(c & 1 ? half.x() : -half.x(), c & 2 ? half.y() : -half.y(),
                                         c & 4 ? half.z() : -half.z()));
    }
    const Vec3 lo = box.min() / 1e-3 + r.shift, hi = box.max() / 1e-3 + r.shift;
    EXPECT_TRUE((lo.array() >= r.lo.array() - 1).all()) << r.link << " " << lo.transpose();
    EXPECT_TRUE((hi.array() <= r.hi.array() + 1).all()) << r.link << " " << hi.transpose();
  }
  // The distal tip reaches 59 mm beyond the distal axis; the palm's top is at z = 0.
  EXPECT_NEAR(test::link_distance(h.links[h.link_index("f1_distal")], Vec3(mm(59), mm(0.75), 0)), 0, 1e-9);
  EXPECT_NEAR(test::link_distance(h.links[0], Vec3(0.01, 0.01, 0)), 0, 1e-12);
}

/// Grid points inside a primitive, in its link frame.
std::vector<Vec3> interior_points(const Shape& s) {
  const Vec3 half = s.type == Shape::Type::box ? Vec3(0.5 * s.box_size) : Vec3(s.radius, s.radius, 0.5 * s.length);
  std::vector<Vec3> out;
  const int n = 6;
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j <= n; ++j)
      for (int k = 0; k <= n; ++k) {
        const Vec3 p = s.T_link_shape * Vec3((2.0 * i / n - 1) * half.x(), (2.0 * j / n - 1) * half.y(),
                                             (2.0 * k / n - 1) * half.z());
        if (test::signed_distance(s, p) <= 0) out.push_back(p);
      }
  return out;
}

/// Non-adjacent link pairs that overlap with the fingers open at the given spread.
std::vector<std::string> overlapping_pairs(const HandModel& h, double spread) {
  const auto k = h.forward_kinematics(h.joint_values(h.state_from_dofs(Eigen::Vector4d(spread, 0, 0, 0))));
  const auto adjacent = [&](std::size_t x, std::size_t y) {
    return h.links[x].parent_joint >= 0 && h.joints[h.links[x].parent_joint].parent_link == static_cast<int>(y);
  };
  std::vector<std::string> out;
  for (std::size_t a = 0; a < h.links.size(); ++a)
    for (std::size_t b = 0; b < h.links.size(); ++b) {
      if (a == b || adjacent(a, b) || adjacent(b, a)) continue;
      const Pose T_b_a = k.T_palm_link[b].inverse() * k.T_palm_link[a];
      bool inside = false;
      for (const auto& s : h.links[a].collision)
        for (const Vec3& p : interior_points(s)) inside = inside || test::link_distance(h.links[b], T_b_a * p) < 0;
      if (inside) out.push_back(h.links[a].name + " in " + h.links[b].name);
    }
  return out;
}

TEST(BarrettGeometry, OpenHandHasNoOverlapBetweenNonAdjacentLinks) {
  // Adjacent links (parent and child) overlap at their joint; no other pair may, at any
  // spread with the fingers open, so a collision checker may skip only adjacent pairs.
  for (double spread : {0.0, 0.5, 1.0, kPi / 2, 2.0, kPi})
    EXPECT_TRUE(overlapping_pairs(barrett(), spread).empty()) << spread << ": " << overlapping_pairs(barrett(), spread)[0];
  // The check sees an overlap: F1's proximal box stretched 10 mm back into the palm.
  HandModel h = barrett();
  Shape& s = h.links[h.link_index("f1_proximal")].collision[0];
  s.box_size.x() += 0.02;
  EXPECT_FALSE(overlapping_pairs(h, 0.0).empty());
}

}  // namespace
}  // namespace tg::hand
