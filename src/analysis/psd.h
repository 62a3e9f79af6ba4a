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

/// Standard sieve apertures, m: the ISO 565 principal series R 20/3 from
/// 0.063 mm to 125 mm (0.063, 0.09, 0.125, ... 4, 5.6, 8, 11.2, 16, 22.4, 31.5, 45, 63, 90, 125
/// mm).
const std::vector<double> &standardSieves_m();

/// Characteristic sizes of a grading by mass and its coefficients.
struct GradingMeasures {
  double d10_m = 0.0, d30_m = 0.0, d50_m = 0.0, d60_m = 0.0;
  double uniformity = 0.0; ///< Cu = D60 / D10; 1 for one size, > 4-6 well graded
  double curvature = 0.0;  ///< Cc = D30^2 / (D10 D60); 1-3 well graded
};
GradingMeasures gradingMeasures(const std::vector<SizedPiece> &pieces);

/// Hardin's (1985) breakage potential B_p: the mass-weighted mean of
/// log10(d / 0.074 mm) over pieces larger than 0.074 mm (the area between the
/// grading curve and the No. 200 sieve on a log10 size axis, in decades).
double hardinBreakagePotential(const std::vector<SizedPiece> &pieces);
constexpr double kHardinCutoff_m = 0.074e-3;

/// Hardin's relative breakage B_r = (B_p before - B_p after) / B_p before:
/// 0 for no breakage, 1 if everything went below 0.074 mm.
double hardinRelativeBreakage(const std::vector<SizedPiece> &before,
                              const std::vector<SizedPiece> &after);

/// Marsal's (1967) breakage index B_g, percent: the sum of the positive
/// differences of the percentages retained on each sieve, before minus after.
double marsalBreakage(const std::vector<SizedPiece> &before, const std::vector<SizedPiece> &after,
                      const std::vector<double> &sieves_m);

/// Equivalent-circle diameter of an area: sqrt(4 A / pi), the 2D size measure used here.
double equivalentDiameter_m(double area_m2);

} // namespace rc
