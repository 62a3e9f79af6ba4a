// Runs the figure script of the source tree, scripts/plot.py, for `rockcreep
// compare` (after writing the comparison) and `rockcreep plot`.
#pragma once

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <spawn.h>
#include <string>
#include <sys/wait.h>
#include <vector>

extern char **environ;

namespace rc {

/// Runs /usr/bin/python3 <ROCKCREEP_SOURCE_DIR>/scripts/plot.py with the
/// arguments (no shell, so paths need no quoting), its output on ours.
/// Returns the script's exit status, or -1 with the reason in problem if the
/// script or the interpreter is absent or could not be started.
inline int runPlotScript(const std::vector<std::string> &args, std::string &problem) {
  const std::string python = "/usr/bin/python3";
  const std::string script = std::string(ROCKCREEP_SOURCE_DIR) + "/scripts/plot.py";
  std::error_code error;
  if (!std::filesystem::is_regular_file(script, error)) {
    problem = script + " not found";
    return -1;
  }
  if (!std::filesystem::exists(python, error)) {
    problem = python + " not found";
    return -1;
  }
  std::vector<std::string> words = {python, script};
  words.insert(words.end(), args.begin(), args.end());
  std::vector<char *> argv;
  for (std::string &word : words) argv.push_back(word.data());
  argv.push_back(nullptr);
  std::fflush(stdout); // keep our output before the script's
  std::fflush(stderr);
  pid_t pid = 0;
  const int started = posix_spawn(&pid, python.c_str(), nullptr, nullptr, argv.data(), environ);
  if (started != 0) {
    problem = "cannot start " + python + ": " + std::strerror(started);
    return -1;
  }
  int status = 0;
  while (waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) {
      problem = std::string("waitpid: ") + std::strerror(errno);
      return -1;
    }
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  problem = "plot.py ended by signal " + std::to_string(WTERMSIG(status));
  return -1;
}

} // namespace rc
