// Bringing a packing back to rest after a change (loading, a split): the
// strategies a creep loop chooses from, behind one interface.
//
// The default profile, quasi_static, makes the contacts springs (the paper's
// kn, ks) and brings the packing to a true static equilibrium by minimisation
// (quasi_static.h); Box2D only deposits the specimen. Box2D's own settles
// rest polygon contacts 15 um apart, so they push every split's pieces apart,
// which soft contacts do not (docs/numerics.md). Its reference is the
// same with tolerance / 10 and a collision every iteration (referenceOf).
//
// The Box2D profiles keep fragments and contacts rigid: a state is an
// equilibrium when admissible contact forces exist, every body balanced
// under its loads with no tension and within the friction cone. The
// minimum-energy solve (contact/min_energy.h) answers that question at a
// geometry without moving anything, and names the bodies it cannot balance.
// box2d settles the whole specimen under the paper's criterion after every
// change; box2d_reference is it with tight tolerances. admissible skips the
// settle where a split leaves every load-bearing body balanced, and can first
// relax only the neighbourhood of the unbalanced bodies; Box2D still moves a
// skipped state by micrometres when it settles it, which changes the top 1 %
// bond loads by a few percent (docs/numerics.md). fast is the
// paper's criterion alone (the strain increment), tested twice as often.
//
// The paper profile is the paper's own procedure on the same soft contacts:
// explicit damped dynamics with real masses, a servo platen, and the stop by
// the relative strain test (damped_dynamics.h), which leaves a state short
// of equilibrium; it loads the specimen as the quasi-static profile does.
#pragma once

#include "contact/world_contacts.h"
#include "relax/damped_dynamics.h"
#include "relax/quasi_static.h"
#include "world/world.h"

#include <functional>
#include <limits>
#include <stdexcept>
#include <string_view>
#include <vector>

