#include "sweep/sweep_command.h"

#include "sweep/sweep_collect.h"
#include "sweep/sweep_runner.h"

#include <fmt/format.h>

#include <cstdio>
#include <filesystem>

namespace rc {

int collectCommand(const std::string &out_dir) {
  const SweepCollection collection = collectSweep(out_dir);
  for (const std::string &warning : collection.warnings)
    std::fprintf(stderr, "rockcreep: warning: %s\n", warning.c_str());
  writeSweepCollection(collection);
  fmt::print("{}", sweepCollectionText(collection));
  std::string written = "sweep_cases.csv, sweep_groups.csv";
  if (!collection.fits.empty()) written += ", sweep_fits.csv";
  if (!collection.window_fits.empty()) written += ", sweep_window_fits.csv";
  if (!collection.specimen_fits.empty()) written += ", sweep_specimen_fits.csv";
  std::fprintf(stderr, "rockcreep: sweep tables written to %s (%s, sweep_collect.json)\n",
               out_dir.c_str(), written.c_str());
  return 0;
}

int sweepCommand(const SweepCommand &command) {
  const SweepSpec spec = readSweepFile(command.file);
  if (command.list) {
    fmt::print("{}", sweepListText(spec));
    return 0;
  }
  if (command.out_dir.empty())
    throw ScenarioError(fmt::format("{}: --out DIR is needed (the sweep directory)", command.file));
  if (command.collect) {
    // Collecting creates nothing: a mistyped --out would give empty tables.
    std::error_code error;
    if (!std::filesystem::is_directory(command.out_dir, error))
      throw ScenarioError(fmt::format("--out {}: no such sweep directory (run `rockcreep sweep {} "
                                      "--out {}` first)",
                                      command.out_dir, command.file, command.out_dir));
    writeSweepIndex(spec, command.out_dir);
    return collectCommand(command.out_dir);
  }
  SweepRunOptions options;
  options.out_dir = command.out_dir;
  options.jobs = command.jobs;
  options.only_case = caseFromEnvironment(command.only_case);
  options.progress = !command.quiet;
  const SweepRunResult result = runSweep(spec, options);
  std::fprintf(stderr, "rockcreep: sweep %s: %d run, %d complete already, %zu failed\n",
               command.out_dir.c_str(), result.complete, result.skipped, result.failed.size());
  for (const std::string &failure : result.failed)
    std::fprintf(stderr, "rockcreep: %s\n", failure.c_str());
  return result.failed.empty() ? 0 : 1;
}

} // namespace rc
