// Particle-size distributions by mass (2D: mass is area per unit thickness).
#pragma once

#include <vector>

namespace rc {

/// One piece of solid: its size measure and its mass (or area).
struct SizedPiece {
  double size_m = 0.0;
  double mass = 0.0;
};

/// Percent passing by mass at each sieve size: pieces with size <= sieve pass.
std::vector<double> percentPassing(const std::vector<SizedPiece> &pieces,
                                   const std::vector<double> &sieves_m);

/// Size at which the given percent passes (e.g. 50 for D50), interpolated
/// linearly in log size between the sorted pieces' sizes.
double sizeAtPercentPassing(std::vector<SizedPiece> pieces, double percent);

/// Equivalent-circle diameter of an area: sqrt(4 A / pi), the 2D size measure used here.
double equivalentDiameter_m(double area_m2);

} // namespace rc
