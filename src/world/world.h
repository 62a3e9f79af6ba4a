// The Box2D world of a scene: one compound body per fragment (one fixture per
// cell), boundaries (platens, walls) as boxes, and the contact forces Box2D
// settled on. SI at this interface; the scale layer converts to Box2D's mm.
#pragma once

#include "fracture/particle.h"
#include "fracture/split.h"
#include "units/scale.h"

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <tuple>
#include <vector>

class b2World;
class b2Body;
class b2Contact;
struct b2ManifoldPoint;
class b2Fixture;
class b2Shape;
class b2CircleShape;
class b2PolygonShape;

namespace rc {

/// Numerical set-up of the world. Numerical time is not creep time: only a
/// dt^2 matters for the quasi-static states we read.
struct WorldDef {
  Scale scale;
  Vec2 gravity_m_per_s2 = Vec2::Zero(); ///< 0 for crushing; -9.81 y for packings
  double density_kg_per_m3 = 2640.0;    ///< solid density (specific gravity 2.64)
  double friction = 0.7;                ///< fragment-fragment Coulomb coefficient
  double time_step_s = 1.0 / 60.0;      ///< numerical step
  int velocity_iterations = 20;
  int position_iterations = 8;
  double linear_damping_per_s = 5.0; ///< numerical damping toward rest
  double angular_damping_per_s = 5.0;
};

/// What a contact point touches on one side.
struct BodyRef {
  int fragment = -1; ///< fragment id, or -1 for a boundary
  int cell = -1;     ///< particle cell of that fragment
  int boundary = -1; ///< boundary id, or -1 for a fragment
};

/// One contact point of the last step. The force on side b is
/// normal_force_N * normal + tangent_force_N * tangent, tangent = (n_y, -n_x);
/// side a gets the opposite. N per m thickness, world frame.
struct ContactPoint {
  BodyRef a, b;
  Vec2 point_m;
  Vec2 normal; ///< unit, from a to b
  double normal_force_N = 0.0;
  double tangent_force_N = 0.0;
  double friction = 0.0; ///< Coulomb coefficient of this pair (Box2D's mix)
  double separation_m =
      0.0; ///< gap between the true cell surfaces (not Box2D's skin); < 0: overlap
};

/// A fragment: a connected set of one particle's cells and the intact bonds between them.
struct Fragment {
  int particle = 0;
  std::vector<int> cells;
  std::vector<int> bonds;
  bool alive = true; ///< false once it was split into new fragments
  b2Body *body = nullptr;
};

enum class BoundaryMotion { fixed, force_controlled };

/// Box2D's own numbers of one body (its units, not SI): enough to make it again
/// bit for bit.
struct BodyState {
  float x = 0.0f, y = 0.0f;   ///< body origin
  float angle = 0.0f;         ///< rad
  float vx = 0.0f, vy = 0.0f; ///< centre-of-mass velocity
  float spin = 0.0f;          ///< angular velocity
  /// The pose the minimiser placed the body at, which x, y and angle round
  /// (equal to them where nothing placed it): a world made again from the
  /// state stands where this one stood to the last bit. A float's rounding,
  /// up to 8 nm at 200 mm, is kn times 8 nm = 5 N at a contact, near the
  /// 6 N tolerance of a 5 mm grain's balance at 1.14 MPa.
  double precise_x = 0.0, precise_y = 0.0, precise_angle = 0.0;
};

/// A boundary as it was made, and its motion now.
struct BoundaryState {
  Vec2 centre_m = Vec2::Zero(); ///< where it was made (the slide of a force-controlled one)
  Vec2 half_size_m = Vec2::Zero();
  BoundaryMotion motion = BoundaryMotion::fixed;
  double friction = 0.0;
  double mass_kg = 0.0; ///< as asked for when it was made
  double force_y_N = 0.0;
  BodyState body;
  float slide_impulse[2] = {0.0f, 0.0f}; ///< warm start of its prismatic joint (Box2D units)
};

/// The warm-start impulses of one manifold point: the two fixtures (lower id
/// first, see World::fixtureId) and Box2D's feature key in that order.
struct ImpulseRecord {
  std::int64_t fixture_a = 0, fixture_b = 0;
  std::uint32_t feature = 0;
  float normal = 0.0f, tangent = 0.0f;
};

/// Everything a World is, as plain data: what a checkpoint holds, and what
/// World::restore makes a world from.
struct WorldState {
  WorldDef def;
  std::vector<Particle> particles;
  std::vector<Fragment> fragments; ///< body pointers null
  std::vector<BodyState> bodies;   ///< per fragment (dead ones: zero)
  std::vector<BoundaryState> boundaries;
  std::vector<ImpulseRecord> impulses;   ///< every manifold point, sorted by key
  std::vector<ContactPoint> contacts;    ///< contacts() when the state was taken
  float inverse_time_step_before = 0.0f; ///< Box2D's 1/dt of the last step: scales warm starts
};

/// Soft contacts, the quasi-static solver's contact law (relax/quasi_static.h):
/// a linear spring on the overlap of the true cell surfaces and a tangential
/// spring on the relative sliding, capped by Coulomb friction, as PFC's
/// linear contact model. N/m per m thickness; paper 7e8 (creep).
struct SoftContactLaw {
  double normal_N_per_m = 7e8;
  double shear_N_per_m = 7e8;
};

/// How far each body moved since the soft loads were last computed: what
/// the tangential springs stretch by. SI, by fragment and boundary id.
struct BodyIncrements {
  std::vector<Vec2> fragment_m;     ///< centre of mass
  std::vector<double> fragment_rad; ///< rotation
  std::vector<double> boundary_y_m; ///< vertical, force-controlled boundaries
};

/// Net soft-contact force on every body. SI, by fragment and boundary id;
/// torque about the fragment's centre of mass, N m per m.
struct BodyLoads {
  std::vector<Vec2> fragment_N;
  std::vector<double> fragment_Nm;
  std::vector<double> fragment_carried_N; ///< sum of |contact force| on it
  std::vector<int> fragment_points;       ///< manifold points touching it
  std::vector<double> boundary_y_N;
  std::vector<int> boundary_points;
};

/// The bodies a local soft-contact pass moves, by fragment and boundary id.
struct MovingBodies {
  std::vector<char> fragment;
  std::vector<char> boundary;
};

/// Where softContactLoads takes the contact geometry from.
enum class ContactGeometry {
  collide, ///< Box2D's collision at the current poses: exact
  /// The last collide pass's points carried by the bodies' increments
  /// (overlap changed by the relative motion along the normal, the normal
  /// kept): a linearisation, exact to first order in the motion, at a tenth
  /// of the cost. No contact starts or ends. A collide pass if the last pass
  /// was not one with nothing in between.
  carry
};

/// Position and angle of a fragment (particle frame -> world frame).
struct Pose {
  Vec2 position_m;
  double angle_rad = 0.0;
  Vec2 toWorld(const Vec2 &particle_point) const;
  Vec2 rotateToWorld(const Vec2 &particle_vector) const;
  Vec2 rotateToParticle(const Vec2 &world_vector) const;
};

class World {
public:
  explicit World(const WorldDef &def);
  ~World();
  World(const World &) = delete;
  World &operator=(const World &) = delete;

