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

TEST(Cluster, InvalidInputThrows) {
  EXPECT_THROW(makeCluster("zz", 0.018), std::invalid_argument);
  EXPECT_THROW(makeCluster("c", 0.0), std::invalid_argument);
  EXPECT_THROW(makeCluster("c", -1.0), std::invalid_argument);
}
