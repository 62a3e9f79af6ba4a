#include "relax/relaxation.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace rc {

bool parseRelaxProfile(std::string_view text, RelaxProfile &out) {
  if (text == "default") text = toString(RelaxProfile::quasi_static);
  for (RelaxProfile profile :
       {RelaxProfile::whole, RelaxProfile::admissible, RelaxProfile::reference, RelaxProfile::fast,
        RelaxProfile::quasi_static, RelaxProfile::paper})
    if (text == toString(profile)) {
      out = profile;
      return true;
    }
  return false;
}

const char *toString(RelaxProfile profile) {
  switch (profile) {
  case RelaxProfile::admissible:
    return "admissible";
  case RelaxProfile::reference:
    return "box2d_reference";
  case RelaxProfile::fast:
    return "fast";
  case RelaxProfile::whole:
    return "box2d";
  case RelaxProfile::paper:
    return "paper";
  case RelaxProfile::quasi_static:
    break;
  }
  return "quasi_static";
}

RelaxDef referenceOf(RelaxDef def) {
  if (def.profile == RelaxProfile::paper) def.profile = RelaxProfile::quasi_static;
  if (def.profile == RelaxProfile::quasi_static) {
    def.quasi_static_tolerance /= 10.0;
    def.quasi_static_max_iterations *= 5;
    def.quasi_static_local = false;
    def.quasi_static_collide_every = 1;
    def.quasi_static_recollide_travel_m = 0.0;
    def.quasi_static_solver = QuasiStaticSolver::fire;
    def.quasi_static_affine = false;
  } else {
    def.profile = RelaxProfile::reference;
  }
  def.strain_tolerance /= 10.0;
  def.force_tolerance /= 10.0;
  def.motion_tolerance = def.motion_tolerance > 0.0 ? def.motion_tolerance / 10.0 : 1e-3;
  def.average_platen_force = true;
  def.max_settle_steps *= 5;
  return def;
}

Relaxer::Relaxer(World &world, const RelaxDef &def, PlatenTarget platen)
    : world_(world), def_(def), platen_(std::move(platen)) {}

Relaxer::Check Relaxer::unbalanced(bool keep_forces) {
  Check check;
  WorldImbalance imbalance;
  std::vector<ContactPoint> forces = minEnergyContactForces(
      world_, world_.contacts(), def_.stiffness, nullptr, nullptr, &imbalance);
  // What each body carries: a rattler (no more than its own weight) may fall
  // into its cage without moving anything else, so only load-bearing bodies count.
  std::vector<double> carried_N(world_.fragments().size(), 0.0);
  for (const ContactPoint &c : forces)
    for (const BodyRef &ref : {c.a, c.b})
      if (ref.fragment >= 0)
        carried_N[ref.fragment] += std::hypot(c.normal_force_N, c.tangent_force_N);
  const double g = world_.def().gravity_m_per_s2.norm();
  for (int id : world_.aliveFragments()) {
    const double weight_N = world_.fragmentMass_kg(id) * g;
    if (carried_N[id] <= kRattlerLoadRatio * weight_N) continue;
    // Scale: what it carries, at least the typical contact force of its
    // size (a lightly loaded body's few-mN residuals are the solve's noise).
    const double diameter = world_.particle(world_.fragments()[id].particle).geometry.diameter_m;
    const double scale_N = std::max(carried_N[id], def_.stress_Pa * diameter);
    if (imbalance.fragment_N[id] > def_.imbalance_tolerance * scale_N)
      check.fragments.push_back(id);
  }
  check.platen = platen_.boundary >= 0 && imbalance.boundary_N[platen_.boundary] >
                                              def_.imbalance_tolerance * platen_.applied_force_N;
  if (keep_forces) check.forces = std::move(forces);
  return check;
}

void Relaxer::addNeighbourhood(const std::vector<int> &seeds, std::vector<char> &region) const {
  const std::vector<int> alive = world_.aliveFragments();
  std::vector<double> radius(world_.fragments().size(), 0.0);
  for (int id : alive) radius[id] = world_.fragmentBoundingRadius_m(id);
  for (int seed : seeds) {
    region[seed] = 1;
    const Vec2 centre = world_.fragmentCentre_m(seed);
    const double reach =
        radius[seed] + def_.neighbourhood_diameters *
                           world_.particle(world_.fragments()[seed].particle).geometry.diameter_m;
    for (int id : alive)
      if ((world_.fragmentCentre_m(id) - centre).norm() < reach + radius[id]) region[id] = 1;
  }
}