  /// Adds a particle as one fragment at a pose; returns the particle id.
  int addParticle(Particle particle, const Pose &pose);
  /// Adds a rectangular boundary. A force-controlled one moves only along y
  /// (prismatic joint, fixed rotation) under the force set by setBoundaryForce.
  int addBoundary(const Vec2 &centre_m, const Vec2 &half_size_m, BoundaryMotion motion,
                  double friction, double mass_kg = 0.0);
  /// Vertical force on a force-controlled boundary, N per m; applied every step.
  void setBoundaryForce(int boundary, double force_y_N);

  /// Replaces a fragment by the given pieces (cells and bonds of it), each a new
  /// body with the parent's pose and velocity field. Returns the new ids.
  std::vector<int> splitFragment(int fragment, const std::vector<FragmentPiece> &pieces);

  /// Changes the numerical step and damping (e.g. after preparation).
  void setTimeStep(double time_step_s, double damping_per_s);
  /// Changes the gravity (preparation may deposit under boosted gravity).
  void setGravity(const Vec2 &gravity_m_per_s2);
  /// Changes the fragment-fragment friction of every fragment, present and future.
  void setFragmentFriction(double friction);

  void step();
  /// Contact points of the last step (only points Box2D solved), or of the
  /// last updateContacts.
  const std::vector<ContactPoint> &contacts() const { return contacts_; }
  /// Brings Box2D's contacts up to date with the current poses without moving
  /// anything (a split's new pieces get their contacts, manifolds are
  /// recomputed), and makes contacts() every touching point, with the
  /// impulses of the last step as forces (0 for new contacts).
  void updateContacts();
  /// Moves a fragment to a pose given by its centre of mass (the quasi-static
  /// solver moves bodies itself; nothing is stepped).
  void placeFragment(int fragment, const Vec2 &centre_m, double angle_rad);
  /// Moves a force-controlled boundary to a height (its centre).
  void placeBoundary(int boundary, double y_m);
  /// Sets a force-controlled boundary's vertical velocity, m/s (its motion
  /// then goes on under its force).
  void setBoundaryVelocity(int boundary, double velocity_y_m_per_s);
  /// Recomputes every manifold at the current poses and the soft-contact
  /// forces on it: the normal spring on the overlap, the tangential spring
  /// kept per manifold point (Box2D carries it over by feature id; a new point
  /// starts at 0) and stretched by the bodies' relative motion `moved` (none
  /// if null), capped at friction x normal. The forces are stored as the
  /// points' impulses over one step, so contacts() reports them, checkpoints
  /// keep them and World::restore gives them back. Sums them per body.
  ///
  /// With `moving`, only the manifolds of contacts that touch a moving body
  /// are recomputed, and forces are summed over the contacts of the moving
  /// bodies and of the bodies touching them: the loads of both are complete,
  /// every other body's are 0, and contacts() holds only those contacts. The
  /// cost then goes with the moving region, not the specimen; bodies not
  /// moving must not have moved since the last full pass.
  ///
  /// With keepDroppedPoints on, a collision pass over every contact also
  /// keeps the last pass's points that Box2D's manifolds dropped while they
  /// still overlap (see there).
  void softContactLoads(const SoftContactLaw &law, const BodyIncrements *moved, BodyLoads &loads,
                        const MovingBodies *moving = nullptr,
                        ContactGeometry geometry = ContactGeometry::collide);
  /// Box2D's clipping can drop a manifold point that still overlaps by
  /// micrometres and restore it a pass later, the bodies hardly moved: the
  /// contact force jumps, no balance exists there and the minimisation
  /// cycles (docs/numerics.md "The long relaxations"). While on, such a
  /// point is kept, carried with its bodies as between passes, until it
  /// opens, Box2D gives back its feature, or one of the pair's points lies
  /// within `reach_m` of it. Points are keyed from the next collision pass
  /// on; switching off forgets every kept point.
  void keepDroppedPoints(bool on, double reach_m = 0.0);
  /// From now on a collision pass of softContactLoads with `moved` recomputes
  /// the manifolds of a body's contacts only once it has travelled
  /// `travel_m` (centre plus rotation x reach) since they were last
  /// recomputed, or once its broadphase proxies moved (a new contact may have
  /// begun): such a body is due. A due body's contacts are read at the
  /// present poses; a contact between two bodies not due keeps the last
  /// pass's points, carried by the bodies' increments as between passes. A
  /// pass without `moved` recomputes and reads every manifold. 0 (the
  /// default): every manifold at every pass.
  void setRecollideTravel(double travel_m);
  /// Contact manifolds Box2D has recomputed in collision passes so far (a
  /// pass over every contact counts them all): what setRecollideTravel saves.
  long manifoldsRecomputed() const { return manifolds_recomputed_; }
  /// Largest distance from the centre of mass to the fragment's surface, m:
  /// the lever arm of its contact forces.
  double fragmentBoundingRadius_m(int fragment) const;
  /// After the quasi-static solver: every body at rest (so that a Box2D step
  /// starts from rest) and Box2D's broadphase brought up to the placed poses.
  void finishPlacing();
  /// Holds the marked fragments and boundaries in place (static bodies: they
  /// leave Box2D's island and cost nothing per step) and releases the others.
  /// Warm-start impulses of the contacts that Box2D recreates are kept, so a
  /// release does not restart the contact solve cold. Empty vectors: hold nothing.
  void hold(const std::vector<char> &held_fragment, const std::vector<char> &held_boundary);
  bool isHeld(int fragment) const;
  bool boundaryIsHeld(int boundary) const;

