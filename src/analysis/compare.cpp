// PSD distances, creep RMS over log time and the lambda_t power-law fit.
#include "analysis/compare.h"

#include "analysis/weibull.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace rc {

namespace {

void checkPsd(const PsdCurve &c, const char *which) {
  const std::string name = std::string("psdDistance: curve ") + which;
  if (c.size_m.empty()) throw std::invalid_argument(name + " is empty");
  if (c.size_m.size() != c.percent_passing.size())
    throw std::invalid_argument(name + ": " + std::to_string(c.size_m.size()) + " sizes but " +
                                std::to_string(c.percent_passing.size()) + " percentages");
  for (std::size_t i = 0; i < c.size_m.size(); ++i) {
    if (!std::isfinite(c.size_m[i]) || !(c.size_m[i] > 0.0))
      throw std::invalid_argument(name + ": sizes must be finite and > 0");
    if (i > 0 && !(c.size_m[i] > c.size_m[i - 1]))
      throw std::invalid_argument(name + ": sizes must be strictly increasing");
    if (!std::isfinite(c.percent_passing[i]))
      throw std::invalid_argument(name + ": non-finite percent passing");
  }
}

// A PSD curve in x = log10(size), with its one-sided limits at any x.
struct LogCurve {
  std::vector<double> x, p;

  explicit LogCurve(const PsdCurve &c) : p(c.percent_passing) {
    for (double s : c.size_m) x.push_back(std::log10(s));
  }
  // Linear interpolation for x inside [x.front(), x.back()].
  double inside(double at) const {
    const auto it = std::upper_bound(x.begin(), x.end(), at);
    if (it == x.end()) return p.back();
    const std::size_t k = std::size_t(it - x.begin());
    if (k == 0) return p.front();
    const double t = (at - x[k - 1]) / (x[k] - x[k - 1]);
    return p[k - 1] + t * (p[k] - p[k - 1]);
  }
  double left(double at) const {
    if (at <= x.front()) return 0.0;
    if (at > x.back()) return 100.0;
    return inside(at);
  }
  double right(double at) const {
    if (at < x.front()) return 0.0;
    if (at >= x.back()) return 100.0;
    return inside(at);
  }
};

// Integral over [0, h] of |d(t)| with d linear from d0 to d1: exact, also when
// the sign changes inside (two triangles).
double absLinearIntegral(double d0, double d1, double h) {
  if ((d0 >= 0.0 && d1 >= 0.0) || (d0 <= 0.0 && d1 <= 0.0))
    return 0.5 * (std::abs(d0) + std::abs(d1)) * h;
  const double a0 = std::abs(d0), a1 = std::abs(d1);
  return 0.5 * (a0 * a0 + a1 * a1) / (a0 + a1) * h;
}

void checkCreep(const CreepCurve &c, const char *which) {
  const std::string name = std::string("creepRmsDifference: ") + which;
  if (c.time_s.empty()) throw std::invalid_argument(name + " curve is empty");
  if (c.time_s.size() != c.creep_strain.size())
    throw std::invalid_argument(name + ": " + std::to_string(c.time_s.size()) + " times but " +
                                std::to_string(c.creep_strain.size()) + " strains");
  for (std::size_t i = 0; i < c.time_s.size(); ++i) {
    if (!std::isfinite(c.time_s[i]) || c.time_s[i] < 0.0 || !std::isfinite(c.creep_strain[i]))
      throw std::invalid_argument(name + ": times must be finite and >= 0, strains finite");
    if (i > 0 && c.time_s[i] < c.time_s[i - 1])
      throw std::invalid_argument(name + ": times must not decrease");
  }
}

} // namespace

double percentPassingAt(const PsdCurve &curve, double size_m) {
  checkPsd(curve, "");
  const LogCurve c(curve);
  const double x = std::log10(size_m);
  if (x < c.x.front()) return 0.0;
  if (x > c.x.back()) return 100.0;
  return c.inside(x);
}

PsdDistance psdDistance(const PsdCurve &a, const PsdCurve &b) {
  checkPsd(a, "1");
  checkPsd(b, "2");
  const LogCurve ca(a), cb(b);
  std::vector<double> breaks = ca.x;
  breaks.insert(breaks.end(), cb.x.begin(), cb.x.end());
  std::sort(breaks.begin(), breaks.end());
  breaks.erase(std::unique(breaks.begin(), breaks.end()), breaks.end());

  // Between breakpoints both curves are linear, so |P1 - P2| peaks at an end
  // of a segment: the one-sided limits at the breakpoints cover every sup.
  // Outside the breakpoints both are 0 or both 100.
  PsdDistance out;
  double ks = 0.0, area = 0.0;
  for (std::size_t k = 0; k < breaks.size(); ++k) {
    const double x = breaks[k];
    ks = std::max(ks, std::abs(ca.left(x) - cb.left(x)));
    ks = std::max(ks, std::abs(ca.right(x) - cb.right(x)));
    if (k + 1 < breaks.size()) {
      const double x1 = breaks[k + 1];
      area += absLinearIntegral(ca.right(x) - cb.right(x), ca.left(x1) - cb.left(x1), x1 - x);
    }
  }
  out.ks = ks / 100.0;
  out.area_decades = area / 100.0;
  return out;
}

