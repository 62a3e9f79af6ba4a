// `rockcreep compare`: reads finished run directories (one run, or a set whose
// immediate subdirectories are runs, e.g. several stress levels) and builds
// the side-by-side table of our results against a reference file
// (analysis/reference.h), with the metrics of analysis/compare.h.
//
// Rows, per oedometer run: psd_final_ks, psd_final_area_decades (and
// psd_initial_* when the reference has an initial psd) against the reference
// psd of that stage at the run's stress (within 1 %; else the only one of the
// stage); creep_rms against the creep curve at the run's stress;
// lambda_t_ratio against a [[lambda_t]] point at the run's stress, else
// against every [[lambda_t_fit]]. Per set with >= 2 oedometer stresses:
// lambda_t_fit_a, lambda_t_fit_b of our power-law fit against every reference
// fit; a collected sweep directory (sweep_collect.json) of two or more series
// (e.g. scales) has instead per series its weighted fit on the seed means
// against every reference fit and size law at the series' d_max, the
// intervals in the note. Per crushing run (and diameter of a size series): weibull_m and
// weibull_sigma0 against the [[crushing]] entry of that diameter (and A, s).
#pragma once

#include "analysis/reference.h"

#include <nlohmann/json.hpp>

#include <optional>
#include <string>
#include <vector>

namespace rc {

/// One row of the table. Value rows (weibull_m, lambda_t_ratio, ...) have ours
/// and reference, difference = ours - reference and ratio = ours / reference.
/// Distance rows (psd_*_ks, psd_*_area_decades, creep_rms) compare two curves:
/// ours and reference are null, difference is the distance, ratio null.
/// Null (nullopt) wherever a value is not available; the note says why.
struct ComparisonRow {
  std::string quantity; ///< e.g. "psd_final_ks", "weibull_m"
  std::string run;      ///< run directory, or the set directory for set rows
  std::optional<double> ours, reference, difference, ratio;
  std::string unit; ///< of ours, reference and difference; ratio is dimensionless
  std::string note; ///< which reference entry, the overlap range, ...
};

struct Comparison {
  std::string run_or_set;        ///< as given
  std::vector<std::string> runs; ///< absolute paths of the runs compared
  std::string reference;         ///< absolute path of the reference file
  std::vector<ComparisonRow> rows;
  std::vector<std::string> warnings; ///< runs skipped and why
};

/// The run directories of a run or a set: the directory itself if it has
/// manifest.json, else its immediate subdirectories that have one, sorted.
/// Runs whose status is not "complete" or whose kind is unknown are left out
/// with a warning. Throws ScenarioError if the directory does not exist or
/// holds no complete run.
std::vector<std::string> findRunDirectories(const std::string &run_or_set,
                                            std::vector<std::string> &warnings);

/// Another run or set as the reference (e.g. the same specimen with disk
/// cells): its PSD curves, creep curves (its steps, as points), lambda_t by
/// stress and crushing strengths.
Reference referenceFromRuns(const std::string &run_or_set, std::vector<std::string> &warnings);

/// Builds the comparison. Throws ScenarioError for unreadable run files.
Comparison compareWithReference(const std::string &run_or_set, const Reference &reference);

/// The table as aligned text, for stdout.
std::string comparisonText(const Comparison &comparison);

/// {"runs": [...], "reference": "...", "rows": [{"quantity", "run", "ours",
/// "reference", "difference", "ratio", "unit", "note"}, ...]} in that order;
/// missing values as JSON null.
nlohmann::ordered_json comparisonJson(const Comparison &comparison);

/// Writes out_dir/comparison.csv and out_dir/comparison.json (atomically),
/// creating out_dir. Empty cells in the CSV for nulls; text cells with commas
/// are quoted.
void writeComparison(const Comparison &comparison, const std::string &out_dir);

} // namespace rc
