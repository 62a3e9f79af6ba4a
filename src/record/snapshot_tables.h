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

/// One loaded crack on an intact bond at a snapshot.
struct BondRecord {
  int bond = 0; ///< index in its particle
  int particle = 0;
  int fragment = 0;
  int cell_a = 0, cell_b = 0;
  Vec2 point_m;              ///< bond point, world frame
  Vec2 normal;               ///< unit normal from cell_a to cell_b, world frame
  double normal_force_N = 0; ///< F_n per m thickness, tension > 0
  double shear_force_N = 0;  ///< F_s per m thickness
  CrackEvaluation crack;     ///< sigma_n, tau, half-length, K_I, K_II, theta_0, K_e, state
};

/// Records of the evaluated cracks at the world's current poses; forces
/// from the stresses of Eq. 6 (F = sigma 2r).
std::vector<BondRecord> bondRecords(const World &world, const std::vector<CrackEvaluation> &cracks);

/// bonds.csv: bond, particle, fragment, cell_a, cell_b, x_m, y_m, normal_x,
/// normal_y, F_n_N_per_m, F_s_N_per_m, sigma_n_Pa, tau_Pa, half_length_m,
/// K_I_Pa_sqrt_m, K_II_Pa_sqrt_m, theta0_deg (MTS kink angle), Ke_over_Kc,
/// state (dormant, subcritical, critical).
void writeBondsCsv(const std::vector<BondRecord> &bonds, double toughness_Pa_sqrt_m,
                   const std::string &path);

} // namespace rc
