#include "fracture/split.h"
#include "relax/relaxation.h"
#include "scenarios/oedometer_scenario.h"

#include <gtest/gtest.h>

#include <box2d/b2_settings.h>

#include <Eigen/LU>

#include <algorithm>
#include <cmath>

using namespace rc;

namespace {

// One 37-cell cluster (D = 18 mm) on a fixed floor under a force-controlled
// platen, gravity on, Box2D in mm: the smallest scene with a load path.
struct PlatenScene {
  static constexpr double kDiameter_m = 0.018;
  static constexpr double kForce_N = 2e4; // platen load, N per m (about 1 MPa on the particle)
  std::unique_ptr<World> world;
  int platen = -1;
  double top_m = 0.0; ///< initial platen surface

  explicit PlatenScene(double friction = 0.7) {
    WorldDef def;
    def.gravity_m_per_s2 = Vec2(0.0, -9.81);
    def.time_step_s = 2e-5; // a dt^2 about 0.01 cell radius under the platen load
    def.linear_damping_per_s = def.angular_damping_per_s = 0.05 / def.time_step_s;
    world = std::make_unique<World>(def);
    Particle particle;
    particle.geometry = makeCluster("c", kDiameter_m);
    particle.bond_intact.assign(particle.geometry.bonds.size(), 1);
    particle.crack_half_length_m.assign(particle.geometry.bonds.size(), 0.0);
    double low = 1e9, high = -1e9;
    for (const Vec2 &c : particle.geometry.cell_centres_m) {
      low = std::min(low, c.y());
      high = std::max(high, c.y());
    }
    const double r = particle.geometry.cell_radius_m, lift = 2.0 * r - low; // bottom 1 r up
    world->addParticle(particle, Pose{Vec2(0.0, lift), 0.0});
    world->addBoundary({0.0, -0.005}, {0.05, 0.005}, BoundaryMotion::fixed, friction);
    top_m = lift + high + 2.0 * r;
    platen = world->addBoundary({0.0, top_m + 0.005}, {0.05, 0.005},
                                BoundaryMotion::force_controlled, friction, 0.01);
    world->setBoundaryForce(platen, -(kForce_N - world->boundaryMass_kg(platen) * 9.81));
  }
  PlatenTarget target() const {
    return {platen, kForce_N, 0.0,
            [this] { return world->boundaryPosition_m(platen).y() - 0.005; }};
  }
  RelaxDef relaxDef() const {
    RelaxDef def;
    def.profile = RelaxProfile::admissible;
    def.reference_length_m = cellRadiusForDiameter_m(kDiameter_m);
    def.stress_Pa = kForce_N / kDiameter_m;
    def.max_settle_steps = 40000;
    return def;
  }
};

// Splits fragment 0 in two along a line in its particle's frame.
void splitFirstFragment(World &world, const CrackLine &line) {
  const Fragment &whole = world.fragments()[0];
  const SplitResult split =
      splitAlongLine(world.particle(0).geometry, whole.cells, whole.bonds, line);
  ASSERT_EQ(split.pieces.size(), 2u);
  world.splitFragment(0, split.pieces);
}

double platenCarried_N(const std::vector<ContactPoint> &forces, int platen) {
  return boundaryContactForce_N(forces, platen).y();
}

} // namespace

// At rest nothing is out of balance: no step is taken, and the min-energy
// forces it returns carry the platen load (1e-6, the solve's softness).
TEST(Relaxation, BalancedSceneNeedsNoSettle) {
  PlatenScene scene;
  Relaxer relaxer(*scene.world, scene.relaxDef(), scene.target());
  ASSERT_TRUE(relaxer.settleAll().converged);
  const RelaxReport report = relaxer.relaxAfterChange();
  EXPECT_TRUE(report.skipped);
  EXPECT_EQ(report.steps, 0);
  ASSERT_FALSE(report.forces.empty());
  EXPECT_NEAR(platenCarried_N(report.forces, scene.platen), PlatenScene::kForce_N,
              1e-6 * PlatenScene::kForce_N);
}

// Rigid statics is homogeneous: a doubled platen load leaves the particle
// balanced (no step), and the forces carry exactly the new load.
TEST(Relaxation, DoubledLoadStaysAdmissible) {
  PlatenScene scene;
  Relaxer relaxer(*scene.world, scene.relaxDef(), scene.target());
  ASSERT_TRUE(relaxer.settleAll().converged);
  const double doubled_N = 2.0 * PlatenScene::kForce_N;
  const double weight_N = scene.world->boundaryMass_kg(scene.platen) * 9.81;
  scene.world->setBoundaryForce(scene.platen, -(doubled_N - weight_N));
  relaxer.setAppliedForce(doubled_N);
  const RelaxReport report = relaxer.relaxAfterChange();
  EXPECT_TRUE(report.skipped);
  EXPECT_EQ(report.steps, 0);
  EXPECT_NEAR(platenCarried_N(report.forces, scene.platen), doubled_N, 1e-6 * doubled_N);
}

// Holding leaves poses exactly in place, and a release restores the contacts'
// warm-start impulses exactly (Box2D recreates the contacts in between).
TEST(Relaxation, HoldKeepsPosesAndWarmStarts) {
  PlatenScene scene;
  Relaxer relaxer(*scene.world, scene.relaxDef(), scene.target());
  ASSERT_TRUE(relaxer.settleAll().converged);
  scene.world->updateContacts();
  const std::vector<ContactPoint> before = scene.world->contacts();
  const Pose pose = scene.world->fragmentPose(0);
  scene.world->hold({1}, {0, 1});
  EXPECT_TRUE(scene.world->isHeld(0));
  for (int i = 0; i < 20; ++i) scene.world->step();
  EXPECT_EQ(scene.world->fragmentPose(0).position_m, pose.position_m);
  scene.world->hold({}, {});
  EXPECT_FALSE(scene.world->isHeld(0));
  scene.world->updateContacts();
  const std::vector<ContactPoint> &after = scene.world->contacts();
  ASSERT_EQ(after.size(), before.size());
  double total_before = 0.0, total_after = 0.0;
  for (std::size_t i = 0; i < before.size(); ++i) {
    total_before += before[i].normal_force_N;
    total_after += after[i].normal_force_N;
  }
  EXPECT_GT(total_before, 0.0);
  EXPECT_EQ(total_after, total_before);
}

