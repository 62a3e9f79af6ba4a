#include "creep/creep_clock.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

using namespace rc;

namespace {

// The paper's creep set: K_c = 0.5, K_0 = 0.15 MPa m^0.5, V0 = 0.1 m/s, n = 25.
CrackParams creepParams() {
  CrackParams p;
  p.toughness_Pa_sqrt_m = 0.5e6;
  p.threshold_Pa_sqrt_m = 0.15e6;
  p.charles_velocity_m_per_s = 0.1;
  p.charles_exponent_n = 25.0;
  return p;
}

// Closed form: t_c = 2/(n-2) a0 / (V0 (K/K_c)^n) (1 - (K/K_c)^(n-2)).
double closedFormTimeToCritical(const CrackParams &p, double a, double k) {
  const double ratio = k / p.toughness_Pa_sqrt_m, n = p.charles_exponent_n;
  return 2.0 / (n - 2.0) * a / (p.charles_velocity_m_per_s * std::pow(ratio, n)) *
         (1.0 - std::pow(ratio, n - 2.0));
}

} // namespace

TEST(CreepClock, ThreeCracksFailInOrderAtTheRightTimes) {
  // Three cracks under constant loads; one dormant one never grows. Between
  // events the survivors grow by the exact formula, so after each jump the
  // remaining times are the closed-form ones minus the time elapsed
  // (relative 1e-9).
  const CrackParams p = creepParams();
  std::vector<LoadedCrack> cracks = {
      {1.0e-3, 0.45e6}, {0.5e-3, 0.47e6}, {2.0e-3, 0.40e6}, {1e-3, 0.1e6}};
  std::vector<double> expected;
  for (int i = 0; i < 3; ++i)
    expected.push_back(
        closedFormTimeToCritical(p, cracks[i].half_length_m, cracks[i].equivalent_Pa_sqrt_m));
  const double dormant_length = cracks[3].half_length_m;

  double time = 0.0;
  std::vector<int> order;
  std::vector<bool> failed(4, false);
  for (int event = 0; event < 3; ++event) {
    std::vector<LoadedCrack> alive;
    std::vector<int> index;
    for (int i = 0; i < 4; ++i)
      if (!failed[i]) {
        alive.push_back(cracks[i]);
        index.push_back(i);
      }
    const CreepJump jump = nextCreepJump(p, alive);
    ASSERT_GE(jump.crack, 0);
    const int id = index[jump.crack];
    EXPECT_NEAR(time + jump.jump_s, expected[id], 1e-9 * expected[id]) << "crack " << id;
    growCracks(p, alive, jump.jump_s);
    // The failing crack has just reached K_c; the others follow the formula.
    EXPECT_NEAR(alive[jump.crack].equivalent_Pa_sqrt_m, p.toughness_Pa_sqrt_m,
                1e-6 * p.toughness_Pa_sqrt_m);
    for (std::size_t k = 0; k < alive.size(); ++k) cracks[index[k]] = alive[k];
    time += jump.jump_s;
    failed[id] = true;
    order.push_back(id);
  }
  // Order by closed-form time.
  std::vector<int> by_time = {0, 1, 2};
  std::sort(by_time.begin(), by_time.end(),
            [&](int a, int b) { return expected[a] < expected[b]; });
  EXPECT_EQ(order, by_time);
  EXPECT_EQ(cracks[3].half_length_m, dormant_length);
  const CreepJump none = nextCreepJump(p, {cracks[3]});
  EXPECT_EQ(none.crack, -1);
  EXPECT_TRUE(std::isinf(none.jump_s));
}

TEST(CreepClock, SurvivorsGrowByTheExactFormula) {
  const CrackParams p = creepParams();
  std::vector<LoadedCrack> cracks = {{1.0e-3, 0.45e6}};
  const double t_life = 2.0 / (p.charles_exponent_n - 2.0) * 1.0e-3 /
                        (p.charles_velocity_m_per_s * std::pow(0.45 / 0.5, p.charles_exponent_n));
  const double dt = 0.3 * t_life;
  growCracks(p, cracks, dt);
  const double expected = 1.0e-3 * std::pow(1.0 - 0.3, -2.0 / (p.charles_exponent_n - 2.0));
  EXPECT_NEAR(cracks[0].half_length_m, expected, 1e-12 * expected);
  EXPECT_NEAR(cracks[0].equivalent_Pa_sqrt_m, 0.45e6 * std::sqrt(expected / 1.0e-3), 1e-6);
}

TEST(CreepClock, GrowthCapArrestsACrackThatReachesKcOnlyPastIt) {
  // K ~ sqrt(a): a crack at K_e = 0.8 K_c reaches K_c at a / 0.64. A cap below
  // that arrests it (no event, growth stops at the cap with K_e = 0.8 K_c
  // sqrt(cap / a)); a cap beyond it changes nothing (relative 1e-12).
  const CrackParams p = creepParams();
  const double a = 1.0e-3, k = 0.4e6, critical_a = a / 0.64;
  const std::vector<LoadedCrack> free = {{a, k}};
  const double t_free = nextCreepJump(p, free).jump_s;
  EXPECT_NEAR(t_free, closedFormTimeToCritical(p, a, k), 1e-9 * t_free);

  std::vector<LoadedCrack> wide = {{a, k, 1.01 * critical_a}};
  EXPECT_EQ(nextCreepJump(p, wide).crack, 0);
  EXPECT_NEAR(nextCreepJump(p, wide).jump_s, t_free, 1e-12 * t_free);

  std::vector<LoadedCrack> capped = {{a, k, 0.9 * critical_a}};
  EXPECT_EQ(nextCreepJump(p, capped).crack, -1);
  growCracks(p, capped, 0.999 * t_free); // long enough to pass the cap uncapped
  EXPECT_DOUBLE_EQ(capped[0].half_length_m, 0.9 * critical_a);
  EXPECT_NEAR(capped[0].equivalent_Pa_sqrt_m, k * std::sqrt(0.9 * critical_a / a), 1e-6);
  EXPECT_LT(capped[0].equivalent_Pa_sqrt_m, p.toughness_Pa_sqrt_m);
  EXPECT_EQ(nextCreepJump(p, capped).crack, -1); // still arrested
}
