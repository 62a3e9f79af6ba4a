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

/// Largest sieve size a grading file may give, m: a larger one is taken for
/// a file in mm.
constexpr double kMaxGradingSize_m = 1.0;

/// Reads a CSV with header "size_m,percent_passing" ('#' lines are comments):
/// two columns, sizes increasing in (0, kMaxGradingSize_m], passing
/// non-decreasing from 0 (first row) to 100 % (last row). Throws
/// ScenarioError naming the file, the line and what was expected.
Grading readGradingCsv(const std::string &path);

/// d_max: the smallest sieve that everything passes (m); 0 if none does.
double gradingMaxSize_m(const Grading &grading);

/// Expected number of cells drawGradedParticles gives for target_area_m2: the
/// area of each sieve interval over the mean cell area there, a cell of a
/// particle of diameter D having the area cell_area_per_D2 D^2 (D
/// log-uniform in the interval: mean D^2 = (b^2 - a^2) / (2 ln(b/a))).
double expectedCellCount(const Grading &grading, double target_area_m2, double cell_area_per_D2);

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
