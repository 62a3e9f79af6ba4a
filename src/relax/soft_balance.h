// The bodies of a soft-contact solve and the balance test the minimisers
// share (FIRE in quasi_static.cpp, Newton in newton_static.cpp): poses and
// masses read once, the increments the tangential springs stretch by, the
// loads of the last pass, and the residuals as shares of their tolerance;
// and the move of a body by its increment, which the damped dynamics
// (damped_dynamics.cpp) shares too.
#pragma once

#include "relax/quasi_static.h"

#include <algorithm>
#include <cmath>

namespace rc::detail {

/// Moves fragment id by its increment in `moved`: its pose, kept in centre
/// and angle, and its body in the world. Returns how far the move reaches,
/// centre travel plus rotation x radius_m (its bounding radius); 0, and
/// nothing done, for no increment.
inline double moveFragment(World &world, int id, const BodyIncrements &moved, double radius_m,
                           Vec2 &centre, double &angle) {
  if (moved.fragment_m[id].isZero(0.0) && moved.fragment_rad[id] == 0.0) return 0.0;
  centre += moved.fragment_m[id];
  angle += moved.fragment_rad[id];
  world.placeFragment(id, centre, angle);
  return moved.fragment_m[id].norm() + std::abs(moved.fragment_rad[id]) * radius_m;
}

struct SoftBodies {
  SoftBodies(World &world, const QuasiStaticDef &def, const QuasiStaticPlaten &platen)
      : def(def), platen(platen), alive(world.aliveFragments()),
        fragment_count(world.fragments().size()), gravity(world.def().gravity_m_per_s2),
        servo(platen.boundary >= 0 && world.boundaryIsForceControlled(platen.boundary) &&
              !world.boundaryIsHeld(platen.boundary)),
        centre(fragment_count, Vec2::Zero()), angle(fragment_count, 0.0),
        radius(fragment_count, 0.0), mass(fragment_count, 0.0), scale(fragment_count, 0.0),
        ever_moved(fragment_count, 0) {
    for (int id : alive) {
      centre[id] = world.fragmentCentre_m(id);
      angle[id] = world.fragmentPose(id).angle_rad;
      radius[id] = world.fragmentBoundingRadius_m(id);
      mass[id] = world.fragmentMass_kg(id);
      scale[id] =
          def.stress_Pa * world.particle(world.fragments()[id].particle).geometry.diameter_m;
    }
    platen_y = servo ? world.boundaryPosition_m(platen.boundary).y() : 0.0;
    moved.fragment_m.assign(fragment_count, Vec2::Zero());
    moved.fragment_rad.assign(fragment_count, 0.0);
    moved.boundary_y_m.assign(std::size_t(world.boundaryCount()), 0.0);
    world.softContactLoads(def.law, nullptr, loads);
  }

  Vec2 force(int id) const { return loads.fragment_N[id] + mass[id] * gravity; }
  double platenForce() const {
    return servo ? loads.boundary_y_N[platen.boundary] - platen.applied_force_N : 0.0;
  }
  /// Carries no more than kRattlerLoadRatio x its weight: not checked.
  bool rattles(int id) const {
    return loads.fragment_carried_N[id] <= kRattlerLoadRatio * mass[id] * gravity.norm();
  }
  /// Balanced at or below 1. A body the last loads did not reach (0 points)
  /// has nothing to balance.
  double bodyResidual(int id) const {
    if (rattles(id)) return 0.0;
    const double limit_N = def.force_tolerance * std::max(loads.fragment_carried_N[id], scale[id]);
    return std::max(force(id).norm() / limit_N,
                    std::abs(loads.fragment_Nm[id]) / (limit_N * radius[id]));
  }
  double platenResidual() const {
    if (!servo || (def.local && loads.boundary_points[platen.boundary] == 0)) return 0.0;
    return std::abs(platenForce()) / (def.force_tolerance * std::abs(platen.applied_force_N));
  }
  double worstResidual() const {
    double worst = platenResidual();
    for (int id : alive) worst = std::max(worst, bodyResidual(id));
    return worst;
  }
  int movedCount() const { return int(std::count(ever_moved.begin(), ever_moved.end(), 1)); }

  const QuasiStaticDef &def;
  const QuasiStaticPlaten platen;
  const std::vector<int> alive;
  const std::size_t fragment_count;
  const Vec2 gravity;
  const bool servo;
  std::vector<Vec2> centre;
  std::vector<double> angle, radius, mass, scale;
  double platen_y = 0.0;
  BodyIncrements moved; ///< since the last pass, by fragment and boundary id
  std::vector<char> ever_moved;
  BodyLoads loads; ///< of the last pass
};

} // namespace rc::detail
