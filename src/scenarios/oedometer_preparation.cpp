// Before the creep test: the specimen's world (particles, walls, servo platen,
// time step), its preparation without breakage (deposit or target porosity),
// and loading to a stress.
#include "scenarios/oedometer_run.h"

#include "scenarios/specimen.h"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>

namespace rc::detail {

namespace {

constexpr double kPreparationGravity = 100.0; ///< times g while depositing
/// Held-platen rest after a compaction stopped at the target porosity: no
/// fragment moves more than this share of the smallest cell radius per step.
constexpr double kRestMotionRatio = 1e-5;

} // namespace

void OedometerTest::build() {
  std::vector<PlacedParticle> particles;
  // region_height_m: top of the region the particles occupy; the platen starts 1 mm above it.
  double region_height_m = 0.0;
  platen_head_start_m_ = 0.0;
  if (def_.copy_scale > 0.0)
    particles = scaledCopy(region_height_m);
  else if (def_.specimen_in.empty())
    particles = drawSpecimen(def_, rng_, region_height_m);
  else
    particles = readSpecimen(def_, region_height_m, &saved_at_rest_);

  const double unit_cell_area = makeCluster("hex61", 1.0, def_.cell_shape).cellArea_m2(); // D = 1 m
  double solid = 0.0, d_min = 1e300;
  for (const PlacedParticle &p : particles) {
    const double d = p.particle.geometry.diameter_m; // the grading's own area formula
    solid += p.particle.geometry.cellCount() * unit_cell_area * d * d;
    d_min = std::min(d_min, p.particle.geometry.diameter_m);
  }
  result_.solid_area_m2 = solid;
  if (def_.copy_scale == 0.0 && def_.specimen_in.empty() && def_.placement == Placement::ballistic)
    platen_head_start_m_ =
        std::max(0.0, solid / (def_.width_m * kLooseSolidFraction) - region_height_m);
  min_cell_radius_m_ = cellRadiusForDiameter_m(d_min);

  // Numerical step from the stiffest demand: the smallest particle under the
  // creep stress (contact force ~ sigma d on a mass ~ rho 0.4 d^2), or gravity.
  const double smallest_mass = def_.density_kg_per_m3 * 0.4 * d_min * d_min;
  const double accel = std::max(def_.stress_Pa * d_min / smallest_mass, def_.gravity_m_per_s2);
  creep_time_step_s_ = std::sqrt(def_.step_ratio * min_cell_radius_m_ / accel);
  // Preparation: gravity boosted so that deposition takes hundreds of steps.
  const double prep_accel = std::max(def_.preparation_stress_Pa * d_min / smallest_mass,
                                     kPreparationGravity * def_.gravity_m_per_s2);
  const double prep_step_s = std::sqrt(def_.step_ratio * min_cell_radius_m_ / prep_accel);

  // Lengths of the numerics at unit scale times L: a scaled copy is exactly similar.
  const double L = def_.lengthScale();
  WorldDef world_def;
  world_def.scale = Scale::forSmallestCellRadius(min_cell_radius_m_ / L).lengthsTimes(L);
  world_def.scale.box2d_time_per_second = (1.0 / 60.0) / prep_step_s; // Box2D sees dt = 1/60
  world_def.gravity_m_per_s2 = Vec2(0.0, -kPreparationGravity * def_.gravity_m_per_s2);
  world_def.density_kg_per_m3 = def_.density_kg_per_m3;
  world_def.friction = def_.preparation_friction;
  world_def.time_step_s = prep_step_s;
  world_def.linear_damping_per_s = world_def.angular_damping_per_s =
      def_.preparation_damping_per_step / prep_step_s;
  world_def.velocity_iterations = def_.velocity_iterations;
  world_def.position_iterations = def_.position_iterations;
  world_ = std::make_unique<World>(world_def);
  for (PlacedParticle &p : particles) {
    bond_offset_.push_back(int(drawn_half_length_m_.size()));
    drawn_half_length_m_.insert(drawn_half_length_m_.end(), p.particle.crack_half_length_m.begin(),
                                p.particle.crack_half_length_m.end());
    result_.cells += p.particle.geometry.cellCount();
    world_->addParticle(std::move(p.particle), p.pose);
  }
  result_.particles = int(particles.size());

  // Box: fixed smooth walls and bottom platen, servo-controlled top platen.
  const double W = def_.width_m;
  const double wall = 0.05 * L, height = region_height_m * 1.5 + 0.1 * L;
  world_->addBoundary({-wall / 2, height / 2 - wall}, {wall / 2, height / 2}, BoundaryMotion::fixed,
                      def_.wall_friction);
  world_->addBoundary({W + wall / 2, height / 2 - wall}, {wall / 2, height / 2},
                      BoundaryMotion::fixed, def_.wall_friction);
  world_->addBoundary({W / 2, -wall / 2}, {W / 2 + wall, wall / 2}, BoundaryMotion::fixed,
                      def_.wall_friction);
  bottom_surface_y_m_ = 0.0;
  top_half_thickness_m_ = 0.01 * L;
  // Slightly narrower than the box, so the platen never rubs the walls; by
  // less than the smallest cell's radius, so no grain passes beside it (a
  // 0.3 mm specimen at sample.scale 0.005 had a platen narrower than a grain).
  const double specimen_mass = def_.density_kg_per_m3 * solid;
  const double side_clearance_m = std::min(2.5e-4 * L, min_cell_radius_m_);
  top_ =
      world_->addBoundary({W / 2, region_height_m + kPlatenStartGap_m * L + top_half_thickness_m_},
                          {W / 2 - side_clearance_m, top_half_thickness_m_},
                          BoundaryMotion::force_controlled, def_.wall_friction, specimen_mass);
  makeRelaxers();
}

std::vector<PlacedParticle> OedometerTest::scaledCopy(double &region_height_m) {
  // The unit-scale specimen of the same seed, drawn and prepared as a run at
  // sample.scale = 1 would; its random stream then goes on here.
  const double L = def_.copy_scale;
  OedometerDef unit = def_;
  unit.copy_scale = 0.0;
  unit.width_m /= L;
  unit.height_m /= L;
  for (double &size : unit.grading.size_m) size /= L;
  unit.specimen_out.clear();
  unit.tables_dir.clear();
  unit.probe_defect = false;
  OedometerTest original(unit, 0);
  original.rng_.setState(rng_.state());
  original.hooks_.stage = hooks_.stage;
  original.stage_ = stage_;
  original.build();
  copied_preparation_steps_ = original.prepare();
  copied_preparation_end_stress_Pa_ = original.result_.preparation_end_stress_Pa;
  rng_.setState(original.rng_.state());
  nlohmann::json specimen = specimenJson(*original.world_, unit.width_m, unit.cell_shape,
                                         original.world_->boundaryPosition_m(original.top_).y() -
                                             original.top_half_thickness_m_);
  scaleSpecimen(specimen, L);
  return specimenParticles(def_, specimen, fmt::format("the scaled copy (x{:g})", L),
                           region_height_m);
}

long OedometerTest::prepare() {
  // Deposit under boosted gravity at the preparation stress, no breakage; the
  // platen's own weight counts in the stress it applies.
  const auto start = Clock::now();
  const double weight_N = world_->boundaryMass_kg(top_) * def_.gravity_m_per_s2;
  applied_force_N_ = def_.preparation_stress_Pa * def_.width_m;
  result_.preparation_end_stress_Pa = def_.preparation_stress_Pa;
  long steps = 0;
  bool held = false; // the platen held at the target height
  // A saved specimen or a scaled copy is deposited already (a copy is its
  // unit-scale original's prepared state, at rest).
  const bool deposit_here = def_.specimen_in.empty() && def_.copy_scale == 0.0;
  if (deposit_here && def_.preparation == Preparation::target_porosity) {
    // The paper's compaction to the target: the gap where the solid fills
    // (1 - n) of the box, reached while the packing still moves; a packing at
    // rest above it is pushed harder, as the paper moves its plates.
    const double target_gap_m =
        result_.solid_area_m2 / (def_.width_m * (1.0 - def_.target_porosity));
    double stress_Pa = def_.preparation_stress_Pa;
    for (;;) {
      applied_force_N_ = stress_Pa * def_.width_m;
      world_->setBoundaryForce(top_, -(applied_force_N_ - kPreparationGravity * weight_N));
      preparation_relaxer_->setAppliedForce(applied_force_N_);
      preparation_relaxer_->setReferenceHeight(0.0);
      const std::function<bool()> report_steps = stageSteps();
      const RelaxReport report = preparation_relaxer_->settleAll([&] {
        if (report_steps) report_steps();
        return gap_m() <= target_gap_m;
      });
      steps += report.steps;
      result_.preparation_end_stress_Pa = stress_Pa;
      if (report.stopped || stress_Pa >= def_.stress_Pa) break;
      stress_Pa = std::min(2.0 * stress_Pa, def_.stress_Pa);
    }
    held = gap_m() <= target_gap_m;
    if (!held)
      fmt::print(stderr,
                 "warning: preparation: porosity {:.4f} at {:g} Pa, above sample.porosity = {:g}: "
                 "the target needs more compaction than the creep stress gives (lower "
                 "sample.preparation_friction)\n",
                 1.0 - result_.solid_area_m2 / (def_.width_m * gap_m()),
                 result_.preparation_end_stress_Pa, def_.target_porosity);
  } else if (deposit_here) {
    world_->setBoundaryForce(top_, -(applied_force_N_ - kPreparationGravity * weight_N));
    if (platen_head_start_m_ > 0.0) {
      // A ballistic column starts near its deposited height, at rest. It is
      // given the motion the random sequential placement's fall ends with (the
      // compaction that packs the default to n = 0.27 comes from it): the
      // particles move down at their terminal speed under the boosted gravity
      // and the deposition's damping (at most the speed of a free fall over
      // the head start), and the platen, undamped, at the speed its net force
      // gives it over the head start.
      const double g = kPreparationGravity * def_.gravity_m_per_s2;
      double particle_speed = std::sqrt(2.0 * g * platen_head_start_m_);
      if (def_.preparation_damping_per_step > 0.0)
        particle_speed = std::min(particle_speed, g * world_->def().time_step_s /
                                                      def_.preparation_damping_per_step);
      for (int id : world_->aliveFragments())
        world_->setFragmentVelocity(id, Vec2(0.0, -particle_speed), 0.0);
      world_->setBoundaryVelocity(top_,
                                  -std::sqrt(2.0 * applied_force_N_ /
                                             world_->boundaryMass_kg(top_) * platen_head_start_m_));
    }
    steps += settleEquilibrium(*preparation_relaxer_);
  }
  world_->setGravity(Vec2(0.0, -def_.gravity_m_per_s2));
  world_->setTimeStep(world_->def().time_step_s, def_.damping_per_step / world_->def().time_step_s);
  world_->setFragmentFriction(def_.friction);
  if (held) {
    // The platen stays where the porosity is the target (stopped compaction,
    // not an equilibrium at a stress) while the particles come to rest under g.
    std::vector<char> held_boundary(world_->boundaryCount(), 0);
    held_boundary[top_] = 1;
    world_->hold({}, held_boundary);
    const std::function<bool()> report_steps = stageSteps();
    for (long rest = 0; rest < def_.relax.max_settle_steps; ++rest) {
      world_->step();
      ++steps;
      if (report_steps) report_steps();
      if (rest % def_.relax.check_every == 0 &&
          world_->maxStepMotionRatio(min_cell_radius_m_) < kRestMotionRatio)
        break;
    }
  } else {
    applied_force_N_ = def_.preparation_stress_Pa * def_.width_m;
    if (def_.copy_scale > 0.0) {
      steps += copied_preparation_steps_;
      result_.preparation_end_stress_Pa = copied_preparation_end_stress_Pa_;
    } else if (saved_at_rest_) {
      // A saved specimen of the same cells is its run's prepared state, the
      // platen where it rested: settling it again costs nearly a deposition
      // (Box2D's rigid contacts creep) and only moves it within that creep.
    } else {
      world_->setBoundaryForce(top_, -(applied_force_N_ - weight_N));
      steps += settleEquilibrium(*preparation_relaxer_);
    }
  }
  result_.initial_height_m = gap_m();
  result_.preparation_porosity =
      1.0 - result_.solid_area_m2 / (def_.width_m * result_.initial_height_m);
  result_.fragments_prepared = fragmentRecords(*world_);
  if (!def_.specimen_out.empty())
    writeSpecimen(*world_, def_.specimen_out, def_.width_m, def_.cell_shape,
                  world_->boundaryPosition_m(top_).y() - top_half_thickness_m_);
  if (held) world_->hold({}, {}); // loading moves the platen again
  world_->setTimeStep(creep_time_step_s_, def_.damping_per_step / creep_time_step_s_);
  result_.preparation_steps = steps;
  result_.preparation_time_s = secondsSince(start);
  return steps;
}

long OedometerTest::loadTo(double stress_Pa) {
  const double weight_N = world_->boundaryMass_kg(top_) * def_.gravity_m_per_s2;
  applied_force_N_ = stress_Pa * def_.width_m;
  world_->setBoundaryForce(top_, -(applied_force_N_ - weight_N));
  return settleEquilibrium(*loading_relaxer_);
}

} // namespace rc::detail
