// The oedometer creep run's event loop: loading, the instantaneous cascade of
// critical failures, creep jumps to the next subcritical failure, each failure
// cut into the world and every equilibrium streamed as a row; and the public
// entry points of oedometer.h. The other jobs of the run are in the files
// oedometer_run.h lists.
#include "scenarios/oedometer.h"

#include "creep/creep_clock.h"
#include "fracture/particle.h"
#include "scenarios/oedometer_run.h"

#include <algorithm>
#include <cmath>
#include <string_view>

namespace rc {

bool parsePreparation(std::string_view text, Preparation &out) {
  if (text == "deposit")
    out = Preparation::deposit;
  else if (text == "target_porosity")
    out = Preparation::target_porosity;
  else
    return false;
  return true;
}

const char *toString(Preparation preparation) {
  return preparation == Preparation::deposit ? "deposit" : "target_porosity";
}

bool parsePlacement(std::string_view text, Placement &out) {
  if (text == "ballistic")
    out = Placement::ballistic;
  else if (text == "random_sequential")
    out = Placement::random_sequential;
  else
    return false;
  return true;
}

const char *toString(Placement placement) {
  return placement == Placement::ballistic ? "ballistic" : "random_sequential";
}

namespace detail {

long OedometerTest::prepareOnly(const std::string &vtk_dir) {
  enterStage("preparing");
  build();
  snapshot(vtk_dir, "initial", 0.0);
  const long steps = prepare();
  snapshot(vtk_dir, "prepared", 0.0);
  return steps;
}

OedometerResult OedometerTest::run(const std::string &vtk_dir, const OedometerHooks &hooks) {
  hooks_ = hooks;
  prepareOnly(vtk_dir); // its steps are the result's preparation_steps, not the loading's
  enterStage("loading");
  const long steps = loadTo(def_.stress_Pa);
  time_s_ = 0.0;
  cracks_ = evaluate();
  record("loading", steps, cracks_, time_s_);
  phase_ = Phase::instantaneous;
  return continueRun(vtk_dir);
}

// Instantaneous phase, and creep whenever a failure left cracks at K_c: every
// critical crack fails, strongest first, then one relaxation.
bool OedometerTest::failCritical(const std::string &vtk_dir) {
  std::vector<const CrackEvaluation *> critical;
  for (const CrackEvaluation &c : cracks_)
    if (c.state == CrackState::critical) critical.push_back(&c);
  if (critical.empty()) return false;
  std::stable_sort(critical.begin(), critical.end(), [](const auto *a, const auto *b) {
    return a->mts.equivalent_Pa_sqrt_m > b->mts.equivalent_Pa_sqrt_m;
  });
  // The event cap holds exactly: a cascade is cut there, the highest K_e failing first.
  critical.resize(
      std::min(critical.size(), std::size_t(def_.max_events) - result_.failures.size()));
  for (const CrackEvaluation *c : critical) fail(*c, time_s_, "critical");
  const long event_steps = relaxAfterFailures();
  cracks_ = evaluate();
  record("critical", event_steps, cracks_, time_s_);
  periodicSnapshot(vtk_dir, time_s_);
  return true;
}

OedometerResult OedometerTest::continueRun(const std::string &vtk_dir) {
  try {
    return runEvents(vtk_dir);
  } catch (const UnstableError &error) {
    if (hooks_.unstable && boundary_world_) hooks_.unstable(lastBoundaryState(), error.what());
    throw;
  }
}

OedometerResult OedometerTest::runEvents(const std::string &vtk_dir) {
  while (true) {
    if (eventBoundary()) {
      result_.interrupted = true;
      return result_;
    }
    if (phase_ == Phase::instantaneous) {
      // Every crack at K_c fails, cascade until none.
      if (int(result_.failures.size()) < def_.max_events && failCritical(vtk_dir)) {
        if (hooks_.progress) hooks_.progress(result_);
        continue;
      }
      result_.instantaneous_strain = result_.creep.back().axial_strain;
      result_.instantaneous_elastic_strain = result_.creep.back().elastic_strain;
      snapshot(vtk_dir, "loaded", time_s_);
      phase_ = Phase::creep;
      result_.stop_reason = "event cap";
    }
    // Creep: jump to the next subcritical failure, growing every crack exactly.
    if (int(result_.failures.size()) >= def_.max_events) break;
    if (failCritical(vtk_dir)) {
      if (hooks_.progress) hooks_.progress(result_);
      continue;
    }
    // Jump to the next failure, humidity change or the end, growing every
    // crack exactly in the measure of the integral of V0 dt.
    std::vector<LoadedCrack> loaded = loadedCracks(cracks_);
    const ClockAdvance advance =
        advanceCreepClock(def_.crack, humidity_, humidity_piece_, time_s_, def_.end_time_s, loaded);
    const bool failure = advance.event == ClockEvent::failure;
    growCracks(def_.crack, loaded, advance.damage_s, failure ? advance.crack : -1);
    for (std::size_t i = 0; i < cracks_.size(); ++i) {
      world_->particle(cracks_[i].particle).crack_half_length_m[cracks_[i].bond] =
          loaded[i].half_length_m;
      const double growth =
          std::sqrt(loaded[i].half_length_m / cracks_[i].half_length_m); // K ~ sqrt(a)
      cracks_[i].k = {cracks_[i].k.mode_I * growth, cracks_[i].k.mode_II * growth};
      cracks_[i].half_length_m = loaded[i].half_length_m;
      cracks_[i].mts.equivalent_Pa_sqrt_m = loaded[i].equivalent_Pa_sqrt_m;
    }
    time_s_ = advance.time_s;
    if (advance.event == ClockEvent::end || advance.event == ClockEvent::exhausted) {
      result_.stop_reason = advance.event == ClockEvent::end ? "end time" : "no subcritical crack";
      record("end", 0, cracks_, time_s_);
      break;
    }
    if (advance.event == ClockEvent::humidity_change) {
      // An event boundary without a failure: the loads stand, the lives are
      // recomputed at the new V0 from the grown cracks.
      ++humidity_piece_;
      record("humidity", 0, cracks_, time_s_);
      if (hooks_.progress) hooks_.progress(result_);
      continue;
    }
    fail(cracks_[advance.crack], time_s_, "subcritical");
    const long event_steps = relaxAfterFailures();
    cracks_ = evaluate();
    record("subcritical", event_steps, cracks_, time_s_);
    periodicSnapshot(vtk_dir, time_s_);
    if (hooks_.progress) hooks_.progress(result_);
  }
  result_.end_time_s = time_s_;
  result_.final_strain = result_.creep.back().axial_strain;
  result_.fragments_final = fragmentRecords(*world_);
  snapshot(vtk_dir, "final", time_s_);
  return result_;
}

std::vector<LoadedCrack>
OedometerTest::loadedCracks(const std::vector<CrackEvaluation> &cracks) const {
  const double ratio = def_.crack.max_grown_length_ratio;
  std::vector<LoadedCrack> loaded;
  loaded.reserve(cracks.size());
  for (const CrackEvaluation &c : cracks) {
    LoadedCrack crack{c.half_length_m, c.mts.equivalent_Pa_sqrt_m};
    if (ratio > 0.0)
      crack.max_half_length_m = 0.5 * ratio * world_->particle(c.particle).geometry.diameter_m;
    loaded.push_back(crack);
  }
  return loaded;
}

void OedometerTest::fail(const CrackEvaluation &crack, double time_s, const char *kind) {
  FailureRow row;
  row.time_s = time_s;
  row.particle = crack.particle;
  row.bond = crack.bond;
  row.k = crack.k;
  row.kink_angle_rad = crack.mts.kink_angle_rad;
  row.ke_over_kc = crack.mts.equivalent_Pa_sqrt_m / def_.crack.toughness_Pa_sqrt_m;
  row.drawn_half_length_m = drawn_half_length_m_[bond_offset_[crack.particle] + crack.bond];
  row.half_length_m = crack.half_length_m;
  row.kind = kind;
  const CrackCut cut = cutAlongCrack(*world_, crack.particle, crack.bond, crack.mts.kink_angle_rad,
                                     def_.local_breakage_max_fraction);
  if (!cut.done) return; // an earlier failure of this cascade already cut the bond
  row.bond_point_m =
      cut.parent_pose.toWorld(world_->particle(crack.particle).geometry.bonds[crack.bond].point_m);
  bonds_broken_ += int(cut.split.removed_bonds.size());
  // Per particle: a vertex chip or a split, "mixed" once it has had both.
  int &seen = patterns_seen_[crack.particle];
  seen |= cut.pattern == BreakagePattern::local ? 1 : 2;
  row.pattern = seen == 3                               ? "mixed"
                : cut.pattern == BreakagePattern::local ? "vertex chip"
                                                        : "split";
  row.pieces = int(cut.split.pieces.size());
  result_.failures.push_back(row);
}

void OedometerTest::record(const char *kind, long steps, const std::vector<CrackEvaluation> &cracks,
                           double time_s) {
  work_since_rebuild_ += steps;
  CreepRow row;
  row.time_s = time_s;
  row.steps = steps;
  const double gap = gap_m();
  row.rigid_strain = (result_.initial_height_m - gap) / result_.initial_height_m;
  // Clapeyron's P delta = 2 U holds for a body loaded from a stress-free
  // state. A packing prepared under gravity and a light load holds forces
  // that no load explains, and at that light load they dominate U / P (on
  // oedometer_small, seed 7, they made the elastic strain since preparation
  // -0.38). So the elastic displacement is taken as linear in the load: since
  // preparation, delta(P) (1 - P_prep / P).
  const double preparation_force_N = def_.preparation_stress_Pa * def_.width_m;
  row.elastic_strain = applied_force_N_ > preparation_force_N
                           ? platen_elastic_m_ * (1.0 - preparation_force_N / applied_force_N_) /
                                 result_.initial_height_m
                           : 0.0;
  row.axial_strain = row.rigid_strain + (def_.elastic_strain ? row.elastic_strain : 0.0);
  row.porosity = 1.0 - result_.solid_area_m2 / (def_.width_m * gap);
  row.kind = kind;
  row.relative_humidity = humidity_.relativeHumidity(humidity_piece_, time_s);
  // The end row and a humidity change follow no relaxation.
  if (std::string_view(kind) != "end" && std::string_view(kind) != "humidity") {
    row.relax_stop = relax_stop_;
    row.relax_residual = relax_residual_;
  }
  row.bonds_broken = bonds_broken_;
  row.fragments = int(world_->aliveFragments().size());
  std::vector<int> fragments_of(world_->particleCount(), 0);
  for (int id : world_->aliveFragments()) ++fragments_of[world_->fragments()[id].particle];
  for (int n : fragments_of) row.clusters_broken += n > 1 ? 1 : 0;
  // The contacts carry the whole load: the servo force plus the platen's
  // weight (loadTo applies stress W less the weight), so nothing is taken off.
  row.platen_stress_Pa = platen_force_N_ / def_.width_m;
  for (const ContactPoint &c : world_->contacts())
    row.max_overlap_m = std::max(row.max_overlap_m, -c.separation_m);
  for (const CrackEvaluation &c : cracks) {
    row.subcritical_cracks += c.state == CrackState::subcritical;
    row.critical_cracks += c.state == CrackState::critical;
  }
  result_.creep.push_back(row);
  if (hooks_.rows)
    hooks_.rows(std::vector<FailureRow>(result_.failures.begin() + long(failures_streamed_),
                                        result_.failures.end()),
                row);
  failures_streamed_ = result_.failures.size();
}

} // namespace detail

OedometerResult runOedometer(const OedometerDef &def, std::uint64_t seed,
                             const std::string &vtk_dir, const ProgressFn &progress) {
  OedometerHooks hooks;
  hooks.progress = progress;
  return runOedometer(def, seed, vtk_dir, hooks);
}

OedometerResult runOedometer(const OedometerDef &def, std::uint64_t seed,
                             const std::string &vtk_dir, const OedometerHooks &hooks) {
  detail::OedometerTest test(def, seed);
  return test.run(vtk_dir, hooks);
}

void prepareOedometer(const OedometerDef &def, std::uint64_t seed, const std::string &vtk_dir) {
  detail::OedometerTest test(def, seed);
  test.prepareOnly(vtk_dir);
}

OedometerResult resumeOedometer(const OedometerDef &def, const std::string &state,
                                const std::string &source, const std::string &vtk_dir,
                                const OedometerHooks &hooks) {
  detail::OedometerTest test(def, 0); // the seed's stream comes back with the state
  return test.resume(state, source, vtk_dir, hooks);
}

} // namespace rc
