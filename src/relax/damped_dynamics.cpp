#include "relax/damped_dynamics.h"

#include "relax/soft_balance.h"
#include "units/stop_request.h"

#include <algorithm>
#include <limits>

namespace rc {

namespace {

double criticalTimeStep_s(const World &world, const std::vector<int> &alive, const BodyLoads &loads,
                          const SoftContactLaw &law) {
  const double point_stiffness = law.normal_N_per_m + law.shear_N_per_m;
  double step = std::numeric_limits<double>::infinity();
  for (int id : alive) {
    const double r = world.fragmentBoundingRadius_m(id);
    const double inertial =
        std::min(world.fragmentMass_kg(id), world.fragmentInertia_kg_m2(id) / (r * r));
    step =
        std::min(step, std::sqrt(inertial / (point_stiffness * (loads.fragment_points[id] + 2))));
  }
  return step;
}

} // namespace

DampedDynamicsReport relaxDampedDynamics(World &world, const DampedDynamicsDef &def,
                                         const DampedPlaten &platen) {
  DampedDynamicsReport report;
  const std::vector<int> alive = world.aliveFragments();
  const std::size_t fragment_count = world.fragments().size();
  const Vec2 gravity = world.def().gravity_m_per_s2;
  const bool servo = platen.boundary >= 0 && world.boundaryIsForceControlled(platen.boundary) &&
                     !world.boundaryIsHeld(platen.boundary);

  std::vector<Vec2> centre(fragment_count, Vec2::Zero()), velocity(fragment_count, Vec2::Zero());
  std::vector<double> angle(fragment_count, 0.0), spin(fragment_count, 0.0);
  std::vector<double> mass(fragment_count, 0.0), inertia(fragment_count, 0.0);
  std::vector<double> radius(fragment_count, 0.0), scale_N(fragment_count, 0.0);
  for (int id : alive) {
    centre[id] = world.fragmentCentre_m(id);
    angle[id] = world.fragmentPose(id).angle_rad;
    mass[id] = world.fragmentMass_kg(id);
    inertia[id] = world.fragmentInertia_kg_m2(id);
    radius[id] = world.fragmentBoundingRadius_m(id);
    scale_N[id] =
        def.stress_Pa * world.particle(world.fragments()[id].particle).geometry.diameter_m;
    if (def.keep_velocities) {
      velocity[id] = world.fragmentVelocity_m_per_s(id);
      spin[id] = world.fragmentSpin_rad_per_s(id);
    }
  }
  double platen_y = servo ? world.boundaryPosition_m(platen.boundary).y() : 0.0;

  BodyIncrements moved;
  moved.fragment_m.assign(fragment_count, Vec2::Zero());
  moved.fragment_rad.assign(fragment_count, 0.0);
  moved.boundary_y_m.assign(std::size_t(world.boundaryCount()), 0.0);
  BodyLoads loads;
  world.softContactLoads(def.law, nullptr, loads);

  const double dt = def.time_step_s > 0.0
                        ? def.time_step_s
                        : def.time_step_safety * criticalTimeStep_s(world, alive, loads, def.law);
  report.time_step_s = dt;
  const bool measured = bool(platen.gap_m); // without a gap, no strain test: to the cap
  double gap_at_test_m = measured ? platen.gap_m() : 0.0;
  const double height_m = def.reference_height_m > 0.0 ? def.reference_height_m : gap_at_test_m;
  double travel_m = 0.0; // bound on any body's travel since the last collision
  const double alpha = def.local_damping;

  while (report.cycles < def.max_cycles) {
    checkStopNow();
    // Central differences: velocities at half steps from the forces at the poses.
    double largest_step_m = 0.0;
    for (int id : alive) {
      const Vec2 force = loads.fragment_N[id] + mass[id] * gravity;
      velocity[id].x() += dt * locallyDamped(force.x(), velocity[id].x(), alpha) / mass[id];
      velocity[id].y() += dt * locallyDamped(force.y(), velocity[id].y(), alpha) / mass[id];
      spin[id] += dt * locallyDamped(loads.fragment_Nm[id], spin[id], alpha) / inertia[id];
      moved.fragment_m[id] = dt * velocity[id];
      moved.fragment_rad[id] = dt * spin[id];
      largest_step_m = std::max(largest_step_m, detail::moveFragment(world, id, moved, radius[id],
                                                                     centre[id], angle[id]));
    }
    if (servo) {
      // PFC's servo: a velocity that would remove servo_gain of the force
      // error in one cycle if the platen's contacts were all that gave way.
      const int points = std::max(1, loads.boundary_points[platen.boundary]);
      const double error_N = loads.boundary_y_N[platen.boundary] - platen.applied_force_N;
      const double speed =
          std::clamp(def.servo_gain * error_N / (def.law.normal_N_per_m * points * dt),
                     -def.servo_max_velocity_m_per_s, def.servo_max_velocity_m_per_s);
      moved.boundary_y_m[platen.boundary] = speed * dt;
      if (speed != 0.0) {
        platen_y += speed * dt;
        world.placeBoundary(platen.boundary, platen_y);
        largest_step_m = std::max(largest_step_m, std::abs(speed) * dt);
      }
    }
    ++report.cycles;
    travel_m += largest_step_m;
    const bool collide =
        report.cycles % std::max(1, def.collide_every) == 0 || travel_m > def.carry_travel_m;
    world.softContactLoads(def.law, &moved, loads, nullptr,
                           collide ? ContactGeometry::collide : ContactGeometry::carry);
    if (collide) travel_m = 0.0;

    if (!measured || report.cycles % def.check_cycles != 0) continue;
    // The paper's test: the strain increment of the last interval over the
    // strain accumulated up to the test before (a state not yet compressed
    // at all is measured against 1e-4, as the Box2D settles do).
    const double gap_m = platen.gap_m();
    if (!std::isfinite(gap_m)) break; // diverged: the caller's stability check names it
    const double increment = std::abs(gap_m - gap_at_test_m) / height_m;
    const double accumulated = std::max((height_m - gap_at_test_m) / height_m, 1e-4);
    gap_at_test_m = gap_m;
    if (increment < def.strain_tolerance * accumulated) {
      report.stopped_by_strain = true;
      break;
    }
  }

  // The state at the stop, exactly: a collision pass, then the residuals.
  world.softContactLoads(def.law, nullptr, loads);
  for (int id : alive) {
    if (loads.fragment_carried_N[id] <= kRattlerLoadRatio * mass[id] * gravity.norm()) continue;
    const double limit_N = std::max(loads.fragment_carried_N[id], scale_N[id]);
    const Vec2 force = loads.fragment_N[id] + mass[id] * gravity;
    report.residual = std::max({report.residual, force.norm() / limit_N,
                                std::abs(loads.fragment_Nm[id]) / (limit_N * radius[id])});
  }
  if (servo && platen.applied_force_N != 0.0) {
    report.platen_force_N = loads.boundary_y_N[platen.boundary];
    report.residual =
        std::max(report.residual, std::abs(report.platen_force_N - platen.applied_force_N) /
                                      std::abs(platen.applied_force_N));
  }
  world.finishPlacing();
  if (def.keep_velocities)
    for (int id : alive) world.setFragmentVelocity(id, velocity[id], spin[id]);
  return report;
}

} // namespace rc
