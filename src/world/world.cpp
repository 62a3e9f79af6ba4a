#include "world/world.h"

#include "units/stop_request.h"
#include "world/box2d_reading.h"

#include <box2d/box2d.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <tuple>

namespace rc {

namespace {

// Body user data: fragment id + 1 in the low half, boundary id + 1 above it.
constexpr uintptr_t kBoundaryTag = uintptr_t(1) << 32;

BodyRef bodyRef(const b2Body *body) {
  BodyRef ref;
  const uintptr_t tag = const_cast<b2Body *>(body)->GetUserData().pointer;
  if (tag >= kBoundaryTag)
    ref.boundary = int(tag - kBoundaryTag) - 1;
  else
    ref.fragment = int(tag) - 1;
  return ref;
}

// A body's entry in per-fragment and per-boundary vectors, grown on demand;
// null for a body that is neither (the anchor).
template <class T>
T *bodySlot(std::vector<T> &by_fragment, std::vector<T> &by_boundary, const b2Body *body) {
  const BodyRef ref = bodyRef(body);
  std::vector<T> &slots = ref.fragment >= 0 ? by_fragment : by_boundary;
  const int index = ref.fragment >= 0 ? ref.fragment : ref.boundary;
  if (index < 0) return nullptr;
  if (slots.size() <= std::size_t(index)) slots.resize(std::size_t(index) + 1);
  return &slots[std::size_t(index)];
}
// The same entry without growing the vectors: null where there is none yet.
template <class T>
const T *bodySlot(const std::vector<T> &by_fragment, const std::vector<T> &by_boundary,
                  const b2Body *body) {
  const BodyRef ref = bodyRef(body);
  const std::vector<T> &slots = ref.fragment >= 0 ? by_fragment : by_boundary;
  const int index = ref.fragment >= 0 ? ref.fragment : ref.boundary;
  if (index < 0 || slots.size() <= std::size_t(index)) return nullptr;
  return &slots[std::size_t(index)];
}

BodyRef bodyRef(b2Fixture *fixture) {
  BodyRef ref = bodyRef(fixture->GetBody());
  if (ref.fragment >= 0) ref.cell = int(fixture->GetUserData().pointer) - 1;
  return ref;
}

// Box2D keeps two numbers a restored world needs out of reach: the world's
// last 1/dt (it scales every warm start of the next step; a new world has 0,
// so its first step would start cold) and a prismatic joint's accumulated
// impulse. Explicit instantiation may name private members (C++ [temp.explicit]),
// which gives a member pointer to each without touching Box2D.
template <class Tag, typename Tag::type Member> struct MemberAccess {
  friend typename Tag::type memberOf(Tag) { return Member; }
};
struct WorldInverseTimeStep {
  using type = float b2World::*;
  friend type memberOf(WorldInverseTimeStep);
};
template struct MemberAccess<WorldInverseTimeStep, &b2World::m_inv_dt0>;
struct PrismaticImpulse {
  using type = b2Vec2 b2PrismaticJoint::*;
  friend type memberOf(PrismaticImpulse);
};
template struct MemberAccess<PrismaticImpulse, &b2PrismaticJoint::m_impulse>;
// A body's pose without its fixtures' broadphase update (SetTransform does both).
struct BodyTransform {
  using type = b2Transform b2Body::*;
  friend type memberOf(BodyTransform);
};
template struct MemberAccess<BodyTransform, &b2Body::m_xf>;
struct BodySweep {
  using type = b2Sweep b2Body::*;
  friend type memberOf(BodySweep);
};
template struct MemberAccess<BodySweep, &b2Body::m_sweep>;
// Recomputing one contact's manifold, which Box2D does only for all at once.
struct ContactUpdate {
  using type = void (b2Contact::*)(b2ContactListener *);
  friend type memberOf(ContactUpdate);
};
template struct MemberAccess<ContactUpdate, &b2Contact::Update>;

// A placed body's fixtures need their broadphase proxies moved only once it has
// moved by a share of Box2D's AABB margin: before that, every pair it can touch
// is a contact already.
constexpr double kSyncShareOfMargin = 0.1;

b2PrismaticJoint *slideOf(b2Body *body) {
  for (b2JointEdge *edge = body->GetJointList(); edge; edge = edge->next)
    if (edge->joint->GetType() == e_prismaticJoint)
      return static_cast<b2PrismaticJoint *>(edge->joint);
  return nullptr;
}

} // namespace

Vec2 Pose::rotateToWorld(const Vec2 &v) const {
  const double c = std::cos(angle_rad), s = std::sin(angle_rad);
  return {c * v.x() - s * v.y(), s * v.x() + c * v.y()};
}
Vec2 Pose::rotateToParticle(const Vec2 &v) const {
  const double c = std::cos(angle_rad), s = std::sin(angle_rad);
  return {c * v.x() + s * v.y(), -s * v.x() + c * v.y()};
}
Vec2 Pose::toWorld(const Vec2 &p) const {
  return position_m + rotateToWorld(p);
}

// Collects the impulses Box2D solved in one step. Only impulse->count points
// are read: a stale second manifold point can linger otherwise (DESIGN.md).
class World::ContactRecorder : public b2ContactListener {
public:
  ContactRecorder(const Scale &scale, double time_step_s, std::vector<ContactPoint> &out)
      : scale_(scale), time_step_box2d_(time_step_s * scale.box2d_time_per_second), out_(out) {}
  void setTimeStep(double time_step_s) {
    time_step_box2d_ = time_step_s * scale_.box2d_time_per_second;
  }