namespace rc {

enum class RelaxProfile {
  whole, ///< "box2d": Box2D settles the whole specimen after every change, the paper's criterion
  admissible,   ///< "admissible": no settle where admissible, else neighbourhoods or whole
  reference,    ///< "box2d_reference": as box2d with tight tolerances (the scene sets them)
  fast,         ///< "fast": the strain increment only, checked every check_every / 2 steps
  quasi_static, ///< "quasi_static" or "default": soft contacts in static equilibrium
                ///< (quasi_static.h)
  paper ///< "paper": soft contacts, damped dynamics stopped by the strain test (damped_dynamics.h)
};
/// A profile by name; "default" is quasi_static ("reference", its reference
/// settings, is for the scene to make with referenceOf).
bool parseRelaxProfile(std::string_view text, RelaxProfile &out);
const char *toString(RelaxProfile profile);
/// The profiles whose contacts are springs (quasi_static, paper): their
/// geometry holds the contact compression, and their forces are the springs'.
inline bool hasSoftContacts(RelaxProfile profile) {
  return profile == RelaxProfile::quasi_static || profile == RelaxProfile::paper;
}

/// The servo platen whose stress a scene holds, and how its strain is measured.
struct PlatenTarget {
  int boundary = -1;
  double applied_force_N = 0.0;    ///< downward load it must carry, N per m (typically stress W)
  double reference_height_m = 0.0; ///< strain reference; 0: the gap when a settle starts
  std::function<double()> gap_m;   ///< current specimen height
};

struct RelaxDef {
  RelaxProfile profile = RelaxProfile::whole;
  /// Global settle: the paper's criterion, strain increment over one check
  /// interval / accumulated strain, with the platen's force balance and the
  /// load-bearing bodies at rest.
  double strain_tolerance = 1e-3;
  double force_tolerance = 1e-3; ///< |platen contact force - applied| / applied
  /// The platen force tested: false, the last step's (the paper's criterion as
  /// the project has run it); true, its mean over the check interval (one
  /// step's impulses scatter by about 1 %). The mean gives smaller defects per
  /// failure but, on the small specimen, more breakage than the reference in
  /// the ensemble (docs/numerics.md), so it is the reference's, not the default's.
  bool average_platen_force = false;
  /// Largest displacement of a load-bearing body over one check interval
  /// (centre, plus rotation x half its particle's diameter) / reference
  /// length; 0: not checked. Off by default: on the 200 mm specimen's
  /// instantaneous cascade 1e-2 kept settles going to the step cap (docs/numerics.md).
  double motion_tolerance = 0.0;
  int check_every = 50;         ///< steps between checks
  int max_settle_steps = 20000; ///< cap per settle, with a warning
  /// A load-bearing body is balanced when what the contact forces cannot
  /// balance is below this share of the contact force it carries (sum of |f|,
  /// at least stress x its particle diameter).
  double imbalance_tolerance = 1e-5;
  /// Neighbourhood: fragments within this many particle diameters of an
  /// unbalanced body (surface to surface) relax with it.
  double neighbourhood_diameters = 1.0;
  /// Neighbourhood settles before a global one; 0: none (admissible or the
  /// whole specimen). Measured slower than the global settle (docs/numerics.md).
  int max_rounds = 0;
  /// More unbalanced fragments than this share (or the platen): settle whole.
  double max_unbalanced_share = 0.05;
  int region_check_every = 25;           ///< steps between the neighbourhood's checks
  double region_motion_tolerance = 1e-5; ///< per step, relative to the reference length
  double reference_length_m = 1e-3;      ///< typically the smallest cell radius
  /// Multiplies the solvers' lengths in metres (carry travel, Newton's step):
  /// 1, or a scaled copy's scale, so that the copy relaxes as its original.
  double length_scale = 1.0;
  double stress_Pa = 1e6;     ///< sets the imbalance scale
  ContactStiffness stiffness; ///< of the min-energy solve
  /// Where every fragment centre must stay (the box of the scene); outside,
  /// or a non-finite pose, or an overlap beyond max_overlap_ratio x the
  /// radius of the contact's smaller cell (at least the reference length),
  /// and the relaxation throws UnstableError.
  Vec2 container_min_m = Vec2::Constant(-1e300);
  Vec2 container_max_m = Vec2::Constant(1e300);
  double max_overlap_ratio = 0.5;
  /// Quasi-static profile: balance tolerance and iteration cap of the
  /// soft-contact equilibrium (QuasiStaticDef); its springs are `stiffness`.
  double quasi_static_tolerance = 1e-3;
  long quasi_static_max_iterations = 20000;
  /// Quasi-static profile: after a change, move only the region out of
  /// balance (QuasiStaticDef::local); loading and the reference are global.
  bool quasi_static_local = false;
  /// Quasi-static profile: iterations per collision pass (QuasiStaticDef::collide_every).
  int quasi_static_collide_every = 10;
  /// Quasi-static profile, FIRE: QuasiStaticDef::keep_dropped_after.
  long quasi_static_keep_dropped_after = 1000;
  /// Quasi-static profile: travel between collision passes, m (QuasiStaticDef::carry_travel_m).
  double quasi_static_carry_travel_m = 4e-6;
  /// Quasi-static profile, FIRE: QuasiStaticDef::recollide_travel_m (m).
  double quasi_static_recollide_travel_m = 5e-7;
  /// Quasi-static profile: the minimiser (QuasiStaticDef::solver); the reference's is FIRE.
  QuasiStaticSolver quasi_static_solver = QuasiStaticSolver::fire;
  /// Quasi-static profile, FIRE: the platen's uniform strain mode (QuasiStaticDef::affine).
  bool quasi_static_affine = false;
  /// Quasi-static profile: settleAll lets Box2D bring the packing near rest
  /// before the minimisation (large motions: a scene built with gaps). From
  /// a deposited specimen the minimisation loads it alone: 5 times faster on
  /// oedometer_small, the same ensemble (docs/numerics.md).
  bool settle_dynamics_first = true;
  /// Paper profile: the integrator's settings (its contact law, stress and
  /// reference height come from the relaxer).
  DampedDynamicsDef dynamics;
};

/// A relaxation that went numerically unstable: the message says what and where.
class UnstableError : public std::runtime_error {
public:
  using std::runtime_error::runtime_error;
};

/// The reference profile's criteria from the given ones: strain, force and
/// motion tolerances / 10 (motion 1e-3 where it is not checked), the platen
/// force averaged over the check interval, step cap x 5. A quasi-static
/// profile stays quasi-static with its balance tolerance / 10, global, with
/// a collision pass every iteration. The paper profile's reference is the
/// quasi-static one: the static equilibrium its stop falls short of.
RelaxDef referenceOf(RelaxDef def);

/// What one relaxation did.
struct RelaxReport {
  long steps = 0;      ///< Box2D steps
  long iterations = 0; ///< quasi-static iterations (each about one collision pass)
  bool converged = false;
  bool skipped = false; ///< admissible as it was: no step taken
  bool stopped = false; ///< settleAll's stop predicate ended it (not converged)
  bool global_fallback = false;
  int rounds = 0;           ///< neighbourhood settles
  int region_fragments = 0; ///< fragments in the largest neighbourhood
  /// How it ended: "balanced" (soft contacts in equilibrium), "strain" (the
  /// strain test of the paper or a Box2D settle), "cap" (the step or
  /// iteration cap), "skipped" (admissible as it was).
  const char *stop = "cap";
  /// Force imbalance left: the largest |net force| / what the body carries
  /// over the load-bearing bodies and the platen (soft-contact profiles), or
  /// the platen's |contact force - applied| / applied (Box2D profiles).
  double residual = std::numeric_limits<double>::quiet_NaN();
  /// Contact force on the platen, mean over the last check interval of a
  /// global settle, N per m (NaN where no global settle ran).
  double platen_force_N = std::numeric_limits<double>::quiet_NaN();
  /// Min-energy forces at the final geometry, for contacts() of the world,
  /// where the last check computed them over every body (else empty).
  std::vector<ContactPoint> forces;
};

class Relaxer {
public:
  Relaxer(World &world, const RelaxDef &def, PlatenTarget platen);

