#include "analysis/compare.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

using namespace rc;

namespace {

// 0 % at lo, 100 % at hi: slope 100 % per decade times 1 / (decades from lo to hi).
PsdCurve ramp(double lo_m, double hi_m, double p_lo = 0.0, double p_hi = 100.0) {
  return PsdCurve{{lo_m, hi_m}, {p_lo, p_hi}};
}

} // namespace

TEST(PsdDistance, IdenticalCurvesAreZeroApart) {
  const PsdCurve c{{0.005, 0.01, 0.02, 0.04}, {0.0, 20.0, 55.0, 100.0}};
  const PsdDistance d = psdDistance(c, c);
  EXPECT_EQ(d.ks, 0.0);
  EXPECT_EQ(d.area_decades, 0.0);
}

TEST(PsdDistance, ShiftedRampsGiveTheShiftInDecades) {
  // One-decade ramps shifted by a quarter decade: where both are on their ramp
  // they differ by 25 %, and the area between two shifted CDFs is the shift.
  const double shift = std::pow(10.0, 0.25);
  const PsdCurve a = ramp(1e-3, 1e-2), b = ramp(1e-3 * shift, 1e-2 * shift);
  const PsdDistance d = psdDistance(a, b);
  EXPECT_NEAR(d.ks, 0.25, 1e-12);
  EXPECT_NEAR(d.area_decades, 0.25, 1e-12);
  const PsdDistance back = psdDistance(b, a);
  EXPECT_NEAR(back.ks, d.ks, 1e-15);
  EXPECT_NEAR(back.area_decades, d.area_decades, 1e-15);
}

TEST(PsdDistance, CrossingCurvesSplitTheAreaAtTheCrossing) {
  // a: 0 -> 100 % over two decades; b: 50 % from 1 mm to 100 mm (jumps at both
  // ends). a - b goes from -50 to +50 across the segment, crossing at 10 mm:
  // two triangles of one decade by 0.5.
  const PsdCurve a = ramp(1e-3, 1e-1), b = ramp(1e-3, 1e-1, 50.0, 50.0);
  const PsdDistance d = psdDistance(a, b);
  EXPECT_NEAR(d.ks, 0.5, 1e-12);
  EXPECT_NEAR(d.area_decades, 0.5, 1e-12);
}

TEST(PsdDistance, JumpsAtTheEndsCount) {
  // A curve that stops at 80 % jumps to 100 % above its last size.
  const PsdDistance d = psdDistance(ramp(1e-3, 1e-2, 0.0, 80.0), ramp(1e-3, 1e-2));
  EXPECT_NEAR(d.ks, 0.2, 1e-12);
  EXPECT_NEAR(d.area_decades, 0.1, 1e-12); // triangle 1 decade x 0.2
  // Disjoint one-point curves: 0 % / 100 % steps one decade apart.
  const PsdDistance steps = psdDistance(PsdCurve{{1e-3}, {100.0}}, PsdCurve{{1e-2}, {100.0}});
  EXPECT_NEAR(steps.ks, 1.0, 1e-12);
  EXPECT_NEAR(steps.area_decades, 1.0, 1e-12);
}

TEST(PsdDistance, PercentPassingInterpolatesInLogSize) {
  const PsdCurve c = ramp(1e-3, 1e-1);
  EXPECT_NEAR(percentPassingAt(c, 1e-2), 50.0, 1e-12);
  EXPECT_EQ(percentPassingAt(c, 1e-4), 0.0);
  EXPECT_EQ(percentPassingAt(c, 1.0), 100.0);
}

TEST(PsdDistance, RejectsBadCurves) {
  EXPECT_THROW(psdDistance(PsdCurve{}, ramp(1e-3, 1e-2)), std::invalid_argument);
  EXPECT_THROW(psdDistance(PsdCurve{{1e-2, 1e-3}, {0, 100}}, ramp(1e-3, 1e-2)),
               std::invalid_argument);
  EXPECT_THROW(psdDistance(PsdCurve{{1e-3, 1e-2}, {0}}, ramp(1e-3, 1e-2)), std::invalid_argument);
  EXPECT_THROW(psdDistance(PsdCurve{{0.0, 1e-2}, {0, 100}}, ramp(1e-3, 1e-2)),
               std::invalid_argument);
}

