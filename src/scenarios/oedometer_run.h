// Internal to the oedometer scenario: the one run (OedometerTest) behind
// runOedometer, resumeOedometer, probeBondLoads and probeDrift, declared once
// for the files that implement its jobs:
//   oedometer.cpp              the event loop: loading cascade, creep jumps, failures, rows
//   oedometer_preparation.cpp  building the specimen's world, preparing it, loading it
//   oedometer_equilibrium.cpp  relaxers, settling, and reading an equilibrium (cracks, strain)
//   oedometer_state.cpp        event boundaries: the run's state, written and read back
//   oedometer_snapshot.cpp     VTK snapshots and per-snapshot tables
//   oedometer_probes.cpp       bench probes: equilibrium defect, bond-load models, drift
#pragma once

#include "bonds/bond_loads.h"
#include "creep/creep_clock.h"
#include "fracture/breakage.h"
#include "record/pvd.h"
#include "relax/relaxation.h"
#include "scenarios/oedometer.h"
#include "scenarios/specimen.h"
#include "units/random.h"
#include "world/world.h"

#include <chrono>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace rc::detail {

using Clock = std::chrono::steady_clock;
inline double secondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

/// Where the run is between two event boundaries.
enum class Phase : std::uint8_t { instantaneous, creep };

class OedometerTest {
public:
  OedometerTest(const OedometerDef &def, std::uint64_t seed)
      : def_(def), rng_(seed, 0), bond_loads_(def.bond), humidity_(def.humidity) {}
  OedometerResult run(const std::string &vtk_dir, const OedometerHooks &hooks);
  /// The specimen built and prepared, with its snapshots; run()'s start. Its steps.
  long prepareOnly(const std::string &vtk_dir);
  OedometerResult resume(const std::string &state, const std::string &source,
                         const std::string &vtk_dir, const OedometerHooks &hooks);
  std::vector<BondLoadProbe> probe(const std::vector<double> &stresses_Pa,
                                   const std::vector<BondLoadModel> &models, bool cold_start);
  std::vector<DriftRow> drift(const std::vector<long> &step_counts);
  /// Every member that carries over from one event boundary to the next.
  template <class Archive> void fields(Archive &a);

private:
  void build();
  void makeRelaxers();
  /// From the loaded state on: the instantaneous cascade, then creep.
  /// continueRun, which hands the last good state to OedometerHooks::unstable
  /// when a relaxation goes unstable.
  OedometerResult continueRun(const std::string &vtk_dir);
  OedometerResult runEvents(const std::string &vtk_dir);
  /// At a rebuild boundary (OedometerDef::rebuild_after_iterations): the
  /// world made again, the caller's checkpoint; true: stop.
  bool eventBoundary();
  /// The run's whole state with the given world (resume() reads it).
  std::string stateBytes(const WorldState &world);
  /// stateBytes as it was at the last event boundary (with OedometerHooks::unstable).
  std::string lastBoundaryState() const;
  bool failCritical(const std::string &vtk_dir);
  long prepare();
  /// The specimen of def_.copy_scale: prepared at unit scale, every length
  /// then times copy_scale (OedometerDef::copy_scale).
  std::vector<PlacedParticle> scaledCopy(double &region_height_m);
  long loadTo(double stress_Pa);
  long settleEquilibrium(Relaxer &relaxer);
  /// Enters a stage of OedometerHooks::stage, and the settle callback that
  /// reports its steps (empty without the hook; it never stops a settle).
  void enterStage(const char *stage);
  std::function<bool()> stageSteps();
  long relaxAfterFailures();
  void probeDefect(const RelaxReport &fast, double strain_before);
  std::vector<CrackEvaluation> evaluate();
  /// The cracks as the creep clock sees them, with the growth cap of their particle.
  std::vector<LoadedCrack> loadedCracks(const std::vector<CrackEvaluation> &cracks) const;
  /// The platen's elastic displacement (down positive) under the given
  /// contact and bond forces, m (0 with elastic strain off).
  double platenElastic_m(const std::vector<ContactPoint> &contacts,
                         const std::vector<FragmentBondForces> &bonds) const;
  void fail(const CrackEvaluation &crack, double time_s, const char *kind);
  void record(const char *kind, long steps, const std::vector<CrackEvaluation> &cracks,
              double time_s);
  double gap_m() const {
    return world_->boundaryPosition_m(top_).y() - top_half_thickness_m_ - bottom_surface_y_m_;
  }
  void snapshot(const std::string &vtk_dir, const std::string &name, double time_s);
  /// Every def_.vtk_every_events failures (0: never).
  void periodicSnapshot(const std::string &vtk_dir, double time_s);