// A fragment outside the scene's box is reported as instability, not carried on.
TEST(Relaxation, LeavingTheBoxIsAnError) {
  PlatenScene scene;
  RelaxDef def = scene.relaxDef();
  def.container_max_m = Vec2(1.0, 0.002); // the particle's centre sits near 9 mm
  Relaxer relaxer(*scene.world, def, scene.target());
  EXPECT_THROW(relaxer.settleAll(), UnstableError);
}

// Stress test: a tiny specimen at 3-8 MPa (cascades of simultaneous failures,
// one-cell chips): finite, inside the box, overlaps bounded, balanced platen.
// Box2D's rigid contacts keep overlaps near its slop; soft contacts overlap by
// force / kn, which at 5-8 MPa reaches half a cell radius where a force chain
// carries the load of this 4-particle-wide specimen (the contact law out of
// its range: the run stops as unstable, seed 1 at 5 MPa), so they are tested
// at 3 MPa, 2.6 times the paper's creep stress.
struct HighStressCase {
  const char *profile;
  double stress_Pa;
  double max_overlap_over_r_min; ///< the contact law's range
};
void PrintTo(const HighStressCase &c, std::ostream *os) {
  *os << c.profile << " at " << c.stress_Pa << " Pa";
}
class HighStress : public testing::TestWithParam<HighStressCase> {};

TEST_P(HighStress, SpecimenStaysPhysical) {
  const RunContext context =
      resolveScenario(std::string(ROCKCREEP_SOURCE_DIR) + "/scenarios/oedometer_small.toml",
                      {"sample.width_m=0.035", "sample.height_m=0.035", "test.max_events=40",
                       "test.stress_Pa=" + std::to_string(GetParam().stress_Pa),
                       std::string("numerics.profile=") + GetParam().profile},
                      "/tmp/unused");
  const OedometerDef def = oedometerDef(context.params, context.scenario_file);
  const OedometerResult r = runOedometer(def, 2);
  ASSERT_GT(r.failures.size(), 10u);
  const double r_min = cellRadiusForDiameter_m(0.005);
  for (const CreepRow &row : r.creep) {
    EXPECT_TRUE(std::isfinite(row.axial_strain));
    EXPECT_LT(row.max_overlap_m, GetParam().max_overlap_over_r_min * r_min);
    // At 8 MPa the default 1.5e8 N/m contact and bond springs compress by
    // 10-16 % (Clapeyron); the min-energy multipliers once gave 150 % on the
    // 200 mm specimen at 1.14 MPa.
    EXPECT_GT(row.elastic_strain, -1e-3);
    EXPECT_LT(row.elastic_strain, 0.3);
  }
  for (const FragmentRecord &f : r.fragments_final) {
    EXPECT_GT(f.centroid_m.x(), 0.0);
    EXPECT_LT(f.centroid_m.x(), def.width_m);
    EXPECT_GT(f.centroid_m.y(), 0.0);
  }
}

INSTANTIATE_TEST_SUITE_P(Relaxation, HighStress,
                         testing::Values(HighStressCase{"box2d", 8e6, 0.05},
                                         HighStressCase{"admissible", 8e6, 0.05},
                                         HighStressCase{"fast", 8e6, 0.05},
                                         HighStressCase{"quasi_static", 3e6, 0.5}),
                         [](const testing::TestParamInfo<HighStressCase> &info) {
                           return std::string(info.param.profile);
                         });

// A run whose relaxation goes unstable hands over the state of the last event
// boundary: the state it was resumed from (the same bytes but for its
// wall-clock timings), so both continue alike. An overlap limit below zero
// (every touching contact too deep) makes the first settle after that
// boundary "unstable" on purpose.
TEST(Relaxation, UnstableRunGivesBackTheLastGoodState) {
  const RunContext context = resolveScenario(
      std::string(ROCKCREEP_SOURCE_DIR) + "/scenarios/oedometer_small.toml",
      {"sample.width_m=0.035", "sample.height_m=0.035", "test.stress_Pa=4e6"}, "/tmp/unused");
  OedometerDef def = oedometerDef(context.params, context.scenario_file);
  std::string saved;
  int boundaries = 0;
  OedometerHooks stop_at_third;
  stop_at_third.boundary = [&](const std::function<std::string()> &state) {
    if (++boundaries < 3) return false;
    saved = state();
    return true;
  };
  const OedometerResult stopped = runOedometer(def, 3, "", stop_at_third);
  ASSERT_TRUE(stopped.interrupted);
  def.max_events = int(stopped.failures.size()) + 6; // the continuations below: a few more

  OedometerDef unstable = def;
  unstable.relax.max_overlap_ratio = -1.0;
  std::string handed_over, reason;
  OedometerHooks watch;
  watch.unstable = [&](const std::string &state, const std::string &why) {
    handed_over = state;
    reason = why;
  };
  EXPECT_THROW(resumeOedometer(unstable, saved, "saved", "", watch), UnstableError);
  EXPECT_NE(reason.find("overlaps"), std::string::npos) << reason;
  ASSERT_EQ(handed_over.size(), saved.size());

  const OedometerResult from_saved = resumeOedometer(def, saved, "saved", "", {});
  const OedometerResult from_handed = resumeOedometer(def, handed_over, "handed over", "", {});
  ASSERT_EQ(from_saved.creep.size(), from_handed.creep.size());
  ASSERT_GT(from_saved.failures.size(), stopped.failures.size());
  for (std::size_t i = 0; i < from_saved.creep.size(); ++i) {
    EXPECT_EQ(from_saved.creep[i].time_s, from_handed.creep[i].time_s);
    EXPECT_EQ(from_saved.creep[i].axial_strain, from_handed.creep[i].axial_strain);
  }
}

