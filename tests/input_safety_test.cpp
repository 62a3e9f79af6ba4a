// Bad input and unsafe output (issue 12): command-line errors, run
// directories, plausibility of gradings and specimens, truncated tables,
// unwritable files. Each case gets an error (exit 2, naming what is wrong)
// or the correct result, never a silent "complete".
#include "cli_run.h"

#include <gtest/gtest.h>

#include <filesystem>

using namespace rc::test;
namespace fs = std::filesystem;

namespace {

std::string smallScenario() {
  return sourceFile("scenarios/oedometer_small.toml");
}

} // namespace

TEST(CommandLine, EveryErrorExitsTwoHelpAndVersionZero) {
  const fs::path out = freshTempDir("rockcreep_cli_codes");
  for (const char *seed : {"-1", "abc", "1.5", "4294967296", "2^32"}) {
    const CliOutcome r = runCliCapture("run " + smallScenario() + " --out " +
                                       (out / "run").string() + " --seed '" + seed + "'");
    EXPECT_EQ(r.status, 2) << seed << ": " << r.stderr_text;
    EXPECT_NE(r.stderr_text.find("--seed"), std::string::npos) << r.stderr_text;
  }
  EXPECT_FALSE(fs::exists(out / "run"));
  EXPECT_EQ(runCliCapture("").status, 2);                           // no subcommand
  EXPECT_EQ(runCliCapture("frobnicate").status, 2);                 // unknown subcommand
  EXPECT_EQ(runCliCapture("run").status, 2);                        // missing arguments
  EXPECT_EQ(runCliCapture("run a.toml --out x --bogus").status, 2); // unknown option
  EXPECT_EQ(runCliCapture("--help").status, 0);
  EXPECT_EQ(runCliCapture("run --help").status, 0);
  EXPECT_EQ(runCliCapture("--version").status, 0);
}

namespace {

// A quick oedometer run: 35 mm specimen, a few events, no VTK.
std::string quickRunArgs() {
  return " --set sample.width_m=0.035 --set sample.height_m=0.035 --set test.max_events=3"
         " --set output.vtk=false --quiet";
}

} // namespace

TEST(RunDirectory, AnExistingRunIsRefusedUnlessForcedWhichEmptiesIt) {
  const fs::path base = freshTempDir("rockcreep_run_dir");
  const fs::path run = base / "run";
  ASSERT_EQ(
      runCliCapture("run " + smallScenario() + " --out " + run.string() + quickRunArgs()).status,
      0);
  const std::string creep = slurpFile(run / "creep.csv");
  writeTextFile(run / "stale_curve.csv", "left by an older run\n");

  // Again without --force: refused, naming the directory, nothing touched.
  const CliOutcome again =
      runCliCapture("run " + smallScenario() + " --out " + run.string() + quickRunArgs());
  EXPECT_EQ(again.status, 2);
  EXPECT_NE(again.stderr_text.find(run.string()), std::string::npos) << again.stderr_text;
  EXPECT_NE(again.stderr_text.find("--force"), std::string::npos) << again.stderr_text;
  EXPECT_TRUE(fs::exists(run / "stale_curve.csv"));
  EXPECT_EQ(slurpFile(run / "creep.csv"), creep);

  // --force empties it first: no stale file, the same results.
  ASSERT_EQ(runCliCapture("run " + smallScenario() + " --out " + run.string() + quickRunArgs() +
                          " --force")
                .status,
            0);
  EXPECT_FALSE(fs::exists(run / "stale_curve.csv"));
  EXPECT_EQ(slurpFile(run / "creep.csv"), creep);

  // An empty directory is fine without --force.
  fs::create_directories(base / "empty");
  EXPECT_EQ(runCliCapture("run " + smallScenario() + " --out " + (base / "empty").string() +
                          quickRunArgs())
                .status,
            0);
}

TEST(RunDirectory, RootFilesAndForeignDirectoriesAreRefused) {
  const fs::path base = freshTempDir("rockcreep_run_dir_bad");
  for (const char *out : {"/", "/.", "/tmp/.."}) {
    const CliOutcome r =
        runCliCapture("run " + smallScenario() + " --out " + std::string(out) + " --force");
    EXPECT_EQ(r.status, 2) << out;
    EXPECT_NE(r.stderr_text.find("root"), std::string::npos) << r.stderr_text;
  }
  writeTextFile(base / "a_file", "not a directory\n");
  CliOutcome r = runCliCapture("run " + smallScenario() + " --out " + (base / "a_file").string());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.stderr_text.find("not a directory"), std::string::npos) << r.stderr_text;
  EXPECT_EQ(slurpFile(base / "a_file"), "not a directory\n");

  // --force never empties a directory that is not a run's.
  writeTextFile(base / "notes" / "thesis.tex", "precious\n");
  r = runCliCapture("run " + smallScenario() + " --out " + (base / "notes").string() + " --force");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.stderr_text.find("not a run directory"), std::string::npos) << r.stderr_text;
  EXPECT_EQ(slurpFile(base / "notes" / "thesis.tex"), "precious\n");

  // ... nor one holding an input of the run (here its scenario file).
  const fs::path run = base / "run";
  ASSERT_EQ(
      runCliCapture("run " + smallScenario() + " --out " + run.string() + quickRunArgs()).status,
      0);
  fs::copy_file(smallScenario(), run / "mine.toml");
  writeTextFile(run / "grading.csv", slurpFile(sourceFile("data/grading_5_10mm.csv")));
  r = runCliCapture("run " + (run / "mine.toml").string() + " --out " + run.string() +
                    " --set sample.grading_csv=grading.csv --force");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.stderr_text.find("input file"), std::string::npos) << r.stderr_text;
  EXPECT_TRUE(fs::exists(run / "mine.toml"));
}
