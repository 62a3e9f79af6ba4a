// Weibull fit (paper Eqs. 3, 13), least-squares line and the log-log size
// regression (Eq. 5).
#include "analysis/weibull.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace rc {

namespace {

bool allFinite(const std::vector<double> &v) {
  return std::all_of(v.begin(), v.end(), [](double a) { return std::isfinite(a); });
}

// Strengths and diameters enter through a logarithm, so they must be finite and > 0.
void requirePositiveFinite(const std::vector<double> &v, const char *what) {
  for (double a : v) {
    if (!std::isfinite(a) || !(a > 0.0))
      throw std::invalid_argument(std::string(what) + ": values must be finite and > 0, got " +
                                  std::to_string(a));
  }
}

// Mean shifted by the first element: exact when all values are equal (so a
// constant series has exactly zero deviations) and less cancellation when the
// values sit far from zero, e.g. ln(sigma/Pa) ~ 15.
double shiftedMean(const std::vector<double> &v) {
  const double ref = v.front();
  double sum = 0.0;
  for (double a : v) sum += a - ref;
  return ref + sum / static_cast<double>(v.size());
}

} // namespace

std::vector<double> meanRankSurvival(int count) {
  if (count < 0)
    throw std::invalid_argument("meanRankSurvival: count must be >= 0, got " +
                                std::to_string(count));
  std::vector<double> ps(static_cast<std::size_t>(count));
  const double denom = static_cast<double>(count) + 1.0;
  // Eq. 13 with 1-based rank i+1; the smallest strength survives most often.
  for (int i = 0; i < count; ++i)
    ps[static_cast<std::size_t>(i)] = 1.0 - static_cast<double>(i + 1) / denom;
  return ps;
}

LineFit fitLine(const std::vector<double> &x, const std::vector<double> &y) {
  if (x.size() != y.size())
    throw std::invalid_argument("fitLine: x and y differ in size (" + std::to_string(x.size()) +
                                " vs " + std::to_string(y.size()) + ")");
  if (x.size() < 2)
    throw std::invalid_argument("fitLine: need at least 2 points, got " + std::to_string(x.size()));
  if (!allFinite(x) || !allFinite(y)) throw std::invalid_argument("fitLine: non-finite input");

  // Two-pass centred sums avoid the catastrophic cancellation of the
  // textbook sum(x^2) - n*xbar^2 form.
  const double xbar = shiftedMean(x);
  const double ybar = shiftedMean(y);
  double sxx = 0.0, sxy = 0.0, syy = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double dx = x[i] - xbar, dy = y[i] - ybar;
    sxx += dx * dx;
    sxy += dx * dy;
    syy += dy * dy;
  }
  if (!(sxx > 0.0)) throw std::invalid_argument("fitLine: x has zero variance");

  LineFit fit;
  fit.slope = sxy / sxx;
  fit.intercept = ybar - fit.slope * xbar;
  fit.count = static_cast<int>(x.size());

  // Residuals from the centred form; summing them directly stays >= 0, unlike
  // syy - slope*sxy which can go slightly negative for near-perfect fits.
  double ssres = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double r = (y[i] - ybar) - fit.slope * (x[i] - xbar);
    ssres += r * r;
  }
  if (syy > 0.0)
    fit.r_squared = 1.0 - ssres / syy;
  else
    fit.r_squared = ssres == 0.0 ? 1.0 : 0.0; // constant y: a flat line is perfect
  return fit;
}

WeibullFit fitWeibull(std::vector<double> strengths_Pa) {
  const std::size_t n = strengths_Pa.size();
  if (n < 3)
    throw std::invalid_argument("fitWeibull: need at least 3 strengths, got " + std::to_string(n));
  requirePositiveFinite(strengths_Pa, "fitWeibull");
  std::sort(strengths_Pa.begin(), strengths_Pa.end());
  if (strengths_Pa.front() == strengths_Pa.back())
    throw std::invalid_argument("fitWeibull: all strengths are equal; modulus undefined");

  const std::vector<double> ps = meanRankSurvival(static_cast<int>(n));
  std::vector<double> x(n), y(n);
  for (std::size_t i = 0; i < n; ++i) {
    x[i] = std::log(strengths_Pa[i]);
    // ln ln(1/Ps) written as ln(-ln Ps); log1p keeps precision for Ps near 1.
    y[i] = std::log(-std::log1p(ps[i] - 1.0));
  }
  const LineFit line = fitLine(x, y);

  WeibullFit fit;
  // Sorted x with strictly increasing y gives slope > 0, so the division is safe.
  fit.modulus_m = line.slope;
  fit.characteristic_Pa = std::exp(-line.intercept / line.slope);
  fit.r_squared = line.r_squared;
  fit.count = static_cast<int>(n);
  return fit;
}

SizeEffectFit fitSizeEffect(const std::vector<double> &diameters_m,
                            const std::vector<double> &strengths_Pa) {
  if (diameters_m.size() != strengths_Pa.size())
    throw std::invalid_argument("fitSizeEffect: diameters and strengths differ in size (" +
                                std::to_string(diameters_m.size()) + " vs " +
                                std::to_string(strengths_Pa.size()) + ")");
  requirePositiveFinite(diameters_m, "fitSizeEffect diameters");
  requirePositiveFinite(strengths_Pa, "fitSizeEffect strengths");

  std::vector<double> lnd(diameters_m.size()), lns(strengths_Pa.size());
  for (std::size_t i = 0; i < lnd.size(); ++i) {
    lnd[i] = std::log(diameters_m[i]);
    lns[i] = std::log(strengths_Pa[i]);
  }

  SizeEffectFit fit;
  fit.log_fit = fitLine(lnd, lns);
  const double slope = fit.log_fit.slope;
  // No size dependence means an infinitely narrow strength distribution.
  if (slope == 0.0) {
    fit.implied_m_3d = std::numeric_limits<double>::infinity();
    fit.implied_m_2d = std::numeric_limits<double>::infinity();
  } else {
    fit.implied_m_3d = -3.0 / slope;
    fit.implied_m_2d = -2.0 / slope;
  }
  return fit;
}

} // namespace rc
