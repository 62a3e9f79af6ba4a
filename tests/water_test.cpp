// Humidity in the oedometer creep test (docs/water.md): bad water.* input
// exits 2 naming the file, line, key and unit; RH constant at RH_ref gives
// the tables of a run without a humidity key byte for byte; a run stopped at
// the boundaries around a humidity step and resumed gives the rows of the
// run that was never stopped.
#include "cli_run.h"
#include "record/csv_read.h"
#include "scenarios/oedometer_scenario.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

using namespace rc;
using namespace rc::test;
namespace fs = std::filesystem;

namespace {

// The small specimen's scenario with a [water] table of the given lines.
fs::path writeWaterScenario(const fs::path &dir, const std::string &water_lines) {
  const fs::path file = dir / "water.toml";
  writeTextFile(file, "kind = \"oedometer_creep\"\nseed = 1\n[sample]\nwidth_m = 0.06\n"
                      "height_m = 0.06\ngrading_csv = \"" +
                          sourceFile("data/grading_5_10mm.csv") +
                          "\"\n[test]\nstress_Pa = 1.14e6\n[water]\n" + water_lines);
  return file;
}

CliOutcome runScenario(const fs::path &file, const fs::path &out, const std::string &extra = "") {
  return runCliCapture("run " + file.string() + " --out " + out.string() + " --quiet --force" +
                       extra);
}

void expectMentions(const CliOutcome &r, const std::vector<std::string> &words) {
  for (const std::string &word : words)
    EXPECT_NE(r.stderr_text.find(word), std::string::npos)
        << "'" << word << "' in " << r.stderr_text;
}

} // namespace

TEST(Water, BadHumidityInputNamesFileLineKeyAndUnit) {
  const fs::path base = freshTempDir("rc_water_bad");
  struct Case {
    std::string lines;
    std::vector<std::string> words; // besides the file
  };
  // The [water] table holds lines 10 on of the scenario.
  const std::vector<Case> cases = {
      {"relative_humidity = 1.5\n", {":10:", "water.relative_humidity", "fraction"}},
      {"relative_humidity = 0.0\n", {":10:", "water.relative_humidity", "fraction"}},
      {"relative_humidity = 50\n", {":10:", "water.relative_humidity", "50 % is 0.5"}},
      {"schedule_time_s = [1e6]\nschedule_relative_humidity = [100]\n",
       {":11:", "water.schedule_relative_humidity", "fraction", "not %"}},
      {"schedule_time_s = [2e6, 1e6]\nschedule_relative_humidity = [1.0, 0.5]\n",
       {":10:", "water.schedule_time_s", "not in time order", "in s"}},
      {"schedule_time_s = [1e6, 2e6]\nschedule_relative_humidity = [1.0, 0.5]\n"
       "schedule_ramp_s = [5e6, 0]\n",
       {":10:", "water.schedule_time_s", "not in time order", "in s"}},
      {"schedule_time_s = [2e10]\nschedule_relative_humidity = [1.0]\n",
       {":10:", "water.schedule_time_s", "test.end_time_s", "in s"}},
      {"schedule_time_s = [1e9]\nschedule_relative_humidity = [1.0]\nschedule_ramp_s = [1e10]\n",
       {":10:", "water.schedule_time_s", "test.end_time_s", "ramp"}},
      {"schedule_time_s = [1e6, 2e6]\nschedule_relative_humidity = [1.0]\n",
       {":11:", "water.schedule_relative_humidity", "fraction"}},
      {"schedule_time_s = [0.0]\nschedule_relative_humidity = [1.0]\n",
       {":10:", "water.schedule_time_s", "in s"}},
  };
  for (std::size_t i = 0; i < cases.size(); ++i) {
    SCOPED_TRACE(cases[i].lines);
    const fs::path dir = base / std::to_string(i);
    const fs::path file = writeWaterScenario(dir, cases[i].lines);
    const CliOutcome r = runScenario(file, dir / "run");
    EXPECT_EQ(r.status, 2) << r.stderr_text;
    expectMentions(r, {file.string()});
    expectMentions(r, cases[i].words);
    EXPECT_FALSE(fs::exists(dir / "run" / "creep.csv")); // nothing that looks like a result
  }
  // --set names itself as the origin.
  const fs::path file = writeWaterScenario(base / "set", "");
  const CliOutcome r = runScenario(file, base / "set" / "run", " --set water.relative_humidity=80");
  EXPECT_EQ(r.status, 2);
  expectMentions(r, {"--set water.relative_humidity", "50 % is 0.5"});
}

