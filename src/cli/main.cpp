// rockcreep command line: a thin layer over the scenario registry.
#include "scenarios/registry.h"

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>

namespace {

// Scenario files shipped with the program: ./scenarios, else the source tree's.
std::vector<std::string> shippedScenarioFiles() {
  namespace fs = std::filesystem;
  std::vector<std::string> files;
  for (const fs::path &dir :
       {fs::path("scenarios"), fs::path(ROCKCREEP_SOURCE_DIR) / "scenarios"}) {
    std::error_code error;
    if (!fs::is_directory(dir, error)) continue;
    for (const auto &entry : fs::directory_iterator(dir))
      if (entry.path().extension() == ".toml") files.push_back(entry.path().string());
    if (!files.empty()) break;
  }
  std::sort(files.begin(), files.end());
  return files;
}

void listScenarios() {
  fmt::print("Scenario kinds:\n");
  for (const rc::ScenarioKind &kind : rc::scenarioKinds())
    fmt::print("  {:<24} {}\n", kind.name, kind.summary);
  fmt::print("Scenario files:\n");
  for (const std::string &file : shippedScenarioFiles()) {
    std::string kind;
    try {
      kind = rc::readScenarioKind(file);
    } catch (const rc::ScenarioError &error) {
      kind = "(unreadable)";
    }
    fmt::print("  {:<48} {}\n", file, kind);
  }
}

} // namespace

int main(int argc, char **argv) {
  CLI::App app{"rockcreep: random virtual crack DEM model of rockfill creep"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string(ROCKCREEP_VERSION));

  CLI::App *run = app.add_subcommand("run", "run a scenario file into a run directory");
  std::string scenario_file, out_dir;
  std::vector<std::string> overrides;
  long long seed = -1;
  bool quiet = false;
  run->add_option("scenario", scenario_file, "scenario TOML file")->required();
  run->add_option("--out", out_dir, "run directory (created)")->required();
  run->add_option("--set", overrides, "override a parameter: key=value (repeatable)");
  run->add_option("--seed", seed, "run seed (overrides the file's seed)")
      ->check(CLI::Range(0LL, 4294967295LL));
  run->add_flag("--quiet", quiet, "no progress on stderr");

  app.add_subcommand("list", "list scenario kinds and shipped scenario files");
  CLI::App *analyze =
      app.add_subcommand("analyze", "recompute the derived figures of a finished run");
  std::string run_dir;
  analyze->add_option("run_dir", run_dir, "run directory")->required();

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError &error) {
    return app.exit(error);
  }

  if (app.got_subcommand("list")) {
    listScenarios();
    return 0;
  }
  try {
    if (app.got_subcommand("analyze")) {
      rc::analyzeRun(run_dir);
      std::fprintf(stderr, "rockcreep: analysis updated in %s\n", run_dir.c_str());
      return 0;
    }
    if (seed >= 0) overrides.push_back(fmt::format("seed={}", seed));
    rc::RunContext context = rc::resolveScenario(scenario_file, overrides, out_dir);
    context.quiet = quiet;
    const rc::ScenarioKind *kind = rc::findScenarioKind(rc::readScenarioKind(scenario_file));
    rc::runScenario(*kind, context);
    if (!quiet) std::fprintf(stderr, "rockcreep: run complete in %s\n", out_dir.c_str());
    return 0;
  } catch (const rc::ScenarioError &error) {
    std::fprintf(stderr, "rockcreep: error: %s\n", error.what());
    return 2;
  } catch (const std::exception &error) {
    std::fprintf(stderr, "rockcreep: failed: %s\n", error.what());
    return 1;
  }
}
