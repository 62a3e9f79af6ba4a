// Runs the figure script of the source tree, scripts/plot.py, for `rockcreep
// compare` (after writing the comparison) and `rockcreep plot`.
#pragma once

#include <string>
#include <vector>

namespace rc {

/// Runs ROCKCREEP_PYTHON (Debian's /usr/bin/python3, which has matplotlib)
/// <ROCKCREEP_SOURCE_DIR>/scripts/plot.py with the arguments (no shell, so
/// paths need no quoting), its output on ours. Returns the script's exit
/// status, or -1 with the reason in problem if the script or the interpreter
/// is absent or could not be started.
int runPlotScript(const std::vector<std::string> &args, std::string &problem);

} // namespace rc
