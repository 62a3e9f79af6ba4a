// Tests for the Weibull / line / size-effect fits (paper Eqs. 3, 5, 13).
#include "analysis/weibull.h"

#include <gsl/gsl_rng.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>
#include <vector>

namespace {

constexpr double kTrueM = 5.7;    // the paper's fitted modulus (Sect. 4.2)
constexpr double kTrueS0 = 5.0e6; // Pa, a typical rockfill particle strength

using RngPtr = std::unique_ptr<gsl_rng, decltype(&gsl_rng_free)>;

RngPtr makeRng(unsigned long seed) {
  RngPtr rng(gsl_rng_alloc(gsl_rng_mt19937), &gsl_rng_free);
  gsl_rng_set(rng.get(), seed);
  return rng;
}

// Inverse transform of Ps = exp(-(sigma/sigma0)^m); uniform_pos excludes 0 so ln u is finite.
std::vector<double> weibullSample(gsl_rng *rng, int n, double m, double s0) {
  std::vector<double> s(static_cast<std::size_t>(n));
  for (double &v : s) v = s0 * std::pow(-std::log(gsl_rng_uniform_pos(rng)), 1.0 / m);
  return s;
}

} // namespace

TEST(MeanRankSurvival, ThirtyGivesThirtyOverThirtyOneDownToOne) {
  const std::vector<double> ps = rc::meanRankSurvival(30);
  ASSERT_EQ(ps.size(), 30u);
  // 1 - k/31 vs (31-k)/31 differ by at most a couple of ulps of 1.
  for (int i = 0; i < 30; ++i) EXPECT_NEAR(ps[i], (30.0 - i) / 31.0, 1e-15) << "i=" << i;
  EXPECT_TRUE(rc::meanRankSurvival(0).empty());
}

TEST(FitLine, RecoversExactLine) {
  std::vector<double> x, y;
  for (int i = 0; i < 20; ++i) {
    x.push_back(-3.0 + 0.37 * i);
    y.push_back(2.5 - 1.75 * x.back());
  }
  const rc::LineFit f = rc::fitLine(x, y);
  // Exact data: only rounding in O(1) sums over 20 points, far below 1e-12.
  EXPECT_NEAR(f.slope, -1.75, 1e-12);
  EXPECT_NEAR(f.intercept, 2.5, 1e-12);
  EXPECT_NEAR(f.r_squared, 1.0, 1e-12);
  EXPECT_EQ(f.count, 20);
}

TEST(FitLine, ExactLineFarFromOrigin) {
  // x near 1e6 with spread 0.3: uncentred sums (sum x^2 - n xbar^2) would lose ~13
  // digits here. Centred sums are exact for this data (measured error 0); 1e-9 leaves
  // room for other compilers' rounding while still failing any uncentred algorithm.
  std::vector<double> x, y;
  for (int i = 0; i < 30; ++i) {
    x.push_back(1.0e6 + 0.01 * i);
    y.push_back(3.0 * (x.back() - 1.0e6) + 7.0);
  }
  const rc::LineFit f = rc::fitLine(x, y);
  EXPECT_NEAR(f.slope, 3.0, 1e-9);
  EXPECT_NEAR(f.r_squared, 1.0, 1e-9);
}

TEST(FitLine, HandComputedRSquared) {
  // x = 0..3, y = 1,3,2,5: xbar = 1.5, ybar = 2.75, Sxx = 5, Sxy = 5.5,
  // Syy = 8.75 -> slope 1.1, intercept 1.1, R^2 = slope*Sxy/Syy = 6.05/8.75 = 121/175.
  const rc::LineFit f = rc::fitLine({0, 1, 2, 3}, {1, 3, 2, 5});
  // Small integers and four points: a few ulps of error at most.
  EXPECT_NEAR(f.slope, 1.1, 1e-12);
  EXPECT_NEAR(f.intercept, 1.1, 1e-12);
  EXPECT_NEAR(f.r_squared, 121.0 / 175.0, 1e-12);
  EXPECT_EQ(f.count, 4);
}

