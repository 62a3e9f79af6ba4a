#include "bonds/bond_loads.h"
#include "bonds/bond_network.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numeric>

using namespace rc;

namespace {

// A straight chain of cells along x, each bonded to the next.
ClusterGeometry chain(int cells, double r) {
  ClusterGeometry g;
  g.shape_name = "chain";
  g.cell_radius_m = r;
  g.diameter_m = 18 * r;
  for (int i = 0; i < cells; ++i) g.cell_centres_m.emplace_back(2.0 * r * i, 0.0);
  for (int i = 0; i + 1 < cells; ++i)
    g.bonds.push_back({i, i + 1, Vec2((2.0 * i + 1.0) * r, 0.0), Vec2(1.0, 0.0)});
  return g;
}

std::vector<int> all(int n) {
  std::vector<int> v(n);
  std::iota(v.begin(), v.end(), 0);
  return v;
}

// Sum of force and moment (about the origin) that the bonds crossing to the
// left side exert on the cells of the left side.
void bondActionOnSide(const ClusterGeometry &g, const std::vector<BondForce> &forces,
                      const std::vector<bool> &left, Vec2 &force, double &moment) {
  force = Vec2::Zero();
  moment = 0.0;
  for (std::size_t i = 0; i < g.bonds.size(); ++i) {
    const BondGeometry &b = g.bonds[i];
    if (left[b.cell_a] == left[b.cell_b]) continue;
    const Vec2 tangent(b.normal.y(), -b.normal.x());
    // Tension pulls cell_b towards cell_a: force on b is -(Fn n + Fs t), on a the opposite.
    Vec2 on_b = -(forces[i].normal_N * b.normal + forces[i].shear_N * tangent);
    Vec2 on_left = left[b.cell_b] ? on_b : Vec2(-on_b);
    force += on_left;
    moment += b.point_m.x() * on_left.y() - b.point_m.y() * on_left.x();
  }
}

} // namespace

TEST(BondNetwork, ChainUnderAxialEndLoadsCarriesTheLoadInEveryBond) {
  // Statically determinate: every bond of the chain carries the end load, in
  // tension for a pull and compression for a push; no shear. Tolerance 1e-9
  // relative (double precision of a well-conditioned 3N system).
  const double r = 1e-3, load = 1.0e5;
  const ClusterGeometry g = chain(9, r);
  BondNetwork network(g, all(9), all(8), {1.5e8, 1.5e8});
  for (double sign : {1.0, -1.0}) {
    const std::vector<CellLoad> loads = {{0, Vec2(-sign * load, 0.0), g.cell_centres_m[0]},
                                         {8, Vec2(sign * load, 0.0), g.cell_centres_m[8]}};
    for (const BondForce &f : network.solve(loads)) {
      EXPECT_NEAR(f.normal_N, sign * load, 1e-9 * load);
      EXPECT_NEAR(f.shear_N, 0.0, 1e-9 * load);
    }
  }
  EXPECT_EQ(network.factorizationCount(), 1);
}

TEST(BondNetwork, ChainEnergyIsTheSpringEnergy) {
  const double r = 1e-3, load = 2.0e4, kn = 7e8;
  const ClusterGeometry g = chain(5, r);
  BondNetwork network(g, all(5), all(4), {kn, kn});
  const auto forces = network.solve(
      {{0, Vec2(-load, 0), g.cell_centres_m[0]}, {4, Vec2(load, 0), g.cell_centres_m[4]}});
  EXPECT_NEAR(network.energy_J(forces), 4 * 0.5 * load * load / kn, 1e-9 * load * load / kn);
}

TEST(BondNetwork, ForcesBalanceAcrossAnyCutOfALoadedCluster) {
  // hex61 squeezed by two opposite point loads at off-centre cells plus a
  // tangential pair: the bonds cut by any straight line must balance the
  // external loads on one side, force and moment (relative 1e-8).
  const ClusterGeometry g = makeCluster("hex61", 0.018);
  BondNetwork network(g, all(g.cellCount()), all(int(g.bonds.size())), {1.5e8, 1.5e8});
  const double p = 1e5;
  const int top = 2, bottom = 58, side_a = 30, side_b = 26;
  std::vector<CellLoad> loads = {
      {top, Vec2(0.0, -p), g.cell_centres_m[top] + Vec2(0.0, 0.8e-3)},
      {bottom, Vec2(0.0, p), g.cell_centres_m[bottom] - Vec2(0.0, 0.8e-3)},
      {side_a, Vec2(0.1 * p, 0.05 * p), g.cell_centres_m[side_a]},
      {side_b, Vec2(-0.1 * p, -0.05 * p), g.cell_centres_m[side_b]},
  };
  // The loads balance in force but not in moment, so inertia relief takes part
  // and its body forces count as external loads of each side.
  const auto forces = network.solve(loads);
  for (double angle : {0.0, 0.4, 1.3, 2.2}) {
    for (double offset : {-3.1e-3, 0.2e-3, 4.3e-3}) {
      const Vec2 direction(std::cos(angle), std::sin(angle));
      std::vector<bool> left(g.cellCount());
      for (int c = 0; c < g.cellCount(); ++c) {
        const Vec2 d = g.cell_centres_m[c];
        left[c] = direction.x() * d.y() - direction.y() * d.x() > offset;
      }
      Vec2 bond_force;
      double bond_moment;
      bondActionOnSide(g, forces, left, bond_force, bond_moment);
      // External loads plus the inertia-relief body forces on the left side.
      Vec2 net = Vec2::Zero();
      double net_moment = 0.0;
      for (const CellLoad &l : loads) {
        net += l.force_N;
        net_moment += l.point_m.x() * l.force_N.y() - l.point_m.y() * l.force_N.x();
      }
      ASSERT_NEAR(net.norm(), 0.0, 1e-9 * p); // the loads balance in force
      Vec2 external = Vec2::Zero();
      double external_moment = 0.0;
      for (const CellLoad &l : loads) {
        if (!left[l.cell]) continue;
        external += l.force_N;
        external_moment += l.point_m.x() * l.force_N.y() - l.point_m.y() * l.force_N.x();
      }
      // Relief of the residual moment: alpha field per cell (equal masses).
      Vec2 centroid = Vec2::Zero();
      for (const Vec2 &c : g.cell_centres_m) centroid += c;
      centroid /= g.cellCount();
      const double circum = 2.0 * g.cell_radius_m / std::sqrt(3.0);
      const double cell_inertia = 5.0 / 12.0 * circum * circum;
      double polar = g.cellCount() * cell_inertia;
      for (const Vec2 &c : g.cell_centres_m) polar += (c - centroid).squaredNorm();
      const double alpha = (net_moment - (centroid.x() * net.y() - centroid.y() * net.x())) / polar;
      for (int c = 0; c < g.cellCount(); ++c) {
        if (!left[c]) continue;
        const Vec2 arm = g.cell_centres_m[c] - centroid;
        const Vec2 body = -alpha * Vec2(-arm.y(), arm.x());
        external += body;
        external_moment += g.cell_centres_m[c].x() * body.y() - g.cell_centres_m[c].y() * body.x() -
                           alpha * cell_inertia;
      }
      EXPECT_NEAR((bond_force + external).norm(), 0.0, 1e-8 * p) << angle << " " << offset;
      EXPECT_NEAR(bond_moment + external_moment, 0.0, 1e-8 * p * 0.018) << angle << " " << offset;
    }
  }
}