TEST(Water, HumidityAtTheReferenceGivesTheTablesOfARunWithoutIt) {
  // oedometer_small, 12 failures: no water key; RH = RH_ref = 1 given, under
  // the power law (V0 / V0_ref is 1 exactly there too; the RH column says 1
  // in both); and, so that the comparison can fail, RH 0.5 (V0 / 2).
  const fs::path base = freshTempDir("rc_water_same");
  const std::string events = " --set test.max_events=12";
  ASSERT_EQ(runCliCapture("run " + sourceFile("scenarios/oedometer_small.toml") + " --out " +
                          (base / "plain").string() + " --quiet" + events)
                .status,
            0);
  const fs::path at_reference =
      writeWaterScenario(base, "relative_humidity = 1.0\nreference_relative_humidity = 1.0\n"
                               "law = \"power\"\nexponent_m = 2.0\n");
  ASSERT_EQ(runScenario(at_reference, base / "reference", events).status, 0);
  ASSERT_EQ(runScenario(at_reference, base / "half",
                        events + " --set water.relative_humidity=0.5 --set water.law=linear")
                .status,
            0);
  for (const char *table : {"creep.csv", "events.csv"}) {
    SCOPED_TRACE(table);
    const std::string plain = slurpFile(base / "plain" / table);
    ASSERT_GT(plain.size(), 200u);
    EXPECT_TRUE(plain == slurpFile(base / "reference" / table));
    EXPECT_FALSE(plain == slurpFile(base / "half" / table));
  }
  // At V0 / 2 the run is the reference run with every time doubled (exact in
  // binary): the same failures, in the same order, with the same strains.
  const CsvData plain = readCsv((base / "plain" / "events.csv").string()),
                half = readCsv((base / "half" / "events.csv").string());
  ASSERT_EQ(plain.rows.size(), half.rows.size());
  const int time = plain.column("time_s");
  for (std::size_t i = 0; i < plain.rows.size(); ++i) {
    EXPECT_EQ(half.number(i, time), 2.0 * plain.number(i, time)) << i;
    for (std::size_t c = 0; c < plain.header.size(); ++c)
      if (int(c) != time) {
        EXPECT_EQ(half.rows[i][c], plain.rows[i][c]) << i << " " << c;
      }
  }
}

namespace {

OedometerDef tinyWettingSpecimen(double wetting_s) {
  const std::vector<std::string> sets = {"sample.width_m=0.035",
                                         "sample.height_m=0.035",
                                         "test.max_events=25",
                                         "water.relative_humidity=0.1",
                                         "water.schedule_time_s=[" + std::to_string(wetting_s) +
                                             "]",
                                         "water.schedule_relative_humidity=[1.0]",
                                         "numerics.rebuild_after_iterations=0"}; // stops anywhere
  const RunContext context =
      resolveScenario(sourceFile("scenarios/oedometer_small.toml"), sets, "/tmp/unused");
  return oedometerDef(context.params, context.scenario_file);
}

} // namespace

TEST(Water, ResumedAcrossAHumidityStepTheRowsAreTheSame) {
  // Stopped at the boundary before the step, at the step's own boundary and
  // after it, each resumed run gives every row of the uninterrupted one.
  const OedometerDef def = tinyWettingSpecimen(3e4);
  std::vector<CreepRow> rows;
  OedometerHooks watch;
  watch.rows = [&](const std::vector<FailureRow> &, const CreepRow &row) { rows.push_back(row); };
  const OedometerResult full = runOedometer(def, 3, "", watch);
  std::size_t step = 0;
  for (std::size_t i = 0; i < full.creep.size(); ++i)
    if (full.creep[i].kind == "humidity") step = i;
  ASSERT_GT(step, 1u) << "no humidity row";
  ASSERT_LT(step + 2, full.creep.size()) << "too little after the step";
  EXPECT_EQ(full.creep[step].relative_humidity, 1.0);
  EXPECT_EQ(full.creep[step - 1].relative_humidity, 0.1);
  EXPECT_EQ(full.creep[step].time_s, 3e4);
  for (const std::size_t stop_after : {step - 1, step, step + 1}) {
    SCOPED_TRACE(stop_after);
    std::string saved;
    std::size_t seen = 0;
    OedometerHooks stopper;
    stopper.rows = [&](const std::vector<FailureRow> &, const CreepRow &) { ++seen; };
    stopper.boundary = [&](const std::function<std::string()> &state) {
      if (seen != stop_after + 1) return false;
      saved = state();
      return true;
    };
    const OedometerResult first = runOedometer(def, 3, "", stopper);
    ASSERT_TRUE(first.interrupted);
    const OedometerResult resumed = resumeOedometer(def, saved, "saved", "", {});
    ASSERT_EQ(resumed.creep.size(), full.creep.size());
    ASSERT_EQ(resumed.failures.size(), full.failures.size());
    for (std::size_t i = 0; i < full.creep.size(); ++i) {
      EXPECT_EQ(resumed.creep[i].time_s, full.creep[i].time_s) << i;
      EXPECT_EQ(resumed.creep[i].axial_strain, full.creep[i].axial_strain) << i;
      EXPECT_EQ(resumed.creep[i].kind, full.creep[i].kind) << i;
      EXPECT_EQ(resumed.creep[i].relative_humidity, full.creep[i].relative_humidity) << i;
    }
    for (std::size_t i = 0; i < full.failures.size(); ++i) {
      EXPECT_EQ(resumed.failures[i].time_s, full.failures[i].time_s) << i;
      EXPECT_EQ(resumed.failures[i].half_length_m, full.failures[i].half_length_m) << i;
    }
  }
}
