#include "fracture/particle.h"

#include "crack/crack.h"

#include <gsl/gsl_rng.h>

namespace rc {

Particle makeParticle(ClusterGeometry geometry, const CrackParams &params, gsl_rng *rng) {
  Particle particle;
  const std::size_t bonds = geometry.bonds.size();
  particle.bond_intact.assign(bonds, 1);
  particle.crack_half_length_m.assign(bonds, 0.0);
  for (std::size_t b = 0; b < bonds; ++b) {
    // Draw the presence first, so p = 1 and p < 1 share the length stream layout.
    const bool cracked = gsl_rng_uniform(rng) < params.crack_probability;
    const double half_length = drawCrackHalfLength_m(params, geometry.diameter_m, rng);
    if (cracked) particle.crack_half_length_m[b] = half_length;
  }
  particle.geometry = std::move(geometry);
  return particle;
}

} // namespace rc