  /// A new load on the platen (loading to the creep stress).
  void setAppliedForce(double force_N) { platen_.applied_force_N = force_N; }
  void setReferenceHeight(double height_m) { platen_.reference_height_m = height_m; }

  /// The whole specimen under the paper's criterion (preparation, loading,
  /// and every event with the reference profile). `stop`, if given, is asked
  /// after every step; true ends the settle there (RelaxReport::stopped):
  /// preparation stops compaction at a target porosity with it.
  RelaxReport settleAll(const std::function<bool()> &stop = {});
  /// After a change (splits): the profile's strategy. The check finds what
  /// must move, so it needs no list of what changed.
  RelaxReport relaxAfterChange();

private:
  struct Check {
    std::vector<int> fragments; ///< unbalanced fragment ids
    bool platen = false;        ///< the platen is unbalanced
    std::vector<ContactPoint> forces;
  };
  /// Min-energy over the bodies not held, at the world's current contacts.
  Check unbalanced(bool keep_forces);
  /// Poses of the alive fragments, by id (empty poses if motion is not checked).
  std::vector<Pose> poses() const;
  /// Largest motion since the given poses of a body that carries more than a
  /// rattler, m.
  double loadBearingMotion_m(const std::vector<Pose> &since) const;
  void addNeighbourhood(const std::vector<int> &seeds, std::vector<char> &region) const;
  long settleRegion();
  RelaxReport globalFallback(RelaxReport report);
  /// The soft-contact equilibrium (quasi_static profile), at the def's
  /// tolerance, local or global; adds its iterations and platen force to `report`.
  QuasiStaticReport quasiStatic(RelaxReport &report, bool local);
  /// The paper profile's damped dynamics from the current state.
  void dampedDynamics(RelaxReport &report);
  /// |platen force - applied| / applied (NaN without a platen or a force).
  double platenResidual(double platen_force_N) const;
  /// Throws UnstableError if the world left the physical range.
  void checkStable() const;

  World &world_;
  RelaxDef def_;
  PlatenTarget platen_;
};

} // namespace rc
