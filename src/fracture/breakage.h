// Cracks of a world under its bond forces, and cutting a fragment along a
// failed crack: shared by every scenario that breaks particles.
#pragma once

#include "bonds/bond_loads.h"
#include "crack/crack.h"
#include "fracture/split.h"
#include "world/world.h"

#include <vector>

namespace rc {

/// One virtual crack under the current bond forces.
struct CrackEvaluation {
  int fragment = 0;
  int particle = 0;
  int bond = 0;
  double half_length_m = 0.0;
  double normal_stress_Pa = 0.0; ///< sigma_n = F_n / 2r, tension > 0
  double shear_stress_Pa = 0.0;  ///< tau = F_s / 2r
  StressIntensity k;
  MtsResult mts;
  bool closed = false; ///< bond in compression
  CrackState state = CrackState::dormant;
};

/// Every crack on an intact bond of the given fragments, with K from the bond
/// forces times force_factor (Eq. 6, 7, 9, 10).
std::vector<CrackEvaluation> evaluateCracks(const World &world,
                                            const std::vector<FragmentBondForces> &bond_forces,
                                            const CrackParams &params, double force_factor = 1.0);

/// What one cut did.
struct CrackCut {
  bool done = false; ///< false if the bond was already gone
  int parent_fragment = -1;
  int parent_cells = 0;
  Pose parent_pose; ///< of the parent, before the cut
  std::vector<int> new_fragments;
  SplitResult split;
  BreakagePattern pattern = BreakagePattern::global;
};

/// Cuts whichever fragment now holds the bond along the crack line through the
/// bond point at the kink angle (DESIGN.md, Split); marks the cut bonds broken.
CrackCut cutAlongCrack(World &world, int particle, int bond, double kink_angle_rad,
                       double local_fraction);

/// Cells of the largest fragment of a particle.
int largestFragmentCells(const World &world, int particle);

} // namespace rc