  /// The world as plain data. Nothing may be held.
  WorldState state() const;
  /// Replaces the whole world (Box2D's included) by one made from a state, in
  /// a canonical order: the alive fragments by id (cells in order), then the
  /// boundaries by id; contacts found at once and given the state's warm-start
  /// impulses, and Box2D's last 1/dt, so the next step warm-starts as it would
  /// have. Two worlds restored from equal states step identically, bit for
  /// bit. A restored world does not step exactly as the world the state came
  /// from: Box2D's contact order and broadphase tree depend on its history.
  void restore(const WorldState &state);
  /// Id of a fixture, stable across restores: fragment * 65536 + cell, or
  /// -(1 + boundary) for a boundary.
  static std::int64_t fixtureId(const b2Fixture *fixture);

  const std::vector<Fragment> &fragments() const { return fragments_; }
  std::vector<int> aliveFragments() const;
  const Particle &particle(int id) const { return particles_[id]; }
  Particle &particle(int id) { return particles_[id]; }
  int particleCount() const { return int(particles_.size()); }

  Pose fragmentPose(int fragment) const;
  Vec2 fragmentCentre_m(int fragment) const; ///< centre of mass, world frame
  /// The centre of mass (m) and angle where placeFragment last put the
  /// fragment, in double, while Box2D's float pose is their rounding (up to
  /// 8 nm off at 200 mm in mm units); else Box2D's. FIRE starts from it, so
  /// that its first move does not snap bodies to the rounding.
  Pose fragmentPlacement(int fragment) const;
  double fragmentMass_kg(int fragment) const; ///< per m thickness
  /// Polar moment of inertia about the centre of mass, kg m^2 per m thickness.
  double fragmentInertia_kg_m2(int fragment) const;
  /// Centre-of-mass velocity, m/s, and spin, rad/s (Box2D's: float precision).
  Vec2 fragmentVelocity_m_per_s(int fragment) const;
  double fragmentSpin_rad_per_s(int fragment) const;
  /// Sets them (an integrator of its own keeps them across events: a
  /// checkpoint holds them in the body state).
  void setFragmentVelocity(int fragment, const Vec2 &velocity_m_per_s, double spin_rad_per_s);
  int boundaryCount() const { return int(boundaries_.size()); }
  bool boundaryIsForceControlled(int boundary) const;
  double boundaryForceY_N(int boundary) const { return boundary_force_N_.at(boundary); }
  double boundaryMass_kg(int boundary) const;
  /// Largest displacement of any fragment in the last step over the given length.
  double maxStepMotionRatio(double reference_length_m) const;
  Vec2 boundaryPosition_m(int boundary) const;
  const WorldDef &def() const { return def_; }

private:
  void createBox2dWorld();
  b2Body *createFragmentBody(int fragment, const b2Vec2 &position, float angle);
  b2Body *createBoundaryBody(int boundary);
  /// The Box2D shape of one cell, built in the caller's storage.
  const b2Shape *cellShape(const ClusterGeometry &geometry, int cell, b2CircleShape &circle,
                           b2PolygonShape &polygon) const;
  /// A cell's Box2D shape and mass (world.cpp), built once per particle cell:
  /// its cells never change, and the world is made again at every event boundary.
  struct CellBox2d;
  const CellBox2d &cellBox2d(int particle, int cell);
  /// Mass, centre and inertia of every cell of the fragment (not only those with fixtures).
  void applyFragmentMass(int fragment, b2Body *body);
  void collideNow();
  /// Box2D's collision for the contacts of the bodies due a new manifold
  /// (setRecollideTravel); every body's pose is remembered at a full pass.
  void collideTravelled();
  void rememberCollidedPoses();
  /// softContactLoads over the region of `moving` (see there).
  void localSoftContacts(const MovingBodies &moving,
                         const std::function<void(b2Contact *)> &evaluate);
  /// Every manifold point's impulses into the map (by fixture ids and feature).
  void saveImpulses();
  /// The map's impulses into the manifold points it has.
  void loadImpulses();
  void readContactList();
  class ContactRecorder;

