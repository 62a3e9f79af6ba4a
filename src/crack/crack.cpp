// Crack layer implementation: Eq. 1-2 (Charles' law and lifetime), Eq. 7
// (stress intensity factors) and Eqs. 9-10 (MTS criterion) of the paper.
#include "crack/crack.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include <gsl/gsl_randist.h>

namespace rc {

namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

} // namespace

bool parseClosedCrackModel(std::string_view text, ClosedCrackModel &out) {
  if (text == "dormant") {
    out = ClosedCrackModel::dormant;
  } else if (text == "shear") {
    out = ClosedCrackModel::shear;
  } else if (text == "shear_friction") {
    out = ClosedCrackModel::shear_friction;
  } else {
    return false;
  }
  return true;
}

const char *toString(ClosedCrackModel model) {
  switch (model) {
  case ClosedCrackModel::dormant:
    return "dormant";
  case ClosedCrackModel::shear:
    return "shear";
  case ClosedCrackModel::shear_friction:
    return "shear_friction";
  }
  return "unknown"; // only reached for a value cast from outside the enum
}

const char *toString(CrackState state) {
  switch (state) {
  case CrackState::dormant:
    return "dormant";
  case CrackState::subcritical:
    return "subcritical";
  case CrackState::critical:
    return "critical";
  }
  return "unknown";
}

double drawCrackHalfLength_m(const CrackParams &params, double diameter_m, gsl_rng *rng) {
  const double max_ratio = params.max_length_ratio_A;
  const double sd = params.length_ratio_sd_s;
  // An empty range [0, A] would make the rejection loop below endless.
  if (!(max_ratio > 0.0)) return 0.0;
  const double mean = 0.5 * max_ratio;
  // No scatter: every crack has the mean length, and the generator is untouched.
  if (!(sd > 0.0)) return 0.5 * mean * diameter_m;
  double alpha = 0.0;
  do {
    alpha = mean + gsl_ran_gaussian(rng, sd);
  } while (alpha < 0.0 || alpha > max_ratio);
  return 0.5 * alpha * diameter_m; // a = l / 2 = alpha d / 2
}

StressIntensity stressIntensity(const CrackParams &params, double normal_stress_Pa,
                                double shear_stress_Pa, double half_length_m) {
  const double scale = params.geometry_factor_beta * std::sqrt(std::numbers::pi * half_length_m);
  if (normal_stress_Pa > 0.0) return {scale * normal_stress_Pa, scale * shear_stress_Pa};

  // Closed crack: the faces touch, so there is no opening mode.
  switch (params.closed_crack) {
  case ClosedCrackModel::dormant:
    return {};
  case ClosedCrackModel::shear:
    return {0.0, scale * shear_stress_Pa};
  case ClosedCrackModel::shear_friction: {
    // Face friction only resists sliding; it never drives it backwards.
    const double drive = std::max(0.0, std::abs(shear_stress_Pa) -
                                           params.face_friction * std::abs(normal_stress_Pa));
    return {0.0, scale * std::copysign(drive, shear_stress_Pa)};
  }
  }
  return {};
}

MtsResult maximumTangentialStress(StressIntensity k) {
  // The MTS criterion assumes an open crack. A negative K_I (faces pressed
  // together) is not physical here, so treat it as zero rather than let it
  // pick the minimising root.
  const double k1 = std::max(0.0, k.mode_I);
  const double k2 = k.mode_II;
  if (k1 == 0.0 && k2 == 0.0) return {};

  // Maximising root of Eq. 9, K_I sin(t) + K_II (3 cos(t) - 1) = 0, rewritten as
  // tan(t/2) = -2 K_II / (K_I + sqrt(K_I^2 + 8 K_II^2)): no cancellation as
  // K_II -> 0 and no division by K_II. hypot avoids overflow of the squares.
  const double root = std::hypot(k1, 2.0 * std::numbers::sqrt2 * k2);
  const double theta = -2.0 * std::atan(2.0 * k2 / (k1 + root));

  // Eq. 10.
  const double ke =
      0.5 * std::cos(0.5 * theta) * (k1 * (1.0 + std::cos(theta)) - 3.0 * k2 * std::sin(theta));
  return {theta, std::max(0.0, ke)}; // clamp guards against round-off only
}

CrackState classify(const CrackParams &params, double equivalent_Pa_sqrt_m) {
  if (equivalent_Pa_sqrt_m >= params.toughness_Pa_sqrt_m) return CrackState::critical;
  if (equivalent_Pa_sqrt_m >= params.threshold_Pa_sqrt_m) return CrackState::subcritical;
  return CrackState::dormant;
}

double charlesVelocity_m_per_s(const CrackParams &params, double equivalent_Pa_sqrt_m) {
  if (!(equivalent_Pa_sqrt_m > 0.0)) return 0.0;
  // Even K_e = 1e3 K_c with n = 25 is 1e75: no overflow in double.
  return params.charles_velocity_m_per_s *
         std::pow(equivalent_Pa_sqrt_m / params.toughness_Pa_sqrt_m, params.charles_exponent_n);
}

double lifetime_s(const CrackParams &params, double half_length_m, double equivalent_Pa_sqrt_m) {
  const double velocity = charlesVelocity_m_per_s(params, equivalent_Pa_sqrt_m);
  if (velocity == 0.0) return kInfinity; // includes underflow of a tiny K_e / K_c
  return 2.0 / (params.charles_exponent_n - 2.0) * half_length_m / velocity;
}

double timeToCritical_s(const CrackParams &params, double half_length_m,
                        double equivalent_Pa_sqrt_m) {
  if (equivalent_Pa_sqrt_m >= params.toughness_Pa_sqrt_m) return 0.0;
  // A crack below K_0 does not grow (see grownHalfLength_m), so it never gets
  // to K_c; K_e = 0 falls in here as well.
  if (!(equivalent_Pa_sqrt_m > 0.0) || equivalent_Pa_sqrt_m < params.threshold_Pa_sqrt_m)
    return kInfinity;
  const double n = params.charles_exponent_n;
  const double ratio = equivalent_Pa_sqrt_m / params.toughness_Pa_sqrt_m;
  // 1 - ratio^(n-2) via expm1: accurate for K_e just below K_c.
  const double fraction = -std::expm1((n - 2.0) * std::log(ratio));
  return lifetime_s(params, half_length_m, equivalent_Pa_sqrt_m) * fraction;
}

double grownHalfLength_m(const CrackParams &params, double half_length_m,
                         double equivalent_Pa_sqrt_m, double jump_s) {
  if (equivalent_Pa_sqrt_m < params.threshold_Pa_sqrt_m) return half_length_m; // no corrosion
  if (!(jump_s > 0.0)) return half_length_m;
  const double life = lifetime_s(params, half_length_m, equivalent_Pa_sqrt_m);
  if (std::isinf(life)) return half_length_m;
  if (jump_s >= life) return kInfinity; // the crack has run through (Eq. 2's limit)
  // (1 - dt/t)^(-2/(n-2)) through log1p: short jumps keep their small growth.
  const double exponent = -2.0 / (params.charles_exponent_n - 2.0);
  return half_length_m * std::exp(exponent * std::log1p(-jump_s / life));
}

} // namespace rc