TEST(FitLine, ConstantYIsPerfectFlatFit) {
  // SStot == 0 and SSres == 0 is defined as R^2 = 1; 0.1 is not exactly representable,
  // so this also checks the mean of equal values comes out exact.
  const rc::LineFit f = rc::fitLine({1, 2, 3}, {0.1, 0.1, 0.1});
  EXPECT_EQ(f.slope, 0.0);
  EXPECT_EQ(f.intercept, 0.1);
  EXPECT_EQ(f.r_squared, 1.0);
}

TEST(FitLine, InvalidInputThrows) {
  EXPECT_THROW(rc::fitLine({1, 2, 3}, {1, 2}), std::invalid_argument);
  EXPECT_THROW(rc::fitLine({1}, {1}), std::invalid_argument);
  EXPECT_THROW(rc::fitLine({}, {}), std::invalid_argument);
  EXPECT_THROW(rc::fitLine({2, 2, 2}, {1, 2, 3}), std::invalid_argument);
  EXPECT_THROW(rc::fitLine({1, std::nan(""), 3}, {1, 2, 3}), std::invalid_argument);
}

TEST(FitWeibull, ExactQuantilesGiveExactParameters) {
  const int n = 30;
  const std::vector<double> ps = rc::meanRankSurvival(n);
  std::vector<double> s;
  for (double p : ps) s.push_back(kTrueS0 * std::pow(-std::log(p), 1.0 / kTrueM));
  // Reverse the order so that the fit has to sort.
  std::vector<double> shuffled(s.rbegin(), s.rend());
  const rc::WeibullFit f = rc::fitWeibull(shuffled);
  // The points lie on the line exactly; only pow/log rounding remains (~1e-14 relative).
  EXPECT_NEAR(f.modulus_m, kTrueM, 1e-9);
  EXPECT_NEAR(f.characteristic_Pa / kTrueS0, 1.0, 1e-9);
  EXPECT_NEAR(f.r_squared, 1.0, 1e-9);
  EXPECT_EQ(f.count, n);
}

TEST(FitWeibull, SyntheticSampleN30OverSeeds) {
  // The paper's single-particle test size (N = 30), repeated over 400 fixed seeds.
  const int n = 30, seeds = 400;
  double sum_m = 0.0, sum_m2 = 0.0, sum_s0 = 0.0;
  for (int seed = 1; seed <= seeds; ++seed) {
    RngPtr rng = makeRng(static_cast<unsigned long>(seed));
    const rc::WeibullFit f = rc::fitWeibull(weibullSample(rng.get(), n, kTrueM, kTrueS0));
    sum_m += f.modulus_m;
    sum_m2 += f.modulus_m * f.modulus_m;
    sum_s0 += f.characteristic_Pa;
  }
  const double mean_m = sum_m / seeds;
  const double sd_m = std::sqrt(std::max(0.0, sum_m2 / seeds - mean_m * mean_m));
  const double mean_s0 = sum_s0 / seeds;
  const double bias_m = mean_m / kTrueM - 1.0;
  RecordProperty("mean_m", std::to_string(mean_m));
  RecordProperty("sd_m", std::to_string(sd_m));

  // Mean-rank least squares of ln ln(1/Ps) on ln sigma underestimates m at small N.
  // Measured: -8.4 % over these 400 seeds, -9.3 % over 20000 seeds (median -10.5 %).
  // The standard error of the 400-seed mean is 0.17/sqrt(400) ~ 0.9 % of m, so
  // +-3 % around the converged bias is ~3.5 standard errors.
  EXPECT_NEAR(bias_m, -0.093, 0.03) << "mean fitted m = " << mean_m;
  // sigma0 is nearly unbiased: measured +0.9 % (400 seeds), +0.6 % (20000 seeds);
  // a single fit scatters 3.5 %, so the 400-seed mean has SE ~0.2 %.
  EXPECT_NEAR(mean_s0 / kTrueS0, 1.0, 0.02);
  // Expected scatter of one N = 30 fit: sd(m) ~ 0.2 m. Measured sd/m_true = 0.159 here,
  // 0.172 over 20000 seeds; the band allows the seed-set variation seen (0.16-0.18).
  EXPECT_GT(sd_m / kTrueM, 0.12) << "sd m = " << sd_m;
  EXPECT_LT(sd_m / kTrueM, 0.24) << "sd m = " << sd_m;
}

