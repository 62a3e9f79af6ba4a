// Crack layer: virtual cracks on bonds, their stress intensity factors, the
// maximum tangential stress (MTS) criterion and Charles' law of subcritical
// growth. Pure functions of SI numbers; nothing here knows Box2D.
#pragma once

#include <cstdint>
#include <string_view>

// GSL declares gsl_rng as a typedef of an anonymous struct, which C++ cannot
// forward-declare; a `typedef struct gsl_rng gsl_rng;` here clashes with it.
#include <gsl/gsl_rng.h>

namespace rc {

/// How a crack whose bond is in compression (sigma_n < 0) is treated.
enum class ClosedCrackModel {
  dormant,        ///< the paper: K is computed only for bonds in tension
  shear,          ///< K_I = 0, K_II from the full shear stress
  shear_friction, ///< K_I = 0, K_II from |tau| - mu_face |sigma_n| (never below 0)
};

/// Parses "dormant", "shear", "shear_friction"; returns false on anything else.
bool parseClosedCrackModel(std::string_view text, ClosedCrackModel &out);
const char *toString(ClosedCrackModel model);

/// Material and crack parameters. Defaults: the paper's crushing tests (Sect. 4).
struct CrackParams {
  double max_length_ratio_A = 0.5;       ///< A: l_max = A d; paper 0.1-0.5
  double length_ratio_sd_s = 0.1;        ///< s: sd of alpha = l/d; paper 0.05-0.2
  double crack_probability = 1.0;        ///< chance that a bond holds a crack, 0-1
  double geometry_factor_beta = 1.0;     ///< beta of Eq. 7, 1 for short cracks
  double toughness_Pa_sqrt_m = 1.0e6;    ///< K_c; limestone 0.78-2.06e6
  double threshold_Pa_sqrt_m = 0.3e6;    ///< K_0, stress-corrosion limit; 0.3 K_c
  double charles_velocity_m_per_s = 0.1; ///< V0 of Eq. 1; paper 0.1
  double charles_exponent_n = 25.0;      ///< n of Eq. 1; paper 25 (must be > 2)
  ClosedCrackModel closed_crack = ClosedCrackModel::dormant;
  double face_friction = 0.7; ///< mu of closed crack faces (shear_friction)
  /// Creep only: the longest a growing crack gets, as l/d of its particle
  /// (0: no cap, the paper's model). A crack that would reach K_c only past
  /// it is arrested there and never fails.
  double max_grown_length_ratio = 0.0;
};

/// Draws the half-length a = alpha d / 2 of one virtual crack, with
/// alpha ~ Gaussian(mean 0.5 A, sd s) redrawn until it lies in [0, A] (Sect. 3.3).
/// diameter_m: particle diameter d. Uses gsl_ran_gaussian (portable across libcs).
double drawCrackHalfLength_m(const CrackParams &params, double diameter_m, gsl_rng *rng);

/// Stress intensity factors of one crack (Pa sqrt(m)). Signed: the sign of
/// K_II sets the side the crack kinks to.
struct StressIntensity {
  double mode_I = 0.0;
  double mode_II = 0.0;
};

/// Eq. 7 with the closed-crack model: sigma_n > 0 is tension, tau signed.
/// Returns {0, 0} for a dormant closed crack.
StressIntensity stressIntensity(const CrackParams &params, double normal_stress_Pa,
                                double shear_stress_Pa, double half_length_m);

/// MTS result: kink angle theta_0 (rad, from the crack plane; K_II > 0 gives
/// theta_0 < 0) and the equivalent stress intensity K_e (Pa sqrt(m), >= 0).
struct MtsResult {
  double kink_angle_rad = 0.0;
  double equivalent_Pa_sqrt_m = 0.0;
};

/// Erdogan-Sih criterion, Eqs. 9-10, for K_I >= 0. Pure mode I: theta_0 = 0,
/// K_e = K_I; pure mode II: theta_0 = -70.53 deg, K_e = 1.1547 |K_II|.
MtsResult maximumTangentialStress(StressIntensity k);

enum class CrackState : std::uint8_t { dormant, subcritical, critical };
const char *toString(CrackState state);

/// K_e < K_0 dormant; K_0 <= K_e < K_c subcritical; K_e >= K_c critical.
CrackState classify(const CrackParams &params, double equivalent_Pa_sqrt_m);

/// Charles' law, Eq. 1: V = V0 (K_e / K_c)^n, m/s.
double charlesVelocity_m_per_s(const CrackParams &params, double equivalent_Pa_sqrt_m);

/// Lifetime under constant load, Eq. 2: t = 2/(n-2) a / V(a), s. Infinite for V = 0.
double lifetime_s(const CrackParams &params, double half_length_m, double equivalent_Pa_sqrt_m);

/// Time for a subcritical crack under constant load to reach K_c:
/// t_life (1 - (K_e/K_c)^(n-2)), s. 0 if already critical, infinite if K_e = 0.
double timeToCritical_s(const CrackParams &params, double half_length_m,
                        double equivalent_Pa_sqrt_m);

/// Exact growth over a creep time jump dt at constant load (K_e grows as
/// sqrt(a)): a(dt) = a0 (1 - dt/t_life)^(-2/(n-2)). Returns a, m. Requires
/// dt < t_life; cracks below K_0 do not grow.
double grownHalfLength_m(const CrackParams &params, double half_length_m,
                         double equivalent_Pa_sqrt_m, double jump_s);

} // namespace rc