TEST(Relaxation, ElasticDisplacementsDoTheWorkOfTheLoads) {
  // Settled cluster under the platen, gravity on: the work of the loads on
  // the elastic displacements is twice the complementary energy,
  // P delta_platen + sum W_f . u_f = sum f^2 / k (plastic slip on the cone
  // does no work: the cone goes through the origin). It holds for the
  // regularised solve up to the energy of the ties (about eps = 1e-7 of it;
  // measured 9e-8): 1e-6. The bond network's compliance makes the platen sink further.
  PlatenScene scene;
  World &world = *scene.world;
  Relaxer relaxer(world, scene.relaxDef(), scene.target());
  ASSERT_TRUE(relaxer.settleAll().converged);
  const RelaxReport report = relaxer.relaxAfterChange();
  ASSERT_TRUE(report.skipped);

  const ContactStiffness stiffness = scene.relaxDef().stiffness;
  WorldDisplacement rigid_cells;
  const std::vector<ContactPoint> forces = minEnergyContactForces(
      world, world.contacts(), stiffness, nullptr, nullptr, nullptr, &rigid_cells);
  double twice_energy = 0.0;
  for (const ContactPoint &c : forces)
    twice_energy += c.normal_force_N * c.normal_force_N / stiffness.normal_N_per_m +
                    c.tangent_force_N * c.tangent_force_N / stiffness.shear_N_per_m;
  const double delta = -rigid_cells.boundary_y_m[scene.platen];
  double work = PlatenScene::kForce_N * delta; // servo force plus the platen's weight
  for (int id : world.aliveFragments())
    work +=
        world.fragmentMass_kg(id) * world.def().gravity_m_per_s2.dot(rigid_cells.fragment_m[id]);
  ASSERT_GT(delta, 0.0);
  EXPECT_NEAR(work, twice_energy, 1e-6 * twice_energy);

  BondLoadSolver bonds(BondStiffness{stiffness.normal_N_per_m, stiffness.shear_N_per_m});
  WorldDisplacement elastic_cells;
  minEnergyContactForces(world, world.contacts(), stiffness, &bonds, nullptr, nullptr,
                         &elastic_cells);
  EXPECT_GT(-elastic_cells.boundary_y_m[scene.platen], 1.05 * delta);
}

namespace {
// Lever arms (x - the cluster's centre) of the loaded contact points on a boundary.
std::vector<double> armsOn(const World &world, int boundary) {
  std::vector<double> arms;
  const double centre_x = world.fragmentCentre_m(0).x();
  for (const ContactPoint &c : world.contacts())
    if ((c.a.boundary == boundary || c.b.boundary == boundary) && c.normal_force_N > 0.0)
      arms.push_back(c.point_m.x() - centre_x);
  return arms;
}
} // namespace

// The soft-contact equilibrium of one cluster between a floor and a platen,
// frictionless, by FIRE and by Newton: both carry the load (the floor the cluster's weight too) to
// the solver's tolerance, and a doubled load moves the platen by what the
// contact springs give in closed form. The cluster is a rigid body on two
// rows of parallel springs at its contact points; the platen's increment dw,
// the cluster's du (down) and dtheta follow from three linear equations: the
// platen carries dP, the cluster's vertical forces and moments balance (arms
// a from its centre; a point's overlap grows by du - dtheta a below, dw - du +
// dtheta a above), with the arms halfway between the two states. Tolerance
// 5e-3: the cluster rotates by 3.5 mrad to 7 mrad, which lowers points 9 mm
// above its centre by (cos 3.5e-3 - cos 7e-3) 9 mm = 1.7e-7 m, a second-order
// term of 2e-3 of the 7.4e-5 m the linear equations leave out. A second solve at the same load
// finds nothing to do.
TEST(QuasiStatic, ClusterBetweenPlatensMatchesItsSprings) {
  for (const QuasiStaticSolver solver : {QuasiStaticSolver::fire, QuasiStaticSolver::newton}) {
    SCOPED_TRACE(solver == QuasiStaticSolver::fire ? "fire" : "newton");
    PlatenScene scene(0.0);
    RelaxDef def = scene.relaxDef();
    def.profile = RelaxProfile::quasi_static;
    def.quasi_static_tolerance = 1e-6;
    def.quasi_static_solver = solver;
    Relaxer relaxer(*scene.world, def, scene.target());
    const RelaxReport first = relaxer.settleAll();
    ASSERT_TRUE(first.converged);
    EXPECT_GT(first.iterations, 0);
    World &world = *scene.world;
    const int floor = 0;
    const double P = PlatenScene::kForce_N, weight_N = world.fragmentMass_kg(0) * 9.81;
    EXPECT_NEAR(platenCarried_N(world.contacts(), scene.platen), P, 2e-6 * P);
    EXPECT_NEAR(-boundaryContactForce_N(world.contacts(), floor).y(), P + weight_N, 2e-6 * P);
    for (const ContactPoint &c : world.contacts()) EXPECT_GE(c.normal_force_N, 0.0);

    const RelaxReport again = relaxer.relaxAfterChange();
    EXPECT_TRUE(again.skipped);
    EXPECT_EQ(again.iterations, 0);

    const std::vector<double> below_P = armsOn(world, floor), above_P = armsOn(world, scene.platen);
    ASSERT_GE(below_P.size(), 2u);
    ASSERT_GE(above_P.size(), 2u);
    const double y_before = world.boundaryPosition_m(scene.platen).y();
    relaxer.setAppliedForce(2.0 * P);
    ASSERT_TRUE(relaxer.relaxAfterChange().converged);
    const std::vector<double> below_2P = armsOn(world, floor),
                              above_2P = armsOn(world, scene.platen);
    ASSERT_EQ(above_2P.size(), above_P.size());
    ASSERT_EQ(below_2P.size(), below_P.size());

    Eigen::Matrix3d K = Eigen::Matrix3d::Zero(); // unknowns dw, du, dtheta
    for (std::size_t i = 0; i < above_P.size(); ++i) {
      const double a = 0.5 * (above_P[i] + above_2P[i]); // the rotation moves the arms
      const Eigen::RowVector3d overlap(1.0, -1.0, a);    // dw - du + dtheta a
      K.row(0) += overlap;
      K.row(1) -= overlap;
      K.row(2) -= a * overlap;
    }
    for (std::size_t i = 0; i < below_P.size(); ++i) {
      const double a = 0.5 * (below_P[i] + below_2P[i]);
      const Eigen::RowVector3d overlap(0.0, 1.0, -a); // du - dtheta a
      K.row(1) += overlap;
      K.row(2) += a * overlap;
    }
    const double kn = def.stiffness.normal_N_per_m;
    const Eigen::Vector3d increment = K.fullPivLu().solve(Eigen::Vector3d(P / kn, 0.0, 0.0));
    EXPECT_NEAR(y_before - world.boundaryPosition_m(scene.platen).y(), increment(0),
                5e-3 * increment(0));
  }
}

