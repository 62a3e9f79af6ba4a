// Equilibria of an oedometer run: the relaxers for the specimen's box, settling
// and relaxing after failures (src/relax does the work), and reading an
// equilibrium: contact forces, bond loads, cracks and the platen's elastic
// displacement.
#include "scenarios/oedometer_run.h"

#include <algorithm>
#include <cmath>

namespace rc::detail {

void OedometerTest::makeRelaxers() {
  const double W = def_.width_m;
  RelaxDef relax = def_.relax;
  relax.reference_length_m = min_cell_radius_m_;
  relax.length_scale = def_.lengthScale();
  relax.stress_Pa = def_.stress_Pa;
  relax.stiffness = def_.contact;
  relax.container_min_m = Vec2(0.0, 0.0); // walls and the bottom platen: no centre beyond them
  relax.container_max_m = Vec2(W, 1e300);
  relaxer_ = std::make_unique<Relaxer>(*world_, relax,
                                       PlatenTarget{top_, 0.0, 0.0, [this] { return gap_m(); }});
  RelaxDef dynamic = relax;
  if (hasSoftContacts(dynamic.profile)) dynamic.profile = RelaxProfile::whole;
  preparation_relaxer_ = std::make_unique<Relaxer>(
      *world_, dynamic, PlatenTarget{top_, 0.0, 0.0, [this] { return gap_m(); }});
  // Box2D profiles load with the reference's criteria. Soft contacts load by
  // the minimisation alone from the deposited specimen (at rest already), at
  // the creep relaxations' tolerance, over every body: on oedometer_small 20
  // times faster than a Box2D reference settle and a solve to tolerance / 10,
  // with the same ensemble (docs/numerics.md).
  RelaxDef loading = relax.profile == RelaxProfile::reference ? relax : referenceOf(relax);
  if (hasSoftContacts(relax.profile)) {
    loading = relax;
    loading.profile = RelaxProfile::quasi_static;
    loading.settle_dynamics_first = false;
    loading.quasi_static_local = false;
  }
  loading_relaxer_ = std::make_unique<Relaxer>(
      *world_, loading, PlatenTarget{top_, 0.0, 0.0, [this] { return gap_m(); }});
  if (def_.probe_defect) {
    reference_relaxer_ = std::make_unique<Relaxer>(
        *world_, referenceOf(relax), PlatenTarget{top_, 0.0, 0.0, [this] { return gap_m(); }});
  }
}

long OedometerTest::settleEquilibrium(Relaxer &relaxer) {
  const auto start = Clock::now();
  relaxer.setAppliedForce(applied_force_N_);
  relaxer.setReferenceHeight(result_.initial_height_m);
  const RelaxReport report = relaxer.settleAll(stageSteps());
  if (!report.converged) ++result_.warnings_step_cap;
  platen_force_N_ = report.platen_force_N;
  relax_stop_ = report.stop;
  relax_residual_ = report.residual;
  relaxed_forces_.clear();
  result_.time_settling_s += secondsSince(start);
  return report.steps + report.iterations;
}

void OedometerTest::enterStage(const char *stage) {
  stage_ = stage;
  stage_steps_ = 0;
  if (hooks_.stage) hooks_.stage(stage_, 0, world_ ? gap_m() : std::nan(""));
}

std::function<bool()> OedometerTest::stageSteps() {
  if (!hooks_.stage) return {};
  return [this] {
    if (++stage_steps_ % 250 == 0) hooks_.stage(stage_, stage_steps_, gap_m());
    return false;
  };
}

// After the splits of one event: the relaxation profile decides what moves.
long OedometerTest::relaxAfterFailures() {
  const auto start = Clock::now();
  relaxer_->setAppliedForce(applied_force_N_);
  relaxer_->setReferenceHeight(result_.initial_height_m);
  const double strain_before = (result_.initial_height_m - gap_m()) / result_.initial_height_m;
  RelaxReport report = relaxer_->relaxAfterChange();
  if (!report.converged) ++result_.warnings_step_cap;
  if (!std::isnan(report.platen_force_N)) platen_force_N_ = report.platen_force_N;
  relax_stop_ = report.stop;
  relax_residual_ = report.residual;
  RelaxCounts &counts = result_.relax_counts;
  ++counts.events;
  counts.skipped += report.skipped;
  const bool local = !report.skipped && !report.global_fallback && report.rounds > 0;
  counts.local += local;
  counts.global += report.global_fallback || (!report.skipped && report.rounds == 0);
  if (local) {
    counts.region_fragments_max = std::max(counts.region_fragments_max, report.region_fragments);
    counts.region_fragments_sum += report.region_fragments;
  }
  counts.rounds += report.rounds;
  relaxed_forces_ = std::move(report.forces);
  const double seconds = secondsSince(start);
  result_.time_settling_s += seconds;
  result_.time_relaxing_s += seconds;
  if (reference_relaxer_) probeDefect(report, strain_before);
  return report.steps + report.iterations;
}

std::vector<CrackEvaluation> OedometerTest::evaluate() {
  auto start = Clock::now();
  std::vector<ContactPoint> contacts;
  // The relaxation's last check solved the same problem at the same geometry.
  if (def_.bond_load == BondLoadModel::min_energy && !def_.fragment_compliance &&
      !relaxed_forces_.empty())
    contacts = std::move(relaxed_forces_);
  else
    contacts = contactForces(def_.bond_load, *world_, world_->contacts(), def_.contact,
                             def_.fragment_compliance ? &bond_loads_ : nullptr);
  relaxed_forces_.clear();
  result_.time_contacts_s += secondsSince(start);
  start = Clock::now();
  const std::vector<FragmentBondForces> forces = bond_loads_.solve(*world_, contacts, 1.0, 1.0);
  platen_elastic_m_ = platenElastic_m(contacts, forces);
  result_.time_bonds_s += secondsSince(start);
  start = Clock::now();
  std::vector<CrackEvaluation> cracks = evaluateCracks(*world_, forces, def_.crack);
  result_.time_cracks_s += secondsSince(start);
  last_contacts_ = std::move(contacts);
  last_cracks_ = cracks;
  return cracks;
}

// Clapeyron: the platen load's work on its elastic displacement is twice the
// complementary energy of the contact and bond springs, P delta = sum f^2 / k.
// Gravity's work on the fragments' displacements is left out (weight over
// platen load: 0.3 % at 1.14 MPa on the 200 mm specimen). The min-energy
// solve's multipliers would give delta too, but a body no forces can balance
// (a rattler on one point) or a sliding mechanism makes them arbitrary: on
// the 200 mm specimen they gave strains of 1.5. On soft contacts (the
// quasi-static profile) the geometry holds the contact springs' compression
// already, so only the bonds' counts.
double OedometerTest::platenElastic_m(const std::vector<ContactPoint> &contacts,
                                      const std::vector<FragmentBondForces> &bonds) const {
  if (applied_force_N_ <= 0.0) return 0.0;
  double twice_energy_J = 0.0; // per m thickness
  if (!hasSoftContacts(def_.relax.profile))
    for (const ContactPoint &c : contacts)
      twice_energy_J += c.normal_force_N * c.normal_force_N / def_.contact.normal_N_per_m +
                        c.tangent_force_N * c.tangent_force_N / def_.contact.shear_N_per_m;
  for (const FragmentBondForces &f : bonds) twice_energy_J += 2.0 * f.energy_J;
  return twice_energy_J / applied_force_N_;
}

} // namespace rc::detail
