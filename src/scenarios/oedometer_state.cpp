// Event boundaries of an oedometer run: the world made again from its plain
// state, the run's whole state as bytes for a checkpoint, and a run resumed
// from those bytes.
#include "scenarios/oedometer_run.h"

#include "world/world_serialize.h"

namespace rc {

// The fields of the run's state (record/state_io.h), found by argument lookup.
template <class A> void serialize(A &a, CreepRow &r) {
  a(r.time_s, r.steps, r.axial_strain, r.porosity, r.kind, r.bonds_broken, r.fragments,
    r.clusters_broken, r.subcritical_cracks, r.critical_cracks, r.platen_stress_Pa, r.max_overlap_m,
    r.rigid_strain, r.elastic_strain, r.relax_stop, r.relax_residual, r.relative_humidity);
}
template <class A> void serialize(A &a, StressIntensity &k) {
  a(k.mode_I, k.mode_II);
}
template <class A> void serialize(A &a, FailureRow &r) {
  a(r.time_s, r.particle, r.bond, r.bond_point_m, r.k, r.kink_angle_rad, r.ke_over_kc,
    r.drawn_half_length_m, r.half_length_m, r.kind, r.pattern, r.pieces);
}
template <class A> void serialize(A &a, RelaxCounts &c) {
  a(c.events, c.skipped, c.local, c.global, c.rounds, c.region_fragments_max,
    c.region_fragments_sum);
}
template <class A> void serialize(A &a, DefectRow &r) {
  a(r.event, r.skipped, r.global, r.rounds, r.steps, r.reference_steps, r.event_strain,
    r.reference_strain, r.top_ke_change_median, r.top_ke_change_max, r.next_life_change_decades);
}
template <class A> void serialize(A &a, FragmentRecord &f) {
  a(f.fragment, f.particle, f.cells, f.area_m2, f.equivalent_diameter_m, f.min_feret_m, f.mass_kg,
    f.centroid_m);
}
template <class A> void serialize(A &a, OedometerResult &r) {
  a(r.particles, r.cells, r.solid_area_m2, r.preparation_porosity, r.preparation_steps,
    r.preparation_time_s, r.preparation_end_stress_Pa, r.initial_height_m, r.instantaneous_strain,
    r.instantaneous_elastic_strain, r.final_strain, r.end_time_s, r.stop_reason,
    r.warnings_step_cap, r.relax_counts, r.time_settling_s, r.time_contacts_s, r.time_bonds_s,
    r.time_cracks_s, r.time_rebuild_s, r.rebuilds, r.time_relaxing_s, r.creep, r.failures,
    r.defects, r.fragments_prepared, r.fragments_final);
}
template <class A> void serialize(A &a, MtsResult &m) {
  a(m.kink_angle_rad, m.equivalent_Pa_sqrt_m);
}
template <class A> void serialize(A &a, CrackEvaluation &c) {
  a(c.fragment, c.particle, c.bond, c.half_length_m, c.normal_stress_Pa, c.shear_stress_Pa, c.k,
    c.mts, c.closed, c.state);
}
template <class A> void serialize(A &a, PvdCollection::Dataset &d) {
  a(d.step, d.part, d.file, d.label);
}

namespace detail {

// 3: preparation steps, time; 4: how each relaxation ended; 5: the humidity
// schedule's piece, RH per row; 6: the minimiser's precise poses; 7: the
// count of rebuilds
constexpr char kStateMagic[] = "rockcreep oedometer state 7";

template <class A> void OedometerTest::fields(A &a) {
  a(result_, top_, top_half_thickness_m_, bottom_surface_y_m_, applied_force_N_, min_cell_radius_m_,
    creep_time_step_s_, drawn_half_length_m_, bond_offset_, next_snapshot_events_, patterns_seen_,
    last_contacts_, bonds_broken_, snapshots_written_, failures_streamed_, phase_, time_s_, cracks_,
    platen_force_N_, platen_elastic_m_, humidity_piece_);
  last_cracks_ = cracks_; // at a boundary evaluate() has set both: stored once
}

OedometerResult OedometerTest::resume(const std::string &state, const std::string &source,
                                      const std::string &vtk_dir, const OedometerHooks &hooks) {
  hooks_ = hooks;
  StateReader in(state, source);
  if (in.get<std::string>() != kStateMagic)
    throw std::runtime_error(source + ": not an oedometer state of this version");
  WorldState world;
  std::string rng_state;
  std::vector<PvdCollection::Dataset> datasets;
  in(world, rng_state, datasets);
  fields(in);
  if (!in.atEnd()) throw std::runtime_error(source + ": bytes after the end of the state");
  rng_.setState(rng_state);
  pvd_.setDatasets(std::move(datasets));
  world_ = std::make_unique<World>(world.def);
  world_->restore(world);
  resumed_state_ = std::move(world);
  makeRelaxers();
  return continueRun(vtk_dir);
}

bool OedometerTest::eventBoundary() {
  // At a rebuild boundary the world is made again from its plain state,
  // checkpoint or not, and a checkpoint holds that state: a resumed run makes
  // the same world from the same state. A resumed run's first boundary is
  // the checkpoint's own, its world just made from it. The first boundary,
  // after loading, is one; then a rebuild (what about 80 iterations cost on
  // the 200 mm specimen) waits until the relaxations since have cost far
  // more. The wait is a count, not a clock: results do not depend on when
  // checkpoints are written or a run is stopped.
  if (!resumed_state_ && rebuilt_once_ && work_since_rebuild_ < def_.rebuild_after_iterations)
    return false;
  rebuilt_once_ = true;
  work_since_rebuild_ = 0;
  const auto start = Clock::now();
  WorldState state;
  if (resumed_state_) {
    state = std::move(*resumed_state_);
    resumed_state_.reset();
  } else {
    state = world_->state();
    world_->restore(state);
    ++result_.rebuilds; // a resumed run's first was counted by the run it continues
  }
  result_.time_rebuild_s += secondsSince(start);
  const bool stop = hooks_.boundary && hooks_.boundary([&] { return stateBytes(state); });
  if (hooks_.unstable) {
    // StateWriter appends values without framing: the rest's bytes follow the world's.
    StateWriter rest;
    rest(rng_.state(), pvd_.datasets());
    fields(rest);
    boundary_rest_ = rest.bytes();
    boundary_world_ = std::move(state);
  }
  return stop;
}

std::string OedometerTest::stateBytes(const WorldState &world) {
  StateWriter out;
  out(std::string(kStateMagic), world, rng_.state(), pvd_.datasets());
  fields(out);
  return out.bytes();
}

std::string OedometerTest::lastBoundaryState() const {
  StateWriter world;
  world(std::string(kStateMagic), *boundary_world_);
  return world.bytes() + boundary_rest_;
}

} // namespace detail

} // namespace rc