CreepRms creepRmsDifference(const CreepCurve &ours_steps, const CreepCurve &reference, int points) {
  checkCreep(ours_steps, "ours");
  checkCreep(reference, "reference");
  if (points < 2)
    throw std::invalid_argument("creepRmsDifference: points must be >= 2, got " +
                                std::to_string(points));
  // The reference in ln t: only its points at t > 0.
  std::vector<double> ref_ln_t, ref_strain;
  for (std::size_t i = 0; i < reference.time_s.size(); ++i)
    if (reference.time_s[i] > 0.0) {
      if (!ref_ln_t.empty() && std::log(reference.time_s[i]) == ref_ln_t.back()) {
        ref_strain.back() = reference.creep_strain[i];
        continue;
      }
      ref_ln_t.push_back(std::log(reference.time_s[i]));
      ref_strain.push_back(reference.creep_strain[i]);
    }
  CreepRms out;
  if (ref_ln_t.empty()) return out;
  const double lo = std::max(ours_steps.time_s.front(), std::exp(ref_ln_t.front()));
  const double hi = std::min(ours_steps.time_s.back(), std::exp(ref_ln_t.back()));
  if (!(lo > 0.0) || !(hi >= lo)) return out;
  out.defined = true;
  out.t_min_s = lo;
  out.t_max_s = hi;
  const int n = hi > lo ? points : 1;
  out.points = n;

  auto oursAt = [&](double t) {
    const auto it = std::upper_bound(ours_steps.time_s.begin(), ours_steps.time_s.end(), t);
    // t >= the first time, so at least one row is at or before t.
    return ours_steps.creep_strain[std::size_t(it - ours_steps.time_s.begin()) - 1];
  };
  auto referenceAt = [&](double ln_t) {
    if (ln_t <= ref_ln_t.front()) return ref_strain.front();
    if (ln_t >= ref_ln_t.back()) return ref_strain.back();
    const std::size_t k =
        std::size_t(std::upper_bound(ref_ln_t.begin(), ref_ln_t.end(), ln_t) - ref_ln_t.begin());
    const double u = (ln_t - ref_ln_t[k - 1]) / (ref_ln_t[k] - ref_ln_t[k - 1]);
    return ref_strain[k - 1] + u * (ref_strain[k] - ref_strain[k - 1]);
  };

  const double ln_lo = std::log(lo), ln_hi = std::log(hi);
  double sum = 0.0;
  for (int i = 0; i < n; ++i) {
    // The ends exactly, so a row at the last time is not lost to rounding.
    const double ln_t = n == 1 ? ln_lo : ln_lo + (ln_hi - ln_lo) * double(i) / double(n - 1);
    const double t = i == 0 ? lo : (i == n - 1 ? hi : std::exp(ln_t));
    const double d = oursAt(t) - referenceAt(ln_t);
    sum += d * d;
  }
  out.rms = std::sqrt(sum / double(n));
  return out;
}

PowerLawFit fitPowerLaw(const std::vector<double> &stress_Pa, const std::vector<double> &lambda_t) {
  if (stress_Pa.size() != lambda_t.size())
    throw std::invalid_argument("fitPowerLaw: " + std::to_string(stress_Pa.size()) +
                                " stresses but " + std::to_string(lambda_t.size()) + " values");
  std::vector<double> x, y;
  for (std::size_t i = 0; i < stress_Pa.size(); ++i) {
    if (!std::isfinite(stress_Pa[i]) || !(stress_Pa[i] > 0.0) || !std::isfinite(lambda_t[i]) ||
        !(lambda_t[i] > 0.0))
      throw std::invalid_argument("fitPowerLaw: stresses and lambda_t must be finite and > 0");
    x.push_back(std::log(stress_Pa[i] / 1e6));
    y.push_back(std::log(lambda_t[i]));
  }
  if (x.size() < 2 || std::all_of(x.begin(), x.end(), [&](double v) { return v == x.front(); }))
    throw std::invalid_argument("fitPowerLaw: need at least 2 distinct stresses");
  const LineFit line = fitLine(x, y);
  PowerLawFit fit;
  fit.a = std::exp(line.intercept);
  fit.b = line.slope;
  fit.r_squared = line.r_squared;
  fit.count = line.count;
  return fit;
}

double powerLawAt(double a, double b, double stress_Pa) {
  return a * std::pow(stress_Pa / 1e6, b);
}

} // namespace rc
