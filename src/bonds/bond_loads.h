// Bond loads of every fragment of a world: contact forces (per contact point,
// from whichever contact-force model the scene uses) plus gravity, passed to
// each fragment's elastic bond network. Networks are cached per fragment and
// rebuilt only for new fragments, i.e. when bonds break.
#pragma once

#include "bonds/bond_network.h"
#include "world/world.h"

#include <map>
#include <memory>
#include <vector>

namespace rc {

/// Bond forces of one fragment, in the order of its network's bonds.
struct FragmentBondForces {
  int fragment = 0;
  std::vector<int> bonds;
  std::vector<BondForce> forces;
  double energy_J = 0.0; ///< complementary energy of its bonds
};

class BondLoadSolver {
public:
  explicit BondLoadSolver(BondStiffness stiffness) : stiffness_(stiffness) {}

  /// Solves every alive fragment that has bonds under the given contact points
  /// (world frame), each force multiplied by force_factor, plus gravity times
  /// gravity_factor.
  std::vector<FragmentBondForces> solve(const World &world,
                                        const std::vector<ContactPoint> &contacts,
                                        double force_factor, double gravity_factor);

  /// The (cached) network of an alive fragment with bonds.
  const BondNetwork &network(const World &world, int fragment);

  /// Factorizations done so far (one per fragment topology).
  int factorizationCount() const { return factorizations_; }

private:
  BondStiffness stiffness_;
  std::map<int, std::unique_ptr<BondNetwork>> networks_; ///< by fragment id
  int factorizations_ = 0;
};

} // namespace rc