// A split leaves its cut faces touching, the bonds' load now on the contact
// between the pieces. Box2D rests every polygon contact at two skins less its
// slop (b2_polygonRadius = 2 b2_linearSlop in mm: a 15 um gap between the
// true surfaces), so it pushes the pieces 15 um apart and the platen up: each
// failure jacks its neighbours. On soft contacts the cut closes under the
// load (overlap force / kn) and the platen goes down by the cut's compliance.
TEST(QuasiStatic, SplitClosesUnderLoadWhereBox2dOpensIt) {
  for (const RelaxProfile profile : {RelaxProfile::whole, RelaxProfile::quasi_static}) {
    SCOPED_TRACE(toString(profile));
    PlatenScene scene;
    RelaxDef def = scene.relaxDef();
    def.profile = profile;
    Relaxer relaxer(*scene.world, def, scene.target());
    ASSERT_TRUE(relaxer.settleAll().converged);
    World &world = *scene.world;
    const double platen_before_m = world.boundaryPosition_m(scene.platen).y();
    splitFirstFragment(world, CrackLine{Vec2(0.0, 0.0005), Vec2(1.0, 0.0)});
    ASSERT_TRUE(relaxer.relaxAfterChange().converged);
    world.updateContacts();
    int cut_points = 0;
    for (const ContactPoint &c : world.contacts()) {
      if (c.a.fragment < 1 || c.b.fragment < 1) continue;
      ++cut_points;
      if (profile == RelaxProfile::whole)
        EXPECT_NEAR(c.separation_m,
                    world.def().scale.toMetres(2.0 * b2_polygonRadius - b2_linearSlop), 1e-7);
      else
        EXPECT_LT(c.separation_m, 0.0);
    }
    EXPECT_GT(cut_points, 4);
    const double platen_moved_m = world.boundaryPosition_m(scene.platen).y() - platen_before_m;
    if (profile == RelaxProfile::whole)
      EXPECT_GT(platen_moved_m, 1e-5);
    else
      EXPECT_LT(platen_moved_m, 0.0);
  }
}

// Local relaxation moves only what a change puts out of balance, and reaches
// the equilibrium the global one does. Beside the platen scene, a second
// cluster is pressed between its own floor and a fixed lid (5 um of overlap):
// loaded, so it is checked, but not connected to the first. A split of the
// first cluster under the platen leaves the second exactly where it was, and
// the platen settles as far as with every body moving, within 1e-3 of the
// settlement (each solve balances to 1e-6 of the loads).
TEST(QuasiStatic, LocalRelaxationMovesOnlyWhatAChangeUnbalances) {
  double settlement_m[2] = {0.0, 0.0};
  for (const bool local : {false, true}) {
    SCOPED_TRACE(local ? "local" : "global");
    PlatenScene scene;
    World &world = *scene.world;
    const double x = 0.2;
    const Particle &first = world.particle(0);
    double low = 1e9, high = -1e9; // the cluster's extent in y, particle frame
    for (std::size_t cell = 0; cell < first.geometry.cell_centres_m.size(); ++cell)
      for (const Vec2 &corner : first.geometry.hexagonOutline_m(int(cell))) {
        low = std::min(low, corner.y());
        high = std::max(high, corner.y());
      }
    const int pressed = world.addParticle(first, Pose{Vec2(x, -low), 0.0});
    world.addBoundary({x, -0.005}, {0.02, 0.005}, BoundaryMotion::fixed, 0.7);
    world.addBoundary({x, high - low - 5e-6 + 0.005}, {0.02, 0.005}, BoundaryMotion::fixed, 0.7);
    RelaxDef def = scene.relaxDef();
    def.profile = RelaxProfile::quasi_static;
    def.quasi_static_tolerance = 1e-6;
    def.quasi_static_local = local;
    Relaxer relaxer(world, def, scene.target());
    ASSERT_TRUE(relaxer.settleAll().converged);
    double pressed_carried_N = 0.0;
    for (const ContactPoint &c : world.contacts())
      if (c.a.fragment == pressed || c.b.fragment == pressed) pressed_carried_N += c.normal_force_N;
    EXPECT_GT(pressed_carried_N, 100.0 * world.fragmentMass_kg(pressed) * 9.81);
    const Pose pressed_before = world.fragmentPose(pressed);
    const double platen_before_m = world.boundaryPosition_m(scene.platen).y();
    splitFirstFragment(world, CrackLine{Vec2(0.0005, 0.0), Vec2(0.0, 1.0)});
    const RelaxReport report = relaxer.relaxAfterChange();
    ASSERT_TRUE(report.converged);
    settlement_m[local] = platen_before_m - world.boundaryPosition_m(scene.platen).y();
    const Pose pressed_after = world.fragmentPose(pressed);
    if (local) {
      EXPECT_EQ(report.region_fragments, 2);
      EXPECT_EQ(pressed_after.position_m, pressed_before.position_m);
      EXPECT_EQ(pressed_after.angle_rad, pressed_before.angle_rad);
      const RelaxReport again = relaxer.relaxAfterChange();
      EXPECT_TRUE(again.skipped);
      EXPECT_EQ(again.iterations, 0);
    }
  }
  EXPECT_GT(settlement_m[0], 0.0);
  EXPECT_NEAR(settlement_m[1], settlement_m[0], 1e-3 * settlement_m[0]);
}

namespace {
// The platen scene's soft-contact solve, called directly (no Relaxer).
QuasiStaticDef softDef(const PlatenScene &scene, QuasiStaticSolver solver, double tolerance) {
  QuasiStaticDef def;
  def.solver = solver;
  def.force_tolerance = tolerance;
  def.stress_Pa = scene.relaxDef().stress_Pa;
  return def;
}
} // namespace

