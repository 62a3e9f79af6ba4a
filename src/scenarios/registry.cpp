#include "scenarios/registry.h"

#include "record/files.h"
#include "scenarios/crush_scenario.h"
#include "scenarios/oedometer_scenario.h"

#include <fmt/format.h>

#include <chrono>
#include <ctime>
#include <filesystem>
#include <fstream>

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

namespace rc {

const std::vector<ScenarioKind> &scenarioKinds() {
  static const std::vector<ScenarioKind> kinds = {oedometerScenarioKind(), crushScenarioKind()};
  return kinds;
}

const ScenarioKind *findScenarioKind(const std::string &name) {
  for (const ScenarioKind &kind : scenarioKinds())
    if (kind.name == name) return &kind;
  return nullptr;
}

namespace {

// The kind's parameters and the run seed.
ParamSet parameterTable(const ScenarioKind &kind) {
  std::vector<ParamSpec> specs = kind.params();
  specs.insert(specs.begin(), ParamSpec{"seed",
                                        "",
                                        "run seed: same seed, same build, same results",
                                        std::int64_t(1),
                                        0,
                                        4294967295.0,
                                        {}});
  return ParamSet(std::move(specs));
}

std::string utcNow() {
  const std::time_t now = std::time(nullptr);
  char stamp[32];
  std::strftime(stamp, sizeof stamp, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
  return stamp;
}

// Calls the kind with the manifest kept up to date: "running" now, then
// "complete", "failed" with the error, or "interrupted".
void runTracked(const std::string &manifest_path, nlohmann::json &manifest,
                const std::function<void()> &work) {
  manifest["status"] = "running";
  writeJson(manifest_path, manifest);
  const auto start = std::chrono::steady_clock::now();
  try {
    work();
  } catch (const RunInterrupted &stop) {
    manifest["status"] = "interrupted";
    manifest["interrupted"] = {
        {"signal", stop.signal_name}, {"events", stop.events}, {"utc", utcNow()}};
    writeJson(manifest_path, manifest);
    throw;
  } catch (const std::exception &error) {
    manifest["status"] = "failed";
    manifest["error"] = error.what();
    writeJson(manifest_path, manifest);
    throw;
  }
  manifest["wall_time_s"] =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  manifest["status"] = "complete";
  writeJson(manifest_path, manifest);
}

// Held while a process runs or resumes a run directory (released by the
// system when the process ends, however it ends): a resume cannot start on a
// run that is still going, whatever its manifest says.
class RunLock {
public:
  explicit RunLock(const std::string &run_dir) {
    const std::string path = (std::filesystem::path(run_dir) / "run.lock").string();
    fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd_ < 0) throw std::runtime_error(fmt::format("cannot open '{}'", path));
    if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
      ::close(fd_);
      throw ScenarioError(
          fmt::format("{}: another rockcreep process is running this run directory", run_dir));
    }
  }
  ~RunLock() { ::close(fd_); }
  RunLock(const RunLock &) = delete;
  RunLock &operator=(const RunLock &) = delete;

private:
  int fd_ = -1;
};

nlohmann::json readManifest(const std::string &manifest_path) {
  std::ifstream in(manifest_path);
  if (!in) throw ScenarioError(fmt::format("{}: no manifest: not a run directory", manifest_path));
  nlohmann::json manifest;
  try {
    in >> manifest;
  } catch (const nlohmann::json::exception &e) {
    throw ScenarioError(fmt::format("{}: not JSON: {}", manifest_path, e.what()));
  }
  return manifest;
}

} // namespace

RunContext resolveScenario(const std::string &file, const std::vector<std::string> &overrides,
                           const std::string &out_dir) {
  const std::string kind_name = readScenarioKind(file);
  const ScenarioKind *kind = findScenarioKind(kind_name);
  if (!kind) {
    std::string known;
    for (const ScenarioKind &k : scenarioKinds()) known += " \"" + k.name + "\"";
    throw ScenarioError(
        fmt::format("{}: unknown scenario kind '{}' (known:{})", file, kind_name, known));
  }
  RunContext context{parameterTable(*kind), 1, file, out_dir, false};
  context.params.loadFile(file, kind_name);
  for (const std::string &assignment : overrides) context.params.applyOverride(assignment);
  if (kind->derive) kind->derive(context.params);
  context.seed = std::uint64_t(context.params.integer("seed"));
  return context;
}

