// The oedometer_creep scenario kind's parameters: their specs with the paper's
// Table 1 as defaults, the values derived from crack.parameter_set, and the
// OedometerDef that resolved parameters describe.
#include "scenarios/oedometer_params.h"

#include "scenarios/common_params.h"
#include "scenarios/oedometer_scenario.h"
#include "scenarios/specimen.h"

#include <fmt/format.h>

#include <algorithm>
#include <sstream>

namespace rc {

namespace {

// What welded cells cost in a specimen (docs/bond_models.md,
// `./build/rockcreep_bench weld_oedometer`).
constexpr char kWeldOedometerRefusal[] =
    "key 'bond_model' = weld: oedometer_creep supports only \"elastic\" (welded cells need "
    "Box2D's stepping, and on oedometer_small, 4,626 cells and 11,181 welds, a welded step "
    "costs 17 times a compound one, 21 ms against 1.25 ms, loading to 1.14 MPa took 191 s "
    "against 18 s, and a run with its 63-77 failures would take about 17-41 minutes against "
    "about 10 s: ./build/rockcreep_bench weld_oedometer, docs/bond_models.md); the weld model "
    "runs in single_particle_crush";

OedometerDef tableOneDefaults() {
  OedometerDef d;
  d.crack.max_length_ratio_A = 0.1;
  d.crack.length_ratio_sd_s = 0.05;
  d.crack.toughness_Pa_sqrt_m = 0.5e6;  // Table 1 (the text says 1.0 for limestone)
  d.crack.threshold_Pa_sqrt_m = 0.15e6; // Table 1 (text: 0.3 K_c)
  d.crack.charles_velocity_m_per_s = 0.1;
  d.crack.charles_exponent_n = 25.0;
  return d;
}

// A relative humidity key: a fraction; the hint catches 0-100 % given instead.
ParamSpec humidityParam(std::string key, std::string doc, double value) {
  ParamSpec spec =
      numberParam(std::move(key), "fraction (0.001 to 1, not %)", std::move(doc), value, 1e-3, 1.0);
  spec.hint = "relative humidity is a fraction: 50 % is 0.5";
  return spec;
}

std::vector<std::string> splitList(const std::string &text) {
  std::vector<std::string> items;
  std::stringstream stream(text);
  for (std::string item; std::getline(stream, item, ',');)
    if (!item.empty()) items.push_back(item);
  return items;
}

} // namespace

namespace detail {

std::vector<ParamSpec> oedometerParams() {
  const OedometerDef d = tableOneDefaults();
  std::vector<ParamSpec> specs = {
      bondModelParamSpec(),
      numberParam("sample.width_m", "m", "specimen width", d.width_m, 1e-3, 100.0),
      numberParam("sample.height_m", "m", "specimen height at the target porosity", d.height_m,
                  1e-3, 100.0),
      numberParam(
          "sample.scale", "",
          "scale of the specimen and of every particle: multiplies sample.width_m, "
          "sample.height_m and the grading's sizes (crack.A and crack.s are ratios, so "
          "crack lengths scale with the particles; the paper's Sect. 6). 0.5 to 20: Box2D's "
          "length unit is a fixed 1 mm, so smaller cells fall below its tolerances (0.001 "
          "aborts inside Box2D) and larger specimens beyond a float's resolution "
          "(docs/bad_input.md)",
          1.0, 0.5, 20.0),
      choiceParam("sample.grading_csv",
                  "grading (size_m, percent_passing), relative to the scenario file",
                  "../data/grading_5_40mm.csv", {}),
      choiceParam("sample.shapes", "comma-separated cluster shapes, equal shares by number",
                  "a,b,c,d", {}),
      choiceParam("sample.cell_shape", "cell shape", toString(d.cell_shape), {"hexagon", "disk"}),
      choiceParam(
          "sample.specimen_in",
          "a prepared specimen (specimen.json of an earlier run) to start from, relative to the "
          "scenario file; empty: draw and deposit a new one",
          "", {}),
      flagParam("sample.scaled_copy",
                "prepare the specimen at sample.scale = 1 and copy it with every length times "
                "sample.scale (positions, cells, cracks, the box, Box2D's unit): every scale of "
                "one seed is the same specimen, as the paper scales its sample 1 (Sect. 6); "
                "false: draw and deposit at sample.scale",
                false),
      integerParam("sample.max_cells",
                   "refuse a grading that would make more cells than this in the specimen "
                   "(memory, time; the default specimen has about 17,000)",
                   1000000, 1, 1e9),
      numberParam("sample.porosity", "", "target porosity: sets the solid area (1 - n) W H",
                  d.target_porosity, 0.01, 0.9),
      numberParam("sample.density_kg_per_m3", "kg/m^3", "solid density (specific gravity 2.64)",
                  d.density_kg_per_m3, 1.0, 1e5),
      numberParam("sample.gravity_m_per_s2", "m/s^2", "gravity", d.gravity_m_per_s2, 0.0, 1e3),
      numberParam("sample.preparation_stress_Pa", "Pa", "platen stress during preparation",
                  d.preparation_stress_Pa, 1.0, 1e9),
      numberParam("sample.preparation_friction", "", "fragment friction during deposition",
                  d.preparation_friction, 0.0, 10.0),
      choiceParam("sample.preparation",
                  "deposit: settle at sample.preparation_stress_Pa, the porosity is a result; "
                  "target_porosity: compaction stopped at sample.porosity and the platen held "
                  "there (the paper's Sect. 5.2), the stress doubled up to test.stress_Pa while "
                  "the packing rests looser",
                  toString(d.preparation), {"deposit", "target_porosity"}),
      choiceParam(
          "sample.placement",
          "where the drawn particles start before the deposition: random_sequential, placed "
          "at random without overlap, largest first, in a region four times the solid "
          "area (a tall loose column that Box2D deposits); ballistic, their bounding "
          "circles dropped one by one in random order at a random x and rolled down onto "
          "the ones below (a column near its deposited height), the deposition started "
          "with the particles at their terminal speed and the platen at the speed of its "
          "fall from the random sequential region's top: cheaper from 300 mm up, the same "
          "porosity, not the same loading strain on the small specimen (docs/numerics.md)",
          toString(d.placement), {"ballistic", "random_sequential"}),
      numberParam("contact.friction", "", "fragment-fragment friction coefficient", d.friction, 0.0,
                  10.0),
      numberParam("contact.wall_friction", "", "wall and platen friction coefficient",
                  d.wall_friction, 0.0, 10.0),
      numberParam("test.stress_Pa", "Pa", "vertical creep stress", d.stress_Pa, 1.0, 1e9),
      numberParam("test.end_time_s", "s", "creep time to stop at", d.end_time_s, 1e-9, 1e20),
      integerParam("test.max_events", "cap on failed cracks", d.max_events, 1, 1e9),
      humidityParam("water.relative_humidity",
                    "relative humidity RH from creep time 0 (and throughout without a schedule); "
                    "V0 = crack.V0_m_per_s at water.reference_relative_humidity (docs/water.md)",
                    d.humidity.initial_relative_humidity),
      humidityParam("water.reference_relative_humidity",
                    "RH_ref: the humidity at which crack.V0_m_per_s holds",
                    d.humidity.reference_relative_humidity),
      choiceParam("water.law",
                  "V0(RH): linear, V0 = V0_ref RH / RH_ref (Freiman, the paper's Sect. 2.2); "
                  "power, V0 = V0_ref (RH / RH_ref)^m (Wiederhorn's reaction-rate form; through "
                  "Kelvin's law an exponential in the total suction)",
                  toString(d.humidity.law), {"linear", "power"}),
      numberParam("water.exponent_m", "", "m of the power law (1: the linear law)",
                  d.humidity.exponent_m, 0.01, 10.0),
      listParam("water.schedule_time_s", "s",
                "creep times at which the humidity changes, increasing, each change over "
                "before the next and before test.end_time_s (empty: constant RH)",
                {}, 1e-9, 1e20),
      [] {
        ParamSpec spec =
            listParam("water.schedule_relative_humidity", "fraction (0.001 to 1, not %)",
                      "RH after each change of water.schedule_time_s", {}, 1e-3, 1.0);
        spec.hint = "relative humidity is a fraction: 50 % is 0.5";
        return spec;
      }(),
      listParam("water.schedule_ramp_s", "s",
                "duration of each change, RH linear in creep time over it (0: a step; empty: "
                "every change a step)",
                {}, 0.0, 1e20),
      flagParam("test.elastic_strain",
                "add the platen's elastic displacement (Clapeyron: contact and bond springs; "
                "always in the elastic_strain column) to axial_strain; false: rigid "
                "rearrangement only (default: it falls during creep, docs/numerics.md)",
                d.elastic_strain),
      numberParam("test.local_breakage_max_fraction", "",
                  "chip (local breakage) if the smallest piece holds at most this share of cells",
                  d.local_breakage_max_fraction, 0.0, 0.5),
      flagParam("output.vtk", "write VTK snapshots (initial, prepared, loaded, final)", true),
      flagParam("output.save_specimen", "write the prepared specimen as specimen.json", true),
      integerParam("output.vtk_every_events", "also a snapshot every this many failures (0: none)",
                   0, 0, 1e9),
      flagParam("output.tables", "write fragments.csv and bonds.csv of every snapshot", true),
      choiceParam("output.sieve_size",
                  "2D sieve size of a fragment: equivalent_diameter sqrt(4 A / pi) or min_feret "
                  "(narrowest caliper width)",
                  "equivalent_diameter", {"equivalent_diameter", "min_feret"}),
      numberParam("analysis.lambda_window_start_s", "s",
                  "start of the fixed window of lambda_t_fitted_window and "
                  "lambda_t_window_secant (creep time)",
                  1.0, 1e-9, 1e20),
      numberParam("analysis.lambda_window_end_s", "s",
                  "end of that window (cut to the run's end if creep could go on after it)", 1e10,
                  1e-9, 1e20),
      numberParam("analysis.collapse_window_ratio", "",
                  "wetting: the collapse strain is the strain gained from the wetting time t_w "
                  "to t_w (1 + this ratio) (summary.json water.wetting)",
                  1.0, 1e-6, 1e6),
      choiceParam(
          "crack.parameter_set",
          "table1: K_c, K_0 from crack.* (Table 1: 0.5, 0.15 MPa m^0.5); text: the paper's text, "
          "K_c = 1.0, K_0 = 0.3 K_c MPa m^0.5 (overrides crack.toughness/threshold)",
          "table1", {"table1", "text"}),
      numberParam("numerics.step_ratio", "", "a dt^2 / r_min at the creep stress", d.step_ratio,
                  1e-8, 0.1),
      numberParam("numerics.preparation_damping_per_step", "",
                  "velocity lost per step while depositing", d.preparation_damping_per_step, 0.0,
                  0.9),
      numberParam("numerics.damping_per_step", "", "velocity lost per step", d.damping_per_step,
                  0.0, 0.9),
      choiceParam(
          "numerics.profile",
          "default (= quasi_static): soft contacts (kn, ks) brought to static "
          "equilibrium by minimisation (FIRE) after loading and after every failure, "
          "Box2D for deposition and loading; reference: the same with quasi_static_tolerance "
          "/ 10 and a collision pass every iteration; box2d: Box2D's rigid contacts, "
          "the whole specimen settled after every failure (the paper's strain "
          "criterion and the platen force); box2d_reference: box2d with tolerances / "
          "10, the platen force averaged, bodies at rest, step cap x 5; fast: box2d "
          "with the strain criterion alone, tested every check_every / 2 steps; "
          "admissible: box2d without a settle where the min-energy solve balances "
          "every load-bearing body (docs/numerics.md); paper: the paper's "
          "procedure on the same soft contacts, explicit damped dynamics with real masses and "
          "a servo platen stopped by the strain test (numerics.strain_tolerance, "
          "numerics.paper.*), loading as the default",
          "default",
          {"default", "reference", "quasi_static", "box2d", "box2d_reference", "fast", "admissible",
           "paper"}),
      numberParam("numerics.paper.local_damping", "",
                  "paper profile: Cundall's local damping alpha (force -alpha |F| against the "
                  "velocity, per degree of freedom; PFC's default 0.7)",
                  d.relax.dynamics.local_damping, 0.0, 1.0),
      numberParam("numerics.paper.time_step_s", "s",
                  "paper profile: time step (0: numerics.paper.time_step_safety x the critical "
                  "step of the stiffest body; the paper's PFC2D run used 1e-7 s)",
                  d.relax.dynamics.time_step_s, 0.0, 1.0),
      numberParam("numerics.paper.time_step_safety", "",
                  "paper profile: share of the critical time step taken",
                  d.relax.dynamics.time_step_safety, 1e-3, 1.0),
      integerParam("numerics.paper.check_cycles",
                   "paper profile: cycles between two strain tests (the strain increment of the "
                   "interval over the strain accumulated before it)",
                   d.relax.dynamics.check_cycles, 1, 1e8),
      integerParam("numerics.paper.max_cycles", "paper profile: cycle cap per relaxation",
                   d.relax.dynamics.max_cycles, 1, 1e10),
      numberParam("numerics.paper.servo_gain", "",
                  "paper profile: share of the platen's force error its servo removes per cycle "
                  "through the stiffness of its contacts (PFC's servo)",
                  d.relax.dynamics.servo_gain, 1e-6, 1.0),
      numberParam("numerics.paper.servo_max_velocity_m_per_s", "m/s",
                  "paper profile: the servo's velocity limit",
                  d.relax.dynamics.servo_max_velocity_m_per_s, 1e-9, 1e3),
      flagParam("numerics.paper.keep_velocities",
                "paper profile: a relaxation starts with the velocities the last one ended with "
                "(PFC's cycles go on); false: from rest",
                d.relax.dynamics.keep_velocities),
      numberParam("numerics.quasi_static_tolerance", "",
                  "quasi_static profile: a load-bearing body is balanced when its net force is "
                  "below this share of what it carries (at least stress x its diameter)",
                  d.relax.quasi_static_tolerance, 1e-9, 1.0),
      flagParam("numerics.quasi_static_local",
                "quasi_static profile: after a failure move only the bodies out of balance "
                "and those their motion unbalances, confirmed over every contact (loading "
                "and the reference stay global)",
                d.relax.quasi_static_local),
      choiceParam("numerics.quasi_static_solver",
                  "quasi_static profile: the minimiser; fire (FIRE 2.0, collision pass every "
                  "quasi_static_collide_every iterations) or newton (damped Newton on the contact "
                  "springs' sparse stiffness, a collision pass every iteration; experimental: "
                  "measured to converge on single clusters, not yet on a packing, "
                  "docs/numerics.md \"Large specimens\"); the reference is always fire",
                  "fire", {"fire", "newton"}),
      flagParam("numerics.quasi_static_affine",
                "quasi_static profile, fire: every balance check also moves every body by the "
                "platen's uniform strain increment, distributed with height (docs/numerics.md "
                "\"Large specimens\")",
                d.relax.quasi_static_affine),
      integerParam("numerics.quasi_static_collide_every",
                   "quasi_static profile: minimisation iterations per Box2D collision pass; in "
                   "between the contact points move with the bodies (1: collide every "
                   "iteration, as the reference does)",
                   d.relax.quasi_static_collide_every, 1, 1000),
      integerParam("numerics.quasi_static_keep_dropped_after",
                   "quasi_static profile, fire: iterations of one minimisation after which a "
                   "contact point that Box2D's manifold drops while it still overlaps is kept, "
                   "carried with its bodies, until it opens or Box2D gives it back (0: from the "
                   "start; docs/numerics.md \"The long relaxations\")",
                   d.relax.quasi_static_keep_dropped_after, 0, 1000000000),
      numberParam("numerics.quasi_static_recollide_travel_m", "m",
                  "quasi_static profile, fire: a collision pass recomputes the manifolds of a "
                  "body's contacts once it has travelled this far since they were last "
                  "recomputed; the others are read at the bodies' present poses, as between "
                  "passes, and a balance is confirmed over every contact (0: every manifold at "
                  "every pass; docs/numerics.md \"Collision passes\")",
                  d.relax.quasi_static_recollide_travel_m, 0.0, 1e-5),
      integerParam("numerics.quasi_static_max_iterations",
                   "quasi_static profile: iteration cap of one minimisation (a relaxation that "
                   "reaches it is counted in summary.json equilibria_at_step_cap and warned); "
                   "the reference has 5 times it. The 400 mm specimen's loading reached 20000 "
                   "(docs/numerics.md \"Cost against size\")",
                   d.relax.quasi_static_max_iterations, 1, 1000000000),
      numberParam("numerics.quasi_static_carry_travel_m", "m",
                  "quasi_static profile, fire: a collision pass once any body may have moved "
                  "this far since the last one (Box2D's manifolds reach 20 um beyond the "
                  "surfaces at sample.scale 1, so two bodies closing by twice this are seen)",
                  d.relax.quasi_static_carry_travel_m, 1e-9, 1e-5),
      numberParam("numerics.strain_tolerance", "",
                  "equilibrium (Box2D and paper profiles): strain increment of a check interval "
                  "/ accumulated strain (the paper's 1e-3)",
                  d.relax.strain_tolerance, 1e-9, 1.0),
      numberParam("numerics.force_tolerance", "", "equilibrium: platen force imbalance / applied",
                  d.relax.force_tolerance, 1e-9, 1.0),
      flagParam("numerics.average_platen_force",
                "equilibrium: test the platen force averaged over a check interval, not the "
                "last step's (the reference profile always does)",
                d.relax.average_platen_force),
      numberParam("numerics.motion_tolerance", "",
                  "equilibrium: largest motion of a load-bearing body over a check interval / "
                  "smallest cell radius (0: not checked)",
                  d.relax.motion_tolerance, 0.0, 1e3),
      integerParam("numerics.check_every", "steps between equilibrium checks", d.relax.check_every,
                   1, 1e6),
      integerParam("numerics.max_settle_steps", "step cap per equilibrium (warned)",
                   d.relax.max_settle_steps, 10, 1e9),
      integerParam("numerics.rebuild_after_iterations",
                   "the Box2D world is made again from its plain state, and a checkpoint or a "
                   "stop can happen, at the first event boundary after this many relaxation "
                   "iterations and Box2D steps since the last (0: at every boundary); results "
                   "depend on it, not on when checkpoints are written or a run is stopped",
                   d.rebuild_after_iterations, 0, 1e9),
      flagParam("numerics.defect_probe",
                "bench: after every failure's relaxation settle on with the reference criteria "
                "and write what still changes to defect.csv (changes the run)",
                false),
      numberParam("numerics.imbalance_tolerance", "",
                  "a body is balanced if the min-energy imbalance is below this times stress x "
                  "its particle diameter",
                  d.relax.imbalance_tolerance, 1e-12, 1.0),
      numberParam("numerics.max_overlap_ratio", "",
                  "a relaxation is refused as unstable where a contact overlaps by more than "
                  "this share of its smaller cell's radius (soft contacts at kn = 3.5e8 N/m "
                  "reach 0.75 at 1.94 MPa on the 200 mm specimen)",
                  d.relax.max_overlap_ratio, 0.01, 2.0),
      numberParam("numerics.neighbourhood_diameters", "",
                  "admissible profile: fragments within this many particle diameters of an "
                  "unbalanced body relax with it",
                  d.relax.neighbourhood_diameters, 0.0, 1e3),
      integerParam(
          "numerics.neighbourhood_rounds",
          "admissible profile: neighbourhood settles (others held) before a whole-specimen "
          "one; 0: none",
          d.relax.max_rounds, 0, 100),
      integerParam("checkpoint.every_failures",
                   "write checkpoint.bin at the first rebuild boundary (see "
                   "numerics.rebuild_after_iterations) after this many failures since the last "
                   "(0: not by count); results do not depend on it",
                   100, 0, 1e9),
      numberParam("checkpoint.every_minutes", "min",
                  "and at the first boundary this many minutes of wall time after the last (0: "
                  "not by time)",
                  5.0, 0.0, 1e6),
      integerParam("numerics.velocity_iterations", "Box2D velocity iterations",
                   d.velocity_iterations, 1, 10000),
      integerParam("numerics.position_iterations", "Box2D position iterations",
                   d.position_iterations, 1, 10000),
  };
  for (const auto &block : {crackParamSpecs(d.crack),
                            stiffnessParamSpecs(d.bond, d.contact, "auto", d.fragment_compliance)})
    specs.insert(specs.end(), block.begin(), block.end());
  return specs;
}

// crack.parameter_set = "text": the paper's text (Sect. 5.2) for limestone,
// K_c = 1.0 MPa m^0.5 and K_0 = 0.3 K_c (Atkinson and Meredith), instead of Table 1.
void deriveOedometerParams(ParamSet &params) {
  if (params.text("crack.parameter_set") != "text") return;
  params.set("crack.toughness_Pa_sqrt_m", 1.0e6, "crack.parameter_set");
  params.set("crack.threshold_Pa_sqrt_m", 0.3e6, "crack.parameter_set");
}

} // namespace detail

namespace {

// The water.* keys, with the checks between them (ranges are the specs').
HumidityDef humidityDefFrom(const ParamSet &p, const std::string &scenario_file,
                            double end_time_s) {
  HumidityDef h;
  parseHumidityLaw(p.text("water.law"), h.law);
  h.exponent_m = p.number("water.exponent_m");
  h.reference_relative_humidity = p.number("water.reference_relative_humidity");
  h.initial_relative_humidity = p.number("water.relative_humidity");
  // Cross-key errors name where the key was set (a default: the scenario file).
  auto where = [&](const std::string &key) {
    const std::string origin = p.origin(key);
    return origin.empty() ? scenario_file : origin;
  };
  const std::vector<double> &times = p.list("water.schedule_time_s"),
                            &humidities = p.list("water.schedule_relative_humidity"),
                            &ramps = p.list("water.schedule_ramp_s");
  if (humidities.size() != times.size())
    throw ScenarioError(
        fmt::format("{}: key 'water.schedule_relative_humidity' has {} values for {} times of "
                    "'water.schedule_time_s' (one RH, a fraction, per change)",
                    where("water.schedule_relative_humidity"), humidities.size(), times.size()));
  if (!ramps.empty() && ramps.size() != times.size())
    throw ScenarioError(fmt::format("{}: key 'water.schedule_ramp_s' has {} values for {} times "
                                    "of 'water.schedule_time_s' (one duration in s per change, "
                                    "or none: every change a step)",
                                    where("water.schedule_ramp_s"), ramps.size(), times.size()));
  double previous_end_s = 0.0;
  for (std::size_t i = 0; i < times.size(); ++i) {
    const HumidityChange change{times[i], ramps.empty() ? 0.0 : ramps[i], humidities[i]};
    if (i > 0 && !(change.start_s > times[i - 1] && change.start_s >= previous_end_s))
      throw ScenarioError(fmt::format(
          "{}: key 'water.schedule_time_s': the change at {:g} s starts before the one before "
          "it is over ({:g} s): the schedule is not in time order (creep times in s, "
          "increasing, each after the previous change's end)",
          where("water.schedule_time_s"), change.start_s, previous_end_s));
    if (!(change.start_s + change.ramp_s < end_time_s))
      throw ScenarioError(fmt::format(
          "{}: key 'water.schedule_time_s': the change at {:g} s{} ends at or after "
          "test.end_time_s = {:g} s (creep times in s, before the end time)",
          where("water.schedule_time_s"), change.start_s,
          change.ramp_s > 0.0 ? fmt::format(" (ramp {:g} s)", change.ramp_s) : "", end_time_s));
    previous_end_s = change.start_s + change.ramp_s;
    h.changes.push_back(change);
  }
  return h;
}

} // namespace

OedometerDef oedometerDef(const ParamSet &p, const std::string &scenario_file) {
  if (p.text("bond_model") == "weld") throw ScenarioError(kWeldOedometerRefusal);
  OedometerDef d = tableOneDefaults();
  const double scale = p.number("sample.scale");
  d.width_m = scale * p.number("sample.width_m");
  d.height_m = scale * p.number("sample.height_m");
  const std::string grading_file = resolveScenarioPath(scenario_file, p.text("sample.grading_csv"));
  d.grading = readGradingCsv(grading_file);
  for (double &size : d.grading.size_m) size *= scale;
  if (!p.text("sample.specimen_in").empty())
    d.specimen_in = resolveScenarioPath(scenario_file, p.text("sample.specimen_in"));
  if (p.flag("sample.scaled_copy")) {
    if (!d.specimen_in.empty())
      throw ScenarioError(fmt::format(
          "{}: keys 'sample.scaled_copy' and 'sample.specimen_in' exclude each other (a saved "
          "specimen is used at its own size; expected one of them)",
          p.origins({"sample.scaled_copy", "sample.specimen_in"})));
    d.copy_scale = scale;
  }
  d.shapes = splitList(p.text("sample.shapes"));
  for (const std::string &shape : d.shapes)
    if (std::find(clusterShapeNames().begin(), clusterShapeNames().end(), shape) ==
        clusterShapeNames().end())
      throw ScenarioError(fmt::format("{}: key 'sample.shapes': unknown shape '{}'",
                                      p.origins({"sample.shapes"}), shape));
  if (d.shapes.empty())
    throw ScenarioError(
        fmt::format("{}: key 'sample.shapes' names no shape", p.origins({"sample.shapes"})));
  parseCellShape(p.text("sample.cell_shape"), d.cell_shape);
  d.target_porosity = p.number("sample.porosity");
  d.density_kg_per_m3 = p.number("sample.density_kg_per_m3");
  d.gravity_m_per_s2 = p.number("sample.gravity_m_per_s2");
  d.preparation_stress_Pa = p.number("sample.preparation_stress_Pa");
  d.preparation_friction = p.number("sample.preparation_friction");
  parsePreparation(p.text("sample.preparation"), d.preparation);
  parsePlacement(p.text("sample.placement"), d.placement);
  d.friction = p.number("contact.friction");
  d.wall_friction = p.number("contact.wall_friction");
  d.bond = bondStiffnessFrom(p);
  d.contact = contactStiffnessFrom(p);
  d.fragment_compliance = p.flag("contact.fragment_compliance");
  d.elastic_strain = p.flag("test.elastic_strain");
  d.crack = crackParamsFrom(p);
  d.vtk_every_events = int(p.integer("output.vtk_every_events"));
  parseSieveSize(p.text("output.sieve_size"), d.sieve_size);
  d.stress_Pa = p.number("test.stress_Pa");
  d.end_time_s = p.number("test.end_time_s");
  d.humidity = humidityDefFrom(p, scenario_file, d.end_time_s);
  d.max_events = int(p.integer("test.max_events"));
  d.local_breakage_max_fraction = p.number("test.local_breakage_max_fraction");
  d.step_ratio = p.number("numerics.step_ratio");
  d.damping_per_step = p.number("numerics.damping_per_step");
  d.preparation_damping_per_step = p.number("numerics.preparation_damping_per_step");
  RelaxDef &relax = d.relax;
  const bool reference = p.text("numerics.profile") == "reference";
  parseRelaxProfile(reference ? "default" : p.text("numerics.profile"), relax.profile);
  d.bond_load = bondLoadFrom(p, hasSoftContacts(relax.profile));
  relax.strain_tolerance = p.number("numerics.strain_tolerance");
  relax.force_tolerance = p.number("numerics.force_tolerance");
  relax.motion_tolerance = p.number("numerics.motion_tolerance");
  relax.average_platen_force = p.flag("numerics.average_platen_force");
  relax.check_every = int(p.integer("numerics.check_every"));
  relax.max_settle_steps = int(p.integer("numerics.max_settle_steps"));
  relax.imbalance_tolerance = p.number("numerics.imbalance_tolerance");
  relax.max_overlap_ratio = p.number("numerics.max_overlap_ratio");
  relax.quasi_static_tolerance = p.number("numerics.quasi_static_tolerance");
  relax.quasi_static_local = p.flag("numerics.quasi_static_local");
  relax.quasi_static_collide_every = int(p.integer("numerics.quasi_static_collide_every"));
  relax.quasi_static_keep_dropped_after = p.integer("numerics.quasi_static_keep_dropped_after");
  relax.quasi_static_carry_travel_m = p.number("numerics.quasi_static_carry_travel_m");
  relax.quasi_static_recollide_travel_m = p.number("numerics.quasi_static_recollide_travel_m");
  relax.quasi_static_max_iterations = p.integer("numerics.quasi_static_max_iterations");
  relax.quasi_static_solver = p.text("numerics.quasi_static_solver") == "newton"
                                  ? QuasiStaticSolver::newton
                                  : QuasiStaticSolver::fire;
  relax.quasi_static_affine = p.flag("numerics.quasi_static_affine");
  relax.neighbourhood_diameters = p.number("numerics.neighbourhood_diameters");
  relax.max_rounds = int(p.integer("numerics.neighbourhood_rounds"));
  d.probe_defect = p.flag("numerics.defect_probe");
  d.rebuild_after_iterations = p.integer("numerics.rebuild_after_iterations");
  DampedDynamicsDef &dynamics = relax.dynamics;
  dynamics.local_damping = p.number("numerics.paper.local_damping");
  dynamics.time_step_s = p.number("numerics.paper.time_step_s");
  dynamics.time_step_safety = p.number("numerics.paper.time_step_safety");
  dynamics.check_cycles = int(p.integer("numerics.paper.check_cycles"));
  dynamics.max_cycles = p.integer("numerics.paper.max_cycles");
  dynamics.servo_gain = p.number("numerics.paper.servo_gain");
  dynamics.servo_max_velocity_m_per_s = p.number("numerics.paper.servo_max_velocity_m_per_s");
  dynamics.keep_velocities = p.flag("numerics.paper.keep_velocities");
  dynamics.strain_tolerance = relax.strain_tolerance;
  dynamics.collide_every = relax.quasi_static_collide_every;
  if (reference || relax.profile == RelaxProfile::reference) relax = referenceOf(relax);
  if (d.bond_load == BondLoadModel::soft && !hasSoftContacts(relax.profile))
    throw ScenarioError(fmt::format(
        "{}: key 'contact.bond_load' = soft needs numerics.profile = default, reference or "
        "quasi_static (soft contacts in static equilibrium); Box2D's rigid contacts have none "
        "(expected auto, box2d, pair_split or min_energy)",
        p.origins({"contact.bond_load", "numerics.profile"})));
  d.velocity_iterations = int(p.integer("numerics.velocity_iterations"));
  d.position_iterations = int(p.integer("numerics.position_iterations"));
  try {
    checkSpecimenPlausible(d, grading_file, p.integer("sample.max_cells"));
  } catch (const ScenarioError &error) { // keys of the scenario file and the grading's
    throw ScenarioError(fmt::format(
        "{}: {}",
        p.origins({"sample.width_m", "sample.height_m", "sample.scale", "sample.grading_csv"}),
        error.what()));
  }
  return d;
}

} // namespace rc
