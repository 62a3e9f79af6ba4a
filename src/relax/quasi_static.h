// Static equilibrium of a packing on soft contacts, by minimisation instead of
// damped dynamics.
//
// Box2D's rigid contacts never come to rest under load: its position
// correction holds part of the load and the packing creeps numerically, so
// every stopping rule of a Box2D settle picks a point of a noisy process
// (docs/numerics.md). Here the contacts are springs (PFC's linear
// model: the paper's kn and ks, Coulomb friction on the tangential spring),
// and the bodies are moved by FIRE (Bitzek et al., PRL 97, 170201, 2006;
// FIRE 2.0 of Guenole et al., Comput. Mater. Sci. 175, 109584, 2020) until
// every load-bearing body is balanced: a true static equilibrium, whose
// contact forces are the ones the bonds carry. The minimisation is global
// (every body moves) or local: only the bodies out of balance move, and the
// region grows by every resting body their motion unbalances
// (docs/numerics.md).
//
// Masses are numerical (only the equilibrium is read): each body gets the
// mass that gives it the same natural period on its contacts, so one time
// step suits them all. Box2D serves as the collision detector; nothing is stepped.
#pragma once

#include "world/world.h"

namespace rc {

/// Carried contact force / weight at or below which a body rattles: it may
/// fall into its cage without moving anything else, so balance checks skip it.
constexpr double kRattlerLoadRatio = 2.0;

/// The minimiser of the soft-contact equilibrium.
enum class QuasiStaticSolver {
  fire,  ///< FIRE 2.0 (below): one collision pass per collide_every iterations
  newton ///< damped Newton on the contact springs' stiffness (relax/newton_static.h)
};

struct QuasiStaticDef {
  SoftContactLaw law;
  QuasiStaticSolver solver = QuasiStaticSolver::fire;
  /// Balanced: the net force on every load-bearing body below this share of
  /// what it carries (sum of |contact force|, at least stress x its particle
  /// diameter), its moment below that times its bounding radius, and the
  /// platen's below this share of its load. Overlaps are read in double
  /// precision: from Box2D's float positions and clip points the floor was
  /// about 1e-3 (box2d_reading::preciseManifold).
  double force_tolerance = 1e-3;
  double stress_Pa = 1e6; ///< sets the force scale of lightly loaded bodies
  long max_iterations = 20000;
  /// FIRE: from this many iterations on, keep the points that Box2D's
  /// manifolds drop while they overlap (World::keepDroppedPoints; a point of
  /// the pair within twice carry_travel_m counts as given back): the jams
  /// such points make end (docs/numerics.md "The long relaxations"); the
  /// short relaxations, most of them, are not touched.
  long keep_dropped_after = 1000;
  int check_every = 10; ///< iterations between balance checks
  /// Most iterations per Box2D collision (1: every one); in between the
  /// contact points are carried by the bodies' increments
  /// (ContactGeometry::carry). Collided again sooner once a body may have
  /// travelled carry_travel_m (a new contact can then have begun), and
  /// before a balance found on carried geometry is accepted. Box2D's
  /// manifolds reach 20 um beyond the surfaces (sample.scale 1), so two
  /// bodies closing by twice the travel are still seen; 4 um halved the
  /// relaxation time against 1 um with the same ensemble statistics
  /// (docs/numerics.md "Travel between collision passes").
  int collide_every = 10;
  double carry_travel_m = 4e-6;
  /// FIRE: a collision pass recomputes the manifolds of a body's contacts
  /// only once it has travelled this far since they were last recomputed
  /// (World::setRecollideTravel); a contact between two bodies that have not
  /// is carried, as between passes (an iteration 3 % cheaper at 200 mm and
  /// 14 % at 400 mm). A balance is confirmed by a pass over every contact.
  /// 0: every manifold at every pass. 0.5 um: the 200 mm ensemble (12
  /// seeds) and the 400 mm one (4 seeds) within their scatter, 30 % less
  /// relaxation time per failure at 400 mm; 2 um lowered the 400 mm creep
  /// strain by a quarter (docs/numerics.md "Collision passes").
  double recollide_travel_m = 5e-7;
  /// Move only the bodies out of balance, and those their motion puts out of
  /// balance, instead of every body: the cost of a relaxation then goes with
  /// the region a change disturbs. Converged when a pass over every contact
  /// finds every body balanced, as the global minimisation is. At tolerance
  /// 1e-3 on the 200 mm specimen the region is most of it (docs/numerics.md).
  bool local = false;
  /// FIRE: every check_every iterations, also move every body by the servo
  /// platen's uniform strain increment, distributed with height (the
  /// displacement e (y - y0), y0 the specimen's base), e the Newton step of
  /// that one mode on the contact springs (its generalised force over its
  /// stiffness). A load-controlled platen makes a failure's settlement a
  /// near-uniform strain of the whole specimen, FIRE's slowest mode. Global only.
  bool affine = false;
  /// Newton: largest motion of a body per iteration (centre plus rotation x
  /// bounding radius), m. Box2D's manifolds reach 20 um beyond the surfaces.
  double max_step_m = 1e-5;
};

/// The servo platen of a scene: a force-controlled boundary that moves only vertically.
struct QuasiStaticPlaten {
  int boundary = -1;            ///< -1: none
  double applied_force_N = 0.0; ///< downward, N per m (its weight included)
};

struct QuasiStaticReport {
  long iterations = 0;
  bool converged = false;
  /// Largest residual at the end, as a share of its tolerance scale.
  double worst_residual = 0.0;
  int moved_fragments = 0;  ///< fragments that moved at all
  int region_fragments = 0; ///< fragments FIRE moved (local: the region it grew to)
  int full_passes = 0;      ///< local: passes over every contact that confirmed the balance
};

/// Moves the alive fragments and the platen to the soft-contact equilibrium
/// under gravity (real masses) and the platen load. Fixed boundaries are
/// ground. On return every body is at rest and World::contacts() holds the
/// soft-contact forces at the final poses.
QuasiStaticReport relaxQuasiStatic(World &world, const QuasiStaticDef &def,
                                   const QuasiStaticPlaten &platen);

} // namespace rc
