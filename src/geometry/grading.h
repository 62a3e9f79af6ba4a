// Grading curves (percent passing by mass against sieve size) and drawing a
// set of particle diameters that fills a solid area with that grading.
#pragma once

#include <gsl/gsl_rng.h>

#include <functional>
#include <string>
#include <vector>

namespace rc {

/// Percent passing by mass against sieve size; sizes increasing, passing
/// non-decreasing from 0 to 100.
struct Grading {
  std::vector<double> size_m;
  std::vector<double> percent_passing;
};

/// Reads a CSV with header "size_m,percent_passing" ('#' lines are comments).
/// Throws ScenarioError naming the file, the line and what was expected.
Grading readGradingCsv(const std::string &path);

/// d_max: the smallest sieve that everything passes (m); 0 if none does.
double gradingMaxSize_m(const Grading &grading);

/// One particle to place: its shape name and diameter D.
struct GradedParticle {
  std::string shape;
  double diameter_m = 0.0;
};

/// Draws particles until their solid area reaches target_area_m2, each sieve
/// interval receiving its share of the area (the grading is by mass, and mass
/// is area in 2D); diameters log-uniform within an interval, shapes uniform
/// over `shapes`. area_of(shape, D) gives a particle's area, m^2.
std::vector<GradedParticle> drawGradedParticles(
    const Grading &grading, double target_area_m2, const std::vector<std::string> &shapes,
    const std::function<double(const std::string &, double)> &area_of, gsl_rng *rng);

} // namespace rc