// Newton finds a known equilibrium from a perturbed start. The cluster under
// the platen (friction 10) is brought to equilibrium by FIRE at 1e-7; the
// cluster is then moved by 0.2 um and 3e-6 rad and the platen by 0.1 um, the
// tangential springs stretched with the motion (every contact sticks: the
// largest stretch force, ks x 0.2 um = 140 N/m, is under a fifth of the
// smallest margin to a friction cap), so the elastic problem is linear and its
// equilibrium unique. Newton and FIRE, each from that start at 1e-7, return
// to it within 1e-9 m and 1e-7 rad (Box2D's float pose of a body 9 mm from
// the origin resolves 1e-10 m; the residual leaves about 1e-12 m, the
// geometry's second order (0.2 um)^2 / 9 mm = 4e-12 m). Measured: Newton 3
// iterations, FIRE 130.
TEST(QuasiStatic, NewtonReturnsToAKnownEquilibriumFromAPerturbedStart) {
  PlatenScene reference(10.0);
  const QuasiStaticPlaten platen{reference.platen, PlatenScene::kForce_N};
  ASSERT_TRUE(
      relaxQuasiStatic(*reference.world, softDef(reference, QuasiStaticSolver::fire, 1e-7), platen)
          .converged);
  const Vec2 centre_m = reference.world->fragmentCentre_m(0);
  const double angle_rad = reference.world->fragmentPose(0).angle_rad;
  const double platen_m = reference.world->boundaryPosition_m(reference.platen).y();
  double smallest_cap_N = 1e300;
  for (const ContactPoint &c : reference.world->contacts())
    if (c.normal_force_N > 0.0)
      smallest_cap_N =
          std::min(smallest_cap_N, c.friction * c.normal_force_N - std::abs(c.tangent_force_N));
  ASSERT_GT(smallest_cap_N, 5.0 * 7e8 * 2e-7);

  for (const QuasiStaticSolver solver : {QuasiStaticSolver::newton, QuasiStaticSolver::fire}) {
    SCOPED_TRACE(solver == QuasiStaticSolver::fire ? "fire" : "newton");
    PlatenScene scene(10.0);
    World &world = *scene.world;
    ASSERT_TRUE(
        relaxQuasiStatic(world, softDef(scene, QuasiStaticSolver::fire, 1e-7), platen).converged);
    ASSERT_EQ(world.fragmentCentre_m(0), centre_m); // the same scene, the same equilibrium
    BodyIncrements moved;
    moved.fragment_m = {Vec2(1.2e-7, -1.6e-7)};
    moved.fragment_rad = {3e-6};
    moved.boundary_y_m.assign(std::size_t(world.boundaryCount()), 0.0);
    moved.boundary_y_m[scene.platen] = -1e-7;
    world.placeFragment(0, centre_m + moved.fragment_m[0], angle_rad + moved.fragment_rad[0]);
    world.placeBoundary(scene.platen, platen_m + moved.boundary_y_m[scene.platen]);
    BodyLoads loads;
    world.softContactLoads(QuasiStaticDef{}.law, &moved, loads);
    const QuasiStaticReport report = relaxQuasiStatic(world, softDef(scene, solver, 1e-7), platen);
    ASSERT_TRUE(report.converged);
    EXPECT_GT(report.iterations, 0);
    EXPECT_LT((world.fragmentCentre_m(0) - centre_m).norm(), 1e-9);
    EXPECT_NEAR(world.fragmentPose(0).angle_rad, angle_rad, 1e-7);
    EXPECT_NEAR(world.boundaryPosition_m(scene.platen).y(), platen_m, 1e-9);
  }
}

// A contact at the friction limit slides, and Newton's active set handles it.
// The cluster under the platen (floor and platen friction 0.2, mixed with
// the fragments' 0.7) is given a sideways gravity whose pull on the cluster
// is a share of what friction can hold at the floor and the platen,
// mu (2 P + m g). At 0.95 of it an equilibrium exists: Newton reaches it, the
// contacts carry the pull (to the solve's tolerance, 1e-6 of the carried
// load), none beyond its cap, and some at it (within 1e-3: measured 5 of
// 10 points within 1e-3, the others at 0.76-0.96). At 1.05 none exists: no
// balance in 300 iterations, and the cluster slides with the pull. Newton
// starts at Box2D's float pose; from the double pose FIRE starts at, its
// active set cycles at 0.95 (docs/numerics.md "Collision passes").
TEST(QuasiStatic, NewtonSlidesAtTheFrictionLimit) {
  for (const double share : {0.95, 1.05}) {
    SCOPED_TRACE(share);
    PlatenScene scene(0.2);
    World &world = *scene.world;
    const QuasiStaticPlaten platen{scene.platen, PlatenScene::kForce_N};
    ASSERT_TRUE(
        relaxQuasiStatic(world, softDef(scene, QuasiStaticSolver::newton, 1e-6), platen).converged);
    double mu = 0.0;
    for (const ContactPoint &c : world.contacts()) mu = std::max(mu, c.friction);
    ASSERT_NEAR(mu, std::sqrt(0.2 * 0.7), 1e-6); // Box2D's mixing rule
    const double m = world.fragmentMass_kg(0), P = PlatenScene::kForce_N;
    const double pull_N = share * mu * (2.0 * P + m * 9.81);
    world.setGravity(Vec2(pull_N / m, -9.81));
    const Vec2 before_m = world.fragmentCentre_m(0);
    QuasiStaticDef def = softDef(scene, QuasiStaticSolver::newton, 1e-6);
    def.max_iterations = 300;
    const QuasiStaticReport report = relaxQuasiStatic(world, def, platen);
    if (share > 1.0) {
      EXPECT_FALSE(report.converged);
      EXPECT_GT(world.fragmentCentre_m(0).x() - before_m.x(), 1e-4); // 300 capped steps of 10 um
      continue;
    }
    ASSERT_TRUE(report.converged);
    double tangential_N = 0.0, carried_N = 0.0;
    int at_cap = 0;
    for (const ContactPoint &c : world.contacts()) {
      if (c.a.fragment != 0 && c.b.fragment != 0) continue;
      const Vec2 t(c.normal.y(), -c.normal.x());
      const Vec2 on_cluster =
          (c.b.fragment == 0 ? 1.0 : -1.0) * (c.normal_force_N * c.normal + c.tangent_force_N * t);
      tangential_N += on_cluster.x();
      carried_N += on_cluster.norm();
      EXPECT_LE(std::abs(c.tangent_force_N), c.friction * c.normal_force_N * (1.0 + 1e-12));
      at_cap += std::abs(c.tangent_force_N) >= c.friction * c.normal_force_N * (1.0 - 1e-3);
    }
    EXPECT_NEAR(tangential_N, -pull_N, 1e-6 * carried_N);
    EXPECT_GT(at_cap, 0);
  }
}

