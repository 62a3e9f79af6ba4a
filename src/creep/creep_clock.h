// Event-driven creep time (paper Sect. 5.3, Fig. 13): between two failures the
// loads are constant, so every subcritical crack grows exactly and the next
// event is the smallest time to reach K_c. Pure crack-layer numerics: the
// caller owns geometry and loads.
#pragma once

#include "crack/crack.h"

#include <limits>
#include <vector>

namespace rc {

/// A crack under a constant load between two events.
struct LoadedCrack {
  double half_length_m = 0.0;
  double equivalent_Pa_sqrt_m = 0.0; ///< K_e at the current half-length
  /// Growth stops here (CrackParams::max_grown_length_ratio); a crack whose
  /// K_c lies beyond it never fails.
  double max_half_length_m = std::numeric_limits<double>::infinity();
};

/// The next creep event among the cracks.
struct CreepJump {
  int crack = -1; ///< index of the crack that fails first, -1 if none can
  double jump_s = std::numeric_limits<double>::infinity(); ///< time until it fails
};

/// Smallest time to K_c over the subcritical cracks (K_0 <= K_e < K_c) that
/// reach K_c within their max_half_length_m.
/// Critical cracks are the caller's to fail first; ties go to the lower index.
CreepJump nextCreepJump(const CrackParams &params, const std::vector<LoadedCrack> &cracks);

/// Grows every subcritical crack exactly over jump_s (must not exceed the
/// smallest time to K_c), updating half-lengths and K_e (K_e grows as sqrt(a)).
/// Dormant cracks stay as they are. reaching_critical (the jump's crack, when
/// jump_s is its whole time to K_c) ends exactly at K_c.
void growCracks(const CrackParams &params, std::vector<LoadedCrack> &cracks, double jump_s,
                int reaching_critical = -1);

} // namespace rc
