#include "scenarios/oedometer_scenario.h"
#include "scenarios/specimen.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <numeric>

using namespace rc;

namespace {

std::string scenario(const std::string &name) {
  return std::string(ROCKCREEP_SOURCE_DIR) + "/scenarios/" + name;
}

// A specimen of a few tens of 5-10 mm clusters, a bounded number of events.
OedometerDef tinySpecimen(const std::vector<std::string> &extra = {}) {
  std::vector<std::string> sets = {"sample.width_m=0.035", "sample.height_m=0.035",
                                   "test.max_events=25"};
  sets.insert(sets.end(), extra.begin(), extra.end());
  const RunContext context = resolveScenario(scenario("oedometer_small.toml"), sets, "/tmp/unused");
  return oedometerDef(context.params, context.scenario_file);
}

double pieceArea(const std::vector<FragmentRecord> &fragments) {
  double area = 0.0;
  for (const FragmentRecord &f : fragments) area += f.area_m2;
  return area;
}

} // namespace

TEST(Oedometer, TinySpecimenRunsWithPhysicalInvariants) {
  for (const std::string profile : {"default", "box2d"}) {
    SCOPED_TRACE(profile);
    const OedometerDef def = tinySpecimen({"numerics.profile=" + profile});
    const OedometerResult r = runOedometer(def, 3);
    ASSERT_GT(r.particles, 10);
    ASSERT_FALSE(r.creep.empty());
    EXPECT_GT(r.failures.size(), 0u);
    // Solid area is conserved through every split (relative 1e-12).
    EXPECT_NEAR(pieceArea(r.fragments_final), r.solid_area_m2, 1e-12 * r.solid_area_m2);
    EXPECT_NEAR(pieceArea(r.fragments_prepared), r.solid_area_m2, 1e-12 * r.solid_area_m2);
    const double r_min = cellRadiusForDiameter_m(0.005);
    for (std::size_t i = 0; i < r.creep.size(); ++i) {
      const CreepRow &row = r.creep[i];
      if (i > 0) {
        // Creep time never runs backwards.
        EXPECT_GE(row.time_s, r.creep[i - 1].time_s);
        // Rigid fragments rearranging may dilate a little, never much: 2e-3.
        EXPECT_GT(row.rigid_strain, r.creep[i - 1].rigid_strain - 2e-3) << i;
      }
      // Rigid contacts: overlaps stay at Box2D's slop, far below a cell, 5 % of
      // the smallest cell radius. Soft ones: a particle carries about stress x D
      // (D up to 10 mm), a force chain up to a few times that, on one contact
      // spring: at most 4 stress D_max / kn (0.23 r_min at 1.14 MPa, kn 7e8 N/m).
      const double overlap_limit_m = profile == "box2d"
                                         ? 0.05 * r_min
                                         : 4.0 * def.stress_Pa * 0.01 / def.contact.normal_N_per_m;
      EXPECT_LT(row.max_overlap_m, overlap_limit_m) << i;
      // The servo holds the stress at each equilibrium within the force tolerance
      // (10x for the rows where the step cap stopped the equilibrium first).
      EXPECT_NEAR(row.platen_stress_Pa, def.stress_Pa,
                  10 * def.relax.force_tolerance * def.stress_Pa)
          << i;
    }
    // Failures: K_e reached K_c, and every subcritical one after some creep time.
    for (const FailureRow &f : r.failures) {
      EXPECT_GE(f.ke_over_kc, 1.0 - 1e-6);
      EXPECT_GE(f.half_length_m, f.drawn_half_length_m);
      if (f.kind == "subcritical") {
        EXPECT_GT(f.time_s, 0.0);
      }
    }
  }
}

TEST(Oedometer, SameSeedSameCreepCurve) {
  for (const std::string profile : {"default", "paper"}) {
    SCOPED_TRACE(profile);
    const OedometerDef def = tinySpecimen({"test.max_events=8", "numerics.profile=" + profile});
    const OedometerResult a = runOedometer(def, 5), b = runOedometer(def, 5);
    ASSERT_EQ(a.creep.size(), b.creep.size());
    for (std::size_t i = 0; i < a.creep.size(); ++i) {
      EXPECT_EQ(a.creep[i].time_s, b.creep[i].time_s);
      EXPECT_EQ(a.creep[i].axial_strain, b.creep[i].axial_strain);
      EXPECT_EQ(a.creep[i].steps, b.creep[i].steps);
      EXPECT_EQ(a.creep[i].relax_stop, b.creep[i].relax_stop);
      EXPECT_EQ(a.creep[i].relax_residual, b.creep[i].relax_residual);
    }
  }
}