long Relaxer::settleRegion() {
  // Until the free bodies are at rest; the global check that follows decides
  // whether they are balanced.
  long steps = 0;
  while (steps < def_.max_settle_steps) {
    world_.step();
    ++steps;
    if (steps < 2 * def_.region_check_every || steps % def_.region_check_every != 0) continue;
    if (world_.maxStepMotionRatio(def_.reference_length_m) < def_.region_motion_tolerance)
      return steps;
  }
  return steps; // at the cap: the global check that follows decides
}

void Relaxer::checkStable() const {
  for (int id : world_.aliveFragments()) {
    const Vec2 centre = world_.fragmentCentre_m(id);
    const double angle = world_.fragmentPose(id).angle_rad;
    if (!centre.allFinite() || !std::isfinite(angle))
      throw UnstableError(fmt::format("fragment {} has a non-finite pose", id));
    if ((centre.array() < def_.container_min_m.array()).any() ||
        (centre.array() > def_.container_max_m.array()).any())
      throw UnstableError(fmt::format("fragment {} left the box: centre ({:.6g}, {:.6g}) m", id,
                                      centre.x(), centre.y()));
  }
  // A contact is out of range once it overlaps the smaller of its cells by a
  // share of that cell's radius (a large particle's cells are larger).
  auto cellRadius_m = [&](const BodyRef &ref) {
    return ref.fragment >= 0
               ? world_.particle(world_.fragments()[ref.fragment].particle).geometry.cell_radius_m
               : 1e300;
  };
  for (const ContactPoint &c : world_.contacts()) {
    const double limit_m =
        def_.max_overlap_ratio *
        std::max(def_.reference_length_m, std::min(cellRadius_m(c.a), cellRadius_m(c.b)));
    if (!std::isfinite(c.normal_force_N) || -c.separation_m > limit_m)
      throw UnstableError(fmt::format(
          "contact at ({:.6g}, {:.6g}) m overlaps by {:.3g} m (limit {:.3g} m) or has a "
          "non-finite force",
          c.point_m.x(), c.point_m.y(), -c.separation_m, limit_m));
  }
}

RelaxReport Relaxer::settleAll(const std::function<bool()> &stop) {
  RelaxReport report;
  // Soft contacts settle the whole specimen by the minimisation (the paper
  // profile too: it loads as the quasi-static profile does).
  const bool soft = hasSoftContacts(def_.profile);
  if (soft && !def_.settle_dynamics_first) {
    report.converged = quasiStatic(report, false).converged;
    return report;
  }
  // Fast: the platen force's test off (one step's impulses scatter by about
  // 1 %, so it mostly waits for a lucky step) and the strain tested twice as often.
  const bool fast = def_.profile == RelaxProfile::fast;
  const int check_every = fast ? std::max(1, def_.check_every / 2) : def_.check_every;
  double last_gap = platen_.gap_m();
  const double reference_height =
      platen_.reference_height_m > 0.0 ? platen_.reference_height_m : last_gap;
  double carried_sum_N = 0.0;
  std::vector<Pose> window_start = poses();
  while (report.steps < def_.max_settle_steps) {
    world_.step();
    ++report.steps;
    if (stop && stop()) {
      report.stopped = true;
      break;
    }
    // One step's contact impulses scatter by about 1 % around the load (the
    // solver's iterations do not converge them); their mean over the interval
    // is the platen's momentum balance.
    if (def_.average_platen_force)
      carried_sum_N += boundaryContactForce_N(world_.contacts(), platen_.boundary).y();
    if (report.steps % check_every != 0) continue;
    const double carried_N = def_.average_platen_force
                                 ? carried_sum_N / check_every
                                 : boundaryContactForce_N(world_.contacts(), platen_.boundary).y();
    carried_sum_N = 0.0;
    report.platen_force_N = carried_N;
    if (report.steps < 2 * check_every) continue;
    const double gap = platen_.gap_m();
    // Paper: strain increment over the accumulated strain below the tolerance
    // (the accumulated strain floored at 1e-4 so a fresh specimen can settle).
    const double increment = std::abs(gap - last_gap) / reference_height;
    const double accumulated = std::max(std::abs(reference_height - gap) / reference_height, 1e-4);
    last_gap = gap;
    const bool still =
        loadBearingMotion_m(window_start) <= def_.motion_tolerance * def_.reference_length_m;
    window_start = poses();
    if (increment < def_.strain_tolerance * accumulated &&
        (fast || std::abs(carried_N - platen_.applied_force_N) <
                     def_.force_tolerance * platen_.applied_force_N) &&
        still) {
      report.converged = true;
      break;
    }
  }
  checkStable();
  report.stop = report.converged ? "strain" : "cap";
  report.residual = platenResidual(report.platen_force_N);
  // Box2D brings a packing near rest (large motions); the soft-contact
  // solve then makes it an equilibrium.
  if (soft && !report.stopped)
    report.converged = quasiStatic(report, false).converged && report.converged;
  return report;
}