// A collision pass with a recollide travel recomputes the manifolds of the
// bodies that travelled that far and carries the contacts between the
// others. After a split of the cluster under the platen (friction 10), at
// rest, one piece is moved by 3 um and the other by 0.2 um, the travel 1 um:
// only the first's contacts are recomputed, and its loads are those of a
// pass that recomputes every manifold, to the last bit (its contacts, the
// other piece's included, are recomputed in both); the second's are within
// 1e-4 of the platen load (its floor and platen contacts are face contacts,
// carried exactly by a translation: what can differ is the float rounding
// of Box2D's recomputed points, measured 0 to 8e-6 of the platen load).
TEST(QuasiStatic, RecollideTravelRecomputesTheTravelledBodiesAndCarriesTheOthers) {
  BodyLoads loads[2];
  long recomputed[2] = {};
  int pieces[2] = {};
  for (int k = 0; k < 2; ++k) {
    SCOPED_TRACE(k == 0 ? "recollide travel 1 um" : "every manifold");
    PlatenScene scene(10.0);
    World &world = *scene.world;
    splitFirstFragment(world, CrackLine{Vec2(0.0, 0.0005), Vec2(1.0, 0.0)});
    const QuasiStaticPlaten platen{scene.platen, PlatenScene::kForce_N};
    ASSERT_TRUE(
        relaxQuasiStatic(world, softDef(scene, QuasiStaticSolver::fire, 1e-7), platen).converged);
    const std::vector<int> alive = world.aliveFragments();
    ASSERT_EQ(alive.size(), 2u);
    std::copy(alive.begin(), alive.end(), pieces);
    world.setRecollideTravel(k == 0 ? 1e-6 : 0.0);
    world.softContactLoads(QuasiStaticDef{}.law, nullptr, loads[k]); // every manifold
    BodyIncrements moved;
    moved.fragment_m.assign(world.fragments().size(), Vec2::Zero());
    moved.fragment_rad.assign(world.fragments().size(), 0.0);
    moved.boundary_y_m.assign(std::size_t(world.boundaryCount()), 0.0);
    moved.fragment_m[pieces[0]] = Vec2(3e-6, 0.0);
    moved.fragment_m[pieces[1]] = Vec2(0.0, -2e-7);
    for (int id : pieces) {
      const Pose pose = world.fragmentPose(id);
      world.placeFragment(id, world.fragmentCentre_m(id) + moved.fragment_m[id], pose.angle_rad);
    }
    const long before = world.manifoldsRecomputed();
    world.softContactLoads(QuasiStaticDef{}.law, &moved, loads[k]);
    recomputed[k] = world.manifoldsRecomputed() - before;
    world.setRecollideTravel(0.0);
  }
  EXPECT_EQ(loads[0].fragment_N[pieces[0]], loads[1].fragment_N[pieces[0]]);
  EXPECT_EQ(loads[0].fragment_Nm[pieces[0]], loads[1].fragment_Nm[pieces[0]]);
  EXPECT_EQ(loads[0].fragment_points[pieces[1]], loads[1].fragment_points[pieces[1]]);
  const Vec2 stale_N = loads[0].fragment_N[pieces[1]] - loads[1].fragment_N[pieces[1]];
  EXPECT_LT(stale_N.norm(), 1e-4 * PlatenScene::kForce_N);
  EXPECT_GT(recomputed[0], 0);
  EXPECT_LT(recomputed[0], recomputed[1]); // not the second piece's floor and platen contacts
  EXPECT_GT(loads[1].fragment_carried_N[pieces[1]], PlatenScene::kForce_N); // it is loaded
}

// A pass in which no body travelled the recollide travel recomputes no
// manifold and carries every contact: its loads are those of a carried pass
// from the same state, to the last bit. Both pieces of a split cluster under
// the platen (friction 10), at rest, are moved by 0.22 um and turned by
// 1e-6 rad (5 nm at a cell's reach), the travel 1 um.
TEST(QuasiStatic, RecollideTravelCarriesTheContactsBetweenBodiesNotDue) {
  BodyLoads loads[2];
  long recomputed = -1;
  std::vector<int> alive;
  int platen_id = -1;
  for (int k = 0; k < 2; ++k) {
    SCOPED_TRACE(k == 0 ? "collision pass, recollide travel 1 um" : "carried pass");
    PlatenScene scene(10.0);
    World &world = *scene.world;
    platen_id = scene.platen;
    splitFirstFragment(world, CrackLine{Vec2(0.0, 0.0005), Vec2(1.0, 0.0)});
    const QuasiStaticPlaten platen{scene.platen, PlatenScene::kForce_N};
    ASSERT_TRUE(
        relaxQuasiStatic(world, softDef(scene, QuasiStaticSolver::fire, 1e-7), platen).converged);
    alive = world.aliveFragments();
    ASSERT_EQ(alive.size(), 2u);
    world.setRecollideTravel(1e-6);
    world.softContactLoads(QuasiStaticDef{}.law, nullptr, loads[k]); // every manifold
    BodyIncrements moved;
    moved.fragment_m.assign(world.fragments().size(), Vec2::Zero());
    moved.fragment_rad.assign(world.fragments().size(), 0.0);
    moved.boundary_y_m.assign(std::size_t(world.boundaryCount()), 0.0);
    for (int id : alive) {
      moved.fragment_m[id] = Vec2(1e-7, -2e-7);
      moved.fragment_rad[id] = 1e-6;
      const Pose pose = world.fragmentPose(id);
      world.placeFragment(id, world.fragmentCentre_m(id) + moved.fragment_m[id],
                          pose.angle_rad + moved.fragment_rad[id]);
    }
    const long before = world.manifoldsRecomputed();
    world.softContactLoads(QuasiStaticDef{}.law, &moved, loads[k], nullptr,
                           k == 0 ? ContactGeometry::collide : ContactGeometry::carry);
    if (k == 0) recomputed = world.manifoldsRecomputed() - before;
    world.setRecollideTravel(0.0);
  }
  EXPECT_EQ(recomputed, 0);
  for (int id : alive) {
    EXPECT_EQ(loads[0].fragment_N[id], loads[1].fragment_N[id]);
    EXPECT_EQ(loads[0].fragment_Nm[id], loads[1].fragment_Nm[id]);
    EXPECT_EQ(loads[0].fragment_points[id], loads[1].fragment_points[id]);
    EXPECT_GT(loads[0].fragment_carried_N[id], PlatenScene::kForce_N); // both are loaded
  }
  EXPECT_EQ(loads[0].boundary_y_N[std::size_t(platen_id)],
            loads[1].boundary_y_N[std::size_t(platen_id)]);
}