TEST(Oedometer, TheWorldIsMadeAgainAfterTheSetWorkAndAResumeThereGivesTheRows) {
  // The boundary hook (checkpoints, stops) is called where the world is made
  // again: after loading, then once the rows since the last call have cost
  // numerics.rebuild_after_iterations. A run stopped at the second such
  // boundary and resumed gives the rows of the run never stopped. The
  // specimen's first failure takes 5,360 iterations and the next 990, so at
  // 6,000 the second call comes after two rows: one boundary is passed by.
  OedometerDef def = tinySpecimen({"numerics.rebuild_after_iterations=6000"});
  const OedometerResult full = runOedometer(def, 3);
  std::vector<long> work_at_calls;
  std::vector<std::size_t> rows_at_calls;
  long work = 0;
  std::size_t rows = 0;
  std::string saved;
  OedometerHooks hooks;
  hooks.rows = [&](const std::vector<FailureRow> &, const CreepRow &row) {
    work += row.steps;
    ++rows;
  };
  hooks.boundary = [&](const std::function<std::string()> &state) {
    work_at_calls.push_back(work);
    rows_at_calls.push_back(rows);
    work = 0;
    if (work_at_calls.size() < 2) return false;
    saved = state();
    return true;
  };
  const OedometerResult stopped = runOedometer(def, 3, "", hooks);
  ASSERT_TRUE(stopped.interrupted);
  ASSERT_EQ(rows_at_calls.size(), 2u);
  EXPECT_EQ(rows_at_calls[0], 1u); // the loading row
  EXPECT_GE(work_at_calls[1], 6000);
  EXPECT_GT(rows_at_calls[1], rows_at_calls[0] + 1) << "no boundary was passed by";
  const OedometerResult resumed = resumeOedometer(def, saved, "saved", "", {});
  ASSERT_EQ(resumed.creep.size(), full.creep.size());
  for (std::size_t i = 0; i < full.creep.size(); ++i) {
    EXPECT_EQ(resumed.creep[i].time_s, full.creep[i].time_s) << i;
    EXPECT_EQ(resumed.creep[i].axial_strain, full.creep[i].axial_strain) << i;
    EXPECT_EQ(resumed.creep[i].steps, full.creep[i].steps) << i;
  }
}

TEST(Oedometer, CompressibilityIndexFollowsEquation14) {
  OedometerResult r;
  r.creep = {{0.0, 0, 0.001, 0.3, "loading"},
             {10.0, 0, 0.002, 0.3, "subcritical"},
             {1000.0, 0, 0.004, 0.3, "subcritical"},
             {1e5, 0, 0.006, 0.3, "end"}};
  r.end_time_s = 1e5;
  r.final_strain = 0.006;
  const CompressibilityIndex index = compressibilityIndex(r);
  ASSERT_TRUE(index.defined);
  EXPECT_DOUBLE_EQ(index.t1_s, 10.0);
  EXPECT_NEAR(index.lambda_t, (0.006 - 0.002) / std::log(1e4), 1e-15);
  EXPECT_NEAR(index.fitted_slope, 0.004 / std::log(1e4), 1e-12); // points on a line in ln t
  // The paper's t1: where the strain leaves the instantaneous 0.001; all the creep strain.
  ASSERT_TRUE(index.paper_defined);
  EXPECT_DOUBLE_EQ(index.paper_t1_s, 10.0);
  EXPECT_NEAR(index.lambda_t_paper_t1, (0.006 - 0.001) / std::log(1e4), 1e-15);
  // The run stopped at its end time (no stop reason given): the window ends there.
  ASSERT_TRUE(index.window_defined);
  EXPECT_DOUBLE_EQ(index.window_end_s, 1e5);
  const double length = std::log(1e5), mid = 0.5 * length;
  auto step = [&](double h, double t_s) { // one step's slope (closed form)
    const double x = std::log(t_s);
    return 6.0 * h * (0.25 * length * length - (x - mid) * (x - mid)) / std::pow(length, 3);
  };
  EXPECT_NEAR(index.lambda_t_fitted_window, step(0.001, 10.0) + step(0.002, 1000.0), 1e-15);
  EXPECT_NEAR(index.lambda_t_window_secant, (0.006 - 0.001) / length, 1e-15);
}

