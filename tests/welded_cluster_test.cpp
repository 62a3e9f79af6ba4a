#include "world/welded_cluster.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace rc;

namespace {

// Two hexagon cells side by side along x, one bond between them.
ClusterGeometry pair(double r) {
  ClusterGeometry g;
  g.shape_name = "pair";
  g.cell_radius_m = r;
  g.diameter_m = 18 * r;
  g.cell_centres_m = {Vec2(0.0, 0.0), Vec2(2.0 * r, 0.0)};
  g.bonds.push_back({0, 1, Vec2(r, 0.0), Vec2(1.0, 0.0)});
  return g;
}

// Net force the bonds across the cut y = 0 (particle frame) exert on the cells below it.
Vec2 forceAcrossCut(const ClusterGeometry &g, const std::vector<BondForce> &forces) {
  Vec2 total = Vec2::Zero();
  for (std::size_t i = 0; i < g.bonds.size(); ++i) {
    const BondGeometry &b = g.bonds[i];
    const bool a_below = g.cell_centres_m[b.cell_a].y() < 0.0;
    const bool b_below = g.cell_centres_m[b.cell_b].y() < 0.0;
    if (a_below == b_below) continue;
    const Vec2 t(b.normal.y(), -b.normal.x());
    const Vec2 on_b = -(forces[i].normal_N * b.normal + forces[i].shear_N * t);
    total += b_below ? on_b : Vec2(-on_b);
  }
  return total;
}

} // namespace

TEST(WeldedCluster, SingleWeldCarriesTheAppliedPullAndShear) {
  // Statically determinate: equal and opposite forces at the bond point on the
  // two cells are carried by the one weld, tension > 0 and shear along
  // t = (n_y, -n_x) positive when cell_b is pushed along +t. The pair is
  // turned, so the world-to-bond frame conversion is tested too. Tolerance 1 %
  // (Box2D solves in float; a single 3x3 weld block is solved exactly).
  const double r = 1e-3;
  const ClusterGeometry g = pair(r);
  WorldDef def;
  def.scale = Scale::perCellRadius(r);
  // Loads as the crushing test's holding load (a dt^2 = 0.002 r of a cell):
  // Box2D's float solve leaves a relative error of about 1e-7 of any force,
  // which must not move the cells measurably in a step.
  const double cell_mass_kg = def.density_kg_per_m3 * g.cellArea_m2();
  const double pull_N = 0.002 * r * cell_mass_kg / (def.time_step_s * def.time_step_s);
  const double shear_N = -0.35 * pull_N;
  const Pose pose{Vec2(0.01, -0.02), 0.6};
  WeldedCluster cluster(g, pose, def);
  const Vec2 on_b = pose.rotateToWorld(pull_N * Vec2(1.0, 0.0) + shear_N * Vec2(0.0, -1.0));
  const Vec2 point = pose.toWorld(g.bonds[0].point_m);
  cluster.setCellForce(1, on_b, point);
  cluster.setCellForce(0, -on_b, point);
  for (int i = 0; i < 5; ++i) cluster.step();
  const BondForce f = cluster.bondForces().at(0);
  EXPECT_NEAR(f.normal_N, pull_N, 0.01 * pull_N);
  EXPECT_NEAR(f.shear_N, shear_N, 0.01 * std::abs(shear_N));
  // Forces at the anchor itself: no moment on the weld.
  EXPECT_NEAR(cluster.bondMoments_N_m().at(0), 0.0, 0.01 * pull_N * r);
}

TEST(WeldedCluster, CrushedClusterAtRestIsInEquilibrium) {
  // At rest each platen carries P (within 1 %), and every cell balances its
  // welds against its platen contacts (imbalance under 1 % of P): the weld
  // reactions are statically admissible, so their error against the elastic
  // network is only the redundant split. Both sets balance the same loads:
  // the net bond force across the cut y = 0 is equal for both (1 % of P).
  WeldedCrushDef def;
  def.shape = "d";
  WeldedCrush crush(def);
  const SettleReport report = crush.settle();
  ASSERT_TRUE(report.converged) << report.steps << " steps, motion " << report.motion_ratio;
  const WeldedCrushState state = crush.state();
  const double P = def.load_N_per_m;
  EXPECT_NEAR(state.top_platen_force_N, P, 0.01 * P);
  EXPECT_NEAR(state.bottom_platen_force_N, P, 0.01 * P);
  EXPECT_LT(state.max_cell_imbalance_N, 0.01 * P);
  ASSERT_EQ(state.weld.size(), state.elastic.size());
  const ClusterGeometry &g = crush.cluster().geometry();
  Vec2 below = Vec2::Zero(); // platen loads on the cells below the cut
  for (const CellLoad &load : state.platen_loads)
    if (g.cell_centres_m[load.cell].y() < 0.0) below += load.force_N;
  ASSERT_GT(below.norm(), 0.5 * P); // the cut separates the two platens
  EXPECT_LT((forceAcrossCut(g, state.weld) + below).norm(), 0.01 * P);
  EXPECT_LT((forceAcrossCut(g, state.elastic) + below).norm(), 0.01 * P);
}
