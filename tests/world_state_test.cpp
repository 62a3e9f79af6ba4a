#include "world/world.h"
#include "world/world_serialize.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>

using namespace rc;

namespace {

// Three 37-cell clusters (D = 18 mm) in a box under a force-controlled platen,
// gravity on: contacts between fragments, with walls and with the platen.
struct BoxScene {
  static constexpr double kDiameter_m = 0.018;
  static constexpr double kForce_N = 2e4; // platen load, N per m
  std::unique_ptr<World> world;
  int platen = -1;

  explicit BoxScene(double diameter_m = kDiameter_m) {
    WorldDef def;
    def.gravity_m_per_s2 = Vec2(0.0, -9.81);
    def.time_step_s = 2e-5;
    def.linear_damping_per_s = def.angular_damping_per_s = 0.05 / def.time_step_s;
    world = std::make_unique<World>(def);
    for (int i = 0; i < 3; ++i) {
      Particle particle;
      particle.geometry = makeCluster("c", diameter_m);
      particle.bond_intact.assign(particle.geometry.bonds.size(), 1);
      particle.crack_half_length_m.assign(particle.geometry.bonds.size(), 1e-4 * (i + 1));
      world->addParticle(particle, Pose{Vec2(0.011 + 0.019 * (i % 2), 0.011 + 0.017 * i), 0.3 * i});
    }
    world->addBoundary({-0.005, 0.05}, {0.005, 0.05}, BoundaryMotion::fixed, 0.0);
    world->addBoundary({0.045, 0.05}, {0.005, 0.05}, BoundaryMotion::fixed, 0.0);
    world->addBoundary({0.02, -0.005}, {0.03, 0.005}, BoundaryMotion::fixed, 0.0);
    platen = world->addBoundary({0.02, 0.075}, {0.0195, 0.005}, BoundaryMotion::force_controlled,
                                0.0, 0.01);
    world->setBoundaryForce(platen, -(kForce_N - world->boundaryMass_kg(platen) * 9.81));
  }
  void steps(int n) {
    for (int i = 0; i < n; ++i) world->step();
  }
};

std::string bytesOf(const WorldState &state) {
  StateWriter out;
  out(state);
  return out.bytes();
}

WorldState stateOf(const std::string &bytes) {
  StateReader in(bytes, "test state");
  WorldState state;
  in(state);
  EXPECT_TRUE(in.atEnd());
  return state;
}

double platenForce_N(const World &world, int platen) {
  return boundaryContactForce_N(world.contacts(), platen).y();
}

} // namespace

TEST(WorldState, WritesAndReadsBackBitForBit) {
  BoxScene scene;
  scene.steps(3000);
  const WorldState state = scene.world->state();
  ASSERT_FALSE(state.impulses.empty());
  ASSERT_FALSE(state.contacts.empty());
  const std::string bytes = bytesOf(state);
  const WorldState back = stateOf(bytes);
  EXPECT_EQ(bytesOf(back), bytes);
  ASSERT_EQ(back.bodies.size(), state.bodies.size());
  for (std::size_t i = 0; i < state.bodies.size(); ++i)
    EXPECT_EQ(std::memcmp(&back.bodies[i], &state.bodies[i], sizeof(BodyState)), 0) << i;
  ASSERT_EQ(back.impulses.size(), state.impulses.size());
  for (std::size_t i = 0; i < state.impulses.size(); ++i) {
    EXPECT_EQ(back.impulses[i].fixture_a, state.impulses[i].fixture_a);
    EXPECT_EQ(back.impulses[i].normal, state.impulses[i].normal);
  }
  EXPECT_EQ(back.contacts.back().normal_force_N, state.contacts.back().normal_force_N);
  EXPECT_EQ(back.particles[2].crack_half_length_m, state.particles[2].crack_half_length_m);
  EXPECT_EQ(back.inverse_time_step_before, state.inverse_time_step_before);
  EXPECT_GT(state.inverse_time_step_before, 0.0f);
  // A cut state does not read.
  EXPECT_THROW(stateOf(bytes.substr(0, bytes.size() - 3)), std::runtime_error);
}

TEST(WorldState, WorldsRestoredFromOneStateStepIdentically) {
  BoxScene scene;
  scene.steps(2000);
  const std::string bytes = bytesOf(scene.world->state());
  World a(scene.world->def()), b(scene.world->def());
  a.restore(stateOf(bytes));
  b.restore(stateOf(bytes));
  for (int i = 0; i < 500; ++i) {
    a.step();
    b.step();
  }
  EXPECT_EQ(bytesOf(a.state()), bytesOf(b.state()));
  // Made again in place from its own state: the same world again.
  scene.world->restore(stateOf(bytes));
  scene.steps(500);
  EXPECT_EQ(bytesOf(scene.world->state()), bytesOf(a.state()));
}

TEST(WorldState, MadeAgainInPlaceFromAnotherWorldItIsThatWorld) {
  // A world keeps the Box2D shapes and masses it built for its cells (made
  // again at every event boundary); another specimen's state must not reuse
  // them. fragmentMass_kg comes from the geometry (the scenes differ); the
  // mass centres and the next step come from the Box2D bodies.
  BoxScene small(0.015), large;
  small.steps(200);
  large.steps(200);
  const WorldState other = large.world->state();
  small.world->restore(other);
  World fresh(other.def);
  fresh.restore(other);
  for (int id : fresh.aliveFragments()) {
    EXPECT_EQ(small.world->fragmentMass_kg(id), fresh.fragmentMass_kg(id)) << id;
    EXPECT_EQ(small.world->fragmentCentre_m(id), fresh.fragmentCentre_m(id)) << id;
  }
  EXPECT_NE(small.world->fragmentMass_kg(0), BoxScene(0.015).world->fragmentMass_kg(0));
  small.world->step();
  fresh.step();
  EXPECT_EQ(bytesOf(small.world->state()), bytesOf(fresh.state()));
}