TEST(Oedometer, CompressibilityIndexDefinitionsDifferWhereTheyShould) {
  // The first subcritical failure moves nothing; the strain rises at 1000 s.
  OedometerResult r;
  r.creep = {{0.0, 0, 0.001, 0.3, "loading"},
             {0.0, 0, 0.0015, 0.3, "critical"},
             {10.0, 0, 0.0015, 0.3, "subcritical"},
             {1000.0, 0, 0.0035, 0.3, "subcritical"},
             {1e6, 0, 0.0035, 0.3, "end"}};
  r.end_time_s = 1e6;
  r.final_strain = 0.0035;
  r.stop_reason = "no subcritical crack";
  const CompressibilityIndex index = compressibilityIndex(r, 1e-2, 1e8);
  EXPECT_DOUBLE_EQ(index.t1_s, 10.0);
  EXPECT_NEAR(index.lambda_t, 0.002 / std::log(1e5), 1e-15);
  EXPECT_DOUBLE_EQ(index.paper_t1_s, 1000.0);
  EXPECT_NEAR(index.lambda_t_paper_t1, 0.002 / std::log(1e3), 1e-15);
  // Nothing can change after the last failure: the window runs on to 1e8 s, and
  // the one step sits at its middle (ln 1000 between ln 1e-2 and ln 1e8): 1.5 h / L.
  EXPECT_DOUBLE_EQ(index.window_end_s, 1e8);
  EXPECT_NEAR(index.lambda_t_fitted_window, 1.5 * 0.002 / std::log(1e10), 1e-15);
  EXPECT_NEAR(index.lambda_t_window_secant, 0.002 / std::log(1e10), 1e-15);
  // A window that ends before the creep starts has no step in it; one after the
  // run's end with creep still possible is undefined.
  EXPECT_NEAR(compressibilityIndex(r, 1.0, 100.0).lambda_t_fitted_window, 0.0, 1e-15);
  r.stop_reason = "event cap";
  EXPECT_FALSE(compressibilityIndex(r, 2e6, 1e10).window_defined);
}

TEST(Oedometer, BadGradingFileNamesFileAndLine) {
  const auto path = std::filesystem::temp_directory_path() / "rc_bad_grading.csv";
  { std::ofstream(path) << "size_m,percent_passing\n0.01,0\n0.005,100\n"; }
  try {
    readGradingCsv(path.string());
    FAIL() << "no error";
  } catch (const ScenarioError &e) {
    EXPECT_NE(std::string(e.what()).find(path.string() + ":3"), std::string::npos) << e.what();
  }
}

namespace {

// Mean of the largest 1 % of the values (at least one).
double topPercentMean(std::vector<double> values) {
  std::sort(values.rbegin(), values.rend());
  const std::size_t n = std::max<std::size_t>(1, values.size() / 100);
  double sum = 0.0;
  for (std::size_t i = 0; i < n; ++i) sum += values[i];
  return sum / double(n);
}

} // namespace

TEST(BondLoads, MinEnergyDoesNotDependOnBox2dForcesAndScalesWithStress) {
  // One small specimen, loaded to 0.5 then 1.0 MPa. At each geometry the
  // min-energy bond loads must not depend on the solver's start (Box2D's
  // forces or zero): the top 1 % of K_e agree within 1 % bond by bond.
  // Doubling the stress doubles them, up to gravity and the small
  // rearrangement between the two equilibria (10 %).
  const OedometerDef def = tinySpecimen({"numerics.profile=box2d"}); // Box2D's forces
  const std::vector<BondLoadProbe> probes = probeBondLoads(
      def, 3, {0.5e6, 1.0e6}, {BondLoadModel::box2d, BondLoadModel::min_energy}, true);
  ASSERT_EQ(probes.size(), 6u);
  for (int level = 0; level < 2; ++level) {
    const BondLoadProbe &warm = probes[3 * level + 1], &cold = probes[3 * level + 2];
    ASSERT_EQ(warm.model, "min_energy");
    ASSERT_EQ(cold.model, "min_energy_cold");
    std::vector<std::size_t> order(warm.equivalent_Pa_sqrt_m.size());
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(), [&](auto a, auto b) {
      return warm.equivalent_Pa_sqrt_m[a] > warm.equivalent_Pa_sqrt_m[b];
    });
    for (std::size_t k = 0; k < std::max<std::size_t>(1, order.size() / 100); ++k) {
      const std::size_t i = order[k];
      EXPECT_NEAR(cold.equivalent_Pa_sqrt_m[i], warm.equivalent_Pa_sqrt_m[i],
                  0.01 * warm.equivalent_Pa_sqrt_m[i]);
    }
  }
  const double ratio = topPercentMean(probes[4].equivalent_Pa_sqrt_m) /
                       topPercentMean(probes[1].equivalent_Pa_sqrt_m);
  EXPECT_NEAR(ratio, 2.0, 0.2);
  EXPECT_NEAR(probes[4].p99_tension_Pa / probes[1].p99_tension_Pa, 2.0, 0.2);
}

