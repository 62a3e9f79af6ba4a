#include "cli/plot_script.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <spawn.h>
#include <sys/wait.h>

extern char **environ;

namespace rc {

int runPlotScript(const std::vector<std::string> &args, std::string &problem) {
  const std::string python = ROCKCREEP_PYTHON;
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
