// Tests of the fragment-size distribution: percent passing, D-values, the
// breakage indices and the 2D sieve sizes, on constructed fragment sets.
#include "analysis/psd.h"
#include "fracture/fragment_sizes.h"
#include "record/snapshot_tables.h"
#include "scenarios/params.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

namespace {

using namespace rc;

// Four sizes of equal mass: 1, 2, 4, 8 mm.
std::vector<SizedPiece> fourSizes() {
  return {{8e-3, 1.0}, {1e-3, 1.0}, {4e-3, 1.0}, {2e-3, 1.0}};
}

TEST(Psd, PercentPassingCountsMassAtOrBelowEachSieve) {
  const std::vector<double> passing = percentPassing(fourSizes(), {0.5e-3, 1e-3, 3e-3, 8e-3, 1.0});
  const std::vector<double> expected = {0.0, 25.0, 50.0, 100.0, 100.0};
  for (std::size_t k = 0; k < expected.size(); ++k) EXPECT_DOUBLE_EQ(passing[k], expected[k]);
}

TEST(Psd, DValuesInterpolateInLogSize) {
  // Cumulative 25, 50, 75, 100 % at 1, 2, 4, 8 mm: D50 = 2 mm exactly, D60
  // 40 % of a doubling above 2 mm, D30 a fifth of a doubling above 1 mm.
  const GradingMeasures g = gradingMeasures(fourSizes());
  EXPECT_NEAR(g.d50_m, 2e-3, 1e-15);
  EXPECT_NEAR(g.d60_m, 2e-3 * std::pow(2.0, 0.4), 1e-15);
  EXPECT_NEAR(g.d30_m, 1e-3 * std::pow(2.0, 0.2), 1e-15);
  EXPECT_NEAR(g.d10_m, 1e-3, 1e-15); // below the first piece's share: its size
  EXPECT_NEAR(g.uniformity, g.d60_m / g.d10_m, 1e-12);
  EXPECT_NEAR(g.curvature, g.d30_m * g.d30_m / (g.d10_m * g.d60_m), 1e-12);
}

TEST(Psd, OneSizeHasUniformityOne) {
  const GradingMeasures g = gradingMeasures({{5e-3, 2.0}, {5e-3, 3.0}});
  EXPECT_DOUBLE_EQ(g.d10_m, 5e-3);
  EXPECT_DOUBLE_EQ(g.d60_m, 5e-3);
  EXPECT_DOUBLE_EQ(g.uniformity, 1.0);
}

TEST(Psd, HardinBreakageOfHalvingEveryPiece) {
  // B_p = mean log10(d / 0.074 mm); halving every size lowers it by log10 2.
  std::vector<SizedPiece> before = fourSizes(), after = fourSizes();
  for (SizedPiece &p : after) p.size_m /= 2.0;
  double potential = 0.0;
  for (const SizedPiece &p : before) potential += 0.25 * std::log10(p.size_m / kHardinCutoff_m);
  EXPECT_NEAR(hardinBreakagePotential(before), potential, 1e-12);
  EXPECT_NEAR(hardinRelativeBreakage(before, after), std::log10(2.0) / potential, 1e-12);
  EXPECT_DOUBLE_EQ(hardinRelativeBreakage(before, before), 0.0);
  // Everything below the No. 200 sieve: fully broken.
  EXPECT_DOUBLE_EQ(hardinRelativeBreakage(before, {{0.05e-3, 4.0}}), 1.0);
}

TEST(Psd, MarsalBreakageIsTheMassThatLeftItsSieve) {
  // Half the 8 mm piece's mass (12.5 % of all) breaks to 1 mm pieces:
  // retained on the 5.6 mm sieve falls by 12.5 %; only losses count.
  const std::vector<SizedPiece> before = fourSizes();
  const std::vector<SizedPiece> after = {{8e-3, 0.5}, {1e-3, 1.5}, {4e-3, 1.0}, {2e-3, 1.0}};
  EXPECT_NEAR(marsalBreakage(before, after, standardSieves_m()), 12.5, 1e-12);
  EXPECT_DOUBLE_EQ(marsalBreakage(before, before, standardSieves_m()), 0.0);
}

TEST(Psd, StandardSievesAreTheIsoR20Over3Series) {
  const std::vector<double> &s = standardSieves_m();
  ASSERT_GE(s.size(), 20u);
  EXPECT_DOUBLE_EQ(s.front(), 0.063e-3);
  for (std::size_t k = 1; k < s.size(); ++k) {
    EXPECT_GT(s[k], s[k - 1]);
    EXPECT_NEAR(s[k] / s[k - 1], std::sqrt(2.0), 0.03); // R 20/3: ratio 10^(3/20) ~ 1.41
  }
}

TEST(FragmentSizes, MinFeretOfARectangleIsItsShortSide) {
  const std::vector<Vec2> rectangle = {{0, 0}, {3, 0}, {3, 1}, {0, 1}, {1.5, 0.5}};
  EXPECT_NEAR(minFeretWidth_m(rectangle), 1.0, 1e-15);
  // A rotated rectangle: the same width.
  std::vector<Vec2> rotated;
  const double c = std::cos(0.3), s = std::sin(0.3);
  for (const Vec2 &p : rectangle) rotated.push_back({c * p.x() - s * p.y(), s * p.x() + c * p.y()});
  EXPECT_NEAR(minFeretWidth_m(rotated), 1.0, 1e-12);
  EXPECT_DOUBLE_EQ(minFeretWidth_m({{0, 0}, {2, 0}}, 0.5), 0.5); // a segment: thickness only
}

TEST(FragmentSizes, MinFeretOfCells) {
  const ClusterGeometry hexagons = makeCluster("hex61", 0.018); // r = 1 mm
  const double r = hexagons.cell_radius_m;
  // One hexagon: flat to flat 2r.
  EXPECT_NEAR(cellsMinFeret_m(hexagons, {0}), 2.0 * r, 1e-15);
  // Two bonded hexagons: across the pair, vertex to vertex 4r / sqrt(3).
  const BondGeometry &b = hexagons.bonds.front();
  EXPECT_NEAR(cellsMinFeret_m(hexagons, {b.cell_a, b.cell_b}), 4.0 * r / std::sqrt(3.0), 1e-15);
  // The whole 61-cell patch: 9 rows sqrt(3) r apart plus a vertex-to-vertex
  // height 4r / sqrt(3), narrower than the 18 r = D along a row.
  std::vector<int> all(61);
  for (int i = 0; i < 61; ++i) all[i] = i;
  EXPECT_NEAR(cellsMinFeret_m(hexagons, all), 8.0 * std::sqrt(3.0) * r + 4.0 * r / std::sqrt(3.0),
              1e-15);
  // Disk cells: a pair is one disk diameter wide, 2r.
  const ClusterGeometry disks = makeCluster("hex61", 0.018, CellShape::disk);
  const BondGeometry &d = disks.bonds.front();
  EXPECT_NEAR(cellsMinFeret_m(disks, {d.cell_a, d.cell_b}), 2.0 * r, 1e-15);
}

TEST(FragmentSizes, FragmentsCsvRoundTrips) {
  FragmentRecord a;
  a.fragment = 3;
  a.particle = 1;
  a.cells = 7;
  a.area_m2 = 1.25e-5;
  a.equivalent_diameter_m = equivalentDiameter_m(a.area_m2);
  a.min_feret_m = 3.1e-3;
  a.mass_kg = 0.033;
  a.centroid_m = Vec2(0.01, -0.02);
  const std::string path =
      (std::filesystem::temp_directory_path() / "rockcreep_fragments_test.csv").string();
  writeFragmentsCsv({a}, SieveSize::min_feret, path);
  const std::vector<FragmentRecord> back = readFragmentsCsv(path);
  ASSERT_EQ(back.size(), 1u);
  EXPECT_EQ(back[0].fragment, 3);
  EXPECT_EQ(back[0].cells, 7);
  EXPECT_EQ(back[0].area_m2, a.area_m2); // 17 significant digits: exact
  EXPECT_EQ(back[0].min_feret_m, a.min_feret_m);
  EXPECT_EQ(back[0].centroid_m, a.centroid_m);
  const std::vector<SizedPiece> pieces = sievedPieces(back, SieveSize::min_feret);
  EXPECT_EQ(pieces[0].size_m, a.min_feret_m);

  std::ofstream(path) << "fragment,particle\n1,2\n";
  EXPECT_THROW(readFragmentsCsv(path), ScenarioError); // missing columns, named in the error
  // A cell that is not a number: the file, its line and the column named.
  std::ofstream(path) << "fragment,particle,cells,area_m2,equivalent_diameter_m,min_feret_m,"
                         "sieve_size_m,mass_kg_per_m,centroid_x_m,centroid_y_m\n"
                         "1,2,3,1e-5,1e-3,1e-3,1e-3,0.02,0,0\n\n1,2,x,1,1,1,1,1,1,1\n";
  try {
    readFragmentsCsv(path);
    FAIL() << "no error";
  } catch (const ScenarioError &e) {
    EXPECT_NE(std::string(e.what()).find(path + ":4: column 'cells'"), std::string::npos)
        << e.what();
  }
  std::filesystem::remove(path);
}

} // namespace
