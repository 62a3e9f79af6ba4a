// Tests of the crack layer: SIFs (Eq. 7), MTS (Eqs. 9-10), states and
// Charles' law (Eqs. 1-2) with its exact growth under constant load.
#include "crack/crack.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <numbers>
#include <utility>

#include <gsl/gsl_rng.h>
#include <gtest/gtest.h>

namespace {

using rc::ClosedCrackModel;
using rc::CrackParams;
using rc::CrackState;
using rc::MtsResult;
using rc::StressIntensity;

constexpr double kPi = std::numbers::pi;
constexpr double kInf = std::numeric_limits<double>::infinity();

struct RngDeleter {
  void operator()(gsl_rng *rng) const { gsl_rng_free(rng); }
};
using RngPtr = std::unique_ptr<gsl_rng, RngDeleter>;

RngPtr makeRng(unsigned long seed) {
  RngPtr rng(gsl_rng_alloc(gsl_rng_mt19937));
  gsl_rng_set(rng.get(), seed);
  return rng;
}

// sigma_theta_theta(theta) sqrt(2 pi r), up to the constant factor.
double hoopStress(StressIntensity k, double theta) {
  return 0.5 * std::cos(0.5 * theta) *
         (k.mode_I * (1.0 + std::cos(theta)) - 3.0 * k.mode_II * std::sin(theta));
}

// sigma_r_theta(theta) sqrt(2 pi r), up to the constant factor.
double shearStress(StressIntensity k, double theta) {
  return 0.5 * std::cos(0.5 * theta) *
         (k.mode_I * std::sin(theta) + k.mode_II * (3.0 * std::cos(theta) - 1.0));
}

// ---- enum names ----

TEST(CrackNames, ClosedCrackModelRoundTrip) {
  for (ClosedCrackModel model :
       {ClosedCrackModel::dormant, ClosedCrackModel::shear, ClosedCrackModel::shear_friction}) {
    ClosedCrackModel parsed = ClosedCrackModel::dormant;
    ASSERT_TRUE(rc::parseClosedCrackModel(rc::toString(model), parsed));
    EXPECT_EQ(parsed, model);
  }
  EXPECT_STREQ(rc::toString(ClosedCrackModel::shear_friction), "shear_friction");
  ClosedCrackModel untouched = ClosedCrackModel::shear;
  EXPECT_FALSE(rc::parseClosedCrackModel("friction", untouched));
  EXPECT_FALSE(rc::parseClosedCrackModel("", untouched));
  EXPECT_FALSE(rc::parseClosedCrackModel("Shear", untouched));
  EXPECT_EQ(untouched, ClosedCrackModel::shear); // a failed parse leaves out alone
}

TEST(CrackNames, CrackState) {
  EXPECT_STREQ(rc::toString(CrackState::dormant), "dormant");
  EXPECT_STREQ(rc::toString(CrackState::subcritical), "subcritical");
  EXPECT_STREQ(rc::toString(CrackState::critical), "critical");
}

// ---- MTS, Eqs. 9-10 ----

TEST(Mts, PureModeI) {
  // theta_0 = 0 and K_e = K_I exactly (cos 0 = 1): tolerance 1e-12 relative.
  const MtsResult r = rc::maximumTangentialStress({2.5e6, 0.0});
  EXPECT_EQ(r.kink_angle_rad, 0.0);
  EXPECT_NEAR(r.equivalent_Pa_sqrt_m, 2.5e6, 2.5e6 * 1e-12);
}

TEST(Mts, PureModeII) {
  // theta_0 = -2 atan(1/sqrt 2) = -70.5288 deg, K_e = (2/sqrt 3) K_II = 1.1547 K_II.
  // Closed-form values, so tolerance 1e-12 (angle, rad) and 1e-12 relative (K_e).
  const double expected_theta = -2.0 * std::atan(1.0 / std::sqrt(2.0));
  const double expected_ratio = 2.0 / std::sqrt(3.0);
  EXPECT_NEAR(expected_theta * 180.0 / kPi, -70.5288, 1e-4); // the printed value
  EXPECT_NEAR(expected_ratio, 1.1547, 1e-4);

  const double k2 = 1.0e6;
  const MtsResult r = rc::maximumTangentialStress({0.0, k2});
  EXPECT_NEAR(r.kink_angle_rad, expected_theta, 1e-12);
  EXPECT_NEAR(r.equivalent_Pa_sqrt_m, expected_ratio * k2, k2 * 1e-12);

  // A negative K_II mirrors the kink to the other side; K_e is unchanged.
  const MtsResult m = rc::maximumTangentialStress({0.0, -k2});
  EXPECT_NEAR(m.kink_angle_rad, -expected_theta, 1e-12);
  EXPECT_NEAR(m.kink_angle_rad * 180.0 / kPi, 70.53, 1e-2);
  EXPECT_NEAR(m.equivalent_Pa_sqrt_m, expected_ratio * k2, k2 * 1e-12);
}

TEST(Mts, ZeroLoad) {
  const MtsResult r = rc::maximumTangentialStress({0.0, 0.0});
  EXPECT_EQ(r.kink_angle_rad, 0.0);
  EXPECT_EQ(r.equivalent_Pa_sqrt_m, 0.0);
}

TEST(Mts, NegativeModeIIsClampedToZero) {
  // K_I < 0 is outside Eqs. 9-10; the implementation treats it as K_I = 0.
  const MtsResult pure = rc::maximumTangentialStress({-3.0e6, 0.0});
  EXPECT_EQ(pure.kink_angle_rad, 0.0);
  EXPECT_EQ(pure.equivalent_Pa_sqrt_m, 0.0);
  const MtsResult mixed = rc::maximumTangentialStress({-3.0e6, 1.0e6});
  const MtsResult shear = rc::maximumTangentialStress({0.0, 1.0e6});
  EXPECT_EQ(mixed.kink_angle_rad, shear.kink_angle_rad);
  EXPECT_EQ(mixed.equivalent_Pa_sqrt_m, shear.equivalent_Pa_sqrt_m);
}

TEST(Mts, MixedModeIsTheMaximumOfHoopStress) {
  // K in units of 1 Pa sqrt(m) so that the tolerances below are absolute.
  for (StressIntensity k :
       {StressIntensity{1.0, 0.6}, StressIntensity{1.0, -0.6}, StressIntensity{0.3, 1.0},
        StressIntensity{1.0, 0.05}, StressIntensity{2.0, -3.0}}) {
    SCOPED_TRACE(testing::Message() << "K_I=" << k.mode_I << " K_II=" << k.mode_II);
    const MtsResult r = rc::maximumTangentialStress(k);
    const double t0 = r.kink_angle_rad;
    ASSERT_GT(t0, -kPi);
    ASSERT_LT(t0, kPi);
    // Kinks away from the side K_II pushes towards.
    EXPECT_EQ(std::signbit(t0), k.mode_II > 0.0);

    // K_e is Eq. 10 at theta_0 (tolerance: round-off, 1e-13).
    EXPECT_NEAR(r.equivalent_Pa_sqrt_m, hoopStress(k, t0), 1e-13);

    // sigma_r_theta = 0 at theta_0, i.e. K_I sin t + K_II (3 cos t - 1) = 0
    // (round-off of O(1) terms: 1e-12).
    EXPECT_NEAR(k.mode_I * std::sin(t0) + k.mode_II * (3.0 * std::cos(t0) - 1.0), 0.0, 1e-12);
    EXPECT_NEAR(shearStress(k, t0), 0.0, 1e-12);

    // Stationary: central difference with h = 1e-5 has truncation ~h^2 = 1e-10
    // and round-off ~1e-16/h = 1e-11, so 1e-8 is safe.
    const double h = 1e-5;
    EXPECT_NEAR((hoopStress(k, t0 + h) - hoopStress(k, t0 - h)) / (2.0 * h), 0.0, 1e-8);

    // Global maximum over (-pi, pi): scan 400000 points (step 1.6e-5 rad).
    const int n = 400000;
    const double step = 2.0 * kPi / n;
    double best = -kInf;
    double best_theta = 0.0;
    for (int i = 1; i < n; ++i) {
      const double theta = -kPi + i * step;
      const double value = hoopStress(k, theta);
      if (value > best) {
        best = value;
        best_theta = theta;
      }
    }
    // No grid point beats theta_0 (beyond round-off, 1e-13), and the grid
    // maximum lies within one grid step of it.
    EXPECT_LE(best, r.equivalent_Pa_sqrt_m + 1e-13);
    EXPECT_NEAR(best_theta, t0, step);
  }
}

TEST(Mts, OneRootOfEquation9AsPrinted) {
  // Eq. 9: theta_0 = 2 arctg[(K_I/K_II +- sqrt((K_I/K_II)^2 + 8)) / 4].
  // Our theta_0 must equal one of the two roots (tolerance 1e-12 rad).
  for (StressIntensity k :
       {StressIntensity{1.0, 0.6}, StressIntensity{1.0, -0.6}, StressIntensity{0.0, 1.0},
        StressIntensity{0.0, -2.0}, StressIntensity{5.0, 0.1}, StressIntensity{0.2, -4.0}}) {
    SCOPED_TRACE(testing::Message() << "K_I=" << k.mode_I << " K_II=" << k.mode_II);
    const double ratio = k.mode_I / k.mode_II;
    const double root = std::sqrt(ratio * ratio + 8.0);
    const double plus = 2.0 * std::atan((ratio + root) / 4.0);
    const double minus = 2.0 * std::atan((ratio - root) / 4.0);
    const double t0 = rc::maximumTangentialStress(k).kink_angle_rad;
    EXPECT_NEAR(std::min(std::abs(t0 - plus), std::abs(t0 - minus)), 0.0, 1e-12);
    // The other root is the minimum of the hoop stress, not the maximum.
    const double other = std::abs(t0 - plus) < std::abs(t0 - minus) ? minus : plus;
    EXPECT_LT(hoopStress(k, other), hoopStress(k, t0));
  }
}

// ---- SIFs, Eq. 7 ----

TEST(StressIntensity, Tension) {
  CrackParams p;
  p.geometry_factor_beta = 1.2;
  const double a = 1.0e-3;
  const double root = 1.2 * std::sqrt(kPi * a); // beta sqrt(pi a) = 0.0672601...
  const StressIntensity k = rc::stressIntensity(p, 2.0e6, -1.0e6, a);
  // Same formula, different evaluation order: tolerance 1e-12 relative.
  EXPECT_NEAR(k.mode_I, 2.0e6 * root, 2.0e6 * root * 1e-12);
  EXPECT_NEAR(k.mode_II, -1.0e6 * root, 1.0e6 * root * 1e-12);
  // Tension ignores the closed-crack model.
  for (ClosedCrackModel model : {ClosedCrackModel::shear, ClosedCrackModel::shear_friction}) {
    p.closed_crack = model;
    const StressIntensity other = rc::stressIntensity(p, 2.0e6, -1.0e6, a);
    EXPECT_EQ(other.mode_I, k.mode_I);
    EXPECT_EQ(other.mode_II, k.mode_II);
  }
}

TEST(StressIntensity, DormantCompression) {
  CrackParams p; // closed_crack = dormant by default, as the paper
  ASSERT_EQ(p.closed_crack, ClosedCrackModel::dormant);
  for (double sigma : {-2.0e6, 0.0}) { // sigma_n = 0 is not tension either
    const StressIntensity k = rc::stressIntensity(p, sigma, 1.0e6, 1.0e-3);
    EXPECT_EQ(k.mode_I, 0.0);
    EXPECT_EQ(k.mode_II, 0.0);
  }
}

TEST(StressIntensity, ShearCompression) {
  CrackParams p;
  p.closed_crack = ClosedCrackModel::shear;
  const double a = 2.0e-3;
  const double root = std::sqrt(kPi * a);
  const StressIntensity k = rc::stressIntensity(p, -5.0e6, -1.5e6, a);
  EXPECT_EQ(k.mode_I, 0.0);
  EXPECT_NEAR(k.mode_II, -1.5e6 * root, 1.5e6 * root * 1e-12); // 1e-12 relative
}

TEST(StressIntensity, ShearFrictionCompression) {
  CrackParams p;
  p.closed_crack = ClosedCrackModel::shear_friction;
  p.face_friction = 0.5;
  p.geometry_factor_beta = 1.1;
  const double a = 1.0e-3;
  const double root = 1.1 * std::sqrt(kPi * a);
  // |tau| - mu |sigma_n| = 3 - 0.5 * 2 = 2 MPa, sign of tau kept (1e-12 relative).
  StressIntensity k = rc::stressIntensity(p, -2.0e6, 3.0e6, a);
  EXPECT_EQ(k.mode_I, 0.0);
  EXPECT_NEAR(k.mode_II, 2.0e6 * root, 2.0e6 * root * 1e-12);
  k = rc::stressIntensity(p, -2.0e6, -3.0e6, a);
  EXPECT_NEAR(k.mode_II, -2.0e6 * root, 2.0e6 * root * 1e-12);
  // Friction exceeding the shear: 1 - 0.5 * 4 < 0, so no driving force at all.
  k = rc::stressIntensity(p, -4.0e6, 1.0e6, a);
  EXPECT_EQ(k.mode_I, 0.0);
  EXPECT_EQ(k.mode_II, 0.0);
  k = rc::stressIntensity(p, -4.0e6, -1.0e6, a);
  EXPECT_EQ(k.mode_II, 0.0);
  EXPECT_EQ(rc::maximumTangentialStress(k).equivalent_Pa_sqrt_m, 0.0);
}

// ---- states ----

TEST(CrackState, Boundaries) {
  CrackParams p; // K_0 = 0.3e6, K_c = 1e6
  const double k0 = p.threshold_Pa_sqrt_m;
  const double kc = p.toughness_Pa_sqrt_m;
  EXPECT_EQ(rc::classify(p, 0.0), CrackState::dormant);
  EXPECT_EQ(rc::classify(p, std::nextafter(k0, 0.0)), CrackState::dormant);
  EXPECT_EQ(rc::classify(p, k0), CrackState::subcritical);
  EXPECT_EQ(rc::classify(p, 0.5 * (k0 + kc)), CrackState::subcritical);
  EXPECT_EQ(rc::classify(p, std::nextafter(kc, 0.0)), CrackState::subcritical);
  EXPECT_EQ(rc::classify(p, kc), CrackState::critical);
  EXPECT_EQ(rc::classify(p, 10.0 * kc), CrackState::critical);
}

// ---- Charles' law, Eqs. 1-2 ----

// Hand-computed case: V0 = 0.1 m/s, n = 25, K_e/K_c = 0.5, a = 1e-3 m.
//   V = 0.1 * 0.5^25 = 0.1 / 33554432 = 2.98023223876953125e-9 m/s
//   t_life = 2/23 * 1e-3 / V = 2/23 * 335544.32 = 671088.64 / 23 = 29177.766956521739 s
//   t_crit = t_life (1 - 0.5^23) = (671088.64 - 0.08) / 23 = 29177.763478260870 s
TEST(Charles, VelocityAndLifetimeByHand) {
  CrackParams p; // V0 = 0.1, n = 25, K_c = 1e6: the paper's values
  const double ke = 0.5e6;
  const double a = 1.0e-3;
  // Tolerances: 1e-12 relative (the hand values carry 17 digits).
  EXPECT_NEAR(rc::charlesVelocity_m_per_s(p, ke), 2.98023223876953125e-9, 2.98e-9 * 1e-12);
  EXPECT_NEAR(rc::lifetime_s(p, a, ke), 29177.766956521739, 29177.77 * 1e-12);
  EXPECT_NEAR(rc::timeToCritical_s(p, a, ke), 29177.763478260870, 29177.77 * 1e-12);
  // At K_c the velocity is V0.
  EXPECT_DOUBLE_EQ(rc::charlesVelocity_m_per_s(p, 1.0e6), 0.1);
}

TEST(Charles, Limits) {
  CrackParams p;
  const double a = 1.0e-3;
  EXPECT_EQ(rc::charlesVelocity_m_per_s(p, 0.0), 0.0);
  EXPECT_EQ(rc::lifetime_s(p, a, 0.0), kInf);
  EXPECT_EQ(rc::timeToCritical_s(p, a, 0.0), kInf);
  // Already critical: fails now.
  EXPECT_EQ(rc::timeToCritical_s(p, a, 1.0e6), 0.0);
  EXPECT_EQ(rc::timeToCritical_s(p, a, 3.0e6), 0.0);
  // Dormant (below K_0): does not grow, so never reaches K_c.
  EXPECT_EQ(rc::timeToCritical_s(p, a, 0.2e6), kInf);
  EXPECT_EQ(rc::grownHalfLength_m(p, a, 0.2e6, 1.0e30), a);
  // No time, no growth; jumping past the lifetime runs the crack through.
  EXPECT_EQ(rc::grownHalfLength_m(p, a, 0.5e6, 0.0), a);
  const double life = rc::lifetime_s(p, a, 0.5e6);
  EXPECT_EQ(rc::grownHalfLength_m(p, a, 0.5e6, life), kInf);
  EXPECT_EQ(rc::grownHalfLength_m(p, a, 0.5e6, 2.0 * life), kInf);
  // Large K_e/K_c with n = 25 stays finite.
  EXPECT_TRUE(std::isfinite(rc::charlesVelocity_m_per_s(p, 1.0e9)));
  EXPECT_GT(rc::lifetime_s(p, a, 1.0e9), 0.0);
}

// da/dt = V0 (K_e(a)/K_c)^n with K_e(a) = K_e0 sqrt(a/a0).
double growthRate(const CrackParams &p, double a0, double ke0, double a) {
  return rc::charlesVelocity_m_per_s(p, ke0 * std::sqrt(a / a0));
}

TEST(Charles, ExactGrowthMatchesRk4) {
  CrackParams p;
  const double a0 = 1.0e-3;
  const double ke0 = 0.5e6;
  const double life = rc::lifetime_s(p, a0, ke0);
  // RK4 in time, 200000 steps to 0.9 t_life (a grows to 10^(2/23) a0 = 1.22 a0);
  // compare at every tenth of the way. RK4 error ~h^4 is far below the 1e-6
  // relative tolerance.
  const int steps = 200000;
  const double end = 0.9 * life;
  const double h = end / steps;
  double a = a0;
  for (int i = 1; i <= steps; ++i) {
    const double k1 = growthRate(p, a0, ke0, a);
    const double k2 = growthRate(p, a0, ke0, a + 0.5 * h * k1);
    const double k3 = growthRate(p, a0, ke0, a + 0.5 * h * k2);
    const double k4 = growthRate(p, a0, ke0, a + h * k3);
    a += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    if (i % (steps / 10) == 0) {
      const double exact = rc::grownHalfLength_m(p, a0, ke0, i * h);
      EXPECT_NEAR(a / exact, 1.0, 1e-6) << "t = " << i * h << " s";
    }
  }
  EXPECT_NEAR(a / a0, std::pow(10.0, 2.0 / 23.0), 1e-6);
}

TEST(Charles, TimeToCriticalReachesCriticalLength) {
  CrackParams p;
  const double a0 = 1.0e-3;
  const double ke0 = 0.5e6;
  const double ac = a0 * std::pow(p.toughness_Pa_sqrt_m / ke0, 2.0); // K_e(a_c) = K_c: 4 a0
  const double tc = rc::timeToCritical_s(p, a0, ke0);

  // Growing for exactly t_crit gives a_c (closed forms: 1e-9 relative).
  EXPECT_NEAR(rc::grownHalfLength_m(p, a0, ke0, tc) / ac, 1.0, 1e-9);
  // ... and the grown crack is then critical, a moment earlier subcritical.
  const double early = rc::grownHalfLength_m(p, a0, ke0, tc * (1.0 - 1e-6));
  EXPECT_EQ(rc::classify(p, ke0 * std::sqrt(early / a0)), CrackState::subcritical);
  const double late = rc::grownHalfLength_m(p, a0, ke0, tc * (1.0 + 1e-9));
  EXPECT_EQ(rc::classify(p, ke0 * std::sqrt(late / a0)), CrackState::critical);

  // Independent check: t_crit = integral from a0 to a_c of da / V(a), RK4
  // (Simpson) quadrature with 100000 steps in a, 1e-6 relative.
  const int steps = 100000;
  const double h = (ac - a0) / steps;
  double t = 0.0;
  for (int i = 0; i < steps; ++i) {
    const double lo = a0 + i * h;
    t += h / 6.0 *
         (1.0 / growthRate(p, a0, ke0, lo) + 4.0 / growthRate(p, a0, ke0, lo + 0.5 * h) +
          1.0 / growthRate(p, a0, ke0, lo + h));
  }
  EXPECT_NEAR(t / tc, 1.0, 1e-6);

  // Growing in two jumps is the same as in one: the state after a jump is a new
  // constant-load start (1e-12 relative).
  const double first = 0.4 * tc;
  const double a1 = rc::grownHalfLength_m(p, a0, ke0, first);
  const double ke1 = ke0 * std::sqrt(a1 / a0);
  EXPECT_NEAR(rc::grownHalfLength_m(p, a1, ke1, 0.3 * tc) /
                  rc::grownHalfLength_m(p, a0, ke0, 0.7 * tc),
              1.0, 1e-12);
  EXPECT_NEAR((first + rc::timeToCritical_s(p, a1, ke1)) / tc, 1.0, 1e-12);
}

TEST(Charles, ShortJumpGrowsLinearly) {
  // For dt << t_life, a - a0 = V dt to first order; log1p keeps this accurate
  // (relative 1e-6 on the increment, second-order term ~ dt/t_life = 1e-9).
  CrackParams p;
  const double a0 = 1.0e-3;
  const double ke0 = 0.5e6;
  const double dt = 1.0e-9 * rc::lifetime_s(p, a0, ke0);
  const double grown = rc::grownHalfLength_m(p, a0, ke0, dt);
  const double expected = rc::charlesVelocity_m_per_s(p, ke0) * dt;
  EXPECT_NEAR((grown - a0) / expected, 1.0, 1e-6);
}

// ---- random crack lengths ----

TEST(CrackLength, DrawsLieInRangeWithTheMean) {
  const double d = 0.02;
  for (auto [ratio, sd] : {std::pair{0.5, 0.1}, std::pair{0.3, 0.5}, std::pair{0.1, 0.02}}) {
    SCOPED_TRACE(testing::Message() << "A=" << ratio << " s=" << sd);
    CrackParams p;
    p.max_length_ratio_A = ratio;
    p.length_ratio_sd_s = sd;
    RngPtr rng = makeRng(42);
    const int n = 100000;
    double sum = 0.0;
    double sum_sq = 0.0;
    for (int i = 0; i < n; ++i) {
      const double a = rc::drawCrackHalfLength_m(p, d, rng.get());
      ASSERT_GE(a, 0.0);
      ASSERT_LE(a, ratio * d / 2.0);
      sum += a;
      sum_sq += a * a;
    }
    const double mean = sum / n;
    const double sd_sample = std::sqrt((sum_sq - n * mean * mean) / (n - 1));
    // The truncation [0, A] is symmetric about 0.5 A, so the mean stays
    // 0.5 A d / 2; tolerance 5 standard errors.
    EXPECT_NEAR(mean, 0.5 * ratio * d / 2.0, 5.0 * sd_sample / std::sqrt(n));
    EXPECT_GT(sd_sample, 0.0);
  }
}

TEST(CrackLength, SameSeedSameSequence) {
  CrackParams p;
  RngPtr first = makeRng(42);
  RngPtr second = makeRng(42);
  RngPtr other = makeRng(43);
  bool differs = false;
  for (int i = 0; i < 1000; ++i) {
    const double a = rc::drawCrackHalfLength_m(p, 0.01, first.get());
    EXPECT_EQ(a, rc::drawCrackHalfLength_m(p, 0.01, second.get()));
    differs = differs || a != rc::drawCrackHalfLength_m(p, 0.01, other.get());
  }
  EXPECT_TRUE(differs);
}

TEST(CrackLength, NoScatterGivesTheMean) {
  CrackParams p;
  p.max_length_ratio_A = 0.4;
  p.length_ratio_sd_s = 0.0;
  RngPtr rng = makeRng(42);
  EXPECT_DOUBLE_EQ(rc::drawCrackHalfLength_m(p, 0.01, rng.get()), 0.5 * 0.4 * 0.01 / 2.0);
}

} // namespace
