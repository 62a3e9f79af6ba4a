#include "creep/creep_clock.h"

#include <cmath>

namespace rc {

CreepJump nextCreepJump(const CrackParams &params, const std::vector<LoadedCrack> &cracks) {
  CreepJump jump;
  for (int i = 0; i < int(cracks.size()); ++i) {
    if (classify(params, cracks[i].equivalent_Pa_sqrt_m) != CrackState::subcritical) continue;
    const double t =
        timeToCritical_s(params, cracks[i].half_length_m, cracks[i].equivalent_Pa_sqrt_m);
    if (t < jump.jump_s) {
      jump.jump_s = t;
      jump.crack = i;
    }
  }
  return jump;
}

void growCracks(const CrackParams &params, std::vector<LoadedCrack> &cracks, double jump_s) {
  for (LoadedCrack &crack : cracks) {
    if (classify(params, crack.equivalent_Pa_sqrt_m) != CrackState::subcritical) continue;
    const double grown =
        grownHalfLength_m(params, crack.half_length_m, crack.equivalent_Pa_sqrt_m, jump_s);
    crack.equivalent_Pa_sqrt_m *= std::sqrt(grown / crack.half_length_m);
    crack.half_length_m = grown;
  }
}

} // namespace rc
