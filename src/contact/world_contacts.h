// Contact-force models of a settled world: Box2D's raw forces, a per-pair
// minimum-norm redistribution, or the minimum-energy forces of its geometry
// (contact/min_energy.h).
#pragma once

#include "bonds/bond_loads.h"
#include "contact/min_energy.h"
#include "world/world.h"

#include <string_view>
#include <vector>

namespace rc {

/// Where the contact forces that load the bonds come from.
enum class BondLoadModel {
  box2d,      ///< Box2D's impulses / dt, as solved (may hold locked-in squeeze)
  pair_split, ///< per body pair: the minimum-norm forces with Box2D's net force and moment
  min_energy, ///< minimum complementary energy at Box2D's geometry (the default)
  soft        ///< the soft-contact forces of the quasi_static profile's equilibrium, as solved
};
bool parseBondLoadModel(std::string_view text, BondLoadModel &out);
const char *toString(BondLoadModel model);

/// Contact spring stiffnesses, N/m (per m thickness); paper 1.5e8 (crushing), 7e8 (creep).
struct ContactStiffness {
  double normal_N_per_m = 1.5e8;
  double shear_N_per_m = 1.5e8;
};

/// What no admissible contact forces balance, per body of a world, N per m
/// (min_energy.h body_residual_N): a body above a small tolerance must move.
struct WorldImbalance {
  std::vector<double> fragment_N; ///< by fragment id; 0 for dead and held fragments
  std::vector<double> boundary_N; ///< by boundary id; 0 for fixed and held ones
};

/// Elastic displacements of a world's bodies in the compatible field of the
/// minimum-energy forces (MinEnergyResult::body_displacement_m), from the
/// stress-free state at the settled geometry: what rigid Box2D bodies leave
/// out. m; zero for bodies that are ground (fixed, held) or have no contact.
/// Exact where every body can be balanced and no contact slides; a body no
/// forces balance (a rattler on one point) or a sliding mechanism makes it
/// arbitrary (strains of 1.5 on the 200 mm specimen), so the oedometer takes
/// the platen's elastic displacement from Clapeyron instead.
struct WorldDisplacement {
  std::vector<Vec2> fragment_m;     ///< by fragment id, centre displacement
  std::vector<double> boundary_y_m; ///< by boundary id, vertical (force-controlled ones: a platen
                                    ///< on 0.2 m of packing at 1 MPa, kn = 7e8 N/m: about -1e-3)
};

/// Replaces the forces of the contact points (same points) by the minimum-energy
/// forces: every alive fragment and every force-controlled boundary balanced
/// under gravity and the applied boundary forces; fixed boundaries are ground.
/// Force-controlled boundaries slide vertically: only their F_y row counts.
/// With fragment_compliance, each fragment's bond network adds its compliance
/// between its contact points (the Schur complement of its elastic solve), so
/// the forces are those of elastic fragments on contact springs. Held
/// fragments and boundaries (World::hold) are ground, like fixed boundaries.
/// `displacement`, if given, receives the bodies' elastic displacements (with
/// fragment_compliance they include the bond springs).
std::vector<ContactPoint> minEnergyContactForces(const World &world,
                                                 const std::vector<ContactPoint> &contacts,
                                                 const ContactStiffness &stiffness,
                                                 BondLoadSolver *fragment_compliance = nullptr,
                                                 MinEnergyResult *report = nullptr,
                                                 WorldImbalance *imbalance = nullptr,
                                                 WorldDisplacement *displacement = nullptr);

/// Per pair of bodies, the contact points' forces replaced by the minimum-norm
/// set with the same net force and moment (cuts locked-in squeeze between two
/// bodies, not squeeze loops through three or more; may leave tension).
std::vector<ContactPoint> pairSplitContactForces(const std::vector<ContactPoint> &contacts);

/// The contact forces of a model at the world's settled geometry.
std::vector<ContactPoint> contactForces(BondLoadModel model, const World &world,
                                        const std::vector<ContactPoint> &contacts,
                                        const ContactStiffness &stiffness,
                                        BondLoadSolver *fragment_compliance = nullptr,
                                        MinEnergyResult *report = nullptr);

/// Share of the contact force that is self-equilibrated (in the null space of
/// the bodies' equilibrium): sum |f - f_needed| / sum |f|, f_needed the
/// least-norm forces with the same net force and moment on every body.
double selfEquilibratedShare(const World &world, const std::vector<ContactPoint> &contacts);

} // namespace rc
