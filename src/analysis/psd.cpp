#include "analysis/psd.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace rc {

std::vector<double> percentPassing(const std::vector<SizedPiece> &pieces,
                                   const std::vector<double> &sieves_m) {
  double total = 0.0;
  for (const SizedPiece &p : pieces) total += p.mass;
  std::vector<double> passing;
  for (double sieve : sieves_m) {
    double through = 0.0;
    for (const SizedPiece &p : pieces)
      if (p.size_m <= sieve) through += p.mass;
    passing.push_back(total > 0.0 ? 100.0 * through / total : 0.0);
  }
  return passing;
}

double sizeAtPercentPassing(std::vector<SizedPiece> pieces, double percent) {
  if (pieces.empty()) return 0.0;
  std::sort(pieces.begin(), pieces.end(),
            [](const auto &a, const auto &b) { return a.size_m < b.size_m; });
  double total = 0.0;
  for (const SizedPiece &p : pieces) total += p.mass;
  double below = 0.0, previous_size = pieces.front().size_m, previous_percent = 0.0;
  for (const SizedPiece &p : pieces) {
    below += p.mass;
    const double at = 100.0 * below / total;
    if (at >= percent) {
      if (at == previous_percent) return p.size_m;
      const double f = (percent - previous_percent) / (at - previous_percent);
      return std::exp(std::log(previous_size) + f * (std::log(p.size_m) - std::log(previous_size)));
    }
    previous_size = p.size_m;
    previous_percent = at;
  }
  return pieces.back().size_m;
}

const std::vector<double> &standardSieves_m() {
  static const std::vector<double> sieves = [] {
    std::vector<double> mm = {0.063, 0.09, 0.125, 0.18, 0.25, 0.355, 0.5,  0.71, 1.0, 1.4, 2.0, 2.8,
                              4.0,   5.6,  8.0,   11.2, 16.,  22.4,  31.5, 45.,  63., 90., 125.};
    for (double &d : mm) d *= 1e-3;
    return mm;
  }();
  return sieves;
}

GradingMeasures gradingMeasures(const std::vector<SizedPiece> &pieces) {
  GradingMeasures g;
  g.d10_m = sizeAtPercentPassing(pieces, 10.0);
  g.d30_m = sizeAtPercentPassing(pieces, 30.0);
  g.d50_m = sizeAtPercentPassing(pieces, 50.0);
  g.d60_m = sizeAtPercentPassing(pieces, 60.0);
  if (g.d10_m > 0.0) {
    g.uniformity = g.d60_m / g.d10_m;
    g.curvature = g.d30_m * g.d30_m / (g.d10_m * g.d60_m);
  }
  return g;
}

double hardinBreakagePotential(const std::vector<SizedPiece> &pieces) {
  double total = 0.0, weighted = 0.0;
  for (const SizedPiece &p : pieces) {
    total += p.mass;
    if (p.size_m > kHardinCutoff_m) weighted += p.mass * std::log10(p.size_m / kHardinCutoff_m);
  }
  return total > 0.0 ? weighted / total : 0.0;
}

double hardinRelativeBreakage(const std::vector<SizedPiece> &before,
                              const std::vector<SizedPiece> &after) {
  const double potential = hardinBreakagePotential(before);
  return potential > 0.0 ? (potential - hardinBreakagePotential(after)) / potential : 0.0;
}

double marsalBreakage(const std::vector<SizedPiece> &before, const std::vector<SizedPiece> &after,
                      const std::vector<double> &sieves_m) {
  // Retained on sieve k: passing sieve k+1 but not sieve k (the top one keeps
  // everything above the coarsest sieve).
  auto retained = [&](const std::vector<SizedPiece> &pieces) {
    std::vector<double> passing = percentPassing(pieces, sieves_m);
    passing.push_back(100.0);
    std::vector<double> on(sieves_m.size());
    for (std::size_t k = 0; k < sieves_m.size(); ++k) on[k] = passing[k + 1] - passing[k];
    return on;
  };
  const std::vector<double> a = retained(before), b = retained(after);
  double index = 0.0;
  for (std::size_t k = 0; k < a.size(); ++k) index += std::max(0.0, a[k] - b[k]);
  return index;
}

double equivalentDiameter_m(double area_m2) {
  return std::sqrt(4.0 * area_m2 / std::numbers::pi);
}

} // namespace rc