TEST(WorldState, RestoredWorldKeepsItsWarmStart) {
  // Box2D scales every warm-start impulse by its last 1/dt: a restored world
  // whose first step started cold would carry a fraction of the load.
  BoxScene scene;
  scene.steps(3000);
  const WorldState state = scene.world->state();
  scene.world->step();
  const double carried_N = platenForce_N(*scene.world, scene.platen);
  ASSERT_NEAR(carried_N, BoxScene::kForce_N, 0.02 * BoxScene::kForce_N);
  World restored(state.def);
  restored.restore(state);
  restored.step();
  const double warm_error_N = std::abs(platenForce_N(restored, scene.platen) - carried_N);
  WorldState cold = state;
  cold.inverse_time_step_before = 0.0f;
  World cold_world(state.def);
  cold_world.restore(cold);
  cold_world.step();
  const double cold_error_N = std::abs(platenForce_N(cold_world, scene.platen) - carried_N);
  EXPECT_LT(warm_error_N, 1e-3 * carried_N);
  EXPECT_LT(20.0 * warm_error_N, cold_error_N) << warm_error_N << " N against " << cold_error_N;
}

TEST(WorldState, MadeAgainWhereTheMinimiserPlacedItsBodies) {
  // The minimiser places bodies at double poses that Box2D's floats round;
  // the state keeps them, so a world made again from it (at every event
  // boundary) has the same soft-contact loads to the last bit. The same
  // state with the float poses alone changes them by kn times the rounding.
  BoxScene scene;
  scene.steps(3000);
  World &world = *scene.world;
  // Pressed into each other by tens of micrometres, by steps no float holds.
  for (int id : world.aliveFragments())
    world.placeFragment(id, world.fragmentCentre_m(id) + Vec2(3.3e-9, -2.1e-5 * (id + 1)),
                        world.fragmentPose(id).angle_rad + 1.1e-8);
  world.placeBoundary(scene.platen, world.boundaryPosition_m(scene.platen).y() - 9.1e-5);
  world.finishPlacing();
  const SoftContactLaw law;
  BodyLoads placed, again, rounded;
  world.softContactLoads(law, nullptr, placed);
  const WorldState state = world.state();
  WorldState floats = state;
  for (BodyState &b : floats.bodies) {
    b.precise_x = b.x;
    b.precise_y = b.y;
    b.precise_angle = b.angle;
  }
  World made(state.def), made_from_floats(state.def);
  made.restore(stateOf(bytesOf(state)));
  made_from_floats.restore(floats);
  made.softContactLoads(law, nullptr, again);
  made_from_floats.softContactLoads(law, nullptr, rounded);
  double largest_change_N = 0.0, largest_N = 0.0;
  for (int id : world.aliveFragments()) {
    EXPECT_EQ(again.fragment_N[id], placed.fragment_N[id]) << id;
    EXPECT_EQ(again.fragment_Nm[id], placed.fragment_Nm[id]) << id;
    largest_change_N =
        std::max(largest_change_N, (rounded.fragment_N[id] - placed.fragment_N[id]).norm());
    largest_N = std::max(largest_N, placed.fragment_N[id].norm());
  }
  EXPECT_EQ(again.boundary_y_N[scene.platen], placed.boundary_y_N[scene.platen]);
  EXPECT_GT(largest_N, 100.0); // pressed: contacts carry load
  EXPECT_GT(largest_change_N, 1e-3) << "the float poses alone should move the loads";
}

TEST(WorldState, APlacementIsReadBackInDoubleUntilBox2DMovesTheBody) {
  // FIRE starts from fragmentPlacement: where placeFragment put the
  // centre of mass, to about 1e-15 m, not Box2D's float rounding of it (nm at
  // these coordinates); once Box2D moves the body, Box2D's pose again.
  BoxScene scene;
  scene.steps(3000);
  World &world = *scene.world;
  const int id = world.aliveFragments().front();
  const Vec2 centre = world.fragmentCentre_m(id) + Vec2(3.3e-9, -2.1e-9);
  const double angle = world.fragmentPose(id).angle_rad + 1.1e-8;
  world.placeFragment(id, centre, angle);
  const Pose placed = world.fragmentPlacement(id);
  EXPECT_LT((placed.position_m - centre).norm(), 1e-15);
  EXPECT_EQ(placed.angle_rad, angle);
  EXPECT_GT((world.fragmentCentre_m(id) - centre).norm(), 1e-12); // the float rounding
  world.setFragmentVelocity(id, Vec2(0.0, 0.5), 5.0);             // separating: Box2D moves it
  scene.steps(1);
  EXPECT_EQ(world.fragmentPlacement(id).position_m, world.fragmentCentre_m(id));
  EXPECT_EQ(world.fragmentPlacement(id).angle_rad, world.fragmentPose(id).angle_rad);
}
