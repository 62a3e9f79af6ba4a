// Weibull statistics of crushing strengths (paper Eqs. 3, 5, 13) and the
// log-log size regression. Pure numerics on SI values.
#pragma once

#include <vector>

namespace rc {

/// Least-squares Weibull fit of ln ln(1/Ps) = m ln sigma - m ln sigma0, with Ps
/// from the mean rank (Eq. 13): Ps_i = 1 - i/(N+1) for the i-th smallest strength.
struct WeibullFit {
  double modulus_m = 0.0;         ///< m, dimensionless; rock 2-10
  double characteristic_Pa = 0.0; ///< sigma_0, strength at Ps = 1/e
  double r_squared = 0.0;         ///< of the linear regression
  int count = 0;                  ///< N strengths used
};

/// Mean-rank survival probabilities of the sorted sample: element i (0-based)
/// of the ascending order gets 1 - (i+1)/(N+1).
std::vector<double> meanRankSurvival(int count);

/// Fits strengths (Pa, all > 0, N >= 3). Throws std::invalid_argument otherwise.
WeibullFit fitWeibull(std::vector<double> strengths_Pa);

/// Linear least squares y = intercept + slope x with R^2.
struct LineFit {
  double slope = 0.0;
  double intercept = 0.0;
  double r_squared = 0.0;
  int count = 0;
};
LineFit fitLine(const std::vector<double> &x, const std::vector<double> &y);

/// Size effect (Eq. 5): regression of ln sigma on ln d over all particles.
/// implied_m_3d = -3/slope (the paper's rule), implied_m_2d = -2/slope (area
/// weakest link in 2D). Self-similarity alone predicts slope -1/2.
struct SizeEffectFit {
  LineFit log_fit; ///< ln(sigma/Pa) against ln(d/m)
  double implied_m_3d = 0.0;
  double implied_m_2d = 0.0;
};
SizeEffectFit fitSizeEffect(const std::vector<double> &diameters_m,
                            const std::vector<double> &strengths_Pa);

} // namespace rc
