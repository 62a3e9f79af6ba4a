#include "relax/quasi_static.h"

#include "relax/newton_static.h"
#include "relax/soft_balance.h"
#include "units/stop_request.h"

#include <algorithm>
#include <cmath>

namespace rc {

namespace {

// FIRE's constants (Bitzek et al. 2006, their recommended values; others
// measured in docs/numerics.md "FIRE's largest step").
constexpr int kDelaySteps = 5;
constexpr double kStepGrowth = 1.1;
constexpr double kStepCut = 0.5;
constexpr double kMixStart = 0.1;
constexpr double kMixDecay = 0.99;
// Time steps in units of 1 / the natural frequency that the numerical masses
// give every body (explicit integration is stable below 2). Up to 1.5: 32 %
// fewer iterations than 1.0 on the 200 mm specimen, none fewer at 1.9
// (docs/numerics.md "FIRE's largest step").
constexpr double kStartStep = 0.25;
constexpr double kMaxStep = 1.5;
constexpr double kMinStep = 0.005;

} // namespace

QuasiStaticReport relaxQuasiStatic(World &world, const QuasiStaticDef &def,
                                   const QuasiStaticPlaten &platen) {
  if (def.solver == QuasiStaticSolver::newton) return relaxNewton(world, def, platen);
  QuasiStaticReport report;
  // Kept points belong to this minimisation alone, whichever way it ends.
  struct KeepDropped {
    World &world;
    ~KeepDropped() { world.keepDroppedPoints(false); }
  } keep_dropped{world};
  const double keep_reach_m = 2.0 * def.carry_travel_m;
  world.keepDroppedPoints(def.keep_dropped_after == 0, keep_reach_m);
  struct RecollideTravel {
    World &world;
    ~RecollideTravel() { world.setRecollideTravel(0.0); }
  } recollide_travel{world};
  world.setRecollideTravel(def.local ? 0.0 : def.recollide_travel_m);
  detail::SoftBodies bodies(world, def, platen);
  const std::vector<int> &alive = bodies.alive;
  const std::size_t fragment_count = bodies.fragment_count;
  const bool servo = bodies.servo;
  std::vector<Vec2> &centre = bodies.centre;
  std::vector<double> &angle = bodies.angle;
  // Collision passes carry the contacts between bodies not due, so a body
  // starts where the last minimisation left it: from Box2D's float rounding
  // of it (up to 8 nm at 200 mm) its first move would jump by that much,
  // which a carried contact keeps until its body is due.
  for (int id : alive) {
    const Pose placed = world.fragmentPlacement(id);
    centre[id] = placed.position_m;
    angle[id] = placed.angle_rad;
  }
  const std::vector<double> &radius = bodies.radius;
  std::vector<Vec2> velocity(fragment_count, Vec2::Zero());
  std::vector<double> spin(fragment_count, 0.0);
  double &platen_y = bodies.platen_y;
  double platen_velocity = 0.0;
  BodyIncrements &moved = bodies.moved;
  std::vector<char> &ever_moved = bodies.ever_moved;
  BodyLoads &loads = bodies.loads;
  auto force = [&](int id) { return bodies.force(id); };
  auto platenForce = [&] { return bodies.platenForce(); };
  auto bodyResidual = [&](int id) { return bodies.bodyResidual(id); };
  auto platenResidual = [&] { return bodies.platenResidual(); };

  // The bodies FIRE moves: every one, or (local) those out of balance, joined
  // by any resting body their motion puts out of balance.
  MovingBodies moving;
  moving.fragment.assign(fragment_count, 0);
  moving.boundary.assign(std::size_t(world.boundaryCount()), 0);
  std::vector<int> movers;
  bool platen_moves = false;
  auto admitUnbalanced = [&] {
    for (int id : alive)
      if (!moving.fragment[id] && (!def.local || bodyResidual(id) > 1.0)) {
        moving.fragment[id] = 1;
        movers.push_back(id);
      }
    if (servo && !platen_moves && (!def.local || platenResidual() > 1.0)) {
      platen_moves = true;
      moving.boundary[platen.boundary] = 1;
    }
  };
  admitUnbalanced();

  // Numerical masses: every body's stiffness on its contacts is at most
  // 2 (kn + ks) per point (Gershgorin, a neighbour moving the other way), so
  // this mass gives each a natural frequency of at most 1 per unit time.
  const double point_stiffness = 2.0 * (def.law.normal_N_per_m + def.law.shear_N_per_m);
  auto numericalMass = [&](int points) { return point_stiffness * std::max(points, 1); };
  std::vector<double> body_mass(fragment_count, 0.0), body_inertia(fragment_count, 0.0);

  // Contact geometry: Box2D's collision every collide_every iterations, after
  // the region grew, once the bodies may have travelled carry_travel_m since,
  // and to confirm a balance found on carried geometry; in between carried by
  // the increments.
  double travel_m = 0.0; // bound on any body's travel since the last collision
  std::size_t movers_at_collision = movers.size();
  bool exact = true; // the loads are of a collision pass

  // The platen's uniform strain mode: fragment centres move by e (y - y0), the
  // platen by e times the height of its contacts above y0, the specimen's
  // base (its lowest fragment surface); e is that mode's Newton step.
  const bool affine = def.affine && !def.local && platen_moves;
  double base_y_m = 1e300;
  for (int id : alive) base_y_m = std::min(base_y_m, centre[id].y() - radius[id]);
  double platen_mode_m = 0.0; // the platen's displacement per unit strain
  auto modeOf = [&](const BodyRef &ref) {
    if (ref.fragment >= 0) return centre[ref.fragment].y() - base_y_m;
    return ref.boundary == platen.boundary ? platen_mode_m : 0.0;
  };
  auto affineStep = [&] {
    double platen_contact_y = 0.0;
    int platen_contacts = 0;
    for (const ContactPoint &c : world.contacts())
      for (const BodyRef &ref : {c.a, c.b})
        if (ref.boundary == platen.boundary && c.normal_force_N > 0.0) {
          platen_contact_y += c.point_m.y();
          ++platen_contacts;
        }
    platen_mode_m =
        (platen_contacts > 0 ? platen_contact_y / platen_contacts : platen_y) - base_y_m;
    double stiffness = 0.0;
    for (const ContactPoint &c : world.contacts()) {
      if (c.normal_force_N <= 0.0) continue;
      const double relative = modeOf(c.b) - modeOf(c.a); // along y, per unit strain
      const bool sticks = std::abs(c.tangent_force_N) < c.friction * c.normal_force_N;
      stiffness += def.law.normal_N_per_m * std::pow(relative * c.normal.y(), 2.0);
      if (sticks) stiffness += def.law.shear_N_per_m * std::pow(relative * c.normal.x(), 2.0);
    }
    if (stiffness <= 0.0) return;
    double generalised_N = platenForce() * platen_mode_m;
    for (int id : movers) generalised_N += force(id).y() * (centre[id].y() - base_y_m);
    // Contacts the mode would close are not in its stiffness, and Box2D sees
    // none beyond its skin: at most carry_travel_m at the platen per step.
    const double strain = std::clamp(generalised_N / stiffness, -def.carry_travel_m / platen_mode_m,
                                     def.carry_travel_m / platen_mode_m);
    for (int id : movers) moved.fragment_m[id].y() += strain * (centre[id].y() - base_y_m);
    moved.boundary_y_m[platen.boundary] += strain * platen_mode_m;
  };

  double dt = kStartStep, mix = kMixStart;
  int positive_steps = 0;
  for (;;) {
    checkStopNow();
    if (report.iterations % def.check_every == 0) {
      double worst = bodies.worstResidual();
      // A balance found on carried geometry, or by a local pass that saw only
      // its region, is confirmed by a collision pass over every contact.
      if (worst <= 1.0 && (!exact || (def.local && report.iterations > 0))) {
        world.softContactLoads(def.law, nullptr, loads);
        exact = true;
        travel_m = 0.0;
        if (def.local) {
          ++report.full_passes;
          admitUnbalanced();
        }
        worst = bodies.worstResidual();
      }
      report.worst_residual = worst;
      if (worst <= 1.0) {
        report.converged = true;
        break;
      }
      if (report.iterations >= def.max_iterations) break;
    }

    if (report.iterations == def.keep_dropped_after) world.keepDroppedPoints(true, keep_reach_m);
    if (affine && report.iterations % def.check_every == 0) affineStep();

    // FIRE: keep going downhill while the power is positive, else stop and restart slower.
    double power = platen_moves ? platenForce() * platen_velocity : 0.0;
    for (int id : movers) power += force(id).dot(velocity[id]) + loads.fragment_Nm[id] * spin[id];
    if (power > 0.0) {
      if (++positive_steps > kDelaySteps) {
        dt = std::min(dt * kStepGrowth, kMaxStep);
        mix *= kMixDecay;
      }
    } else {
      positive_steps = 0;
      dt = std::max(dt * kStepCut, kMinStep);
      mix = kMixStart;
      // FIRE 2.0: back up half a step, the overshoot that made the power negative.
      for (int id : movers) {
        moved.fragment_m[id] -= 0.5 * dt * velocity[id];
        moved.fragment_rad[id] -= 0.5 * dt * spin[id];
        velocity[id] = Vec2::Zero();
        spin[id] = 0.0;
      }
      if (platen_moves) moved.boundary_y_m[platen.boundary] -= 0.5 * dt * platen_velocity;
      platen_velocity = 0.0;
    }

    // Semi-implicit Euler, then FIRE's mixing of the velocity toward the force
    // (in mass-weighted norms: the bodies have different masses).
    double velocity_norm2 = 0.0, force_norm2 = 0.0;
    for (int id : movers) {
      const double m = body_mass[id] = numericalMass(loads.fragment_points[id]);
      const double inertia = body_inertia[id] = m * radius[id] * radius[id];
      velocity[id] += dt * force(id) / m;
      spin[id] += dt * loads.fragment_Nm[id] / inertia;
      velocity_norm2 += m * velocity[id].squaredNorm() + inertia * spin[id] * spin[id];
      force_norm2 +=
          force(id).squaredNorm() / m + loads.fragment_Nm[id] * loads.fragment_Nm[id] / inertia;
    }
    double platen_mass = 0.0;
    if (platen_moves) {
      platen_mass = numericalMass(loads.boundary_points[platen.boundary]);
      platen_velocity += dt * platenForce() / platen_mass;
      velocity_norm2 += platen_mass * platen_velocity * platen_velocity;
      force_norm2 += platenForce() * platenForce() / platen_mass;
    }
    const double pull = force_norm2 > 0.0 ? mix * std::sqrt(velocity_norm2 / force_norm2) : 0.0;
    for (int id : movers) {
      const double m = body_mass[id], inertia = body_inertia[id];
      velocity[id] = (1.0 - mix) * velocity[id] + pull * force(id) / m;
      spin[id] = (1.0 - mix) * spin[id] + pull * loads.fragment_Nm[id] / inertia;
      moved.fragment_m[id] += dt * velocity[id];
      moved.fragment_rad[id] += dt * spin[id];
    }
    if (platen_moves) {
      platen_velocity = (1.0 - mix) * platen_velocity + pull * platenForce() / platen_mass;
      moved.boundary_y_m[platen.boundary] += dt * platen_velocity;
    }

    double largest_step_m = platen_moves ? std::abs(moved.boundary_y_m[platen.boundary]) : 0.0;
    for (int id : movers) {
      const double reach_m =
          detail::moveFragment(world, id, moved, radius[id], centre[id], angle[id]);
      if (reach_m == 0.0) continue;
      largest_step_m = std::max(largest_step_m, reach_m);
      ever_moved[id] = 1;
    }
    if (platen_moves && moved.boundary_y_m[platen.boundary] != 0.0) {
      platen_y += moved.boundary_y_m[platen.boundary];
      world.placeBoundary(platen.boundary, platen_y);
    }
    travel_m += largest_step_m;
    const bool collide = (report.iterations + 1) % std::max(1, def.collide_every) == 0 ||
                         movers.size() != movers_at_collision || travel_m > def.carry_travel_m;
    world.softContactLoads(def.law, &moved, loads, def.local ? &moving : nullptr,
                           collide ? ContactGeometry::collide : ContactGeometry::carry);
    exact = collide && (def.local || def.recollide_travel_m == 0.0);
    if (collide) {
      travel_m = 0.0;
      movers_at_collision = movers.size();
    }
    for (int id : movers) {
      moved.fragment_m[id] = Vec2::Zero();
      moved.fragment_rad[id] = 0.0;
    }
    if (platen_moves) moved.boundary_y_m[platen.boundary] = 0.0;
    if (def.local) admitUnbalanced();
    ++report.iterations;
  }
  world.finishPlacing();
  report.moved_fragments = bodies.movedCount();
  report.region_fragments = int(movers.size());
  return report;
}

} // namespace rc