void runScenario(const ScenarioKind &kind, const RunContext &context) {
  namespace fs = std::filesystem;
  fs::create_directories(context.out_dir);
  const std::string manifest_path = (fs::path(context.out_dir) / "manifest.json").string();
  nlohmann::json manifest;
  manifest["program"] = "rockcreep";
  manifest["version"] = ROCKCREEP_VERSION;
  manifest["kind"] = kind.name;
  manifest["scenario_file"] = context.scenario_file;
  if (!context.scenario_file.empty()) // where a resume finds it, from any directory
    manifest["scenario_file_absolute"] = fs::absolute(context.scenario_file).string();
  manifest["seed"] = context.seed;
  manifest["parameters"] = context.params.toJson();
  manifest["started_utc"] = utcNow();
  const RunLock lock(context.out_dir);
  runTracked(manifest_path, manifest, [&] { kind.run(context); });
}

void resumeRun(const std::string &run_dir, bool quiet) {
  namespace fs = std::filesystem;
  const std::string manifest_path = (fs::path(run_dir) / "manifest.json").string();
  nlohmann::json manifest = readManifest(manifest_path);
  const RunLock lock(run_dir);
  const std::string status = manifest.value("status", "");
  if (status == "complete")
    throw ScenarioError(fmt::format("{}: the run is complete: nothing to resume", manifest_path));
  if (status != "interrupted" && status != "running" && status != "failed")
    throw ScenarioError(fmt::format("{}: status '{}' cannot be resumed", manifest_path, status));
  const ScenarioKind *kind = findScenarioKind(manifest.value("kind", ""));
  if (!kind || !kind->resume)
    throw ScenarioError(fmt::format("{}: runs of kind '{}' cannot be resumed", manifest_path,
                                    manifest.value("kind", "")));
  // The values the run used, whatever its scenario file says now.
  RunContext context{parameterTable(*kind), 1,
                     manifest.value("scenario_file_absolute", manifest.value("scenario_file", "")),
                     run_dir, quiet};
  const nlohmann::json &recorded = manifest["parameters"];
  for (const ParamSpec &spec : context.params.specs()) {
    if (!recorded.contains(spec.key))
      throw ScenarioError(
          fmt::format("{}: parameter '{}' is not recorded", manifest_path, spec.key));
    try {
      std::visit(
          [&](const auto &type) {
            using Value = std::decay_t<decltype(type)>;
            context.params.set(spec.key, recorded[spec.key].get<Value>(), manifest_path);
          },
          spec.value);
    } catch (const nlohmann::json::exception &) {
      throw ScenarioError(
          fmt::format("{}: parameter '{}' has the wrong type", manifest_path, spec.key));
    }
  }
  context.seed = std::uint64_t(context.params.integer("seed"));
  manifest.erase("error");
  manifest.erase("interrupted");
  manifest["resumed_utc"].push_back(utcNow());
  runTracked(manifest_path, manifest, [&] { kind->resume(context); });
}

void analyzeRun(const std::string &run_dir, const std::vector<std::string> &overrides) {
  namespace fs = std::filesystem;
  const std::string manifest_path = (fs::path(run_dir) / "manifest.json").string();
  nlohmann::json manifest = readManifest(manifest_path);
  if (manifest.value("status", "") != "complete")
    throw ScenarioError(fmt::format("{}: the run is not complete (status '{}')", manifest_path,
                                    manifest.value("status", "")));
  const ScenarioKind *kind = findScenarioKind(manifest.value("kind", ""));
  if (!kind || !kind->analyze)
    throw ScenarioError(
        fmt::format("{}: kind '{}' has no analysis", manifest_path, manifest.value("kind", "")));
  // Analysis options (e.g. output.sieve_size) replace the recorded values for
  // this analysis only; the manifest keeps what the run used.
  for (const std::string &assignment : overrides) {
    const auto equals = assignment.find('=');
    const std::string key = assignment.substr(0, equals);
    if (equals == std::string::npos || !manifest["parameters"].contains(key))
      throw ScenarioError(fmt::format("--set '{}': expected key=value with a key of this run's "
                                      "parameters",
                                      assignment));
    manifest["parameters"][key] = assignment.substr(equals + 1);
  }
  kind->analyze(run_dir, manifest);
}

} // namespace rc
