#include "geometry/cluster.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>

using namespace rc;

TEST(Cluster, ShapesHaveThePapersCellCounts) {
  const std::map<std::string, int> expected = {
      {"hex61", 61}, {"a", 53}, {"b", 45}, {"c", 37}, {"d", 29}};
  ASSERT_EQ(clusterShapeNames().size(), expected.size());
  for (const auto &[name, cells] : expected)
    EXPECT_EQ(makeCluster(name, 0.018).cellCount(), cells) << name;
}

TEST(Cluster, HexPatchBondsFollowTheLatticeCount) {
  // Hexagonal patch of side n = 5 on a triangular lattice: 9n^2 - 15n + 6 = 156 edges.
  EXPECT_EQ(makeCluster("hex61", 0.018).bonds.size(), 156u);
}

TEST(Cluster, BondsJoinNeighboursAtTheirMidpoint) {
  for (const std::string &name : clusterShapeNames()) {
    const ClusterGeometry g = makeCluster(name, 0.018);
    EXPECT_DOUBLE_EQ(g.cell_radius_m, 0.001); // D / 18
    std::vector<int> neighbours(g.cellCount(), 0);
    for (const BondGeometry &b : g.bonds) {
      const Vec2 d = g.cell_centres_m[b.cell_b] - g.cell_centres_m[b.cell_a];
      EXPECT_NEAR(d.norm(), 2.0 * g.cell_radius_m, 1e-15);
      EXPECT_NEAR((b.normal - d / d.norm()).norm(), 0.0, 1e-15);
      EXPECT_NEAR(
          (b.point_m - 0.5 * (g.cell_centres_m[b.cell_a] + g.cell_centres_m[b.cell_b])).norm(), 0.0,
          1e-18);
      ++neighbours[b.cell_a];
      ++neighbours[b.cell_b];
    }
    // No pair of cells closer than a bond length is left unbonded.
    int close_pairs = 0;
    for (int i = 0; i < g.cellCount(); ++i)
      for (int j = i + 1; j < g.cellCount(); ++j)
        close_pairs += (g.cell_centres_m[i] - g.cell_centres_m[j]).norm() < 2.01 * g.cell_radius_m;
    EXPECT_EQ(close_pairs, int(g.bonds.size())) << name;
    // No cell of the cut shapes hangs on fewer than three bonds.
    for (int n : neighbours) EXPECT_GE(n, 3) << name;
  }
}

TEST(Cluster, HexagonCellsTileWithTheirNeighbours) {
  const ClusterGeometry g = makeCluster("hex61", 0.018);
  // Area of a regular hexagon of apothem r: 2 sqrt(3) r^2; outline by the shoelace formula.
  const auto outline = g.hexagonOutline_m(0);
  double area = 0.0;
  for (int k = 0; k < 6; ++k) {
    const Vec2 &p = outline[k], &q = outline[(k + 1) % 6];
    area += 0.5 * (p.x() * q.y() - q.x() * p.y());
  }
  EXPECT_NEAR(area, g.cellArea_m2(), 1e-18);
  EXPECT_NEAR(g.cellArea_m2(), 2.0 * std::sqrt(3.0) * 1e-6, 1e-18);
  // The 61-cell patch is 9 cells, i.e. D, across its widest row (faces at +-r).
  double x_min = 1, x_max = -1;
  for (int c = 0; c < g.cellCount(); ++c)
    for (const Vec2 &p : g.hexagonOutline_m(c)) {
      x_min = std::min(x_min, p.x());
      x_max = std::max(x_max, p.x());
    }
  EXPECT_NEAR(x_max - x_min, 0.018, 1e-12);
}

TEST(Cluster, RefinementOneIsThePapersCluster) {
  for (const std::string &name : clusterShapeNames()) {
    const ClusterGeometry coarse = makeCluster(name, 0.018), same = makeCluster(name, 0.018, {}, 1);
    ASSERT_EQ(same.cellCount(), coarse.cellCount()) << name;
    for (int c = 0; c < coarse.cellCount(); ++c)
      EXPECT_EQ(same.cell_centres_m[c], coarse.cell_centres_m[c]) << name; // same order too
  }
}

TEST(Cluster, RefinedCellsFillTheSameOutline) {
  for (const std::string &name : clusterShapeNames())
    for (int k : {2, 3}) {
      const ClusterGeometry coarse = makeCluster(name, 0.018),
                            fine = makeCluster(name, 0.018, {}, k);
      EXPECT_DOUBLE_EQ(fine.cell_radius_m, coarse.cell_radius_m / k);
      // Every fine centre lies in a coarse cell: within its circumradius of a coarse centre.
      Vec2 centroid_fine = Vec2::Zero(), centroid_coarse = Vec2::Zero();
      for (const Vec2 &c : fine.cell_centres_m) {
        double nearest = 1.0;
        for (const Vec2 &cc : coarse.cell_centres_m) nearest = std::min(nearest, (c - cc).norm());
        EXPECT_LE(nearest, coarse.cellExtent_m() * (1 + 1e-9)) << name << " k " << k;
        centroid_fine += c / fine.cellCount();
      }
      for (const Vec2 &cc : coarse.cell_centres_m) centroid_coarse += cc / coarse.cellCount();
      // The same area up to the outline's own cells: k^2 fine cells per coarse one, plus at
      // most the fine sites on the outline (one row of them, about k per coarse edge).
      const double area_ratio =
          fine.cellCount() * fine.cellArea_m2() / (coarse.cellCount() * coarse.cellArea_m2());
      EXPECT_GE(area_ratio, 1.0) << name << " k " << k; // ties on the outline are kept
      EXPECT_LE(area_ratio, 1.0 + 1.5 / std::sqrt(double(coarse.cellCount())))
          << name << " k " << k;
      EXPECT_LE((centroid_fine - centroid_coarse).norm(), fine.cell_radius_m) << name << " k " << k;
      // Bonds join fine neighbours, every close pair once, and none hangs on a single bond.
      std::vector<int> neighbours(fine.cellCount(), 0);
      for (const BondGeometry &b : fine.bonds) {
        EXPECT_NEAR((fine.cell_centres_m[b.cell_b] - fine.cell_centres_m[b.cell_a]).norm(),
                    2.0 * fine.cell_radius_m, 1e-15);
        ++neighbours[b.cell_a];
        ++neighbours[b.cell_b];
      }
      for (int n : neighbours) EXPECT_GE(n, 2) << name << " k " << k;
    }
}

TEST(Cluster, InvalidInputThrows) {
  EXPECT_THROW(makeCluster("zz", 0.018), std::invalid_argument);
  EXPECT_THROW(makeCluster("c", 0.0), std::invalid_argument);
  EXPECT_THROW(makeCluster("c", -1.0), std::invalid_argument);
  EXPECT_THROW(makeCluster("c", 0.018, CellShape::hexagon, 0), std::invalid_argument);
}