TEST(FitWeibull, SyntheticSampleN3000) {
  RngPtr rng = makeRng(12345);
  const rc::WeibullFit f = rc::fitWeibull(weibullSample(rng.get(), 3000, kTrueM, kTrueS0));
  // At N = 3000 the bias shrinks to ~-0.7 % and sd(m) to ~1.9 % (20 seeds), so 5 % is
  // > 2 sd beyond the bias; sigma0 scatters ~0.3 %, so 1 % is > 3 sd.
  // Measured for this seed: m = 5.861 (+2.8 %), sigma0 +0.15 %, R^2 = 0.9990.
  EXPECT_NEAR(f.modulus_m / kTrueM, 1.0, 0.05) << "m = " << f.modulus_m;
  EXPECT_NEAR(f.characteristic_Pa / kTrueS0, 1.0, 0.01);
  // A true Weibull sample is very close to a straight line on the Weibull plot.
  EXPECT_GT(f.r_squared, 0.98);
  EXPECT_EQ(f.count, 3000);
}

TEST(FitWeibull, InvalidInputThrows) {
  EXPECT_THROW(rc::fitWeibull({}), std::invalid_argument);
  EXPECT_THROW(rc::fitWeibull({1e6, 2e6}), std::invalid_argument);
  EXPECT_THROW(rc::fitWeibull({1e6, 0.0, 2e6}), std::invalid_argument);
  EXPECT_THROW(rc::fitWeibull({1e6, -2e6, 3e6}), std::invalid_argument);
  EXPECT_THROW(rc::fitWeibull({1e6, std::nan(""), 3e6}), std::invalid_argument);
  EXPECT_THROW(rc::fitWeibull({1e6, std::numeric_limits<double>::infinity(), 3e6}),
               std::invalid_argument);
  EXPECT_THROW(rc::fitWeibull({4e6, 4e6, 4e6, 4e6}), std::invalid_argument);
  EXPECT_THROW(rc::meanRankSurvival(-1), std::invalid_argument);
}

TEST(FitSizeEffect, SelfSimilarSlopeImpliesM6In3DAnd4In2D) {
  // sigma = C d^-0.5: exact power law, so the log fit is exact up to log rounding.
  const double c = 2.0e4; // Pa m^0.5
  std::vector<double> d, s;
  for (double di : {0.005, 0.01, 0.02, 0.04, 0.06, 0.1}) {
    d.push_back(di);
    s.push_back(c * std::pow(di, -0.5));
  }
  const rc::SizeEffectFit f = rc::fitSizeEffect(d, s);
  // O(10) log values over 6 points: rounding ~1e-15, 1e-12 is generous.
  EXPECT_NEAR(f.log_fit.slope, -0.5, 1e-12);
  EXPECT_NEAR(f.log_fit.intercept, std::log(c), 1e-12);
  EXPECT_NEAR(f.log_fit.r_squared, 1.0, 1e-12);
  EXPECT_NEAR(f.implied_m_3d, 6.0, 1e-10);
  EXPECT_NEAR(f.implied_m_2d, 4.0, 1e-10);
}

TEST(FitSizeEffect, NoSizeDependenceGivesInfiniteModulus) {
  const rc::SizeEffectFit f = rc::fitSizeEffect({0.01, 0.02, 0.04}, {3e6, 3e6, 3e6});
  EXPECT_EQ(f.log_fit.slope, 0.0);
  EXPECT_TRUE(std::isinf(f.implied_m_3d) && f.implied_m_3d > 0);
  EXPECT_TRUE(std::isinf(f.implied_m_2d) && f.implied_m_2d > 0);
}

TEST(FitSizeEffect, InvalidInputThrows) {
  EXPECT_THROW(rc::fitSizeEffect({0.01, 0.02}, {1e6}), std::invalid_argument);
  EXPECT_THROW(rc::fitSizeEffect({0.01, 0.0}, {1e6, 2e6}), std::invalid_argument);
  EXPECT_THROW(rc::fitSizeEffect({0.01, 0.02}, {1e6, -2e6}), std::invalid_argument);
  EXPECT_THROW(rc::fitSizeEffect({0.01, 0.01}, {1e6, 2e6}), std::invalid_argument);
  EXPECT_THROW(rc::fitSizeEffect({0.01}, {1e6}), std::invalid_argument);
}