  void PostSolve(b2Contact *contact, const b2ContactImpulse *impulse) override {
    b2WorldManifold manifold;
    contact->GetWorldManifold(&manifold);
    for (int i = 0; i < impulse->count; ++i)
      out_.push_back(
          box2d_reading::contactPoint(contact, manifold, i, impulse->normalImpulses[i],
                                      impulse->tangentImpulses[i], bodyRef(contact->GetFixtureA()),
                                      bodyRef(contact->GetFixtureB()), scale_, time_step_box2d_));
  }

private:
  Scale scale_;
  double time_step_box2d_;
  std::vector<ContactPoint> &out_;
};

struct World::CellBox2d {
  b2CircleShape circle;
  b2PolygonShape polygon;
  bool built = false, is_polygon = false;
  b2MassData mass{};
  const b2Shape *shape() const {
    return is_polygon ? static_cast<const b2Shape *>(&polygon) : &circle;
  }
};

World::World(const WorldDef &def) : def_(def) {
  createBox2dWorld();
}

void World::createBox2dWorld() {
  if (world_) world_->SetContactListener(nullptr);
  world_.reset(); // before the recorder it calls
  precise_fragment_.clear();
  precise_boundary_.clear();
  fragment_collided_.clear();
  boundary_collided_.clear();
  world_ = std::make_unique<b2World>(b2Vec2(0.0f, 0.0f));
  setGravity(def_.gravity_m_per_s2);
  world_->SetAllowSleeping(false);     // sleeping thresholds are tuned for metres
  world_->SetContinuousPhysics(false); // TOI sub-steps would report extra impulses
  world_->SetWarmStarting(true);       // mandatory for converged stacks
  recorder_ = std::make_unique<ContactRecorder>(def_.scale, def_.time_step_s, contacts_);
  world_->SetContactListener(recorder_.get());
  b2BodyDef anchor_def;
  anchor_ = world_->CreateBody(&anchor_def);
}

World::~World() {
  world_->SetContactListener(nullptr);
}

b2Body *World::createFragmentBody(int fragment_id, const b2Vec2 &position, float angle) {
  Fragment &fragment = fragments_[fragment_id];
  const Particle &particle = particles_[fragment.particle];
  const ClusterGeometry &geometry = particle.geometry;

  b2BodyDef body_def;
  body_def.type = b2_dynamicBody;
  body_def.position = position;
  body_def.angle = angle;
  body_def.userData.pointer = uintptr_t(fragment_id + 1);
  b2Body *body = world_->CreateBody(&body_def);

  // Only cells on the fragment's surface get a fixture: an interior cell
  // (all six lattice neighbours in the fragment) can touch nothing, yet Box2D
  // would move its proxy and test its pairs every step. The body's mass comes
  // from every cell (applyFragmentMass), so fixtures carry no density.
  std::vector<char> in_fragment(geometry.cellCount(), 0);
  for (int cell : fragment.cells) in_fragment[cell] = 1;
  std::vector<int> neighbours_in_fragment(geometry.cellCount(), 0);
  for (const BondGeometry &bond : geometry.bonds)
    if (in_fragment[bond.cell_a] && in_fragment[bond.cell_b]) {
      ++neighbours_in_fragment[bond.cell_a];
      ++neighbours_in_fragment[bond.cell_b];
    }
  constexpr int kLatticeNeighbours = 6;
  b2FixtureDef fixture_def;
  fixture_def.density = 0.0f;
  fixture_def.friction = float(def_.friction);
  fixture_def.restitution = 0.0f;
  for (int cell : fragment.cells) {
    if (neighbours_in_fragment[cell] >= kLatticeNeighbours) continue;
    fixture_def.userData.pointer = uintptr_t(cell + 1);
    fixture_def.shape = cellBox2d(fragment.particle, cell).shape();
    body->CreateFixture(&fixture_def);
  }
  applyFragmentMass(fragment_id, body);
  return body;
}

const b2Shape *World::cellShape(const ClusterGeometry &geometry, int cell, b2CircleShape &circle,
                                b2PolygonShape &polygon) const {
  const Scale &s = def_.scale;
  if (geometry.cell_shape == CellShape::disk) {
    circle.m_p = s.toBox2d(geometry.cell_centres_m[cell]);
    circle.m_radius = float(s.toBox2dLength(geometry.cell_radius_m));
    return &circle;
  }
  b2Vec2 vertices[6];
  const auto outline = geometry.hexagonOutline_m(cell);
  for (int k = 0; k < 6; ++k) vertices[k] = s.toBox2d(outline[k]);
  polygon.Set(vertices, 6);
  return &polygon;
}

const World::CellBox2d &World::cellBox2d(int particle, int cell) {
  if (cell_box2d_.size() <= std::size_t(particle)) cell_box2d_.resize(particles_.size());
  std::vector<CellBox2d> &cells = cell_box2d_[particle];
  const ClusterGeometry &geometry = particles_[particle].geometry;
  if (cells.empty()) cells.resize(std::size_t(geometry.cellCount()));
  CellBox2d &made = cells[cell];
  if (!made.built) {
    const b2Shape *shape = cellShape(geometry, cell, made.circle, made.polygon);
    made.built = true;
    made.is_polygon = shape == &made.polygon;
    shape->ComputeMass(&made.mass, float(def_.scale.toBox2dDensity(def_.density_kg_per_m3)));
  }
  return made;
}

void World::applyFragmentMass(int fragment_id, b2Body *body) {
  // Summed as b2Body::ResetMassData sums its fixture list (newest first), so
  // the mass is what a fixture on every cell would give, to the last bit.
  const Fragment &fragment = fragments_[fragment_id];
  b2MassData total{0.0f, b2Vec2(0.0f, 0.0f), 0.0f};
  for (auto cell = fragment.cells.rbegin(); cell != fragment.cells.rend(); ++cell) {
    const b2MassData &cell_mass = cellBox2d(fragment.particle, *cell).mass;
    total.mass += cell_mass.mass;
    total.center += cell_mass.mass * cell_mass.center;
    total.I += cell_mass.I;
  }
  total.center *= 1.0f / total.mass;
  body->SetMassData(&total);
}

int World::addParticle(Particle particle, const Pose &pose) {
  const int particle_id = int(particles_.size());
  Fragment fragment;
  fragment.particle = particle_id;
  for (int c = 0; c < particle.geometry.cellCount(); ++c) fragment.cells.push_back(c);
  for (int b = 0; b < int(particle.geometry.bonds.size()); ++b)
    if (particle.bond_intact[b]) fragment.bonds.push_back(b);
  particles_.push_back(std::move(particle));
  fragments_.push_back(std::move(fragment));
  const int fragment_id = int(fragments_.size()) - 1;
  fragments_[fragment_id].body =
      createFragmentBody(fragment_id, def_.scale.toBox2d(pose.position_m), float(pose.angle_rad));
  return particle_id;
}

int World::addBoundary(const Vec2 &centre_m, const Vec2 &half_size_m, BoundaryMotion motion,
                       double friction, double mass_kg) {
  const int id = int(boundaries_.size());
  BoundaryState made;
  made.centre_m = centre_m;
  made.half_size_m = half_size_m;
  made.motion = motion;
  made.friction = friction;
  made.mass_kg = mass_kg;
  boundary_defs_.push_back(made);
  b2Body *body = createBoundaryBody(id);
  boundaries_.push_back(body);
  boundary_mass_kg_.push_back(double(body->GetMass()) /
                              def_.scale.box2d_mass_per_kg); // 0 once held
  boundary_force_N_.push_back(0.0);
  return id;
}

b2Body *World::createBoundaryBody(int boundary) {
  const BoundaryState &made = boundary_defs_[boundary];
  const Scale &s = def_.scale;
  b2BodyDef body_def;
  body_def.type = made.motion == BoundaryMotion::fixed ? b2_staticBody : b2_dynamicBody;
  body_def.position = s.toBox2d(made.centre_m);
  body_def.fixedRotation = true;
  body_def.userData.pointer = kBoundaryTag + uintptr_t(boundary + 1);
  b2Body *body = world_->CreateBody(&body_def);

  b2PolygonShape box;
  box.SetAsBox(float(s.toBox2dLength(made.half_size_m.x())),
               float(s.toBox2dLength(made.half_size_m.y())));
  b2FixtureDef fixture_def;
  fixture_def.shape = &box;
  fixture_def.friction = float(made.friction);
  const double area_box2d =
      4.0 * s.toBox2dLength(made.half_size_m.x()) * s.toBox2dLength(made.half_size_m.y());
  fixture_def.density = made.motion == BoundaryMotion::fixed
                            ? 0.0f
                            : float(made.mass_kg * s.box2d_mass_per_kg / area_box2d);
  body->CreateFixture(&fixture_def);

  if (made.motion == BoundaryMotion::force_controlled) {
    b2PrismaticJointDef slide; // through where it was made, whatever it is now
    slide.Initialize(anchor_, body, body->GetPosition(), b2Vec2(0.0f, 1.0f));
    world_->CreateJoint(&slide);
  }
  return body;
}

void World::setBoundaryForce(int boundary, double force_y_N) {
  boundary_force_N_.at(boundary) = force_y_N;
}

std::vector<int> World::splitFragment(int fragment_id, const std::vector<FragmentPiece> &pieces) {
  Fragment &parent = fragments_.at(fragment_id);
  if (!parent.alive) throw std::logic_error("splitting a fragment that no longer exists");
  soft_points_.clear();
  b2Body *old_body = parent.body;
  const Pose pose = fragmentPose(fragment_id);
  const b2Vec2 velocity = old_body->GetLinearVelocity();
  const float spin = old_body->GetAngularVelocity();
  const b2Vec2 old_centre = old_body->GetWorldCenter();
  const int particle_id = parent.particle;
  parent.alive = false;
  parent.body = nullptr;
  preciseSlot(old_body) = PrecisePose{};
  world_->DestroyBody(old_body);

  std::vector<int> ids;
  for (const FragmentPiece &piece : pieces) {
    Fragment fragment;
    fragment.particle = particle_id;
    fragment.cells = piece.cells;
    fragment.bonds = piece.bonds;
    fragments_.push_back(std::move(fragment));
    const int id = int(fragments_.size()) - 1;
    b2Body *body =
        createFragmentBody(id, def_.scale.toBox2d(pose.position_m), float(pose.angle_rad));
    // The parent's rigid velocity field, evaluated at the piece's centre.
    body->SetLinearVelocity(velocity + b2Cross(spin, body->GetWorldCenter() - old_centre));
    body->SetAngularVelocity(spin);
    fragments_[id].body = body;
    ids.push_back(id);
  }
  return ids;
}

void World::setTimeStep(double time_step_s, double damping_per_s) {
  def_.time_step_s = time_step_s;
  def_.linear_damping_per_s = def_.angular_damping_per_s = damping_per_s;
  recorder_->setTimeStep(time_step_s);
}

void World::setGravity(const Vec2 &gravity_m_per_s2) {
  def_.gravity_m_per_s2 = gravity_m_per_s2;
  const Scale &s = def_.scale;
  const double accel_scale =
      s.box2d_units_per_metre / (s.box2d_time_per_second * s.box2d_time_per_second);
  world_->SetGravity(
      b2Vec2(float(gravity_m_per_s2.x() * accel_scale), float(gravity_m_per_s2.y() * accel_scale)));
}

void World::setFragmentFriction(double friction) {
  def_.friction = friction;
  for (const Fragment &fragment : fragments_) {
    if (!fragment.alive) continue;
    for (b2Fixture *f = fragment.body->GetFixtureList(); f; f = f->GetNext())
      f->SetFriction(float(friction));
  }
  for (b2Contact *contact = world_->GetContactList(); contact; contact = contact->GetNext())
    contact->ResetFriction();
}

void World::step() {
  checkStopNow(); // a second stop signal ends even a step loop that never converges
  const Scale &s = def_.scale;
  for (std::size_t i = 0; i < boundaries_.size(); ++i)
    if (boundaries_[i]->GetType() == b2_dynamicBody)
      boundaries_[i]->ApplyForceToCenter(b2Vec2(0.0f, float(s.toBox2dForce(boundary_force_N_[i]))),
                                         true);
  // Damping is applied here, before the step, not by Box2D: Box2D damps the
  // velocity after adding gravity and applied forces, so its damping would
  // pass on only F / (1 + c dt) of every load to the contacts.
  const double dt = def_.time_step_s;
  const float linear_keep = float(1.0 / (1.0 + dt * def_.linear_damping_per_s));
  const float angular_keep = float(1.0 / (1.0 + dt * def_.angular_damping_per_s));
  for (const Fragment &fragment : fragments_) {
    if (!fragment.alive) continue;
    fragment.body->SetLinearVelocity(linear_keep * fragment.body->GetLinearVelocity());
    fragment.body->SetAngularVelocity(angular_keep * fragment.body->GetAngularVelocity());
  }
  contacts_.clear();
  soft_points_.clear();
  world_->Step(float(def_.time_step_s * s.box2d_time_per_second), def_.velocity_iterations,
               def_.position_iterations);
}

void World::readContactList() {
  const double dt = def_.time_step_s * def_.scale.box2d_time_per_second;
  contacts_.clear();
  for (b2Contact *contact = world_->GetContactList(); contact; contact = contact->GetNext()) {
    if (!contact->IsTouching() || !contact->IsEnabled()) continue;
    const b2Manifold *manifold = contact->GetManifold();
    b2WorldManifold world_manifold;
    contact->GetWorldManifold(&world_manifold);
    for (int i = 0; i < manifold->pointCount; ++i)
      contacts_.push_back(box2d_reading::contactPoint(
          contact, world_manifold, i, manifold->points[i].normalImpulse,
          manifold->points[i].tangentImpulse, bodyRef(contact->GetFixtureA()),
          bodyRef(contact->GetFixtureB()), def_.scale, dt));
  }
}

void World::collideNow() {
  soft_points_.clear();
  // What Box2D's Step does before it moves anything: pairs of moved or new
  // proxies become contacts, and every contact's manifold is recomputed (old
  // impulses kept by feature id for warm starting).
  auto &manager = const_cast<b2ContactManager &>(world_->GetContactManager());
  manager.FindNewContacts();
  manager.Collide();
  manifolds_recomputed_ += world_->GetContactCount();
}

void World::updateContacts() {
  collideNow();
  readContactList();
}

void World::placeFragment(int fragment, const Vec2 &centre_m, double angle_rad) {
  b2Body *body = fragments_.at(fragment).body;
  const Scale &s = def_.scale;
  // Box2D places a body by its origin: the centre less the rotated local centre.
  const b2Vec2 local = body->GetLocalCenter();
  const double c = std::cos(angle_rad), sn = std::sin(angle_rad);
  const double x = s.toBox2dLength(centre_m.x()) - (c * local.x - sn * local.y);
  const double y = s.toBox2dLength(centre_m.y()) - (sn * local.x + c * local.y);
  setPrecisePose(body, x, y, angle_rad, c, sn);
}

void World::placeBoundary(int boundary, double y_m) {
  b2Body *body = boundaries_.at(boundary);
  setPrecisePose(body, body->GetPosition().x, def_.scale.toBox2dLength(y_m), body->GetAngle());
}

void World::setBoundaryVelocity(int boundary, double velocity_y_m_per_s) {
  const Scale &s = def_.scale;
  boundaries_.at(boundary)->SetLinearVelocity(
      b2Vec2(0.0f, float(velocity_y_m_per_s * s.box2d_units_per_metre / s.box2d_time_per_second)));
}

World::PrecisePose &World::preciseSlot(const b2Body *body) {
  PrecisePose *slot = bodySlot(precise_fragment_, precise_boundary_, body);
  if (!slot) throw std::logic_error("a precise pose of a body that is no fragment or boundary");
  return *slot;
}

const World::PrecisePose *World::currentPrecisePose(const b2Body *body) const {
  const PrecisePose *pose = bodySlot(precise_fragment_, precise_boundary_, body);
  if (!pose || !pose->known || pose->rounded != body->GetPosition() ||
      pose->rounded_angle != body->GetAngle())
    return nullptr;
  return pose;
}

void World::setPrecisePose(b2Body *body, double x, double y, double angle) {
  setPrecisePose(body, x, y, angle, std::cos(angle), std::sin(angle));
}

void World::setPrecisePose(b2Body *body, double x, double y, double angle, double cos_angle,
                           double sin_angle) {
  PrecisePose &pose = preciseSlot(body);
  if (!pose.known) {
    pose.known = true;
    pose.synced = body->GetPosition();
    pose.synced_angle = body->GetAngle();
    for (const b2Fixture *f = body->GetFixtureList(); f; f = f->GetNext()) {
      b2AABB box;
      f->GetShape()->ComputeAABB(&box, b2Transform(b2Vec2_zero, b2Rot(0.0f)), 0);
      for (const b2Vec2 &corner : {box.lowerBound, box.upperBound})
        pose.reach = std::max(pose.reach, double(corner.Length()));
    }
  }
  pose.x = x;
  pose.y = y;
  pose.angle = angle;
  pose.cos_angle = cos_angle;
  pose.sin_angle = sin_angle;
  pose.rounded = b2Vec2(float(x), float(y));
  pose.rounded_angle = float(angle);
  const double moved = double((pose.rounded - pose.synced).Length()) +
                       std::abs(double(pose.rounded_angle - pose.synced_angle)) * pose.reach;
  if (moved > kSyncShareOfMargin * b2_aabbExtension) {
    body->SetTransform(pose.rounded, pose.rounded_angle);
    if (CollidedPose *collided = collidedPose(body)) collided->proxies_moved = true;
    pose.synced = pose.rounded;
    pose.synced_angle = pose.rounded_angle;
    return;
  }
  const b2Transform xf(pose.rounded, b2Rot(pose.rounded_angle));
  body->*memberOf(BodyTransform{}) = xf;
  b2Sweep &sweep = body->*memberOf(BodySweep{});
  sweep.c = sweep.c0 = b2Mul(xf, sweep.localCenter);
  sweep.a = sweep.a0 = pose.rounded_angle;
}

BodyState World::bodyState(const b2Body *body) const {
  const b2Vec2 p = body->GetPosition(), v = body->GetLinearVelocity();
  BodyState state{p.x, p.y, body->GetAngle(), v.x, v.y, body->GetAngularVelocity(),
                  p.x, p.y, body->GetAngle()};
  if (const PrecisePose *precise = currentPrecisePose(body)) {
    state.precise_x = precise->x;
    state.precise_y = precise->y;
    state.precise_angle = precise->angle;
  }
  return state;
}

void World::placeAsRecorded(b2Body *body, const BodyState &state) {
  if (state.precise_x != state.x || state.precise_y != state.y ||
      state.precise_angle != state.angle)
    setPrecisePose(body, state.precise_x, state.precise_y, state.precise_angle);
  body->SetLinearVelocity(b2Vec2(state.vx, state.vy));
  body->SetAngularVelocity(state.spin);
}

void World::finishPlacing() {
  for (b2Body *body = world_->GetBodyList(); body; body = body->GetNext()) {
    body->SetLinearVelocity(b2Vec2(0.0f, 0.0f));
    body->SetAngularVelocity(0.0f);
  }
  auto sync = [](b2Body *body, PrecisePose &pose) {
    if (!pose.known || (pose.synced == pose.rounded && pose.synced_angle == pose.rounded_angle))
      return;
    body->SetTransform(pose.rounded, pose.rounded_angle);
    pose.synced = pose.rounded;
    pose.synced_angle = pose.rounded_angle;
  };
  // By id: the order the proxies move in shapes Box2D's broadphase tree, and
  // so the order of the contacts it finds next.
  for (std::size_t i = 0; i < precise_fragment_.size(); ++i)
    if (fragments_[i].alive) sync(fragments_[i].body, precise_fragment_[i]);
  for (std::size_t i = 0; i < precise_boundary_.size(); ++i)
    sync(boundaries_[i], precise_boundary_[i]);
}

double World::fragmentBoundingRadius_m(int fragment) const {
  const Fragment &f = fragments_.at(fragment);
  const ClusterGeometry &g = particles_[f.particle].geometry;
  const Pose pose = fragmentPose(fragment);
  const Vec2 centre = fragmentCentre_m(fragment);
  double radius = 0.0;
  for (int cell : f.cells)
    radius = std::max(radius, (pose.toWorld(g.cell_centres_m[cell]) - centre).norm());
  return radius + g.cellExtent_m();
}

void World::softContactLoads(const SoftContactLaw &law, const BodyIncrements *moved,
                             BodyLoads &loads, const MovingBodies *moving,
                             ContactGeometry geometry) {
  const Scale &s = def_.scale;
  const double dt = def_.time_step_s * s.box2d_time_per_second;
  const std::size_t fragment_count = fragments_.size(), boundary_count = boundaries_.size();
  loads.fragment_N.assign(fragment_count, Vec2::Zero());
  loads.fragment_Nm.assign(fragment_count, 0.0);
  loads.fragment_carried_N.assign(fragment_count, 0.0);
  loads.fragment_points.assign(fragment_count, 0);
  loads.boundary_y_N.assign(boundary_count, 0.0);
  loads.boundary_points.assign(boundary_count, 0);
  // Centres and the poses placeFragment set (Box2D's float pose is their
  // rounding), computed once per body on first use; the poses only for a
  // collision pass.
  std::vector<Vec2> &centre_m = soft_centre_m_;
  std::vector<char> &centre_known = soft_centre_known_;
  centre_m.resize(fragment_count);
  centre_known.assign(fragment_count, 0);
  std::vector<box2d_reading::PreciseTransform> fragment_xf, boundary_xf;
  std::vector<char> fragment_known, boundary_known;
  auto knowCentre = [&](const BodyRef &ref) {
    if (ref.fragment < 0 || centre_known[ref.fragment]) return;
    centre_known[ref.fragment] = 1;
    centre_m[ref.fragment] = s.toMetres(fragments_[ref.fragment].body->GetWorldCenter());
  };
  auto preciseTransform = [&](const b2Body *body) {
    box2d_reading::PreciseTransform xf;
    if (const PrecisePose *precise = currentPrecisePose(body)) {
      xf.position = Vec2(precise->x, precise->y);
      xf.cos = precise->cos_angle;
      xf.sin = precise->sin_angle;
    } else {
      const b2Transform &t = body->GetTransform();
      xf.position = Vec2(t.p.x, t.p.y);
      xf.cos = t.q.c;
      xf.sin = t.q.s;
    }
    return xf;
  };
  auto transformOf = [&](const BodyRef &ref) -> const box2d_reading::PreciseTransform & {
    if (ref.fragment >= 0) {
      if (!fragment_known[ref.fragment]) {
        fragment_known[ref.fragment] = 1;
        fragment_xf[ref.fragment] = preciseTransform(fragments_[ref.fragment].body);
        knowCentre(ref);
      }
      return fragment_xf[ref.fragment];
    }
    if (!boundary_known[ref.boundary]) {
      boundary_known[ref.boundary] = 1;
      boundary_xf[ref.boundary] = preciseTransform(boundaries_[ref.boundary]);
    }
    return boundary_xf[ref.boundary];
  };
  // How far the material point at p of a body moved since the last call.
  auto displacement = [&](const BodyRef &ref, const Vec2 &p) -> Vec2 {
    if (ref.fragment >= 0) {
      const Vec2 arm = p - centre_m[ref.fragment];
      return moved->fragment_m[ref.fragment] +
             moved->fragment_rad[ref.fragment] * Vec2(-arm.y(), arm.x());
    }
    return Vec2(0.0, moved->boundary_y_m[ref.boundary]);
  };
  auto countPoint = [&](const BodyRef &ref) {
    if (ref.fragment >= 0)
      ++loads.fragment_points[ref.fragment];
    else
      ++loads.boundary_points[ref.boundary];
  };
  auto add = [&](const BodyRef &ref, const Vec2 &force, double magnitude_N, const Vec2 &p) {
    if (ref.fragment >= 0) {
      const Vec2 arm = p - centre_m[ref.fragment];
      loads.fragment_N[ref.fragment] += force;
      loads.fragment_Nm[ref.fragment] += arm.x() * force.y() - arm.y() * force.x();
      loads.fragment_carried_N[ref.fragment] += magnitude_N;
    } else {
      loads.boundary_y_N[ref.boundary] += force.y();
    }
    countPoint(ref);
  };
  // The springs at a point: normal on the overlap, tangential stretched by
  // the relative motion (of b against a at the point, since the last pass)
  // and capped by friction; stored as Box2D impulses.
  auto load = [&](ContactPoint &point, b2ManifoldPoint &mp, const Vec2 &relative_motion_m) {
    if (point.separation_m >= 0.0) { // open: no force, but a point of the numerical masses
      point.normal_force_N = point.tangent_force_N = 0.0;
      mp.normalImpulse = mp.tangentImpulse = 0.0f;
      countPoint(point.a);
      countPoint(point.b);
      return;
    }
    const Vec2 tangent(point.normal.y(), -point.normal.x());
    const double normal_N = law.normal_N_per_m * -point.separation_m;
    double tangent_N = point.tangent_force_N;
    if (moved) tangent_N -= law.shear_N_per_m * relative_motion_m.dot(tangent);
    const double cap = point.friction * normal_N;
    tangent_N = std::clamp(tangent_N, -cap, cap);
    point.normal_force_N = normal_N;
    point.tangent_force_N = tangent_N;
    mp.normalImpulse = float(s.toBox2dForce(normal_N) * dt);
    mp.tangentImpulse = float(s.toBox2dForce(tangent_N) * dt);
    const Vec2 on_b = normal_N * point.normal + tangent_N * tangent;
    const double magnitude_N = on_b.norm();
    add(point.b, on_b, magnitude_N, point.point_m);
    add(point.a, -on_b, magnitude_N, point.point_m);
  };
  // A point carried by its bodies' increments since the last call: its
  // separation follows them; returns how far each body moved at it.
  auto carry = [&](ContactPoint &point) {
    knowCentre(point.a); // for the arms
    knowCentre(point.b);
    const Vec2 from_a = moved ? displacement(point.a, point.point_m) : Vec2::Zero(),
               from_b = moved ? displacement(point.b, point.point_m) : Vec2::Zero();
    point.separation_m += (from_b - from_a).dot(point.normal);
    return std::pair(from_a, from_b);
  };
  // A point carried and loaded at the bodies' present poses.
  auto carryAndLoad = [&](ContactPoint &point, b2ManifoldPoint &mp) {
    const auto [from_a, from_b] = carry(point);
    load(point, mp, from_b - from_a);
    point.point_m += 0.5 * (from_a + from_b);
  };
  if (geometry == ContactGeometry::carry && moved && soft_points_.size() == contacts_.size()) {
    for (std::size_t k = 0; k < contacts_.size(); ++k) carryAndLoad(contacts_[k], *soft_points_[k]);
    return;
  }
  auto pointKey = [&](const b2Contact *contact, const b2ManifoldPoint &mp) {
    const b2Manifold *manifold = contact->GetManifold();
    return PointKey{fixtureId(contact->GetFixtureA()),
                    fixtureId(contact->GetFixtureB()),
                    mp.id.key,
                    int(manifold->type),
                    manifold->localNormal.x,
                    manifold->localNormal.y};
  };
  fragment_xf.resize(fragment_count);
  boundary_xf.resize(boundary_count);
  fragment_known.assign(fragment_count, 0);
  boundary_known.assign(boundary_count, 0);
  auto evaluate = [&](b2Contact *contact) {
    if (!contact->IsTouching() || !contact->IsEnabled()) return;
    b2Manifold *manifold = contact->GetManifold();
    const b2Fixture *fixture_a = contact->GetFixtureA(), *fixture_b = contact->GetFixtureB();
    const BodyRef a = bodyRef(contact->GetFixtureA()), b = bodyRef(contact->GetFixtureB());
    const box2d_reading::PreciseManifold precise = box2d_reading::preciseManifold(
        *manifold, transformOf(a), *fixture_a->GetShape(), transformOf(b), *fixture_b->GetShape());
    for (int i = 0; i < manifold->pointCount; ++i) {
      b2ManifoldPoint &mp = manifold->points[i];
      ContactPoint point;
      point.a = a;
      point.b = b;
      point.point_m = precise.points[i] / s.box2d_units_per_metre;
      point.normal = precise.normal;
      point.friction = contact->GetFriction();
      point.separation_m =
          s.toMetres(box2d_reading::trueSeparation(contact, 0.0f) + precise.separations[i]);
      point.tangent_force_N = s.toNewtons(mp.tangentImpulse / dt);
      load(point, mp,
           moved ? Vec2(displacement(b, point.point_m) - displacement(a, point.point_m))
                 : Vec2::Zero());
      contacts_.push_back(point);
      soft_points_.push_back(&mp);
      if (keep_dropped_) point_keys_.push_back(pointKey(contact, mp));
    }
  };
  // The last pass's points, carried since: for a partial pass, and if
  // dropped points are kept.
  const bool partial = recollide_travel_ > 0.0 && moved && !moving;
  const bool carried_state = !moving && soft_points_.size() == contacts_.size();
  const bool keyed = keep_dropped_ && carried_state && point_keys_.size() == contacts_.size();
  std::vector<ContactPoint> &last_points = last_points_;
  std::vector<PointKey> &last_keys = last_keys_;
  last_points.clear();
  last_keys.clear();
  last_soft_points_.clear();
  last_pass_contacts_.clear();
  if (keyed || (partial && carried_state)) {
    last_points.swap(contacts_);
    last_soft_points_.swap(soft_points_);
    last_pass_contacts_.swap(pass_contacts_);
    if (keyed) last_keys.swap(point_keys_);
  }
  contacts_.clear();
  soft_points_.clear();
  point_keys_.clear();
  pass_contacts_.clear();
  if (moving) {
    localSoftContacts(*moving, evaluate);
    return;
  }
  if (partial) {
    collideTravelled();
  } else {
    collideNow();
    if (recollide_travel_ > 0.0) rememberCollidedPoses();
  }
  // A contact between two bodies that are not due keeps its manifold, and its
  // bodies moved less than the recollide travel since it was recomputed: its
  // points are carried, as between passes, not read again.
  const std::vector<PassContact> &last_pass = last_pass_contacts_;
  std::size_t next_last = 0;
  const bool carry_not_due = partial && carried_state;
  auto carriedFromLastPass = [&](b2Contact *contact) {
    if (!carry_not_due) return false;
    const BodyRef a = bodyRef(contact->GetFixtureA()), b = bodyRef(contact->GetFixtureB());
    if (recollided(a) || recollided(b)) return false;
    // The contact list keeps its order; new contacts come first and are due.
    std::size_t k = next_last;
    while (k < last_pass.size() && last_pass[k].contact != contact) ++k;
    if (k == last_pass.size()) return false;
    b2Manifold *manifold = contact->GetManifold();
    const std::size_t first = last_pass[k].first;
    if (first + std::size_t(manifold->pointCount) > last_soft_points_.size() ||
        last_soft_points_[first] != &manifold->points[0])
      return false;
    next_last = k + 1;
    pass_contacts_.push_back({contact, contacts_.size()});
    for (int i = 0; i < manifold->pointCount; ++i) {
      ContactPoint point = last_points[first + std::size_t(i)];
      b2ManifoldPoint &mp = manifold->points[i];
      carryAndLoad(point, mp);
      contacts_.push_back(point);
      soft_points_.push_back(&mp);
      if (keep_dropped_) point_keys_.push_back(pointKey(contact, mp));
    }
    return true;
  };
  for (b2Contact *contact = world_->GetContactList(); contact; contact = contact->GetNext()) {
    if (!contact->IsTouching() || !contact->IsEnabled()) continue;
    if (carriedFromLastPass(contact)) continue;
    pass_contacts_.push_back({contact, contacts_.size()});
    evaluate(contact);
  }
  const std::size_t last_manifold_points = manifold_points_;
  manifold_points_ = contacts_.size();
  if (!keyed || last_points.empty()) return;
  // The last pass's points that may have been dropped: those of recomputed
  // manifolds, and the kept ones (a manifold read as it is keeps its points).
  std::vector<std::size_t> &checked = checked_points_;
  checked.clear();
  for (std::size_t k = 0; k < last_points.size(); ++k)
    if (!partial || k >= last_manifold_points || recollided(last_points[k].a) ||
        recollided(last_points[k].b))
      checked.push_back(k);
  // This pass's points of those pairs (of every pair after a full pass), by
  // fixture pair, sorted.
  std::vector<PairPoints> &wanted = wanted_pairs_;
  wanted.clear();
  if (partial) {
    for (std::size_t k : checked)
      wanted.push_back({last_keys[k].fixture_a, last_keys[k].fixture_b});
    std::sort(wanted.begin(), wanted.end());
    wanted.erase(
        std::unique(wanted.begin(), wanted.end(),
                    [](const PairPoints &x, const PairPoints &y) { return !(x < y) && !(y < x); }),
        wanted.end());
  }
  std::vector<PairPoints> &pairs = pair_points_;
  pairs.clear();
  for (std::size_t j = 0; j < contacts_.size(); ++j) {
    const PointKey &key = point_keys_[j];
    if (!pairs.empty() && pairs.back().fixture_a == key.fixture_a &&
        pairs.back().fixture_b == key.fixture_b) {
      pairs.back().end = j + 1;
      continue;
    }
    const PairPoints pair{key.fixture_a, key.fixture_b, j, j + 1};
    if (partial && !std::binary_search(wanted.begin(), wanted.end(), pair)) continue;
    pairs.push_back(pair);
  }
  std::sort(pairs.begin(), pairs.end());
  kept_impulses_.assign(last_points.size(), b2ManifoldPoint{}); // soft_points_ point into it
  for (std::size_t k : checked) {
    // Kept only where the pair still touches on the same reference face
    // (clipping dropped the point), the point still overlaps, and no point
    // of the pair took its place.
    const PointKey &key = last_keys[k];
    const auto pair = std::lower_bound(pairs.begin(), pairs.end(),
                                       PairPoints{key.fixture_a, key.fixture_b, 0, 0});
    if (pair == pairs.end() || pair->fixture_a != key.fixture_a || pair->fixture_b != key.fixture_b)
      continue;
    const PointKey &now = point_keys_[pair->first];
    if (now.reference_type != key.reference_type || now.reference_x != key.reference_x ||
        now.reference_y != key.reference_y)
      continue;
    bool given_back = false;
    for (std::size_t j = pair->first; j < pair->end && !given_back; ++j)
      given_back = point_keys_[j].feature == key.feature;
    if (given_back) continue;
    ContactPoint point = last_points[k];
    const auto [from_a, from_b] = carry(point);
    if (point.separation_m >= 0.0) continue; // opened: a point that Box2D may drop
    point.point_m += 0.5 * (from_a + from_b);
    for (std::size_t j = pair->first; j < pair->end && !given_back; ++j)
      given_back = (contacts_[j].point_m - point.point_m).norm() < keep_reach_m_;
    if (given_back) continue;
    load(point, kept_impulses_[k], from_b - from_a);
    contacts_.push_back(point);
    soft_points_.push_back(&kept_impulses_[k]);
    point_keys_.push_back(key);
  }
}

void World::keepDroppedPoints(bool on, double reach_m) {
  keep_reach_m_ = reach_m;
  if (on == keep_dropped_) return;
  keep_dropped_ = on;
  // Points are keyed from the next pass on; kept points live in
  // kept_impulses_, so without it the carried pass is gone.
  point_keys_.clear();
  if (!on) {
    soft_points_.clear();
    kept_impulses_.clear();
  }
}

void World::setRecollideTravel(double travel_m) {
  recollide_travel_ = def_.scale.toBox2dLength(travel_m);
  for (CollidedPose &pose : fragment_collided_) pose.known = false;
  for (CollidedPose &pose : boundary_collided_) pose.known = false;
}

World::CollidedPose *World::collidedPose(const b2Body *body) {
  return bodySlot(fragment_collided_, boundary_collided_, body);
}

bool World::recollided(const BodyRef &ref) const {
  return ref.fragment >= 0 ? due_fragment_[std::size_t(ref.fragment)] != 0
                           : ref.boundary >= 0 && due_boundary_[std::size_t(ref.boundary)] != 0;
}

void World::rememberCollidedPoses() {
  for (b2Body *body = world_->GetBodyList(); body; body = body->GetNext()) {
    if (body->GetType() == b2_staticBody) continue;
    if (CollidedPose *pose = collidedPose(body))
      *pose = {body->GetPosition(), body->GetAngle(), true, false};
  }
}

void World::collideTravelled() {
  auto &manager = const_cast<b2ContactManager &>(world_->GetContactManager());
  manager.FindNewContacts(); // new contacts: pairs of proxies moved since (their bodies are due)
  // Due: travelled recollide_travel_ since their manifolds were recomputed. A
  // contact of two bodies not due has moved by less than twice that since.
  std::vector<b2Body *> due;
  std::vector<char> &fragment_due = due_fragment_, &boundary_due = due_boundary_;
  fragment_due.assign(fragments_.size(), 0);
  boundary_due.assign(boundaries_.size(), 0);
  for (b2Body *body = world_->GetBodyList(); body; body = body->GetNext()) {
    if (body->GetType() == b2_staticBody) continue;
    CollidedPose *pose = collidedPose(body);
    if (!pose) continue;
    const BodyRef ref = bodyRef(body);
    const PrecisePose &placed = preciseSlot(body); // not known: not moved since the world was made
    const double reach = placed.known ? placed.reach : 0.0;
    const double travel = double((body->GetPosition() - pose->position).Length()) +
                          std::abs(double(body->GetAngle() - pose->angle)) * reach;
    if (pose->known && !pose->proxies_moved && travel < recollide_travel_) continue;
    *pose = {body->GetPosition(), body->GetAngle(), true, false};
    due.push_back(body);
    (ref.fragment >= 0 ? fragment_due[std::size_t(ref.fragment)]
                       : boundary_due[std::size_t(ref.boundary)]) = 1;
  }
  // What Box2D's Collide does, for these bodies' contacts, each once.
  auto tag = [](b2Body *body) { return body->GetUserData().pointer; };
  for (b2Body *body : due)
    for (b2ContactEdge *edge = body->GetContactList(); edge; edge = edge->next) {
      if (recollided(bodyRef(edge->other)) && tag(edge->other) < tag(body)) continue;
      (edge->contact->*memberOf(ContactUpdate{}))(manager.m_contactListener);
      ++manifolds_recomputed_;
    }
}

void World::localSoftContacts(const MovingBodies &moving,
                              const std::function<void(b2Contact *)> &evaluate) {
  auto &manager = const_cast<b2ContactManager &>(world_->GetContactManager());
  manager.FindNewContacts(); // pairs of proxies moved since: new contacts
  // Region: the moving bodies and the bodies touching them, each once.
  std::vector<char> fragment_in(fragments_.size(), 0), boundary_in(boundaries_.size(), 0);
  std::vector<b2Body *> region;
  auto isMoving = [&](const b2Body *body) {
    const BodyRef ref = bodyRef(body);
    return ref.fragment >= 0 ? moving.fragment[ref.fragment] != 0
                             : moving.boundary[ref.boundary] != 0;
  };
  auto join = [&](b2Body *body) {
    const BodyRef ref = bodyRef(body);
    char &in = ref.fragment >= 0 ? fragment_in[ref.fragment] : boundary_in[ref.boundary];
    if (!in) region.push_back(body);
    in = 1;
  };
  auto inRegion = [&](const b2Body *body) {
    const BodyRef ref = bodyRef(body);
    return ref.fragment >= 0 ? fragment_in[ref.fragment] != 0 : boundary_in[ref.boundary] != 0;
  };
  // A contact touches two bodies; the one with the smaller tag handles it
  // when both are in the set being walked.
  auto tag = [](b2Body *body) { return body->GetUserData().pointer; };
  std::vector<b2Body *> movers;
  for (std::size_t i = 0; i < fragments_.size(); ++i)
    if (fragments_[i].alive && moving.fragment[i]) movers.push_back(fragments_[i].body);
  for (std::size_t i = 0; i < boundaries_.size(); ++i)
    if (moving.boundary[i]) movers.push_back(boundaries_[i]);
  // What Box2D's Collide does, for the contacts of moving bodies only (those
  // between two resting bodies keep their manifolds).
  for (b2Body *body : movers) {
    join(body);
    for (b2ContactEdge *edge = body->GetContactList(); edge; edge = edge->next) {
      if (isMoving(edge->other) && tag(edge->other) < tag(body)) continue;
      (edge->contact->*memberOf(ContactUpdate{}))(manager.m_contactListener);
    }
  }
  for (b2Body *body : movers)
    for (b2ContactEdge *edge = body->GetContactList(); edge; edge = edge->next)
      if (edge->contact->IsTouching()) join(edge->other);
  for (b2Body *body : region)
    for (b2ContactEdge *edge = body->GetContactList(); edge; edge = edge->next)
      if (!inRegion(edge->other) || tag(body) < tag(edge->other)) evaluate(edge->contact);
}

std::int64_t World::fixtureId(const b2Fixture *fixture) {
  const BodyRef ref = bodyRef(const_cast<b2Fixture *>(fixture));
  return ref.fragment >= 0 ? std::int64_t(ref.fragment) * 65536 + ref.cell
                           : -(1 + std::int64_t(ref.boundary));
}

namespace {
// A contact's fixtures with the lower id first, and its feature key in that
// order (a restored world may make the pair the other way round).
std::tuple<std::int64_t, std::int64_t, std::uint32_t> impulseKey(const b2Contact *contact,
                                                                 b2ContactID id) {
  std::int64_t a = World::fixtureId(contact->GetFixtureA()),
               b = World::fixtureId(contact->GetFixtureB());
  if (a > b) {
    std::swap(a, b);
    std::swap(id.cf.indexA, id.cf.indexB);
    std::swap(id.cf.typeA, id.cf.typeB);
  }
  return {a, b, id.key};
}
} // namespace

void World::saveImpulses() {
  for (b2Contact *c = world_->GetContactList(); c; c = c->GetNext()) {
    const b2Manifold *m = c->GetManifold();
    for (int i = 0; i < m->pointCount; ++i)
      saved_impulses_[impulseKey(c, m->points[i].id)] = {m->points[i].normalImpulse,
                                                         m->points[i].tangentImpulse};
  }
}

void World::loadImpulses() {
  for (b2Contact *c = world_->GetContactList(); c; c = c->GetNext()) {
    b2Manifold *m = c->GetManifold();
    for (int i = 0; i < m->pointCount; ++i) {
      auto it = saved_impulses_.find(impulseKey(c, m->points[i].id));
      if (it == saved_impulses_.end()) continue;
      m->points[i].normalImpulse = it->second.first;
      m->points[i].tangentImpulse = it->second.second;
    }
  }
}

void World::hold(const std::vector<char> &held_fragment, const std::vector<char> &held_boundary) {
  // SetType destroys a body's contacts, and contacts between two held bodies
  // do not exist at all: their impulses are kept (held bodies do not move, so
  // they stay valid) and given back when Box2D recreates them.
  soft_points_.clear();
  saveImpulses();
  bool changed = false, any_held = false;
  auto setType = [&](b2Body *body, bool held) {
    any_held |= held;
    const b2BodyType type = held ? b2_staticBody : b2_dynamicBody;
    if (body->GetType() == type) return;
    body->SetType(type);
    changed = true;
  };
  for (int i = 0; i < int(fragments_.size()); ++i)
    if (fragments_[i].alive) {
      const bool was_held = isHeld(i);
      setType(fragments_[i].body, i < int(held_fragment.size()) && held_fragment[i]);
      // SetType recomputes the mass from the fixtures, which carry none.
      if (was_held && !isHeld(i)) applyFragmentMass(i, fragments_[i].body);
    }
  for (int i = 0; i < int(boundaries_.size()); ++i)
    if (boundaryIsForceControlled(i))
      setType(boundaries_[i], i < int(held_boundary.size()) && held_boundary[i]);
  if (changed) {
    collideNow();
    loadImpulses();
  }
  if (!any_held) saved_impulses_.clear(); // everything is back: no contact is missing
}

WorldState World::state() const {
  WorldState state;
  state.def = def_;
  state.particles = particles_;
  state.fragments = fragments_;
  state.bodies.resize(fragments_.size());
  for (std::size_t i = 0; i < fragments_.size(); ++i) {
    state.fragments[i].body = nullptr;
    if (!fragments_[i].alive) continue;
    if (fragments_[i].body->GetType() != b2_dynamicBody)
      throw std::logic_error("World::state with fragments held");
    state.bodies[i] = bodyState(fragments_[i].body);
  }
  for (std::size_t i = 0; i < boundaries_.size(); ++i) {
    if (boundaryIsHeld(int(i))) throw std::logic_error("World::state with a boundary held");
    BoundaryState boundary = boundary_defs_[i];
    boundary.force_y_N = boundary_force_N_[i];
    boundary.body = bodyState(boundaries_[i]);
    if (b2PrismaticJoint *slide = slideOf(boundaries_[i])) {
      const b2Vec2 impulse = slide->*memberOf(PrismaticImpulse{});
      boundary.slide_impulse[0] = impulse.x;
      boundary.slide_impulse[1] = impulse.y;
    }
    state.boundaries.push_back(boundary);
  }
  for (b2Contact *c = world_->GetContactList(); c; c = c->GetNext()) {
    const b2Manifold *m = c->GetManifold();
    for (int i = 0; i < m->pointCount; ++i) {
      const auto [a, b, feature] = impulseKey(c, m->points[i].id);
      state.impulses.push_back(
          {a, b, feature, m->points[i].normalImpulse, m->points[i].tangentImpulse});
    }
  }
  std::sort(state.impulses.begin(), state.impulses.end(),
            [](const ImpulseRecord &x, const ImpulseRecord &y) {
              return std::tie(x.fixture_a, x.fixture_b, x.feature) <
                     std::tie(y.fixture_a, y.fixture_b, y.feature);
            });
  state.contacts = contacts_;
  state.inverse_time_step_before = world_.get()->*memberOf(WorldInverseTimeStep{});
  return state;
}

void World::restore(const WorldState &state) {
  soft_points_.clear();
  // The built cells stay valid for the same particles at the same scale and density.
  auto sameCells = [](const ClusterGeometry &a, const ClusterGeometry &b) {
    return a.cell_shape == b.cell_shape && a.cell_radius_m == b.cell_radius_m &&
           a.cell_centres_m == b.cell_centres_m;
  };
  bool cells_kept = state.particles.size() == particles_.size() &&
                    state.def.density_kg_per_m3 == def_.density_kg_per_m3 &&
                    state.def.scale.box2d_units_per_metre == def_.scale.box2d_units_per_metre &&
                    state.def.scale.box2d_mass_per_kg == def_.scale.box2d_mass_per_kg;
  for (std::size_t i = 0; cells_kept && i < particles_.size(); ++i)
    cells_kept = sameCells(particles_[i].geometry, state.particles[i].geometry);
  if (!cells_kept) cell_box2d_.clear();
  def_ = state.def;
  particles_ = state.particles;
  fragments_ = state.fragments;
  boundary_defs_ = state.boundaries;
  boundaries_.clear();
  boundary_force_N_.clear();
  boundary_mass_kg_.clear();
  createBox2dWorld();
  for (std::size_t i = 0; i < fragments_.size(); ++i) {
    if (!fragments_[i].alive) continue;
    const BodyState &b = state.bodies.at(i);
    fragments_[i].body = createFragmentBody(int(i), b2Vec2(b.x, b.y), b.angle);
    placeAsRecorded(fragments_[i].body, b);
  }
  for (std::size_t i = 0; i < boundary_defs_.size(); ++i) {
    const BoundaryState &made = boundary_defs_[i];
    b2Body *body = createBoundaryBody(int(i));
    body->SetTransform(b2Vec2(made.body.x, made.body.y), made.body.angle);
    placeAsRecorded(body, made.body);
    if (b2PrismaticJoint *slide = slideOf(body))
      slide->*memberOf(PrismaticImpulse{}) = b2Vec2(made.slide_impulse[0], made.slide_impulse[1]);
    boundaries_.push_back(body);
    boundary_mass_kg_.push_back(double(body->GetMass()) / def_.scale.box2d_mass_per_kg);
    boundary_force_N_.push_back(made.force_y_N);
  }
  world_.get()->*memberOf(WorldInverseTimeStep{}) = state.inverse_time_step_before;
  collideNow();
  saved_impulses_.clear();
  for (const ImpulseRecord &r : state.impulses)
    saved_impulses_[{r.fixture_a, r.fixture_b, r.feature}] = {r.normal, r.tangent};
  loadImpulses();
  saved_impulses_.clear();
  contacts_ = state.contacts;
}

bool World::isHeld(int fragment) const {
  return fragments_.at(fragment).body->GetType() == b2_staticBody;
}

bool World::boundaryIsHeld(int boundary) const {
  return boundaryIsForceControlled(boundary) &&
         boundaries_.at(boundary)->GetType() == b2_staticBody;
}

std::vector<int> World::aliveFragments() const {
  std::vector<int> ids;
  for (int i = 0; i < int(fragments_.size()); ++i)
    if (fragments_[i].alive) ids.push_back(i);
  return ids;
}

Pose World::fragmentPose(int fragment) const {
  const b2Body *body = fragments_.at(fragment).body;
  return {def_.scale.toMetres(body->GetPosition()), double(body->GetAngle())};
}

Vec2 World::fragmentCentre_m(int fragment) const {
  return def_.scale.toMetres(fragments_.at(fragment).body->GetWorldCenter());
}

Pose World::fragmentPlacement(int fragment) const {
  const b2Body *body = fragments_.at(fragment).body;
  const PrecisePose *precise = currentPrecisePose(body);
  if (!precise) return {fragmentCentre_m(fragment), double(body->GetAngle())};
  const b2Vec2 local = body->GetLocalCenter();
  const double c = precise->cos_angle, s = precise->sin_angle;
  const Scale &scale = def_.scale;
  return {Vec2(scale.toMetres(precise->x + (c * local.x - s * local.y)),
               scale.toMetres(precise->y + (s * local.x + c * local.y))),
          precise->angle};
}

double World::fragmentMass_kg(int fragment) const {
  const Fragment &f = fragments_.at(fragment);
  return def_.density_kg_per_m3 * particles_[f.particle].geometry.cellArea_m2() *
         double(f.cells.size());
}

double World::fragmentInertia_kg_m2(int fragment) const {
  const b2Body *body = fragments_.at(fragment).body;
  const Scale &s = def_.scale;
  // Box2D's inertia is about the body origin; the parallel axis takes it to the centre.
  const b2Vec2 local = body->GetLocalCenter();
  const double about_centre =
      double(body->GetInertia()) - double(body->GetMass()) * double(b2Dot(local, local));
  return about_centre / (s.box2d_mass_per_kg * s.box2d_units_per_metre * s.box2d_units_per_metre);
}

Vec2 World::fragmentVelocity_m_per_s(int fragment) const {
  const Scale &s = def_.scale;
  return s.toMetres(fragments_.at(fragment).body->GetLinearVelocity()) * s.box2d_time_per_second;
}

double World::fragmentSpin_rad_per_s(int fragment) const {
  return double(fragments_.at(fragment).body->GetAngularVelocity()) *
         def_.scale.box2d_time_per_second;
}

void World::setFragmentVelocity(int fragment, const Vec2 &velocity_m_per_s, double spin_rad_per_s) {
  const Scale &s = def_.scale;
  b2Body *body = fragments_.at(fragment).body;
  body->SetLinearVelocity(s.toBox2d(velocity_m_per_s / s.box2d_time_per_second));
  body->SetAngularVelocity(float(spin_rad_per_s / s.box2d_time_per_second));
}

bool World::boundaryIsForceControlled(int boundary) const {
  return boundary_defs_.at(boundary).motion == BoundaryMotion::force_controlled;
}

double World::boundaryMass_kg(int boundary) const {
  return boundary_mass_kg_.at(boundary);
}

double World::maxStepMotionRatio(double reference_length_m) const {
  return box2d_reading::maxStepMotionRatio(
      *world_, def_.scale, def_.time_step_s * def_.scale.box2d_time_per_second, reference_length_m);
}

Vec2 World::boundaryPosition_m(int boundary) const {
  return def_.scale.toMetres(boundaries_.at(boundary)->GetPosition());
}

Vec2 boundaryContactForce_N(const std::vector<ContactPoint> &contacts, int boundary) {
  Vec2 total = Vec2::Zero();
  for (const ContactPoint &contact : contacts) {
    const Vec2 tangent(contact.normal.y(), -contact.normal.x());
    const Vec2 on_b = contact.normal_force_N * contact.normal + contact.tangent_force_N * tangent;
    if (contact.b.boundary == boundary && contact.a.fragment >= 0) total += on_b;
    if (contact.a.boundary == boundary && contact.b.fragment >= 0) total -= on_b;
  }
  return total;
}

} // namespace rc