  const OedometerDef &def_;
  Rng rng_;
  std::unique_ptr<World> world_;
  std::unique_ptr<Relaxer> relaxer_;
  /// Deposition and compaction: the profile's relaxer, but Box2D's dynamics
  /// for a quasi-static profile (its soft-contact solve is for loaded states).
  std::unique_ptr<Relaxer> preparation_relaxer_;
  /// Loading to a stress: the reference criteria, since the loaded state starts every crack.
  std::unique_ptr<Relaxer> loading_relaxer_;
  std::unique_ptr<Relaxer> reference_relaxer_; ///< the defect probe's (bench), if asked for
  double platen_force_N_ = 0.0;    ///< contact force on the platen at the last equilibrium
  std::string relax_stop_ = "cap"; ///< how the last relaxation ended (RelaxReport::stop)
  double relax_residual_ = 0.0;    ///< the force imbalance it left (RelaxReport::residual)
  std::vector<ContactPoint> relaxed_forces_; ///< min-energy forces of the last relaxation, if any
  double platen_elastic_m_ = 0.0; ///< platen elastic displacement at the last evaluation, down +
  BondLoadSolver bond_loads_;
  OedometerResult result_;
  int top_ = -1;
  double top_half_thickness_m_ = 0.0;
  double bottom_surface_y_m_ = 0.0;
  double applied_force_N_ = 0.0; ///< total downward platen load, N per m
  double min_cell_radius_m_ = 0.0;
  double creep_time_step_s_ = 0.0;
  /// A scaled copy's unit-scale preparation: its steps and final platen stress.
  long copied_preparation_steps_ = 0;
  /// Ballistic placement: how much lower the column's top is than the random
  /// sequential placement's region would be (m); the deposition starts with
  /// the motion that fall would have given the particles and the platen.
  double platen_head_start_m_ = 0.0;
  double copied_preparation_end_stress_Pa_ = 0.0;
  /// sample.specimen_in of the same cell shape: the saved prepared state, not settled again.
  bool saved_at_rest_ = false;
  std::vector<double>
      drawn_half_length_m_; ///< per particle, per bond, as drawn (flattened offsets)
  std::vector<int> bond_offset_;
  int next_snapshot_events_ = 0;
  std::map<int, int> patterns_seen_;         ///< per particle: bit 1 chip, bit 2 split
  std::vector<ContactPoint> last_contacts_;  ///< of the last evaluation (bond-load model)
  std::vector<CrackEvaluation> last_cracks_; ///< of the last evaluation
  int bonds_broken_ = 0;
  PvdCollection pvd_; ///< the VTK snapshots so far
  int snapshots_written_ = 0;
  std::size_t failures_streamed_ = 0; ///< failure rows given to OedometerHooks::rows
  OedometerHooks hooks_;
  const char *stage_ = "preparing"; ///< of OedometerHooks::stage; not part of the state
  long stage_steps_ = 0;
  std::optional<WorldState> resumed_state_; ///< the checkpoint's, until the first boundary
  long work_since_rebuild_ = 0; ///< iterations and steps recorded since the world was made again
  bool rebuilt_once_ = false;   ///< the first boundary, after loading, rebuilds whatever the work
  /// The last boundary's state (with OedometerHooks::unstable only): its world
  /// and stateBytes of it, kept apart so a boundary only moves the world.
  std::optional<WorldState> boundary_world_;
  std::string boundary_rest_; ///< stateBytes after the world: rng, snapshots, fields
  Phase phase_ = Phase::instantaneous;
  double time_s_ = 0.0;                 ///< creep time
  HumiditySchedule humidity_;           ///< from def_.humidity
  int humidity_piece_ = 0;              ///< the schedule's piece at time_s_ (in the state)
  std::vector<CrackEvaluation> cracks_; ///< the cracks at the current equilibrium
};

} // namespace rc::detail
