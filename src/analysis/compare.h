// Metrics that compare our results with reference results (published or a
// user's own): distances between particle-size distributions, the RMS
// difference of creep curves over log time, and the power-law fit of the
// compressibility index lambda_t against stress (paper Eq. 15). Pure numerics
// on SI values; bad input throws std::invalid_argument.
#pragma once

#include <vector>

namespace rc {

/// A percent-passing curve by mass. Between its points it is linear in
/// log(size); below the first point 0 %, above the last 100 % (so a curve that
/// does not start at 0 % or end at 100 % has a jump there).
struct PsdCurve {
  std::vector<double> size_m;          ///< sieve sizes, > 0, strictly increasing
  std::vector<double> percent_passing; ///< 0-100 at each size
};

/// Percent passing of the curve at a size (m, > 0); at the first and last
/// point the point's own value.
double percentPassingAt(const PsdCurve &curve, double size_m);

/// Distances between two PSD curves; both exact for piecewise-linear curves.
struct PsdDistance {
  /// Kolmogorov-Smirnov distance: max over all sizes of |P1 - P2| / 100, 0-1.
  /// Includes the jumps at a curve's first and last point (left and right limits).
  double ks = 0.0;
  /// Area between the curves: integral of |P1 - P2| / 100 d(log10 size), in
  /// decades of size (a shift of one decade of a whole curve gives 1).
  double area_decades = 0.0;
};

/// Throws std::invalid_argument for an empty curve, sizes not > 0 and
/// increasing, lengths that differ or non-finite values.
PsdDistance psdDistance(const PsdCurve &a, const PsdCurve &b);

/// A creep curve: creep strain (strain since the start of creep, dimensionless)
/// at times (s, >= 0, non-decreasing).
struct CreepCurve {
  std::vector<double> time_s;
  std::vector<double> creep_strain;
};

/// RMS difference of two creep curves over log time.
struct CreepRms {
  bool defined = false; ///< false when the time ranges do not overlap at t > 0
  double rms = 0.0;     ///< sqrt(mean (ours - reference)^2), strain
  double t_min_s = 0.0; ///< overlap of the two time ranges
  double t_max_s = 0.0;
  int points = 0; ///< evaluation points used
};

/// Ours is a step curve from our events (each value holds until the next row;
/// time 0 rows allowed, several rows at one time: the last counts). The
/// reference is linear in ln t between its points at t > 0 (points at t = 0
/// are not used). Both are evaluated at `points` times uniformly spaced in
/// ln t over the overlap [max(ours first, reference first t > 0), min(ours
/// last, reference last)], both ends included. Throws std::invalid_argument
/// for empty curves, decreasing times or points < 2.
CreepRms creepRmsDifference(const CreepCurve &ours_steps, const CreepCurve &reference,
                            int points = 200);

/// lambda_t = a (sigma / 1 MPa)^b (Eq. 15): least squares of ln lambda_t on
/// ln(sigma / MPa); R^2 is that of the log-log regression.
struct PowerLawFit {
  double a = 0.0; ///< lambda_t at 1 MPa
  double b = 0.0; ///< exponent, dimensionless
  double r_squared = 0.0;
  int count = 0;
};

/// Stresses in Pa (> 0), lambda_t > 0, at least 2 distinct stresses. Throws
/// std::invalid_argument otherwise.
PowerLawFit fitPowerLaw(const std::vector<double> &stress_Pa, const std::vector<double> &lambda_t);

/// a (sigma / 1 MPa)^b.
double powerLawAt(double a, double b, double stress_Pa);

} // namespace rc