TEST(BondNetwork, UniformBodyForceIsRelievedCompletely) {
  // Equal forces on every cell accelerate the fragment as a rigid body: inertia
  // relief cancels them exactly, so they add no bond force (1e-9 relative).
  const ClusterGeometry g = makeCluster("c", 0.018);
  BondNetwork network(g, all(g.cellCount()), all(int(g.bonds.size())), {1.5e8, 1.5e8});
  const double p = 1e5;
  std::vector<CellLoad> loads = {{0, Vec2(0.0, -p), g.cell_centres_m[0]},
                                 {36, Vec2(0.0, p), g.cell_centres_m[36]}};
  const auto reference = network.solve(loads);
  for (int c = 0; c < g.cellCount(); ++c)
    loads.push_back({c, Vec2(0.3 * p, -0.2 * p), g.cell_centres_m[c]});
  const auto relieved = network.solve(loads);
  for (std::size_t i = 0; i < reference.size(); ++i) {
    EXPECT_NEAR(relieved[i].normal_N, reference[i].normal_N, 1e-9 * p);
    EXPECT_NEAR(relieved[i].shear_N, reference[i].shear_N, 1e-9 * p);
  }
}

TEST(BondNetwork, SingleBondPairIsSolvableThanksToBendingRegularisation) {
  // Two cells on one bond spin freely about the bond point without the small
  // bending spring; with it, an axial pull still gives exactly the pull.
  const ClusterGeometry g = chain(2, 1e-3);
  BondNetwork network(g, {0, 1}, {0}, {1.5e8, 1.5e8});
  const auto f = network.solve(
      {{0, Vec2(-10.0, 0), g.cell_centres_m[0]}, {1, Vec2(10.0, 0), g.cell_centres_m[1]}});
  EXPECT_NEAR(f[0].normal_N, 10.0, 1e-9);
}

TEST(BondNetwork, UnchangedTopologyReusesTheFactorization) {
  WorldDef def;
  World world(def);
  Particle particle;
  particle.geometry = makeCluster("c", 0.018);
  particle.bond_intact.assign(particle.geometry.bonds.size(), 1);
  particle.crack_half_length_m.assign(particle.geometry.bonds.size(), 0.0);
  world.addParticle(particle, Pose{Vec2::Zero(), 0.0});
  BondLoadSolver solver({1.5e8, 1.5e8});
  ContactPoint push;
  push.a.boundary = 0;
  push.b = {0, 0, -1};
  push.point_m = world.particle(0).geometry.cell_centres_m[0];
  push.normal = Vec2(0, -1);
  push.normal_force_N = 100.0;
  for (int i = 0; i < 3; ++i) solver.solve(world, {push}, 1.0 + i, 0.0);
  EXPECT_EQ(solver.factorizationCount(), 1);
  // A split makes two new fragments: two more factorizations, then reuse again.
  const Fragment &f = world.fragments()[0];
  std::vector<FragmentPiece> pieces(2);
  for (int c : f.cells)
    pieces[world.particle(0).geometry.cell_centres_m[c].x() < 0 ? 0 : 1].cells.push_back(c);
  for (int b : f.bonds) {
    const BondGeometry &bond = world.particle(0).geometry.bonds[b];
    const bool la = world.particle(0).geometry.cell_centres_m[bond.cell_a].x() < 0;
    const bool lb = world.particle(0).geometry.cell_centres_m[bond.cell_b].x() < 0;
    if (la == lb) pieces[la ? 0 : 1].bonds.push_back(b);
  }
  world.splitFragment(0, pieces);
  push.b.fragment = world.aliveFragments().front();
  push.b.cell = world.fragments()[push.b.fragment].cells.front();
  push.point_m = world.particle(0).geometry.cell_centres_m[push.b.cell];
  for (int i = 0; i < 3; ++i) solver.solve(world, {push}, 1.0, 0.0);
  EXPECT_EQ(solver.factorizationCount(), 3);
}