QuasiStaticReport Relaxer::quasiStatic(RelaxReport &report, bool local) {
  QuasiStaticDef def;
  def.law = {def_.stiffness.normal_N_per_m, def_.stiffness.shear_N_per_m};
  def.force_tolerance = def_.quasi_static_tolerance;
  def.stress_Pa = def_.stress_Pa;
  def.max_iterations = def_.quasi_static_max_iterations;
  def.local = local;
  def.collide_every = def_.quasi_static_collide_every;
  def.keep_dropped_after = def_.quasi_static_keep_dropped_after;
  def.solver = def_.quasi_static_solver;
  def.affine = def_.quasi_static_affine;
  def.carry_travel_m = def_.quasi_static_carry_travel_m * def_.length_scale;
  def.recollide_travel_m = def_.quasi_static_recollide_travel_m * def_.length_scale;
  def.max_step_m *= def_.length_scale;
  const QuasiStaticReport qs =
      relaxQuasiStatic(world_, def, {platen_.boundary, platen_.applied_force_N});
  checkStable();
  report.iterations += qs.iterations;
  report.region_fragments = std::max(report.region_fragments, qs.region_fragments);
  report.platen_force_N = boundaryContactForce_N(world_.contacts(), platen_.boundary).y();
  report.stop = qs.converged ? "balanced" : "cap";
  report.residual = qs.worst_residual * def.force_tolerance;
  return qs;
}

void Relaxer::dampedDynamics(RelaxReport &report) {
  DampedDynamicsDef def = def_.dynamics;
  def.law = {def_.stiffness.normal_N_per_m, def_.stiffness.shear_N_per_m};
  def.stress_Pa = def_.stress_Pa;
  def.reference_height_m = platen_.reference_height_m;
  def.carry_travel_m *= def_.length_scale;
  const DampedDynamicsReport dynamics =
      relaxDampedDynamics(world_, def, {platen_.boundary, platen_.applied_force_N, platen_.gap_m});
  checkStable();
  report.steps += dynamics.cycles;
  report.converged = dynamics.stopped_by_strain;
  report.platen_force_N = dynamics.platen_force_N;
  report.stop = dynamics.stopped_by_strain ? "strain" : "cap";
  report.residual = dynamics.residual;
}

double Relaxer::platenResidual(double platen_force_N) const {
  if (platen_.boundary < 0 || platen_.applied_force_N == 0.0 || std::isnan(platen_force_N))
    return std::numeric_limits<double>::quiet_NaN();
  return std::abs(platen_force_N - platen_.applied_force_N) / platen_.applied_force_N;
}

std::vector<Pose> Relaxer::poses() const {
  std::vector<Pose> out(world_.fragments().size());
  if (def_.motion_tolerance <= 0.0) return out;
  for (int id : world_.aliveFragments()) out[id] = world_.fragmentPose(id);
  return out;
}