TEST(Oedometer, SavedSpecimenStartsAnotherStressLevel) {
  // A specimen prepared and saved once, then loaded for a second run at another
  // stress: same particles and solid, and no preparation steps: the saved
  // state is the first run's prepared one, the platen where it rested (the
  // same height to 1e-6: Box2D's float position of the platen).
  const auto path = (std::filesystem::temp_directory_path() / "rc_specimen.json").string();
  OedometerDef first = tinySpecimen({"test.max_events=1"});
  first.specimen_out = path;
  const OedometerResult a = runOedometer(first, 3);
  OedometerDef second = tinySpecimen({"test.max_events=1", "test.stress_Pa=1.5e6"});
  second.specimen_in = path;
  const OedometerResult b = runOedometer(second, 99); // the seed no longer matters
  EXPECT_EQ(a.particles, b.particles);
  EXPECT_EQ(a.cells, b.cells);
  EXPECT_DOUBLE_EQ(a.solid_area_m2, b.solid_area_m2);
  EXPECT_NEAR(b.initial_height_m, a.initial_height_m, 1e-6 * a.initial_height_m);
  EXPECT_DOUBLE_EQ(b.preparation_porosity, a.preparation_porosity);
  EXPECT_EQ(b.preparation_steps, 0);
  // A wrong width is refused with the file and key named.
  OedometerDef wrong = tinySpecimen({"test.max_events=1", "sample.width_m=0.04"});
  wrong.specimen_in = path;
  try {
    runOedometer(wrong, 1);
    FAIL() << "no error";
  } catch (const ScenarioError &e) {
    EXPECT_NE(std::string(e.what()).find("sample.specimen_in"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("width"), std::string::npos) << e.what();
  }
}

TEST(Oedometer, DiskCellsFromAHexagonSpecimenKeepTheParticles) {
  // The same specimen with disk cells: a hexagon-cell specimen saved, then
  // started with disk cells. Same particles and cells; the solid shrinks by
  // the cell area ratio pi / (2 sqrt 3) and re-settles under the platen.
  const auto path = (std::filesystem::temp_directory_path() / "rc_hex_specimen.json").string();
  OedometerDef hexagons = tinySpecimen({"test.max_events=1"});
  hexagons.specimen_out = path;
  const OedometerResult a = runOedometer(hexagons, 3);
  OedometerDef disks = tinySpecimen({"test.max_events=3", "sample.cell_shape=disk"});
  disks.specimen_in = path;
  const OedometerResult b = runOedometer(disks, 3);
  EXPECT_EQ(a.particles, b.particles);
  EXPECT_EQ(a.cells, b.cells);
  EXPECT_NEAR(b.solid_area_m2 / a.solid_area_m2, std::numbers::pi / (2.0 * std::sqrt(3.0)), 1e-12);
  EXPECT_NEAR(pieceArea(b.fragments_final), b.solid_area_m2, 1e-12 * b.solid_area_m2);
  EXPECT_LT(b.initial_height_m, a.initial_height_m); // smaller cells settle lower
}

TEST(Oedometer, DiskCellVariantRunsTheSameScenario) {
  // PFC2D-style disk clusters in the same test: the solid area is conserved
  // through every split and single-disk fragments are one diameter wide.
  const OedometerDef def = tinySpecimen({"sample.cell_shape=disk", "test.max_events=8"});
  ASSERT_EQ(def.cell_shape, CellShape::disk);
  const OedometerResult r = runOedometer(def, 3);
  ASSERT_GT(r.particles, 10);
  EXPECT_GT(r.failures.size(), 0u);
  EXPECT_NEAR(pieceArea(r.fragments_final), r.solid_area_m2, 1e-12 * r.solid_area_m2);
  for (const FragmentRecord &f : r.fragments_final) {
    if (f.cells == 1) {
      EXPECT_NEAR(f.min_feret_m, f.equivalent_diameter_m, 1e-12);
    }
  }
}

TEST(Oedometer, PlatenStressIsTheAppliedStressAtALightLoad) {
  // The servo applies stress x W less the platen's weight, so the contacts
  // carry stress x W: the reported stress is the applied one even where the
  // platen's weight (about 0.6 kPa here, 30 % of the load) is a large part of
  // it. It read stress minus the weight once. Unloaded from the preparation's
  // 20 kPa to 2 kPa, the minimisation stops at its iteration cap (measured:
  // worst body 20-70 times its tolerance at 2-4 kPa), so the stress is held
  // to 1 %, not to the balance tolerance: the weight counted twice is 30 %.
  const OedometerDef def = tinySpecimen({"test.stress_Pa=2e3", "test.max_events=2"});
  const OedometerResult r = runOedometer(def, 1);
  ASSERT_FALSE(r.creep.empty());
  for (const CreepRow &row : r.creep)
    EXPECT_NEAR(row.platen_stress_Pa, def.stress_Pa, 0.01 * def.stress_Pa) << row.kind;
}

TEST(Oedometer, StrainIsRigidPlusElastic) {
  // The elastic part is only reported: adding it to the strain leaves every
  // rigid number and the elastic column as they were, and the strain is then
  // the sum of the two columns.
  const OedometerDef on = tinySpecimen({"test.max_events=8", "test.elastic_strain=true"}),
                     off = tinySpecimen({"test.max_events=8"});
  ASSERT_TRUE(on.elastic_strain);
  ASSERT_FALSE(off.elastic_strain);
  const OedometerResult a = runOedometer(on, 5), b = runOedometer(off, 5);
  ASSERT_EQ(a.creep.size(), b.creep.size());
  for (std::size_t i = 0; i < a.creep.size(); ++i) {
    EXPECT_EQ(a.creep[i].rigid_strain, b.creep[i].rigid_strain) << i;
    EXPECT_EQ(a.creep[i].time_s, b.creep[i].time_s) << i;
    EXPECT_EQ(a.creep[i].elastic_strain, b.creep[i].elastic_strain) << i;
    EXPECT_EQ(b.creep[i].axial_strain, b.creep[i].rigid_strain);
    EXPECT_EQ(a.creep[i].axial_strain, a.creep[i].rigid_strain + a.creep[i].elastic_strain);
    // Loaded from 0.02 to 1.14 MPa: the contacts compress, never stretch.
    EXPECT_GT(a.creep[i].elastic_strain, 0.0) << i;
  }
  EXPECT_GT(a.instantaneous_elastic_strain, 0.0);
  EXPECT_DOUBLE_EQ(a.instantaneous_strain - a.instantaneous_elastic_strain, b.instantaneous_strain);
}

// Seed 7 of oedometer_small prepares a packing whose forces at the light
// preparation load are mostly its own (gravity, locked in), so Clapeyron's
// 2 U / P there was 38 % of the specimen's height and the elastic strain
// since preparation came out -0.38. Counted as linear in the load it is a
// compression like any other seed's: positive and below the rigid-body
// compaction's order of a few percent.
TEST(Oedometer, ElasticStrainOfAPrestressedPreparationIsACompression) {
  const RunContext context =
      resolveScenario(scenario("oedometer_small.toml"),
                      {"test.max_events=1", "test.elastic_strain=true"}, "/tmp/unused");
  const OedometerResult r = runOedometer(oedometerDef(context.params, context.scenario_file), 7);
  ASSERT_FALSE(r.creep.empty());
  EXPECT_GT(r.creep.front().elastic_strain, 0.0);
  EXPECT_LT(r.creep.front().elastic_strain, 0.05);
}

TEST(Oedometer, TargetPorosityPreparationStopsAtTheTarget) {
  // This specimen's deposit comes to rest at n = 0.36 with friction 0.7 and
  // 0.28 with friction 0 (few grains across: loose at the walls). Stopped
  // compaction holds it at a target above that: one step's platen travel,
  // well inside 2e-3 in porosity, reached at the preparation stress.
  const OedometerDef deposit = tinySpecimen({"test.max_events=1"});
  const OedometerDef target = tinySpecimen(
      {"test.max_events=1", "sample.preparation=target_porosity", "sample.porosity=0.38"});
  ASSERT_EQ(target.preparation, Preparation::target_porosity);
  const OedometerResult d = runOedometer(deposit, 3), t = runOedometer(target, 3);
  EXPECT_LT(d.preparation_porosity, 0.38 - 0.01);
  EXPECT_NEAR(t.preparation_porosity, 0.38, 2e-3);
  EXPECT_LE(t.preparation_porosity, 0.38 + 1e-12); // stopped at, not before
  EXPECT_GT(t.preparation_steps, 0);
  EXPECT_DOUBLE_EQ(t.preparation_end_stress_Pa, target.preparation_stress_Pa);
  // Loading from the held platen compacts the loose specimen.
  ASSERT_FALSE(t.creep.empty());
  EXPECT_LT(t.creep.front().porosity, t.preparation_porosity - 1e-3);
  // The paper's 0.33, which friction 0.7 cannot pack this specimen to, with
  // a frictionless deposit.
  const OedometerResult f =
      runOedometer(tinySpecimen({"test.max_events=1", "sample.preparation=target_porosity",
                                 "sample.preparation_friction=0"}),
                   3);
  EXPECT_EQ(f.particles, d.particles); // the same draw: only the preparation differs
  EXPECT_NEAR(f.preparation_porosity, 0.33, 2e-3);
}

TEST(Oedometer, TargetPorositySameSeedSameSpecimen) {
  const OedometerDef def =
      tinySpecimen({"test.max_events=1", "sample.preparation=target_porosity"});
  const OedometerResult a = runOedometer(def, 7), b = runOedometer(def, 7),
                        c = runOedometer(def, 8);
  EXPECT_EQ(a.preparation_steps, b.preparation_steps);
  EXPECT_EQ(a.preparation_porosity, b.preparation_porosity);
  ASSERT_EQ(a.fragments_prepared.size(), b.fragments_prepared.size());
  for (std::size_t i = 0; i < a.fragments_prepared.size(); ++i) {
    EXPECT_EQ(a.fragments_prepared[i].centroid_m.x(), b.fragments_prepared[i].centroid_m.x()) << i;
    EXPECT_EQ(a.fragments_prepared[i].centroid_m.y(), b.fragments_prepared[i].centroid_m.y()) << i;
  }
  // Another seed, another specimen (the comparison above can tell them apart).
  bool differs = a.fragments_prepared.size() != c.fragments_prepared.size();
  for (std::size_t i = 0; !differs && i < a.fragments_prepared.size(); ++i)
    differs = a.fragments_prepared[i].centroid_m != c.fragments_prepared[i].centroid_m;
  EXPECT_TRUE(differs);
}

TEST(Oedometer, ScaledCopyIsTheOriginalWithEveryLengthScaled) {
  // The paper's scale study: one specimen copied at scale 4. Same particles,
  // cells and cracks, areas x 16 and the prepared height x 4; loaded to
  // 1.14 MPa, the same strain and stress intensities x 2, crack by crack
  // (K ~ F / sqrt(a), F ~ 4, a ~ 4), to 1e-9: a power of two scales every
  // number exactly, so any length left unscaled would show. (At scale 3 the
  // last bit of a position differs, and a packing amplifies that as it does
  // any perturbation: a few 1e-3 in strain.) Without gravity: self-weight is
  // the one load that does not scale with the contact forces (its share
  // grows with the size, as in a real test).
  const std::vector<std::string> copy = {"sample.scaled_copy=true", "test.max_events=1",
                                         "sample.gravity_m_per_s2=0"};
  std::vector<std::string> four = copy;
  four.push_back("sample.scale=4");
  const OedometerDef one_def = tinySpecimen(copy), four_def = tinySpecimen(four);
  EXPECT_DOUBLE_EQ(four_def.copy_scale, 4.0);
  const OedometerResult a = runOedometer(one_def, 5), b = runOedometer(four_def, 5);
  ASSERT_EQ(a.particles, b.particles);
  ASSERT_EQ(a.cells, b.cells);
  EXPECT_NEAR(b.solid_area_m2, 16.0 * a.solid_area_m2, 1e-9 * b.solid_area_m2);
  EXPECT_NEAR(b.initial_height_m, 4.0 * a.initial_height_m, 1e-9 * b.initial_height_m);
  ASSERT_EQ(a.fragments_prepared.size(), b.fragments_prepared.size());
  for (std::size_t i = 0; i < a.fragments_prepared.size(); ++i) {
    const FragmentRecord &f = a.fragments_prepared[i], &g = b.fragments_prepared[i];
    EXPECT_NEAR(g.area_m2, 16.0 * f.area_m2, 1e-9 * g.area_m2);
    EXPECT_NEAR((g.centroid_m - 4.0 * f.centroid_m).norm(), 0.0, 1e-9 * b.initial_height_m);
  }
  ASSERT_FALSE(a.creep.empty());
  ASSERT_FALSE(b.creep.empty());
  EXPECT_EQ(a.creep.front().kind, "loading");
  EXPECT_NEAR(b.creep.front().rigid_strain, a.creep.front().rigid_strain,
              1e-9 * a.creep.front().rigid_strain);
  const std::vector<BondLoadProbe> pa = probeBondLoads(one_def, 5, {1.14e6}, {one_def.bond_load},
                                                       false),
                                   pb = probeBondLoads(four_def, 5, {1.14e6}, {four_def.bond_load},
                                                       false);
  ASSERT_EQ(pa.front().equivalent_Pa_sqrt_m.size(), pb.front().equivalent_Pa_sqrt_m.size());
  std::vector<std::size_t> order(pa.front().equivalent_Pa_sqrt_m.size());
  std::iota(order.begin(), order.end(), 0);
  const std::vector<double> &ka = pa.front().equivalent_Pa_sqrt_m,
                            &kb = pb.front().equivalent_Pa_sqrt_m;
  std::sort(order.begin(), order.end(), [&](auto i, auto j) { return ka[i] > ka[j]; });
  for (std::size_t k = 0; k < std::max<std::size_t>(1, order.size() / 100); ++k)
    EXPECT_NEAR(kb[order[k]], 2.0 * ka[order[k]], 1e-9 * kb[order[k]]);
  // A copy of the paper's preparation (compacted to a target porosity and
  // held) is compacted once, at unit scale: the same porosity at scale 2.
  const std::vector<std::string> held = {"sample.scaled_copy=true", "test.max_events=1",
                                         "sample.preparation=target_porosity"};
  std::vector<std::string> held_two = held;
  held_two.push_back("sample.scale=2");
  EXPECT_NEAR(runOedometer(tinySpecimen(held_two), 5).preparation_porosity,
              runOedometer(tinySpecimen(held), 5).preparation_porosity, 1e-12);
  // Without the copy, sample.scale = 4 deposits a new specimen: not this one.
  const OedometerDef fresh_def = tinySpecimen({"sample.scale=4", "test.max_events=1"});
  EXPECT_EQ(fresh_def.copy_scale, 0.0);
}

TEST(Oedometer, OverlapLimitIsTheKeys) {
  // At 1.14 MPa the tiny specimen's largest overlap is a few percent of its
  // smaller cell's radius: a limit of 1 % refuses the loading as unstable,
  // the default 50 % does not.
  EXPECT_THROW(runOedometer(tinySpecimen({"numerics.max_overlap_ratio=0.01"}), 1), UnstableError);
  const OedometerResult fine = runOedometer(tinySpecimen({"test.max_events=1"}), 1);
  ASSERT_FALSE(fine.creep.empty());
  EXPECT_LT(fine.creep.front().max_overlap_m, 0.5 * cellRadiusForDiameter_m(0.005));
}

TEST(Oedometer, IterationCapIsTheKeys) {
  // The tiny specimen's loading from 20 kPa to 1.14 MPa takes thousands of
  // minimisation iterations: a cap of 30 stops it there, counted and
  // reported as the cap; the default cap lets it balance. The loading row
  // counts the loading's iterations alone, not the preparation's steps.
  const OedometerResult capped = runOedometer(
      tinySpecimen({"test.max_events=1", "numerics.quasi_static_max_iterations=30"}), 1);
  ASSERT_FALSE(capped.creep.empty());
  EXPECT_EQ(capped.creep.front().relax_stop, "cap");
  EXPECT_EQ(capped.creep.front().steps, 30);
  EXPECT_GT(capped.preparation_steps, 0);
  EXPECT_GT(capped.warnings_step_cap, 0);
  const OedometerResult balanced = runOedometer(tinySpecimen({"test.max_events=1"}), 1);
  ASSERT_FALSE(balanced.creep.empty());
  EXPECT_EQ(balanced.creep.front().relax_stop, "balanced");
}

TEST(Specimen, BallisticPlacementIsARestingPackingOfTheDrawnParticles) {
  // The default small specimen (about 110 clusters): bounding circles that do
  // not overlap, inside the box, the solid area the grading drew, a column
  // near its deposited height; the same seed places the same specimen.
  const RunContext context =
      resolveScenario(scenario("oedometer_small.toml"), {"sample.placement=ballistic"}, "unused");
  const OedometerDef def = oedometerDef(context.params, context.scenario_file);
  ASSERT_EQ(def.placement, Placement::ballistic);
  struct Circle {
    Vec2 centre;
    double radius;
  };
  auto place = [&](std::uint64_t seed, double &height_m, std::vector<PlacedParticle> &out) {
    Rng rng(seed, 0);
    out = drawSpecimen(def, rng, height_m);
  };
  double height_m = 0.0, again_m = 0.0, other_seed_m = 0.0;
  std::vector<PlacedParticle> placed, again, other;
  place(1, height_m, placed);
  place(1, again_m, again);
  place(2, other_seed_m, other);
  ASSERT_GT(placed.size(), 50u);

  const double unit_cell_area = makeCluster("hex61", 1.0, def.cell_shape).cellArea_m2();
  double solid_m2 = 0.0, drawn_m2 = 0.0, top_m = 0.0;
  std::vector<Circle> circles;
  for (const PlacedParticle &p : placed) {
    const ClusterGeometry &g = p.particle.geometry;
    solid_m2 += g.cellCount() * g.cellArea_m2();
    drawn_m2 += g.cellCount() * unit_cell_area * g.diameter_m * g.diameter_m;
    Vec2 centroid = Vec2::Zero();
    for (const Vec2 &c : g.cell_centres_m) centroid += c;
    centroid /= g.cellCount();
    double radius = 0.0;
    for (const Vec2 &c : g.cell_centres_m)
      radius = std::max(radius, (c - centroid).norm() + g.cellExtent_m());
    circles.push_back({p.pose.toWorld(centroid), radius});
    for (const Vec2 &c : g.cell_centres_m) {
      const Vec2 w = p.pose.toWorld(c);
      EXPECT_GE(w.x(), 0.0);
      EXPECT_LE(w.x(), def.width_m);
      EXPECT_GE(w.y(), 0.0);
      top_m = std::max(top_m, w.y());
    }
  }
  for (std::size_t i = 0; i < circles.size(); ++i) {
    EXPECT_GE(circles[i].centre.x() - circles[i].radius, -1e-12);
    EXPECT_LE(circles[i].centre.x() + circles[i].radius, def.width_m + 1e-12);
    EXPECT_GE(circles[i].centre.y() - circles[i].radius, -1e-12);
    for (std::size_t k = i + 1; k < circles.size(); ++k)
      EXPECT_GE((circles[i].centre - circles[k].centre).norm(),
                (circles[i].radius + circles[k].radius) * (1.0 - 1e-9))
          << "circles " << i << " and " << k;
  }
  // The cells' own area is the grading's area formula; the drawn solid fills
  // (1 - n) W H to within one particle.
  EXPECT_NEAR(solid_m2, drawn_m2, 1e-9 * drawn_m2);
  EXPECT_NEAR(drawn_m2, (1.0 - def.target_porosity) * def.width_m * def.height_m, 0.05 * drawn_m2);
  EXPECT_LE(top_m, height_m + 1e-12);
  // A packing, not a loose cloud: 1.6 times the target height for seed 1 (the
  // bounding circles are loose on the clusters), below the random sequential
  // placement's region, (1 - n) / 0.25 = 2.7 times it.
  EXPECT_LT(height_m, 1.8 * def.height_m);
  EXPECT_GT(height_m, def.height_m);

  ASSERT_EQ(again.size(), placed.size());
  EXPECT_EQ(again_m, height_m);
  for (std::size_t i = 0; i < placed.size(); ++i) {
    EXPECT_EQ(again[i].pose.position_m, placed[i].pose.position_m);
    EXPECT_EQ(again[i].pose.angle_rad, placed[i].pose.angle_rad);
    EXPECT_EQ(again[i].particle.crack_half_length_m, placed[i].particle.crack_half_length_m);
  }
  EXPECT_NE(other_seed_m, height_m);
}
