// `rockcreep sweep FILE --collect` and `rockcreep analyze SWEEP_DIR`: every
// case of a sweep directory (DIR/sweep.json) in one table, the mean, standard
// deviation, count and standard error per group of seeds, and where the sweep
// varies test.stress_Pa the Eq. 15 fit per series (every other varied
// parameter fixed, e.g. one scale) on the group means weighted by their
// spread, and over two or more series of distinct d_max the Eq. 16 fits
// (analysis/creep_laws.h).
//
// Files written into DIR: sweep_cases.csv, sweep_groups.csv, sweep_fits.csv
// (when there are fits) and sweep_collect.json (all of it).
#pragma once

#include "analysis/creep_laws.h"

#include <nlohmann/json.hpp>

#include <optional>
#include <string>
#include <vector>

namespace rc {

/// The figures gathered per case, in column order.
const std::vector<std::string> &sweepFigureNames();

/// A figure's ensemble: over the group's complete cases where it is defined.
struct FigureStats {
  int count = 0;
  double mean = 0.0, sd = 0.0, se = 0.0; ///< sd: sample (n - 1), 0 for one case; se = sd / sqrt(n)
};

struct CollectedCase {
  int index = 0, group = 0;
  std::string name;
  std::uint64_t seed = 0;
  std::vector<std::pair<std::string, std::string>> parameters; ///< varied key, TOML value
  std::string status;                         ///< "complete", "running", "failed" or "missing"
  std::vector<std::optional<double>> figures; ///< as sweepFigureNames()
  std::optional<double> stress_Pa, d_max_m;   ///< test.stress_Pa, grading_max_size_m
};

struct CollectedGroup {
  int group = 0;
  std::vector<std::pair<std::string, std::string>> parameters;
  int cases = 0, complete = 0;
  std::vector<FigureStats> figures;
  std::optional<double> stress_Pa, d_max_m;
};

/// Eq. 15 over the groups of one series (same parameters but the stress).
struct SeriesFit {
  std::string series; ///< its parameters other than test.stress_Pa, "key=value ..." ("all" if none)
  std::optional<double> d_max_m;
  std::vector<int> groups;
  StressLawFit fit;
};

struct SweepCollection {
  std::string out_dir;
  nlohmann::json index; ///< sweep.json
  std::vector<CollectedCase> cases;
  std::vector<CollectedGroup> groups;
  std::vector<SeriesFit> fits;
  std::optional<SizeLawFit> size_law;
  std::vector<std::string> warnings; ///< cases missing or failed, series not fitted and why
};

/// Reads DIR/sweep.json and every case's manifest.json, summary.json (and
/// weibull.json). Throws ScenarioError if DIR holds no sweep.json.
SweepCollection collectSweep(const std::string &out_dir);

/// Writes the CSV files and sweep_collect.json into collection.out_dir.
void writeSweepCollection(const SweepCollection &collection);

/// For stdout: groups with mean +- sd (n), the Eq. 15 fits in the form of
/// the paper's Table 2 with intervals, and the Eq. 16 fits.
std::string sweepCollectionText(const SweepCollection &collection);

/// True if dir holds a sweep.json (a sweep directory).
bool isSweepDirectory(const std::string &dir);

} // namespace rc