double Relaxer::loadBearingMotion_m(const std::vector<Pose> &since) const {
  if (def_.motion_tolerance <= 0.0) return 0.0;
  std::vector<double> carried_N(world_.fragments().size(), 0.0);
  for (const ContactPoint &c : world_.contacts())
    for (const BodyRef &ref : {c.a, c.b})
      if (ref.fragment >= 0) carried_N[ref.fragment] += std::abs(c.normal_force_N);
  const double g = world_.def().gravity_m_per_s2.norm();
  double largest_m = 0.0;
  for (int id : world_.aliveFragments()) {
    if (id >= int(since.size())) return 1e300; // new since the window began: not settled
    if (carried_N[id] <= kRattlerLoadRatio * world_.fragmentMass_kg(id) * g) continue;
    const Pose now = world_.fragmentPose(id);
    const double radius_m =
        0.5 * world_.particle(world_.fragments()[id].particle).geometry.diameter_m;
    largest_m = std::max(largest_m, (now.position_m - since[id].position_m).norm() +
                                        std::abs(now.angle_rad - since[id].angle_rad) * radius_m);
  }
  return largest_m;
}

RelaxReport Relaxer::relaxAfterChange() {
  if (def_.profile == RelaxProfile::paper) {
    RelaxReport report;
    dampedDynamics(report);
    return report;
  }
  if (def_.profile == RelaxProfile::quasi_static) {
    RelaxReport report;
    const QuasiStaticReport qs = quasiStatic(report, def_.quasi_static_local);
    report.converged = qs.converged;
    report.skipped = qs.moved_fragments == 0;
    report.rounds = qs.full_passes; // a local relaxation's confirmations
    return report;
  }
  if (def_.profile != RelaxProfile::admissible) return settleAll();
  RelaxReport report;
  world_.updateContacts();
  Check check = unbalanced(true);
  if (check.fragments.empty() && !check.platen) {
    report.skipped = report.converged = true;
    report.stop = "skipped";
    report.residual =
        platenResidual(boundaryContactForce_N(world_.contacts(), platen_.boundary).y());
    report.forces = std::move(check.forces);
    return report;
  }
  // A wide disturbance (a cascade, the platen itself) is cheaper to settle
  // whole than to chase with growing neighbourhoods.
  if (def_.max_rounds == 0 || check.platen ||
      double(check.fragments.size()) >
          def_.max_unbalanced_share * double(world_.aliveFragments().size()))
    return globalFallback(report);
  std::vector<char> region(world_.fragments().size(), 0);
  std::vector<char> platen_free(world_.boundaryCount(), 0);
  for (int round = 0; round < def_.max_rounds; ++round) {
    std::vector<int> seeds = check.fragments;
    if (check.platen) {
      // The platen moves with every fragment it rests on.
      platen_free[platen_.boundary] = 1;
      for (const ContactPoint &c : world_.contacts())
        for (const auto &[self, other] : {std::pair{c.a, c.b}, std::pair{c.b, c.a}})
          if (self.boundary == platen_.boundary && other.fragment >= 0)
            seeds.push_back(other.fragment);
    }
    addNeighbourhood(seeds, region);
    std::vector<char> held_fragment(region.size()), held_boundary(platen_free.size());
    for (std::size_t i = 0; i < region.size(); ++i) held_fragment[i] = !region[i];
    for (std::size_t i = 0; i < platen_free.size(); ++i) held_boundary[i] = !platen_free[i];
    report.region_fragments =
        std::max(report.region_fragments, int(std::count(region.begin(), region.end(), 1)));
    world_.hold(held_fragment, held_boundary);
    ++report.rounds;
    report.steps += settleRegion();
    world_.hold({}, {});
    world_.updateContacts();
    check = unbalanced(true);
    checkStable();
    if (check.fragments.empty() && !check.platen) {
      report.converged = true;
      report.stop = "balanced";
      report.residual =
          platenResidual(boundaryContactForce_N(world_.contacts(), platen_.boundary).y());
      report.forces = std::move(check.forces);
      return report;
    }
  }
  return globalFallback(report); // the disturbance did not stay local
}

RelaxReport Relaxer::globalFallback(RelaxReport report) {
  const RelaxReport global = settleAll();
  report.steps += global.steps;
  report.converged = global.converged;
  report.platen_force_N = global.platen_force_N;
  report.stop = global.stop;
  report.residual = global.residual;
  report.global_fallback = true;
  return report;
}

} // namespace rc
