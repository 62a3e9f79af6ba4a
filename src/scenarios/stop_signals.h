// Stopping a long run cleanly: SIGINT, SIGTERM and SIGUSR1 (what Slurm sends
// before a job's time limit) only set a flag, which the run reads at its next
// event boundary, where it writes a checkpoint and stops.
#pragma once

namespace rc {

/// While alive, the three signals set the flag instead of killing the
/// process. A second signal of the same kind acts as usual (a second Ctrl-C
/// kills at once). The destructor puts the previous handlers back.
class StopSignals {
public:
  StopSignals();
  ~StopSignals();
  StopSignals(const StopSignals &) = delete;
  StopSignals &operator=(const StopSignals &) = delete;

  /// The first signal received (SIGINT, SIGTERM or SIGUSR1), or 0.
  static int received();
  /// "SIGINT", "SIGTERM", "SIGUSR1", or "a signal".
  static const char *name(int signal);
};

} // namespace rc
