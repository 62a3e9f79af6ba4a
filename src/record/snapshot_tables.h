// Per-snapshot tables: every fragment (fragments.csv) and every loaded crack
// (bonds.csv) of a run at one moment, in SI units, for analysis outside the
// program (and PSD recomputation by `rockcreep analyze`).
#pragma once

#include "crack/crack.h"
#include "fracture/breakage.h"
#include "fracture/fragment_sizes.h"
#include "world/world.h"

#include <string>
#include <vector>

namespace rc {

/// fragments.csv: fragment, particle, cells, area_m2, equivalent_diameter_m,
/// min_feret_m, sieve_size_m (the measure `sieve` picks), mass_kg_per_m,
/// centroid_x_m, centroid_y_m.
void writeFragmentsCsv(const std::vector<FragmentRecord> &records, SieveSize sieve,
                       const std::string &path);

/// Reads fragments.csv back. Throws ScenarioError naming the file and line.
std::vector<FragmentRecord> readFragmentsCsv(const std::string &path);

/// bonds.csv: one row per intact bond holding a crack, as last evaluated:
/// bond (index in its particle), particle, fragment, cell_a, cell_b, bond point
/// and unit normal (world frame), F_n and F_s (N per m, tension > 0),
/// sigma_n = F_n / 2r and tau = F_s / 2r (Pa, Eq. 6), crack half-length (m),
/// K_I, K_II (Pa m^0.5), theta_0 (deg, MTS kink angle), K_e / K_c, state
/// (dormant, subcritical, critical).
void writeBondsCsv(const World &world, const std::vector<CrackEvaluation> &cracks,
                   double toughness_Pa_sqrt_m, const std::string &path);

} // namespace rc