// After a split, Newton, FIRE with the affine step, FIRE keeping the points
// Box2D's manifolds drop, FIRE with ten times the default travel between
// collision passes (10 um: two bodies closing by 20 um, the reach of Box2D's
// manifolds, are still seen), and FIRE recomputing only the manifolds of
// bodies that travelled 2 um reach plain FIRE's state (every manifold at
// every pass) from the same start: the platen's settlement within 1e-3 of
// it and every piece within 1e-8 m (each balances to 1e-6 of the loads).
// Friction 10 everywhere, so that no contact slides: where one slides the
// answer depends on the path (friction 0.7, a cut at 17 degrees from
// vertical: Newton's settlement 4 % off FIRE's, both balanced), and the
// ensemble bench is the comparison that counts. Measured: a settlement of
// 7 um; FIRE 130 iterations, with the affine step 140, Newton 3, with the
// long carry 130 (no collision pass for travel, against about 7 at 1 um).
TEST(QuasiStatic, NewtonAffineAndLongCarryReachFiresStateAfterASplit) {
  struct Variant {
    const char *name;
    QuasiStaticSolver solver;
    bool affine;
    double carry_travel_m;
    long keep_dropped_after = 1000000000;
    double recollide_travel_m = 0.0;
  };
  const Variant variants[] = {
      {"fire", QuasiStaticSolver::fire, false, 1e-6},
      {"fire, affine", QuasiStaticSolver::fire, true, 1e-6},
      {"newton", QuasiStaticSolver::newton, false, 1e-6},
      {"fire, carry 10 um", QuasiStaticSolver::fire, false, 1e-5},
      {"fire, dropped points kept", QuasiStaticSolver::fire, false, 1e-6, 0},
      {"fire, recollide travel 2 um", QuasiStaticSolver::fire, false, 1e-6, 1000000000, 2e-6}};
  constexpr int kVariants = 6;
  double settlement_m[kVariants] = {};
  std::vector<Vec2> pieces[kVariants];
  for (int k = 0; k < kVariants; ++k) {
    SCOPED_TRACE(variants[k].name);
    PlatenScene scene(10.0);
    scene.world->setFragmentFriction(10.0);
    World &world = *scene.world;
    RelaxDef def = scene.relaxDef();
    def.profile = RelaxProfile::quasi_static;
    def.quasi_static_tolerance = 1e-6;
    Relaxer fire(world, def, scene.target());
    ASSERT_TRUE(fire.settleAll().converged);
    const double platen_before_m = world.boundaryPosition_m(scene.platen).y();
    splitFirstFragment(world, CrackLine{Vec2(0.0, 0.0005), Vec2(1.0, 0.0)});
    def.quasi_static_solver = variants[k].solver;
    def.quasi_static_affine = variants[k].affine;
    def.quasi_static_carry_travel_m = variants[k].carry_travel_m;
    def.quasi_static_keep_dropped_after = variants[k].keep_dropped_after;
    def.quasi_static_recollide_travel_m = variants[k].recollide_travel_m;
    Relaxer relaxer(world, def, scene.target());
    const RelaxReport report = relaxer.relaxAfterChange();
    ASSERT_TRUE(report.converged);
    settlement_m[k] = platen_before_m - world.boundaryPosition_m(scene.platen).y();
    for (int id : world.aliveFragments()) pieces[k].push_back(world.fragmentCentre_m(id));
  }
  EXPECT_GT(settlement_m[0], 0.0);
  for (int k = 1; k < kVariants; ++k) {
    SCOPED_TRACE(variants[k].name);
    EXPECT_NEAR(settlement_m[k], settlement_m[0], 1e-3 * settlement_m[0]);
    ASSERT_EQ(pieces[k].size(), pieces[0].size());
    for (std::size_t i = 0; i < pieces[0].size(); ++i)
      EXPECT_LT((pieces[k][i] - pieces[0][i]).norm(), 1e-8);
  }
}

namespace {
// The paper profile's integrator on its own: no stop by the strain test
// unless asked, one relaxation of `cycles` cycles.
DampedDynamicsDef cyclesOnly(long cycles) {
  DampedDynamicsDef def;
  def.max_cycles = cycles;
  def.check_cycles = 1 << 30;
  return def;
}

} // namespace

// Cundall's local damping under a constant force F: the first cycle starts
// at rest (no direction to damp against), every later one accelerates by
// (1 - alpha) F / m, so v_n = (F / m) dt (1 + (n - 1)(1 - alpha)). A free
// cluster falling under gravity, to float rounding (Box2D keeps the velocity).
TEST(DampedDynamics, LocalDampingUnderConstantForceMatchesItsClosedForm) {
  for (const double alpha : {0.0, 0.7}) {
    SCOPED_TRACE(alpha);
    WorldDef world_def;
    world_def.gravity_m_per_s2 = Vec2(0.0, -9.81);
    World world(world_def);
    Particle particle;
    particle.geometry = makeCluster("c", 0.018);
    particle.bond_intact.assign(particle.geometry.bonds.size(), 1);
    particle.crack_half_length_m.assign(particle.geometry.bonds.size(), 0.0);
    world.addParticle(particle, Pose{Vec2(0.0, 0.1), 0.0});
    DampedDynamicsDef def = cyclesOnly(40);
    def.local_damping = alpha;
    def.time_step_s = 1e-4;
    const DampedDynamicsReport report = relaxDampedDynamics(world, def, {});
    EXPECT_EQ(report.cycles, 40);
    EXPECT_FALSE(report.stopped_by_strain);
    const double expected = -9.81 * 1e-4 * (1.0 + 39.0 * (1.0 - alpha));
    EXPECT_NEAR(world.fragmentVelocity_m_per_s(0).y(), expected, 1e-6 * std::abs(expected));
    EXPECT_EQ(world.fragmentVelocity_m_per_s(0).x(), 0.0);
    EXPECT_EQ(world.fragmentSpin_rad_per_s(0), 0.0);
  }
}