  WorldDef def_;
  std::unique_ptr<b2World> world_;
  std::unique_ptr<ContactRecorder> recorder_;
  std::vector<Particle> particles_;
  std::vector<std::vector<CellBox2d>> cell_box2d_; ///< by particle and cell; empty: not built
  std::vector<Fragment> fragments_;
  std::vector<b2Body *> boundaries_;
  std::vector<BoundaryState> boundary_defs_; ///< as made (motion and forces not kept up to date)
  std::vector<double> boundary_force_N_;
  std::vector<double> boundary_mass_kg_;
  b2Body *anchor_ = nullptr; ///< static body the force-controlled boundaries slide on
  std::vector<ContactPoint> contacts_;
  /// Box2D's manifold point of each of contacts_, while they are the last
  /// soft-contact pass's and nothing has touched Box2D's contacts since
  /// (ContactGeometry::carry); else empty.
  std::vector<b2ManifoldPoint *> soft_points_;
  /// Fixture ids and feature of each of soft_points_ (a kept point's own).
  struct PointKey {
    std::int64_t fixture_a = 0, fixture_b = 0;
    std::uint32_t feature = 0;
    /// The manifold's reference face: its type and normal (reference frame).
    int reference_type = 0;
    float reference_x = 0.0f, reference_y = 0.0f;
  };
  std::vector<PointKey> point_keys_;
  bool keep_dropped_ = false;
  double keep_reach_m_ = 0.0;
  /// Where load() stores a kept point's forces (it has no Box2D manifold point).
  std::vector<b2ManifoldPoint> kept_impulses_;
  /// softContactLoads' buffers for keeping points (their capacity kept).
  std::vector<ContactPoint> last_points_;
  std::vector<PointKey> last_keys_;
  /// A contact's points among the pass's (a contact's points are consecutive).
  struct PairPoints {
    std::int64_t fixture_a = 0, fixture_b = 0;
    std::size_t first = 0, end = 0;
    bool operator<(const PairPoints &other) const {
      return std::tie(fixture_a, fixture_b) < std::tie(other.fixture_a, other.fixture_b);
    }
  };
  std::vector<PairPoints> pair_points_, wanted_pairs_;
  /// The last pass's points that keeping looks at, and how many points of
  /// the last pass came from manifolds (the rest were kept ones).
  std::vector<std::size_t> checked_points_;
  std::size_t manifold_points_ = 0;
  /// The last pass's touching contacts in the order it read them, and where
  /// their points are among its points: a partial pass carries those whose
  /// bodies are not due.
  struct PassContact {
    const b2Contact *contact = nullptr;
    std::size_t first = 0;
  };
  std::vector<PassContact> pass_contacts_, last_pass_contacts_;
  std::vector<b2ManifoldPoint *> last_soft_points_;
  /// softContactLoads' fragment centres, m, and which are known (capacity kept).
  std::vector<Vec2> soft_centre_m_;
  std::vector<char> soft_centre_known_;
  /// setRecollideTravel's travel (Box2D units; 0: off) and, by fragment and
  /// boundary, the pose at which each body's manifolds were last recomputed.
  double recollide_travel_ = 0.0;
  long manifolds_recomputed_ = 0;
  struct CollidedPose {
    b2Vec2 position{0.0f, 0.0f};
    float angle = 0.0f;
    bool known = false;         ///< false: due (new, or not collided since a full pass)
    bool proxies_moved = false; ///< Box2D's broadphase moved it since
  };
  std::vector<CollidedPose> fragment_collided_, boundary_collided_;
  /// Bodies whose manifolds the last collideTravelled recomputed.
  std::vector<char> due_fragment_, due_boundary_;
  CollidedPose *collidedPose(const b2Body *body);
  /// Whether the last collideTravelled recomputed this body's manifolds.
  bool recollided(const BodyRef &ref) const;
  /// Warm-start impulses of contacts that hold() or restore() destroyed, by
  /// fixture ids (lower first) and feature.
  using ImpulseKey = std::tuple<std::int64_t, std::int64_t, std::uint32_t>;
  std::map<ImpulseKey, std::pair<float, float>> saved_impulses_;
  /// Poses that placeFragment / placeBoundary set, before Box2D rounded them to
  /// float (Box2D units): soft-contact overlaps are read from them, since a
  /// float position of 200 mm in mm units resolves 15 nm, about 1e-3 of a
  /// contact's overlap. Used while the body's float pose is what they rounded to.
  struct PrecisePose {
    bool known = false; ///< false: not placed since the world was made
    double x = 0.0, y = 0.0, angle = 0.0;
    double cos_angle = 1.0, sin_angle = 0.0; ///< computed once per placement
    b2Vec2 rounded{0.0f, 0.0f};
    float rounded_angle = 0.0f;
    /// Where Box2D's broadphase last saw the body, and how far its fixtures
    /// reach from the origin (Box2D units).
    b2Vec2 synced{0.0f, 0.0f};
    float synced_angle = 0.0f;
    double reach = 0.0;
  };
  /// By fragment and boundary id, contiguous: the minimiser places every
  /// body every iteration.
  std::vector<PrecisePose> precise_fragment_, precise_boundary_;
  PrecisePose &preciseSlot(const b2Body *body);
  /// The body's precise pose while its float pose is that pose's rounding, else null.
  const PrecisePose *currentPrecisePose(const b2Body *body) const;
  void setPrecisePose(b2Body *body, double x, double y, double angle);
  void setPrecisePose(b2Body *body, double x, double y, double angle, double cos_angle,
                      double sin_angle);
  /// A body's Box2D numbers and its precise pose; a body made at the
  /// recorded float pose given back its precise pose and its motion.
  BodyState bodyState(const b2Body *body) const;
  void placeAsRecorded(b2Body *body, const BodyState &state);
};

/// Net force that fragments exert on a boundary through the given contacts, N per m.
Vec2 boundaryContactForce_N(const std::vector<ContactPoint> &contacts, int boundary);

/// When a world counts as settled: every body moves less than
/// motion_tolerance * reference length per step, and `balanced` agrees.
struct SettleCriteria {
  double reference_length_m = 1e-3; ///< typically the cell radius
  double motion_tolerance = 1e-6;   ///< per step, relative to the reference length
  int min_steps = 30;
  int max_steps = 20000;
  int check_every = 10;
};

struct SettleReport {
  int steps = 0;
  bool converged = false;
  double motion_ratio = 0.0; ///< at the last check
};

/// Steps until the criteria hold (or max_steps). `balanced` adds a
/// scene-specific force-balance check on the last step's contacts. Any world
/// with step() and maxStepMotionRatio(length) settles this way.
template <class Steppable, class Balanced>
SettleReport settle(Steppable &world, const SettleCriteria &criteria, Balanced &&balanced) {
  SettleReport report;
  while (report.steps < criteria.max_steps) {
    world.step();
    ++report.steps;
    if (report.steps < criteria.min_steps || report.steps % criteria.check_every != 0) continue;
    report.motion_ratio = world.maxStepMotionRatio(criteria.reference_length_m);
    if (report.motion_ratio < criteria.motion_tolerance && balanced()) {
      report.converged = true;
      break;
    }
  }
  return report;
}

} // namespace rc
