// A rockfill particle: its cluster geometry and the state of every bond
// (intact or broken, and the virtual crack it holds).
#pragma once

#include "crack/crack.h"
#include "geometry/cluster.h"

#include <vector>

namespace rc {

struct Particle {
  ClusterGeometry geometry;
  /// Half-length a of the virtual crack on each bond, m; 0 where a bond has no crack.
  std::vector<double> crack_half_length_m;
  /// Per bond: 1 while intact, 0 once broken.
  std::vector<char> bond_intact;
};

/// A particle with a virtual crack drawn for every bond: present with the
/// crack probability, half-length from drawCrackHalfLength_m.
Particle makeParticle(ClusterGeometry geometry, const CrackParams &params, gsl_rng *rng);

} // namespace rc
