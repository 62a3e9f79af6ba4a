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
