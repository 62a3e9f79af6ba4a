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

double equivalentDiameter_m(double area_m2) {
  return std::sqrt(4.0 * area_m2 / std::numbers::pi);
}

} // namespace rc
