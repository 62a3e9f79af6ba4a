// Oedometric creep test (paper Sect. 5): a confined specimen of clusters
// under constant vertical stress while virtual cracks grow, fail and split
// particles; creep time advances by event-driven jumps (paper Fig. 13).
//
// Fixed smooth lateral walls and bottom platen, a force-controlled (servo)
// top platen holding the stress. Every equilibrium is settled by Box2D (rigid
// fragments, rigid contacts); the contact forces that load the bonds come from
// the bond-load model at that geometry (min_energy by default).
//
// Event boundaries: after every settled equilibrium with failures (and after
// loading) the run streams its new rows, makes its Box2D world again from the
// world's plain state (World::rebuild) and may save or stop. Because the world
// is made again at every boundary whether or not a checkpoint is taken, a run
// resumed from the state of any boundary continues exactly as the run that
// was not stopped.
#pragma once

#include "bonds/bond_network.h"
#include "contact/world_contacts.h"
#include "crack/crack.h"
#include "creep/humidity.h"
#include "fracture/fragment_sizes.h"
#include "geometry/cluster.h"
#include "geometry/grading.h"
#include "relax/relaxation.h"

#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

namespace rc {

/// How a drawn specimen is brought to its prepared state (both without breakage).
enum class Preparation {
  /// "deposit": settle under boosted gravity at the preparation stress until
  /// at rest; the porosity is a result (about 0.27 for the default specimen).
  deposit,
  /// "target_porosity": the paper's (Sect. 5.2): compaction stopped where the
  /// porosity reaches target_porosity, the platen then held at that height
  /// while the particles come to rest; a deposit that comes to rest looser
  /// goes on under twice the platen stress, up to the creep stress.
  target_porosity
};
bool parsePreparation(std::string_view text, Preparation &out);
const char *toString(Preparation preparation);

/// Where drawn particles start, before the deposition (drawSpecimen).
enum class Placement {
  /// "ballistic": a geometric deposition of the bounding circles in random
  /// order, each dropped at a random x and rolled down over the ones below
  /// until it rests on two of them, a wall or the bottom: a column near its
  /// deposited height. The deposition starts with the motion the random
  /// sequential column's fall would have ended with: the particles at their
  /// terminal speed, the platen at its speed after that fall.
  ballistic,
  /// "random_sequential": random sequential placement, largest first, in a
  /// tall loose region (solid fraction 0.25) that Box2D deposits.
  random_sequential
};
bool parsePlacement(std::string_view text, Placement &out);
const char *toString(Placement placement);

/// Everything one oedometer run needs. Defaults: the paper's Table 1.
struct OedometerDef {
  double width_m = 0.2;     ///< specimen width (and wall spacing)
  double height_m = 0.2;    ///< target specimen height at the target porosity
  Grading grading;          ///< by mass; default: data/grading_5_40mm.csv
  std::string specimen_in;  ///< a saved prepared specimen to start from (empty: draw and deposit)
  std::string specimen_out; ///< where to save the prepared specimen (empty: nowhere)
  /// A scaled copy (the paper's Sect. 6): 0, the specimen is drawn and prepared
  /// at this def's lengths; > 0, it is drawn and prepared at every length /
  /// copy_scale (the same seed, the same specimen at every copy_scale) and then
  /// copied with every length times copy_scale: positions, cells, cracks, the
  /// box, and the numerical lengths (Box2D's unit, the platen's gap and side
  /// clearance, the solvers' carry travel). Typically sample.scale, 1 to 12.
  double copy_scale = 0.0;
  /// Multiplies the numerics' lengths in metres: copy_scale, or 1.
  double lengthScale() const { return copy_scale > 0.0 ? copy_scale : 1.0; }
  std::vector<std::string> shapes = {"a", "b", "c", "d"}; ///< equal shares by number
  CellShape cell_shape = CellShape::hexagon;
  double target_porosity = 0.33; ///< sets the solid area: (1 - n) W H
  Preparation preparation = Preparation::deposit;
  Placement placement = Placement::random_sequential; ///< the particles' start before deposition
  double density_kg_per_m3 = 2640.0;
  double gravity_m_per_s2 = 9.81;
  BondStiffness bond{7e8, 7e8};
  ContactStiffness contact{7e8, 7e8};
  double friction = 0.7;             ///< fragment-fragment, during the test
  double preparation_friction = 0.7; ///< while depositing; 0.7 packs the default to n = 0.27
  double wall_friction = 0.0;        ///< walls and platens
  BondLoadModel bond_load = BondLoadModel::soft; ///< soft needs the quasi_static profile
  bool fragment_compliance = false;              ///< min_energy: elastic fragments (costlier)
  /// Add the platen's elastic displacement (Clapeyron over the contact and
  /// bond springs) to axial_strain. It is reported as CreepRow::elastic_strain
  /// either way; off by default because on the small specimen it falls during
  /// creep by more than the rigid strain grows (docs/numerics.md), not yet understood.
  bool elastic_strain = false;
  CrackParams crack;                     ///< Table 1: K_c 0.5, K_0 0.15 MPa m^0.5, A 0.1, s 0.05
  double preparation_stress_Pa = 0.02e6; ///< platen stress while the specimen is packed
  double stress_Pa = 1.14e6;             ///< creep stress
  double end_time_s = 1e10;              ///< creep time to stop at
  /// Relative humidity in creep time and V0(RH); default RH = RH_ref: V0 as in crack.
  HumidityDef humidity;
  double local_breakage_max_fraction = 0.2;
  int max_events = 100000;
  int vtk_every_events = 0; ///< snapshot every this many failures (0: none between)
  std::string
      tables_dir; ///< per-snapshot fragments.csv, bonds.csv go to tables_dir/NAME/ (empty: none)
  SieveSize sieve_size =
      SieveSize::equivalent_diameter; ///< the sieve_size_m column of fragments.csv
  // Numerics.
  double step_ratio = 0.002;                   ///< a dt^2 / r_min at the creep stress
  double damping_per_step = 0.05;              ///< velocity lost per step, at the test stresses
  double preparation_damping_per_step = 0.002; ///< while depositing: light, or particles float down
  /// Equilibrium criteria and strategy (profile); scene fields set by the run.
  RelaxDef relax = [] {
    RelaxDef soft_contacts;
    soft_contacts.profile = RelaxProfile::quasi_static;
    return soft_contacts;
  }();
  /// Bench: after every failure's relaxation, settle on with the reference
  /// criteria and record what still changes (OedometerResult::defects).
  bool probe_defect = false;
  /// The Box2D world is made again from its plain state (and a checkpoint
  /// can be written) at the first event boundary after this many relaxation
  /// iterations and Box2D steps since the last time; 0: at every boundary.
  long rebuild_after_iterations = 2000;
  int velocity_iterations = 20;
  int position_iterations = 8;
};

/// One row of creep.csv.
struct CreepRow {
  double time_s = 0.0;
  long steps = 0;            ///< numerical steps of the re-equilibration
  double axial_strain = 0.0; ///< rigid_strain, + elastic_strain with OedometerDef::elastic_strain
  double porosity = 0.0;     ///< of the rigid geometry
  std::string kind;          ///< "loading", "critical", "subcritical", "humidity", "end"
  int bonds_broken = 0;
  int fragments = 0;
  int clusters_broken = 0;
  int subcritical_cracks = 0;
  int critical_cracks = 0;
  double platen_stress_Pa = 0.0; ///< carried by the contacts at this equilibrium
  double max_overlap_m = 0.0;    ///< largest contact overlap at this equilibrium
  double rigid_strain = 0.0;     ///< platen travel of the rigid bodies / initial height
  /// Elastic platen displacement since the prepared state / initial height
  /// (contact and bond springs); about 3e-2 at 1.14 MPa on the small specimen.
  double elastic_strain = 0.0;
  /// How the relaxation before this row ended (RelaxReport::stop: balanced,
  /// strain, cap, skipped; "" for the end and humidity rows, which follow
  /// none) and the force imbalance it left (RelaxReport::residual).
  std::string relax_stop;
  double relax_residual = 0.0;
  /// RH at this row's creep time, fraction (a "humidity" row: after the change).
  double relative_humidity = 1.0;
};

/// One row of events.csv: one failed crack.
struct FailureRow {
  double time_s = 0.0;
  int particle = 0;
  int bond = 0;
  Vec2 bond_point_m; ///< world frame, at failure
  StressIntensity k;
  double kink_angle_rad = 0.0;
  double ke_over_kc = 0.0;
  double drawn_half_length_m = 0.0;
  double half_length_m = 0.0; ///< at failure
  std::string kind;           ///< "critical" or "subcritical"
  std::string pattern;        ///< "local" (vertex chip) or "global" (split)
  int pieces = 0;
};

/// How the failures' relaxations went (default profile: most need no settle).
struct RelaxCounts {
  int events = 0;  ///< relaxations after failures
  int skipped = 0; ///< admissible as split: no step
  int local = 0;   ///< neighbourhood settles only
  int global = 0;  ///< whole specimen (reference profile, or a neighbourhood that kept growing)
  int rounds = 0;  ///< neighbourhood settles in all
  int region_fragments_max = 0; ///< of the neighbourhood-only relaxations
  long region_fragments_sum = 0;
};

/// One row of the equilibrium-defect probe: a failure's relaxation, continued
/// with the reference settle.
struct DefectRow {
  int event = 0; ///< failures so far
  bool skipped = false, global = false;
  int rounds = 0;
  long steps = 0, reference_steps = 0;
  double event_strain = 0.0;     ///< platen strain of the relaxation itself
  double reference_strain = 0.0; ///< what the reference settle added
  double top_ke_change_median = 0.0, top_ke_change_max = 0.0; ///< top 1 % cracks, relative
  double next_life_change_decades =
      0.0; ///< log10 of the next failure's remaining life, after / before
};

struct OedometerResult {
  int particles = 0;
  int cells = 0;
  double solid_area_m2 = 0.0;
  double preparation_porosity = 0.0;
  long preparation_steps = 0;                ///< Box2D steps of the preparation
  double preparation_time_s = 0.0;           ///< wall time of the preparation
  double preparation_end_stress_Pa = 0.0;    ///< platen stress when compaction ended
  double initial_height_m = 0.0;             ///< gap after preparation: strain reference
  double instantaneous_strain = 0.0;         ///< rigid + elastic, after the loading cascade
  double instantaneous_elastic_strain = 0.0; ///< its elastic part
  double final_strain = 0.0;
  double end_time_s = 0.0;
  std::string stop_reason;
  bool interrupted = false; ///< stopped at a boundary by OedometerHooks::boundary
  int warnings_step_cap = 0;
  RelaxCounts relax_counts;
  double time_settling_s = 0.0, time_contacts_s = 0.0, time_bonds_s = 0.0, time_cracks_s = 0.0;
  double time_rebuild_s = 0.0;  ///< making the world again at event boundaries
  int rebuilds = 0;             ///< how many times (numerics.rebuild_after_iterations)
  double time_relaxing_s = 0.0; ///< of time_settling_s, the relaxations after failures
  std::vector<CreepRow> creep;
  std::vector<FailureRow> failures;
  std::vector<DefectRow> defects;                 ///< with OedometerDef::probe_defect
  std::vector<FragmentRecord> fragments_prepared; ///< after preparation
  std::vector<FragmentRecord> fragments_final;    ///< at the end
};

/// Progress of a long run: creep time, events so far, and a line of text.
using ProgressFn = std::function<void(const OedometerResult &)>;

/// What a streaming, resumable run tells its caller as it goes.
struct OedometerHooks {
  ProgressFn progress;
  /// Before the first equilibrium row: the stage ("preparing", "loading"),
  /// the Box2D steps of that stage so far and the platen gap, m; called at the
  /// stage's start and every few hundred steps (not at all by a quasi-static solve).
  std::function<void(const char *stage, long steps, double gap_m)> stage;
  /// At every equilibrium: the failures since the last one, then its creep row.
  std::function<void(const std::vector<FailureRow> &failures, const CreepRow &row)> rows;
  /// At every event boundary, after rows: `state` returns the run's whole
  /// state there (for resumeOedometer). Returning true stops the run there
  /// (OedometerResult::interrupted).
  std::function<bool(const std::function<std::string()> &state)> boundary;
  /// When a relaxation goes numerically unstable (UnstableError) after the
  /// first boundary: the state of the last boundary, as `boundary` gives it,
  /// and what went wrong. The run then throws the error on.
  std::function<void(const std::string &last_good_state, const std::string &reason)> unstable;
};

/// Runs one specimen. vtk_dir, if not empty, receives VTK snapshots and their
/// collection run.pvd; def.tables_dir the snapshots' tables.
OedometerResult runOedometer(const OedometerDef &def, std::uint64_t seed,
                             const std::string &vtk_dir = "", const ProgressFn &progress = {});
OedometerResult runOedometer(const OedometerDef &def, std::uint64_t seed,
                             const std::string &vtk_dir, const OedometerHooks &hooks);
/// Continues a run from the state an OedometerHooks::boundary gave, with the
/// same definition: the rows, files and result are those of the run that was
/// not stopped, from that boundary on (the result holds every row). `source`
/// names the state in errors. Throws std::runtime_error for a state that
/// does not read back.
OedometerResult resumeOedometer(const OedometerDef &def, const std::string &state,
                                const std::string &source, const std::string &vtk_dir,
                                const OedometerHooks &hooks);

/// Builds and prepares the specimen as runOedometer does and writes what its
/// preparation writes (the "initial" and "prepared" snapshots into vtk_dir,
/// their vtk/run.pvd, def.tables_dir, def.specimen_out), nothing more: what a
/// resume makes again when it finds them deleted (the same seed, the same files).
void prepareOedometer(const OedometerDef &def, std::uint64_t seed, const std::string &vtk_dir);

/// Bond loads of a prepared specimen at one stress under one bond-load model
/// (no breakage): the figures that compare the models (DESIGN.md, issue 3).
struct BondLoadProbe {
  double stress_Pa = 0.0;
  std::string model; ///< bond-load model; "min_energy_cold": started from zero forces
  int particles = 0;
  int contacts = 0;
  double max_tension_Pa = 0.0; ///< largest bond normal stress (tension > 0)
  double p99_tension_Pa = 0.0; ///< its 99th percentile over all bonds
  double self_equilibrated_share = 0.0;
  double dormant = 0.0, subcritical = 0.0, critical = 0.0; ///< fractions of the cracks
  double solve_ms = 0.0;                    ///< contact forces of the model, wall time
  std::vector<double> equivalent_Pa_sqrt_m; ///< K_e per crack, the same order for every model
};

/// Prepares one specimen, loads it to each stress in turn and measures every
/// model at that geometry.
std::vector<BondLoadProbe> probeBondLoads(const OedometerDef &def, std::uint64_t seed,
                                          const std::vector<double> &stresses_Pa,
                                          const std::vector<BondLoadModel> &models,
                                          bool cold_start);

/// Bench: how the loaded state goes on changing under further dynamic steps
/// (is an equilibrium that passed the criteria one, or does Box2D drift?).
struct DriftRow {
  long steps = 0;                    ///< steps after the loading equilibrium
  double top_ke_change_median = 0.0; ///< top 1 % cracks of the loaded state, relative
  double top_ke_change_max = 0.0;
  double strain_change = 0.0; ///< platen strain since the loaded state
};
/// Prepares and loads to def.stress_Pa, then steps to each cumulative count.
std::vector<DriftRow> probeDrift(const OedometerDef &def, std::uint64_t seed,
                                 const std::vector<long> &step_counts);

} // namespace rc
