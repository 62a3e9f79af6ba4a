// The oedometer_creep scenario kind's front end: one run or its resumption
// with streamed tables, checkpoints and stop signals, summary.json at the end,
// `analyze` of a finished run, and the checks before a run. Its parameters are
// in oedometer_params.cpp, the files it writes in oedometer_outputs.cpp.
#include "scenarios/oedometer_scenario.h"

#include "record/build_identity.h"
#include "record/checksum.h"
#include "record/csv_read.h"
#include "record/files.h"
#include "record/snapshot_tables.h"
#include "record/state_io.h"
#include "scenarios/common_params.h"
#include "scenarios/oedometer_outputs.h"
#include "scenarios/oedometer_params.h"
#include "scenarios/run_progress.h"
#include "scenarios/specimen.h"
#include "scenarios/stop_signals.h"
#include "units/stop_request.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <optional>
#include <tuple>
#include <unistd.h>

namespace rc {

namespace {

// checkpoint.bin: which build wrote it and what the run was (its parameters
// and seed, so a resume can tell it belongs here), how long creep.csv and
// events.csv were and their checksums there, the state; then the checksum of
// all of that (8 bytes), so damage anywhere is refused, not resumed.
constexpr char kCheckpointMagic[] = "rockcreep checkpoint 2"; // 2: build, checksums
constexpr char kCheckpointFile[] = "checkpoint.bin";
struct Checkpoint {
  std::string build; ///< BuildIdentity::text() of the build that wrote it
  std::string run;   ///< version, seed and parameters of the run
  std::uint64_t creep_rows = 0, creep_bytes = 0, creep_checksum = 0;
  std::uint64_t event_rows = 0, event_bytes = 0, event_checksum = 0;
  std::string state; ///< resumeOedometer's
};
template <class A> void serialize(A &a, Checkpoint &c) {
  a(c.build, c.run, c.creep_rows, c.creep_bytes, c.creep_checksum, c.event_rows, c.event_bytes,
    c.event_checksum, c.state);
}

// The window of the fixed-window lambda_t definitions from the manifest's
// parameters: numbers, or text from `analyze --set`; runs from before the
// keys existed get the defaults.
std::pair<double, double> lambdaWindow_s(const nlohmann::json &parameters) {
  auto read = [&](const char *key, double fallback) {
    if (!parameters.contains(key)) return fallback;
    const nlohmann::json &value = parameters.at(key);
    if (value.is_number()) return value.get<double>();
    const std::string text = value.is_string() ? value.get<std::string>() : "";
    std::size_t used = 0;
    double number = 0.0;
    try {
      number = std::stod(text, &used);
    } catch (const std::exception &) {
      used = 0;
    }
    if (used == 0 || used != text.size() || !(number > 0.0) || !std::isfinite(number))
      throw ScenarioError(
          fmt::format("key '{}': '{}' is not a time in s (> 0)", key, value.dump()));
    return number;
  };
  const double start_s = read("analysis.lambda_window_start_s", 1.0);
  const double end_s = read("analysis.lambda_window_end_s", 1e10);
  if (!(end_s > start_s))
    throw ScenarioError(fmt::format("keys 'analysis.lambda_window_start_s', "
                                    "'analysis.lambda_window_end_s': {} s to {} s is not a "
                                    "window (start < end)",
                                    start_s, end_s));
  return {start_s, end_s};
}

// analysis.collapse_window_ratio from the manifest's parameters (a number,
// or text from `analyze --set`); runs from before the key: 1.
double collapseWindowRatio(const nlohmann::json &parameters) {
  constexpr char key[] = "analysis.collapse_window_ratio";
  if (!parameters.contains(key)) return 1.0;
  const nlohmann::json &value = parameters.at(key);
  double ratio = value.is_number() ? value.get<double>() : NAN;
  if (value.is_string()) {
    const std::string text = value.get<std::string>();
    std::size_t used = 0;
    try {
      ratio = std::stod(text, &used);
    } catch (const std::exception &) {
      used = 0;
    }
    if (used != text.size()) ratio = NAN;
  }
  if (!(ratio > 0.0) || !std::isfinite(ratio))
    throw ScenarioError(
        fmt::format("key '{}': '{}' is not a ratio (a number > 0)", key, value.dump()));
  return ratio;
}

std::string runIdentity(const RunContext &context) {
  return fmt::format("{} seed {} {}", ROCKCREEP_VERSION, context.seed,
                     context.params.toJson().dump());
}

std::string checkpointBytes(const Checkpoint &checkpoint) {
  StateWriter writer;
  writer(std::string(kCheckpointMagic), checkpoint);
  writer(checksum(writer.bytes()));
  return writer.bytes();
}

Checkpoint readCheckpoint(const std::string &path) {
  namespace fs = std::filesystem;
  std::error_code error;
  const fs::file_status status = fs::status(path, error);
  if (!fs::exists(status))
    throw ScenarioError(fmt::format("{}: no checkpoint (the run stopped before its first event "
                                    "boundary, after loading): run it again",
                                    path));
  if (!fs::is_regular_file(status))
    throw ScenarioError(fmt::format("{}: not a regular file: not a checkpoint", path));
  std::ifstream in(path, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (!in.good() && !in.eof())
    throw ScenarioError(fmt::format("{}: cannot be read: not a checkpoint", path));
  const std::string damaged =
      fmt::format("{}: damaged: its checksum does not match its content (changed, cut or "
                  "added to after it was written); a resume from it cannot be trusted: restore "
                  "the file, or run again",
                  path);
  Checkpoint checkpoint;
  try {
    StateReader magic(bytes, path);
    if (magic.get<std::string>() != kCheckpointMagic)
      throw ScenarioError(path + ": not a rockcreep checkpoint of this version");
    std::uint64_t stored = 0;
    if (bytes.size() < sizeof stored) throw ScenarioError(damaged);
    std::memcpy(&stored, bytes.data() + bytes.size() - sizeof stored, sizeof stored);
    bytes.resize(bytes.size() - sizeof stored);
    if (checksum(bytes) != stored) throw ScenarioError(damaged);
    StateReader reader(bytes, path);
    reader.get<std::string>();
    reader(checkpoint);
    if (!reader.atEnd()) throw ScenarioError(damaged);
  } catch (const ScenarioError &) {
    throw;
  } catch (const std::runtime_error &error) { // the magic cut short
    throw ScenarioError(fmt::format("{} (not a checkpoint)", error.what()));
  }
  return checkpoint;
}

// The checkpoint of a run to resume, refused (ScenarioError, nothing written)
// if it is damaged, of another run, of another build (unless allowed), or if
// the rows of creep.csv and events.csv it relies on have changed since.
Checkpoint checkedCheckpoint(const RunContext &context) {
  namespace fs = std::filesystem;
  const fs::path out(context.out_dir);
  const std::string path = (out / kCheckpointFile).string();
  Checkpoint checkpoint = readCheckpoint(path);
  if (checkpoint.build != buildIdentity().text() && !context.allow_other_build)
    throw ScenarioError(fmt::format(
        "{}: written by another build ({}); this is {}: its continuation would not be the "
        "run's (same seed, same build, same results). Resume with that build, or give "
        "--allow-other-build to continue anyway",
        path, checkpoint.build, buildIdentity().text()));
  if (checkpoint.run != runIdentity(context))
    throw ScenarioError(fmt::format("{}: the checkpoint is of another run than the manifest's "
                                    "(version {}, seed {}, parameters)",
                                    path, ROCKCREEP_VERSION, context.seed));
  for (const auto &[name, bytes, sum, rows] :
       {std::tuple{"creep.csv", checkpoint.creep_bytes, checkpoint.creep_checksum,
                   checkpoint.creep_rows},
        std::tuple{"events.csv", checkpoint.event_bytes, checkpoint.event_checksum,
                   checkpoint.event_rows}}) {
    const std::string table = (out / name).string();
    std::ifstream in(table, std::ios::binary);
    if (!in || !fs::is_regular_file(table))
      throw ScenarioError(
          fmt::format("{}: missing: {} needs its first {} rows", table, path, rows));
    std::string prefix(bytes, '\0');
    in.read(prefix.data(), std::streamsize(bytes));
    if (std::uint64_t(in.gcount()) != bytes)
      throw ScenarioError(fmt::format("{}: {} bytes, fewer than the {} ({} rows) {} recorded: "
                                      "rows it needs are gone",
                                      table, in.gcount(), bytes, rows, path));
    if (checksum(prefix) != sum)
      throw ScenarioError(fmt::format(
          "{}: its first {} rows ({} bytes, which {} relies on) were changed since the "
          "checkpoint was written (checksum): a resume would carry them into the run; restore "
          "the file, or run again",
          table, rows, bytes, path));
  }
  return checkpoint;
}

// A resume continues from the checkpoint and never prepares again: what the
// preparation wrote, if deleted since, is made again (the same seed gives the
// same specimen); snapshots written after it, before the checkpoint, cannot be
// without running again, and are named in a warning.
void restoreBeforeCheckpoint(const RunContext &context, const OedometerDef &def,
                             const std::string &vtk_dir) {
  namespace fs = std::filesystem;
  const fs::path out(context.out_dir);
  std::vector<fs::path> products;
  if (!def.specimen_out.empty()) products.emplace_back(def.specimen_out);
  for (const char *name : {"initial", "prepared"}) {
    if (!def.tables_dir.empty())
      products.push_back(fs::path(def.tables_dir) / name / "fragments.csv");
    if (!vtk_dir.empty()) products.push_back(fs::path(vtk_dir) / (std::string(name) + ".vtp"));
  }
  std::vector<std::string> missing;
  for (const fs::path &product : products)
    if (!fs::exists(product)) missing.push_back(product.lexically_relative(out).string());
  const fs::path pvd = fs::path(vtk_dir) / "run.pvd";
  std::string pvd_text;
  if (!vtk_dir.empty() && fs::exists(pvd)) pvd_text = readInputFile(pvd.string(), "VTK collection");
  if (!missing.empty()) {
    std::fprintf(stderr,
                 "rockcreep: %s: %s missing: preparing the specimen again (the same seed) "
                 "to write them\n",
                 context.out_dir.c_str(), fmt::format("{}", fmt::join(missing, ", ")).c_str());
    prepareOedometer(def, context.seed, vtk_dir);
    if (!pvd_text.empty()) writeFileAtomic(pvd.string(), pvd_text); // the run's collection
    context.notes.warn(fmt::format("resume: {} had been deleted and were made again by preparing "
                                   "the specimen again",
                                   fmt::join(missing, ", ")));
  }
  // The snapshots the collection lists (their VTK files and tables) that are gone.
  std::vector<std::string> lost, names;
  for (std::size_t at = pvd_text.find("file=\""); at != std::string::npos;
       at = pvd_text.find("file=\"", at + 1)) {
    const std::size_t start = at + 6;
    const std::string file = pvd_text.substr(start, pvd_text.find('"', start) - start);
    if (!fs::exists(fs::path(vtk_dir) / file)) lost.push_back("vtk/" + file);
    std::string name = fs::path(file).stem().string(); // NAME, NAME_bonds, NAME_contacts
    for (const std::string suffix : {"_bonds", "_contacts"})
      if (name.size() > suffix.size() && name.ends_with(suffix))
        name.resize(name.size() - suffix.size());
    if (std::find(names.begin(), names.end(), name) == names.end()) names.push_back(name);
  }
  for (const std::string &name : names)
    if (!def.tables_dir.empty() && !fs::exists(fs::path(def.tables_dir) / name / "fragments.csv"))
      lost.push_back((fs::path("snapshots") / name).string() + "/");
  if (!lost.empty())
    context.notes.warn(fmt::format(
        "resume: {} (written before the checkpoint) are missing and cannot be made again without "
        "running the whole run again (rockcreep run --force)",
        fmt::join(lost, ", ")));
}

// One run or its continuation: creep.csv and events.csv grow a row at a time,
// checkpoints at event boundaries, a clean stop on SIGINT, SIGTERM, SIGUSR1.
void runOrResumeOedometer(const RunContext &context, bool resume) {
  namespace fs = std::filesystem;
  OedometerDef def = oedometerDef(context.params, context.scenario_file);
  const fs::path out(context.out_dir);
  if (context.params.flag("output.save_specimen"))
    def.specimen_out = (out / "specimen.json").string();
  const std::string vtk_dir = context.params.flag("output.vtk") ? (out / "vtk").string() : "";
  if (context.params.flag("output.tables")) def.tables_dir = (out / "snapshots").string();
  if (!vtk_dir.empty()) fs::create_directories(vtk_dir);

  const std::string creep_path = (out / "creep.csv").string(),
                    events_path = (out / "events.csv").string(),
                    checkpoint_path = (out / kCheckpointFile).string();
  const std::string identity = runIdentity(context);
  Checkpoint resumed;
  std::optional<LineAppender> creep_file, events_file;
  if (resume && !fs::exists(checkpoint_path)) {
    // Stopped before its first event boundary: nothing to continue, so the
    // same run from the start (the same seed and parameters, the same files).
    std::fprintf(stderr,
                 "rockcreep: %s: no checkpoint (the run stopped before its first event "
                 "boundary): running it again from the start\n",
                 context.out_dir.c_str());
    resume = false;
  }
  if (resume) {
    resumed = checkedCheckpoint(context);
    creep_file = LineAppender::cutTo(creep_path, resumed.creep_bytes);
    events_file = LineAppender::cutTo(events_path, resumed.event_bytes);
    restoreBeforeCheckpoint(context, def, vtk_dir);
  } else {
    fs::remove(checkpoint_path); // a checkpoint is of this run only
    creep_file = LineAppender::create(creep_path, detail::creepTable().headerText());
    events_file = LineAppender::create(events_path, detail::eventsTable().headerText());
  }

  // Progress: the stage and its figures on stderr, and to the caller's hook.
  RunProgress progress(!context.quiet, context.progress, def.end_time_s, def.max_events);
  OedometerHooks hooks;
  hooks.stage = [&](const char *stage, long steps, double gap_m) {
    progress.stage(stage, steps, gap_m);
  };
  hooks.progress = [&](const OedometerResult &r) { progress.equilibrium(r); };
  std::uint64_t creep_rows = resumed.creep_rows, event_rows = resumed.event_rows;
  hooks.rows = [&](const std::vector<FailureRow> &failures, const CreepRow &row) {
    CsvTable events = detail::eventsTable(), creep = detail::creepTable();
    for (const FailureRow &f : failures) detail::addRow(events, f);
    detail::addRow(creep, row);
    events_file->append(events.rowsText());
    creep_file->append(creep.rowsText());
    event_rows += failures.size();
    ++creep_rows;
  };
  // Checkpoints: at the first boundary (after loading, often the longest
  // stretch), then by failures and minutes, and on a stop signal; only at
  // the boundaries where the world is made again (eventBoundary).
  const std::int64_t every_failures = context.params.integer("checkpoint.every_failures");
  const double every_s = 60.0 * context.params.number("checkpoint.every_minutes");
  bool any_checkpoint = resume;
  double checkpoint_s = 0.0;
  int checkpoints_written = 0;
  std::size_t checkpoint_bytes = 0;
  std::uint64_t last_events = event_rows;
  auto last_time = std::chrono::steady_clock::now();
  // The rows on disk at the last boundary: a checkpoint of its state counts them.
  Checkpoint rows_at_boundary;
  auto rowsNow = [&] {
    Checkpoint rows;
    rows.creep_rows = creep_rows;
    rows.creep_bytes = creep_file->sizeBytes();
    rows.creep_checksum = creep_file->checksum();
    rows.event_rows = event_rows;
    rows.event_bytes = events_file->sizeBytes();
    rows.event_checksum = events_file->checksum();
    return rows;
  };
  auto writeCheckpoint = [&](Checkpoint checkpoint, const std::string &state) {
    const auto started = std::chrono::steady_clock::now();
    // The rows the checkpoint counts are on disk before it is.
    creep_file->sync();
    events_file->sync();
    checkpoint.build = buildIdentity().text();
    checkpoint.run = identity;
    checkpoint.state = state;
    const std::string bytes = checkpointBytes(checkpoint);
    writeFileAtomic(checkpoint_path, bytes);
    syncFile(checkpoint_path);
    checkpoint_s +=
        std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    ++checkpoints_written;
    checkpoint_bytes = bytes.size();
    any_checkpoint = true;
    last_events = checkpoint.event_rows;
    last_time = std::chrono::steady_clock::now();
  };
  hooks.boundary = [&](const std::function<std::string()> &state) {
    const int signal = StopSignals::received();
    const double since_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - last_time).count();
    const bool due = !any_checkpoint ||
                     (every_failures > 0 && event_rows >= last_events + every_failures) ||
                     (every_s > 0.0 && since_s >= every_s) || signal != 0;
    rows_at_boundary = rowsNow();
    if (!due) return false;
    writeCheckpoint(rows_at_boundary, state());
    return signal != 0;
  };
  // Unstable: the last boundary's state and the rows on disk there make a
  // checkpoint; the rows of the events since are cut off.
  std::uint64_t last_good_events = 0;
  hooks.unstable = [&](const std::string &last_good_state, const std::string &) {
    writeCheckpoint(rows_at_boundary, last_good_state);
    creep_file = LineAppender::cutTo(creep_path, rows_at_boundary.creep_bytes);
    events_file = LineAppender::cutTo(events_path, rows_at_boundary.event_bytes);
    last_good_events = rows_at_boundary.event_rows;
  };

  const OedometerResult result = [&] {
    try {
      return resume ? resumeOedometer(def, resumed.state, checkpoint_path, vtk_dir, hooks)
                    : runOedometer(def, context.seed, vtk_dir, hooks);
    } catch (const StopNow &stop) {
      // The rows after the last checkpoint are cut off again by a resume.
      const char *name = StopSignals::name(stop.signal);
      throw RunInterrupted(
          any_checkpoint
              ? fmt::format("stopped at once by {}; the checkpoint {} of the event boundary after "
                            "{} failures is kept: continue with `rockcreep resume {}`",
                            name, checkpoint_path, last_events, context.out_dir)
              : fmt::format("stopped at once by {} before the first event boundary (in "
                            "preparation or loading): no checkpoint; `rockcreep resume {}` "
                            "starts the run again",
                            name, context.out_dir),
          name, int(last_events));
    } catch (const UnstableError &error) {
      if (!any_checkpoint)
        throw std::runtime_error(fmt::format(
            "numerically unstable before the first event boundary (preparation or loading): {}",
            error.what()));
      throw std::runtime_error(
          fmt::format("numerically unstable: {}; the last good state (the event boundary after {} "
                      "failures) is in {}, and creep.csv and events.csv end there",
                      error.what(), last_good_events, checkpoint_path));
    }
  }();
  progress.finish();
  if (result.interrupted) {
    const int signal = StopSignals::received();
    throw RunInterrupted(
        fmt::format("interrupted by {} at {} failures, creep time {:.6g} s; checkpoint {} "
                    "written: continue with `rockcreep resume {}`",
                    StopSignals::name(signal), result.failures.size(),
                    result.creep.empty() ? 0.0 : result.creep.back().time_s, checkpoint_path,
                    context.out_dir),
        StopSignals::name(signal), int(result.failures.size()));
  }
  if (result.particles == 0 || result.creep.empty())
    throw std::runtime_error("the specimen has no particles: nothing to test");

  if (def.probe_defect) detail::writeDefectCsv(result.defects, (out / "defect.csv").string());

  const auto [window_start_s, window_end_s] = lambdaWindow_s(context.params.toJson());
  const CompressibilityIndex index = compressibilityIndex(result, window_start_s, window_end_s);
  int subcritical = 0, critical = 0, local = 0, mixed = 0;
  for (const FailureRow &f : result.failures) {
    (f.kind == "subcritical" ? subcritical : critical)++;
    local += f.pattern == "vertex chip";
    mixed += f.pattern == "mixed";
  }
  nlohmann::json summary;
  summary["particles"] = result.particles;
  summary["cells"] = result.cells;
  summary["solid_area_m2"] = result.solid_area_m2;
  summary["grading_max_size_m"] = gradingMaxSize_m(def.grading); // d_max of Eq. 16
  summary["preparation_porosity"] = result.preparation_porosity;
  summary["preparation"] = {{"mode", toString(def.preparation)},
                            {"target_porosity", def.target_porosity},
                            {"porosity", result.preparation_porosity},
                            {"steps", result.preparation_steps},
                            {"end_stress_Pa", result.preparation_end_stress_Pa}};
  summary["initial_height_m"] = result.initial_height_m;
  summary["instantaneous_strain"] = result.instantaneous_strain;
  summary["instantaneous_elastic_strain"] = result.instantaneous_elastic_strain;
  summary["creep_strain"] = result.final_strain - result.instantaneous_strain;
  summary["final_strain"] = result.final_strain;
  summary["end_time_s"] = result.end_time_s;
  summary["stop_reason"] = result.stop_reason;
  detail::writeCompressibilityIndex(index, summary);
  summary["water"] = detail::waterSummary(result.creep, result.end_time_s,
                                          context.params.number("analysis.collapse_window_ratio"));
  summary["failures"] = {{"critical", critical},
                         {"subcritical", subcritical},
                         {"vertex_chip", local},
                         {"split", int(result.failures.size()) - local - mixed},
                         {"mixed", mixed}};
  summary["clusters_broken"] = result.creep.empty() ? 0 : result.creep.back().clusters_broken;
  summary["clusters_broken_instantaneous"] = [&] {
    int broken = 0;
    for (const CreepRow &r : result.creep)
      if (r.kind == "loading" || r.kind == "critical")
        broken = r.clusters_broken;
      else
        break;
    return broken;
  }();
  summary["equilibria_at_step_cap"] = result.warnings_step_cap;
  summary["creep_rows"] = result.creep.size(); // analyze checks the tables against these
  summary["events_rows"] = result.failures.size();
  const RelaxCounts &relax = result.relax_counts;
  summary["relaxation"] = {{"profile", toString(def.relax.profile)},
                           {"events", relax.events},
                           {"no_settle", relax.skipped},
                           {"neighbourhood", relax.local},
                           {"whole_specimen", relax.global},
                           {"neighbourhood_rounds", relax.rounds},
                           {"neighbourhood_fragments_max", relax.region_fragments_max},
                           {"neighbourhood_fragments_mean",
                            relax.local ? double(relax.region_fragments_sum) / relax.local : 0.0}};
  summary["run_time_s"] = {
      {"preparation", result.preparation_time_s}, // wall times all here: a resume differs
      {"equilibration", result.time_settling_s},
      {"relaxations_after_failures", result.time_relaxing_s},
      {"contact_forces", result.time_contacts_s},
      {"bond_solves", result.time_bonds_s},
      {"crack_evaluation", result.time_cracks_s},
      {"world_rebuild", result.time_rebuild_s},
      {"world_rebuilds", result.rebuilds},
      {"checkpoints", checkpoint_s},
      {"checkpoints_written", checkpoints_written},
      {"checkpoint_bytes", checkpoint_bytes}};
  summary["psd"] = detail::writePsdOutputs(out, result.fragments_prepared, result.fragments_final,
                                           def.sieve_size);
  writeJson((out / "summary.json").string(), summary);
  fs::remove(checkpoint_path); // complete: nothing to resume
  // A result with non-finite numbers cannot be trusted: written, but failed.
  for (std::size_t i = 0; i < result.creep.size(); ++i) {
    const CreepRow &r = result.creep[i];
    for (const auto &[column, value] :
         {std::pair{"time_s", r.time_s}, std::pair{"axial_strain", r.axial_strain},
          std::pair{"porosity", r.porosity}, std::pair{"platen_stress_Pa", r.platen_stress_Pa},
          std::pair{"max_overlap_m", r.max_overlap_m}, std::pair{"rigid_strain", r.rigid_strain},
          std::pair{"elastic_strain", r.elastic_strain}})
      if (!std::isfinite(value))
        throw std::runtime_error(
            fmt::format("creep.csv row {}: {} is {} (not finite)", i + 1, column, value));
  }
  RunNotes &notes = context.notes;
  notes.counts["equilibria_at_step_cap"] = result.warnings_step_cap;
  if (result.warnings_step_cap > 0)
    notes.warn(fmt::format("{} of {} equilibria stopped at numerics.max_settle_steps = {} before "
                           "the equilibrium criteria held (summary.json equilibria_at_step_cap)",
                           result.warnings_step_cap, result.creep.size() + 1,
                           def.relax.max_settle_steps));
  if (result.stop_reason == "event cap") {
    notes.stopped = "max_events";
    notes.warn(fmt::format("the run stopped at test.max_events = {} failures, at creep time {:g} "
                           "s: the creep (or the instantaneous cascade) was not finished",
                           def.max_events, result.end_time_s));
  }
}

void runOedometerScenario(const RunContext &context) {
  runOrResumeOedometer(context, false);
}

void resumeOedometerScenario(const RunContext &context) {
  runOrResumeOedometer(context, true);
}

void checkOedometerResume(const RunContext &context) {
  checkedCheckpoint(context);
}

} // namespace

namespace {

// A table cut at a line end reads as a shorter run: creep.csv and events.csv
// must have the rows summary.json recorded (runs from before it recorded them:
// events as its failure counts, and creep.csv ending at an "end" row unless
// the event cap stopped the run).
void checkTablesComplete(const std::string &run_dir, const CsvData &creep,
                         const nlohmann::json &summary) {
  namespace fs = std::filesystem;
  const CsvData events = readCsv((fs::path(run_dir) / "events.csv").string());
  if (summary.contains("creep_rows") && summary["creep_rows"].is_number_unsigned()) {
    expectRowCount(creep, summary["creep_rows"].get<std::size_t>(), "summary.json creep_rows");
  } else if (summary.value("stop_reason", "") != "event cap" &&
             creep.rows.back()[std::size_t(creep.column("kind"))] != "end") {
    throw ScenarioError(fmt::format("{}: the last row is not the 'end' row: the table is "
                                    "truncated",
                                    creep.path));
  }
  if (summary.contains("events_rows") && summary["events_rows"].is_number_unsigned()) {
    expectRowCount(events, summary["events_rows"].get<std::size_t>(), "summary.json events_rows");
  } else if (summary.contains("failures") && summary["failures"].is_object()) {
    const nlohmann::json &f = summary["failures"];
    expectRowCount(events, f.value("critical", 0) + f.value("subcritical", 0),
                   "summary.json failures (critical + subcritical)");
  }
}

} // namespace

// Recomputes the lambda_t figures of summary.json from creep.csv, and the PSD
// files and measures from the prepared and final fragments.csv.
void analyzeOedometer(const std::string &run_dir, const nlohmann::json &manifest) {
  namespace fs = std::filesystem;
  const CsvData table = readCsv((fs::path(run_dir) / "creep.csv").string());
  const int time = table.column("time_s"), strain = table.column("axial_strain"),
            kind = table.column("kind");
  // Runs from before the humidity column: RH_ref throughout.
  const auto humidity_column =
      std::find(table.header.begin(), table.header.end(), "relative_humidity");
  const int humidity =
      humidity_column == table.header.end() ? -1 : int(humidity_column - table.header.begin());
  OedometerResult result;
  for (std::size_t i = 0; i < table.rows.size(); ++i) {
    CreepRow r;
    r.time_s = table.number(i, time);
    r.axial_strain = table.number(i, strain);
    r.kind = table.rows[i][std::size_t(kind)];
    if (humidity >= 0) r.relative_humidity = table.number(i, humidity);
    result.creep.push_back(r);
  }
  if (result.creep.empty()) throw ScenarioError(table.path + ": no rows");
  result.end_time_s = result.creep.back().time_s;
  result.final_strain = result.creep.back().axial_strain;
  const std::string summary_path = (fs::path(run_dir) / "summary.json").string();
  nlohmann::json summary;
  {
    std::ifstream in(summary_path);
    if (!in) throw ScenarioError(summary_path + ": cannot open");
    summary = nlohmann::json::parse(in, nullptr, false);
    if (!summary.is_object()) throw ScenarioError(summary_path + ": not a JSON object");
  }
  checkTablesComplete(run_dir, table, summary);
  result.stop_reason = summary.value("stop_reason", "");
  const auto [window_start_s, window_end_s] = lambdaWindow_s(manifest.at("parameters"));
  const CompressibilityIndex index = compressibilityIndex(result, window_start_s, window_end_s);
  detail::writeCompressibilityIndex(index, summary);
  summary["water"] = detail::waterSummary(result.creep, result.end_time_s,
                                          collapseWindowRatio(manifest.at("parameters")));

  // d_max of the specified grading, for runs from before it was recorded.
  if (!summary.contains("grading_max_size_m")) {
    try {
      summary["grading_max_size_m"] =
          manifest.value("/parameters/sample.scale"_json_pointer, 1.0) *
          gradingMaxSize_m(readGradingCsv(resolveScenarioPath(
              manifest.value("scenario_file", ""),
              manifest.value("/parameters/sample.grading_csv"_json_pointer, ""))));
    } catch (const ScenarioError &) {
      // the grading file has moved: no d_max (compare then skips Eq. 16)
    }
  }

  // PSD files and measures from the fragment tables (runs with output.tables).
  const fs::path snapshots = fs::path(run_dir) / "snapshots";
  if (fs::exists(snapshots / "prepared" / "fragments.csv") &&
      fs::exists(snapshots / "final" / "fragments.csv")) {
    const std::string sieve_text =
        manifest.value("/parameters/output.sieve_size"_json_pointer, "equivalent_diameter");
    SieveSize sieve;
    if (!parseSieveSize(sieve_text, sieve))
      throw ScenarioError(fmt::format(
          "key 'output.sieve_size': '{}' is not equivalent_diameter or min_feret", sieve_text));
    summary["psd"] = detail::writePsdOutputs(
        run_dir, readFragmentsCsv((snapshots / "prepared" / "fragments.csv").string()),
        readFragmentsCsv((snapshots / "final" / "fragments.csv").string()), sieve);
  }
  writeJson(summary_path, summary);
}

namespace {

/// Above this a stress is no rockfill test: intact limestone crushes at 50-200 MPa.
constexpr double kRockStrength_Pa = 1e8;

// Legal values that together make no physical sense: warned before work (the
// warnings go into the manifest), since each may be meant.
void warnImplausible(const RunContext &context, const OedometerDef &def) {
  const ParamSet &p = context.params;
  RunNotes &notes = context.notes;
  if (def.stress_Pa < def.preparation_stress_Pa)
    notes.warn(fmt::format(
        "{}: test.stress_Pa = {:g} Pa is below sample.preparation_stress_Pa = {:g} Pa: the "
        "specimen is unloaded, not loaded, before creep (stresses are in Pa: 1.14 MPa is 1.14e6)",
        p.origins({"test.stress_Pa", "sample.preparation_stress_Pa"}), def.stress_Pa,
        def.preparation_stress_Pa));
  for (const auto &[key, value] :
       {std::pair{"sample.preparation_stress_Pa", def.preparation_stress_Pa},
        std::pair{"test.stress_Pa", def.stress_Pa}})
    if (value > kRockStrength_Pa)
      notes.warn(fmt::format("{}: {} = {:g} Pa is above {:g} Pa, more than intact rock bears "
                             "(stresses are in Pa: 1.14 MPa is 1.14e6)",
                             p.origins({key}), key, value, kRockStrength_Pa));
  // The specimen's own weight against the platen's stress: a tall or scaled-up
  // specimen is no longer loaded evenly (sample.scale = 1000 makes it 60 m tall).
  const double weight_Pa =
      (1.0 - def.target_porosity) * def.density_kg_per_m3 * def.gravity_m_per_s2 * def.height_m;
  if (weight_Pa > 0.5 * def.stress_Pa)
    notes.warn(fmt::format(
        "{}: the specimen's own weight, (1 - n) rho g H = {:.3g} Pa at H = {:g} m, is more than "
        "half of test.stress_Pa = {:g} Pa: the stress is far from uniform over its height",
        p.origins({"sample.height_m", "sample.scale", "test.stress_Pa"}), weight_Pa, def.height_m,
        def.stress_Pa));
}

} // namespace

// Before the run directory: the grading, the plausibility of the specimen,
// and a saved specimen's contents.
void checkOedometerInputs(const RunContext &context) {
  const OedometerDef def = oedometerDef(context.params, context.scenario_file);
  try {
    lambdaWindow_s(context.params.toJson()); // start < end
  } catch (const ScenarioError &error) {
    throw ScenarioError(fmt::format(
        "{}: {}",
        context.params.origins({"analysis.lambda_window_start_s", "analysis.lambda_window_end_s"}),
        error.what()));
  }
  warnImplausible(context, def);
  if (def.specimen_in.empty()) return;
  double region_height_m = 0.0;
  readSpecimen(def, region_height_m);
}

ScenarioKind oedometerScenarioKind() {
  return {"oedometer_creep",
          "confined specimen under constant vertical stress; event-driven creep of virtual cracks "
          "(paper Sect. 5)",
          detail::oedometerParams,
          runOedometerScenario,
          detail::deriveOedometerParams,
          analyzeOedometer,
          resumeOedometerScenario,
          checkOedometerInputs,
          {"output.sieve_size", "analysis.lambda_window_start_s", "analysis.lambda_window_end_s",
           "analysis.collapse_window_ratio"},
          checkOedometerResume};
}

} // namespace rc
