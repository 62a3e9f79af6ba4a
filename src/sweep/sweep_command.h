// `rockcreep sweep` and `rockcreep analyze SWEEP_DIR`: the command-line
// behaviour of sweeps (sweep/sweep_file.h, sweep_runner.h, sweep_collect.h),
// so that main.cpp only wires options.
#pragma once

#include <optional>
#include <string>

namespace rc {

struct SweepCommand {
  std::string file;             ///< the sweep file
  std::string out_dir;          ///< --out (required except with --list)
  int jobs = 1;                 ///< --jobs
  bool list = false;            ///< --list
  bool collect = false;         ///< --collect
  std::optional<int> only_case; ///< --case (else SLURM_ARRAY_TASK_ID)
  bool quiet = false;           ///< no progress line
};

/// Runs the command; the exit status: 0, 1 if a case failed. Throws
/// ScenarioError for bad input (exit status 2).
int sweepCommand(const SweepCommand &command);

/// Collects a sweep directory, writes its tables and prints the summary:
/// what `analyze` does on a sweep directory. Throws ScenarioError.
int collectCommand(const std::string &out_dir);

} // namespace rc