TEST(CreepRms, IdenticalAndOffsetCurves) {
  const CreepCurve ours{{0.0, 1e4}, {0.01, 0.01}};
  const CreepRms same = creepRmsDifference(ours, CreepCurve{{1.0, 1e4}, {0.01, 0.01}});
  ASSERT_TRUE(same.defined);
  EXPECT_EQ(same.rms, 0.0);
  EXPECT_EQ(same.points, 200);
  const CreepRms offset = creepRmsDifference(ours, CreepCurve{{1.0, 1e4}, {0.0, 0.0}});
  EXPECT_NEAR(offset.rms, 0.01, 1e-15);
  EXPECT_EQ(offset.t_min_s, 1.0);
  EXPECT_EQ(offset.t_max_s, 1e4);
}

TEST(CreepRms, ReferenceIsLinearInLogTime) {
  // Reference a ln t on [1, e^2], ours 0: at u_i = 2 i / (N - 1) the squares
  // average to 4 a^2 (2N - 1) / (6 (N - 1)).
  const double a = 0.003;
  const int n = 200;
  const CreepRms r = creepRmsDifference(CreepCurve{{0.0, std::exp(2.0)}, {0.0, 0.0}},
                                        CreepCurve{{1.0, std::exp(2.0)}, {0.0, 2.0 * a}}, n);
  ASSERT_TRUE(r.defined);
  EXPECT_NEAR(r.rms, 2.0 * a * std::sqrt((2.0 * n - 1.0) / (6.0 * (n - 1.0))), 1e-15);
}

TEST(CreepRms, OursIsAStepCurve) {
  // Events at 10 s (strain 1) and 1000 s (strain 2), end at 1e4 s; three
  // points at 1, 100 and 1e4 s see 0, 1 and 2.
  const CreepCurve ours{{0.0, 0.0, 10.0, 1e3, 1e4}, {5.0, 0.0, 1.0, 2.0, 2.0}};
  const CreepRms r = creepRmsDifference(ours, CreepCurve{{0.0, 1.0, 1e6}, {0.0, 0.0, 0.0}}, 3);
  ASSERT_TRUE(r.defined);
  EXPECT_NEAR(r.rms, std::sqrt(5.0 / 3.0), 1e-15);
  EXPECT_EQ(r.t_min_s, 1.0); // the reference's t = 0 point is not used
  EXPECT_EQ(r.t_max_s, 1e4); // our last row
}

TEST(CreepRms, NoOverlapIsUndefined) {
  const CreepRms r =
      creepRmsDifference(CreepCurve{{0.0, 1.0}, {0.0, 1.0}}, CreepCurve{{10.0, 100.0}, {0, 1}});
  EXPECT_FALSE(r.defined);
  EXPECT_THROW(creepRmsDifference(CreepCurve{{1.0, 0.5}, {0, 0}}, CreepCurve{{1, 2}, {0, 0}}),
               std::invalid_argument);
}

TEST(PowerLawFit, RecoversExactPowerLaw) {
  const double a = 5.31e-05, b = 2.41918;
  const std::vector<double> stress = {0.54e6, 0.94e6, 1.14e6, 1.94e6};
  std::vector<double> lambda;
  for (double s : stress) lambda.push_back(a * std::pow(s / 1e6, b));
  const PowerLawFit fit = fitPowerLaw(stress, lambda);
  EXPECT_NEAR(fit.a, a, 1e-12 * a);
  EXPECT_NEAR(fit.b, b, 1e-12);
  EXPECT_NEAR(fit.r_squared, 1.0, 1e-12);
  EXPECT_EQ(fit.count, 4);
  EXPECT_NEAR(powerLawAt(a, b, 1e6), a, 1e-20);
  EXPECT_THROW(fitPowerLaw({1e6, 1e6}, {1e-4, 2e-4}), std::invalid_argument);
  EXPECT_THROW(fitPowerLaw({1e6, 2e6}, {1e-4, 0.0}), std::invalid_argument);
}