// On a spring, local damping takes (1 - alpha) of the force while a body
// approaches its equilibrium and adds alpha while it moves away, so one
// swing through the equilibrium keeps sqrt((1 - alpha) / (1 + alpha)) of the
// amplitude. A disk cell at rest on the floor (one contact point under its
// centre: a pure vertical spring) whose gravity doubles (to 2e4 m/s^2: a
// micrometre) swings from the old equilibrium past the new one. Each sample
// runs n cycles from the same state in one relaxation (a relaxation starts
// from Box2D's float pose), and the lowest sample is the swing's end; the
// overshoot against the closed form within 1 %, what sampling the swing at
// a fifth of the critical step leaves.
TEST(DampedDynamics, LocalDampingOnASpringKeepsItsClosedFormShareOfASwing) {
  for (const double alpha : {0.0, 0.3, 0.7}) {
    SCOPED_TRACE(alpha);
    World world(WorldDef{});
    Particle disk;
    disk.geometry.shape_name = "c";
    disk.geometry.cell_shape = CellShape::disk;
    disk.geometry.diameter_m = 0.018;
    disk.geometry.cell_radius_m = 0.001;
    disk.geometry.cell_centres_m = {Vec2::Zero()};
    world.addParticle(disk, Pose{Vec2(0.0, 0.001), 0.0}); // touching the floor
    world.addBoundary({0.0, -0.005}, {0.05, 0.005}, BoundaryMotion::fixed, 0.0);
    auto rest = [&] {
      relaxDampedDynamics(world, cyclesOnly(20000), {});
      EXPECT_LT(world.fragmentVelocity_m_per_s(0).norm(), 1e-9);
      world.setFragmentVelocity(0, Vec2::Zero(), 0.0);
      return world.fragmentCentre_m(0).y();
    };
    world.setGravity(Vec2(0.0, -1e4));
    const double old_rest_m = rest();
    world.setGravity(Vec2(0.0, -2e4));
    const WorldState start = world.state();
    double lowest_m = old_rest_m;
    for (long cycles = 1; cycles < 400; ++cycles) {
      world.restore(start);
      DampedDynamicsDef def = cyclesOnly(cycles);
      def.local_damping = alpha;
      def.time_step_safety = 0.2;
      relaxDampedDynamics(world, def, {});
      const double y = world.fragmentCentre_m(0).y();
      if (y > lowest_m) break; // past the swing's end
      lowest_m = y;
    }
    const double new_rest_m = rest();
    const double amplitude_m = old_rest_m - new_rest_m;
    ASSERT_GT(amplitude_m, 1e-7);
    const double overshoot_m = new_rest_m - lowest_m;
    EXPECT_NEAR(overshoot_m / amplitude_m, std::sqrt((1.0 - alpha) / (1.0 + alpha)), 0.01);
  }
}

// The servo brings the platen to its load: from the scene as built (platen
// and cluster apart), at the velocity limit until contact, then damped onto
// the load; the platen's contacts carry it within 1e-3 and every body is
// balanced to 1e-3.
TEST(DampedDynamics, ServoReachesItsTargetStress) {
  PlatenScene scene;
  DampedDynamicsDef def = cyclesOnly(30000);
  def.servo_max_velocity_m_per_s = 0.2;
  const PlatenTarget target = scene.target();
  const DampedDynamicsReport report = relaxDampedDynamics(
      *scene.world, def, {target.boundary, target.applied_force_N, target.gap_m});
  EXPECT_EQ(report.cycles, 30000);
  EXPECT_GT(report.time_step_s, 0.0);
  EXPECT_NEAR(report.platen_force_N, PlatenScene::kForce_N, 1e-3 * PlatenScene::kForce_N);
  EXPECT_NEAR(platenCarried_N(scene.world->contacts(), scene.platen), report.platen_force_N,
              1e-9 * PlatenScene::kForce_N);
  EXPECT_LT(report.residual, 1e-3);
}

// The paper's stop at a known state: a platen still above the particle
// falls at the servo's velocity limit, so each interval of N cycles moves it
// by v N dt, and the test compares v N dt / H with the tolerance times the
// strain accumulated before it ((H - gap) / H). A tolerance 5 % above that
// ratio stops at the first test; 5 % below, no test holds before the cap.
TEST(DampedDynamics, StrainTestStopsWhereTheRatioFallsBelowTheTolerance) {
  const double v = 0.01, dt = 1e-6, height_ratio = 1.1;
  const int interval = 50;
  for (const double factor : {1.05, 0.95}) {
    SCOPED_TRACE(factor);
    PlatenScene scene;
    const PlatenTarget target = scene.target();
    const double gap0 = target.gap_m();
    DampedDynamicsDef def;
    def.time_step_s = dt;
    def.check_cycles = interval;
    def.max_cycles = 4 * interval;
    def.servo_max_velocity_m_per_s = v;
    def.reference_height_m = height_ratio * gap0;
    const double H = def.reference_height_m;
    const double ratio = (v * interval * dt / H) / ((H - gap0) / H);
    def.strain_tolerance = factor * ratio;
    const DampedDynamicsReport report = relaxDampedDynamics(
        *scene.world, def, {target.boundary, target.applied_force_N, target.gap_m});
    EXPECT_NEAR(gap0 - target.gap_m(), v * dt * double(report.cycles), 1e-9);
    EXPECT_EQ(report.stopped_by_strain, factor > 1.0);
    EXPECT_EQ(report.cycles, factor > 1.0 ? interval : 4 * interval);
  }
}
