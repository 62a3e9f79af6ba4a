#include "fracture/split.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <numeric>
#include <set>

using namespace rc;

namespace {

std::vector<int> all(int n) {
  std::vector<int> v(n);
  std::iota(v.begin(), v.end(), 0);
  return v;
}

bool leftOf(const CrackLine &line, const Vec2 &p) {
  const Vec2 d = p - line.point_m;
  return line.direction.x() * d.y() - line.direction.y() * d.x() >= 0.0;
}

} // namespace

TEST(Split, CrackLineFollowsTheBondPlaneTurnedByTheKinkAngle) {
  BondGeometry bond{0, 1, Vec2(1.0, 2.0), Vec2(0.0, 1.0)};
  const CrackLine straight = crackLine(bond, 0.0);
  EXPECT_NEAR(straight.direction.x(), 1.0, 1e-15); // tangent (n_y, -n_x)
  EXPECT_NEAR(straight.direction.y(), 0.0, 1e-15);
  EXPECT_EQ(straight.point_m, bond.point_m);
  const double theta = -70.5288 * std::numbers::pi / 180.0;
  const CrackLine kinked = crackLine(bond, theta);
  EXPECT_NEAR(kinked.direction.x(), std::cos(theta), 1e-15);
  EXPECT_NEAR(kinked.direction.y(), std::sin(theta), 1e-15);
}

TEST(Split, ConservesCellsAreaAndRemovesOnlyBondsAcrossTheLine) {
  const ClusterGeometry g = makeCluster("hex61", 0.018);
  const std::vector<int> cells = all(g.cellCount()), bonds = all(int(g.bonds.size()));
  for (double angle : {0.0, 0.3, 1.0, 1.7, 2.9}) {
    const CrackLine line{Vec2(0.4e-3, -0.7e-3), Vec2(std::cos(angle), std::sin(angle))};
    const SplitResult split = splitAlongLine(g, cells, bonds, line);
    ASSERT_GE(split.pieces.size(), 2u);
    std::set<int> seen;
    std::size_t kept_bonds = 0;
    double area = 0.0;
    for (const FragmentPiece &piece : split.pieces) {
      for (int c : piece.cells) EXPECT_TRUE(seen.insert(c).second) << "cell in two pieces";
      area += piece.cells.size() * g.cellArea_m2();
      kept_bonds += piece.bonds.size();
      // All cells of a piece lie on one side, and its bonds stay inside it.
      const bool side = leftOf(line, g.cell_centres_m[piece.cells.front()]);
      std::set<int> members(piece.cells.begin(), piece.cells.end());
      for (int c : piece.cells) EXPECT_EQ(leftOf(line, g.cell_centres_m[c]), side);
      for (int b : piece.bonds) {
        EXPECT_TRUE(members.count(g.bonds[b].cell_a));
        EXPECT_TRUE(members.count(g.bonds[b].cell_b));
      }
    }
    EXPECT_EQ(int(seen.size()), g.cellCount());
    EXPECT_NEAR(area, g.cellCount() * g.cellArea_m2(), 1e-18);
    EXPECT_EQ(kept_bonds + split.removed_bonds.size(), g.bonds.size());
    for (int b : split.removed_bonds)
      EXPECT_NE(leftOf(line, g.cell_centres_m[g.bonds[b].cell_a]),
                leftOf(line, g.cell_centres_m[g.bonds[b].cell_b]));
    // Pieces come largest first.
    for (std::size_t i = 1; i < split.pieces.size(); ++i)
      EXPECT_GE(split.pieces[i - 1].cells.size(), split.pieces[i].cells.size());
  }
}

TEST(Split, ConnectedPiecesOfAConvexPatchCutOnceAreTwo) {
  // A straight cut through a convex lattice patch leaves each side connected.
  const ClusterGeometry g = makeCluster("hex61", 0.018);
  const SplitResult split =
      splitAlongLine(g, all(61), all(156), CrackLine{Vec2(0.1e-3, 0.0), Vec2(0.0, 1.0)});
  ASSERT_EQ(split.pieces.size(), 2u);
  EXPECT_EQ(split.pieces[0].cells.size() + split.pieces[1].cells.size(), 61u);
}

TEST(Split, NonConvexFragmentCanFallIntoThreePieces) {
  // A U-shaped fragment cut across both arms leaves the arms' tips apart from the base.
  ClusterGeometry g;
  g.cell_radius_m = 1.0;
  const Vec2 centres[] = {{0, 2}, {0, 1}, {0, 0}, {1, 0}, {2, 0}, {2, 1}, {2, 2}};
  for (const Vec2 &c : centres) g.cell_centres_m.push_back(c);
  for (int i = 0; i + 1 < 7; ++i) {
    const Vec2 d = centres[i + 1] - centres[i];
    g.bonds.push_back({i, i + 1, 0.5 * (centres[i] + centres[i + 1]), d.normalized()});
  }
  const SplitResult split = splitAlongLine(g, all(7), all(6), CrackLine{Vec2(0, 1.5), Vec2(1, 0)});
  ASSERT_EQ(split.pieces.size(), 3u);
  EXPECT_EQ(split.pieces[0].cells.size(), 5u);
  EXPECT_EQ(split.removed_bonds.size(), 2u);
}

TEST(Split, CornerChipIsLocalAndMidCutIsGlobal) {
  const ClusterGeometry g = makeCluster("hex61", 0.018);
  // Near the right-hand corner (x = 8r) a vertical line chips the corner cells.
  const SplitResult chip =
      splitAlongLine(g, all(61), all(156), CrackLine{Vec2(7.0e-3, 0.0), Vec2(0.0, 1.0)});
  ASSERT_EQ(chip.pieces.size(), 2u);
  EXPECT_LE(chip.pieces.back().cells.size(), 5u);
  EXPECT_EQ(classifyBreakage(chip, 61, 0.2), BreakagePattern::local);
  const SplitResult half =
      splitAlongLine(g, all(61), all(156), CrackLine{Vec2(0.1e-3, 0.0), Vec2(0.0, 1.0)});
  EXPECT_EQ(classifyBreakage(half, 61, 0.2), BreakagePattern::global);
}
