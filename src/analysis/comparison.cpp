// Reading finished runs and building the comparison table against a reference.
#include "analysis/comparison.h"

#include "analysis/compare.h"
#include "analysis/weibull.h"
#include "record/csv_read.h"
#include "record/files.h"
#include "units/input_error.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>

namespace rc {

namespace {

namespace fs = std::filesystem;

constexpr double kMatchTolerance = 0.01; // stresses, diameters, A and s: within 1 %
constexpr int kCreepPoints = 200;

bool close(double a, double b) {
  return std::abs(a - b) <= kMatchTolerance * std::max(std::abs(a), std::abs(b));
}

std::string absolutePath(const std::string &path) {
  fs::path p = fs::absolute(fs::path(path)).lexically_normal();
  if (p.filename().empty() && p.has_parent_path()) p = p.parent_path(); // trailing slash
  return p.string();
}

std::string mpa(double stress_Pa) {
  return fmt::format("{:.4g} MPa", stress_Pa / 1e6);
}

std::string mm(double size_m) {
  return fmt::format("{:.4g} mm", size_m * 1e3);
}

nlohmann::json readJsonFile(const std::string &path) {
  std::ifstream in(path);
  if (!in) throw ScenarioError(fmt::format("{}: cannot open", path));
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception &error) {
    throw ScenarioError(fmt::format("{}: not JSON: {}", path, error.what()));
  }
}

std::optional<double> jsonNumber(const nlohmann::json &object, const std::string &key) {
  if (!object.is_object()) return std::nullopt;
  const auto it = object.find(key);
  if (it == object.end() || !it->is_number()) return std::nullopt;
  return it->get<double>();
}

std::optional<double> parameter(const nlohmann::json &manifest, const std::string &key) {
  const auto it = manifest.find("parameters");
  if (it == manifest.end()) return std::nullopt;
  return jsonNumber(*it, key);
}

// Our PSD file (size_m, percent_passing); nullopt if absent. Sizes must not
// decrease; repeated sizes keep the largest percentage (passing is <= size).
std::optional<PsdCurve> readOurPsd(const fs::path &path) {
  if (!fs::exists(path)) return std::nullopt;
  const CsvData table = readCsv(path.string());
  const int size = table.column("size_m"), passing = table.column("percent_passing");
  PsdCurve curve;
  for (std::size_t i = 0; i < table.rows.size(); ++i) {
    const double s = table.number(i, size), p = table.number(i, passing);
    if (!std::isfinite(s) || !(s > 0.0) || !std::isfinite(p)) continue;
    if (!curve.size_m.empty() && s < curve.size_m.back())
      throw ScenarioError(
          fmt::format("{}:{}: size_m decreases (sizes must increase)", table.path, i + 2));
    if (!curve.size_m.empty() && s == curve.size_m.back()) {
      curve.percent_passing.back() = std::max(curve.percent_passing.back(), p);
      continue;
    }
    curve.size_m.push_back(s);
    curve.percent_passing.push_back(p);
  }
  if (curve.size_m.empty()) return std::nullopt;
  return curve;
}

// Our creep curve from creep.csv as steps: creep strain = axial strain minus
// the instantaneous strain, that of the last row at t = 0 (the loading and the
// cascade of critical failures it set off), as summary.json counts it.
struct OurCreep {
  CreepCurve steps;
  std::string note;
};
std::optional<OurCreep> readOurCreep(const fs::path &path) {
  if (!fs::exists(path)) return std::nullopt;
  const CsvData table = readCsv(path.string());
  const int time = table.column("time_s"), strain = table.column("axial_strain");
  if (table.rows.empty()) return std::nullopt;
  std::size_t start = 0;
  while (start + 1 < table.rows.size() && table.number(start + 1, time) == 0.0) ++start;
  OurCreep out;
  if (table.number(start, time) != 0.0)
    out.note = "no rows at t = 0 in creep.csv: strain relative to the first row; ";
  const double base = table.number(start, strain);
  for (std::size_t i = start; i < table.rows.size(); ++i) {
    const double t = table.number(i, time);
    if (!out.steps.time_s.empty() && t < out.steps.time_s.back())
      throw ScenarioError(fmt::format("{}:{}: time_s decreases", table.path, i + 2));
    out.steps.time_s.push_back(t);
    out.steps.creep_strain.push_back(table.number(i, strain) - base);
  }
  return out;
}

ComparisonRow valueRow(std::string quantity, const std::string &run, std::optional<double> ours,
                       std::optional<double> reference, std::string unit, std::string note) {
  ComparisonRow row{std::move(quantity), run, ours, reference, {}, {}, std::move(unit),
                    std::move(note)};
  if (ours && reference) {
    row.difference = *ours - *reference;
    if (*reference != 0.0) row.ratio = *ours / *reference;
  }
  return row;
}

ComparisonRow distanceRow(std::string quantity, const std::string &run,
                          std::optional<double> distance, std::string unit, std::string note) {
  return {std::move(quantity), run, {}, {}, distance, {}, std::move(unit), std::move(note)};
}

std::string stressText(const std::optional<double> &stress_Pa) {
  return stress_Pa ? "at " + mpa(*stress_Pa) : "no stress given";
}

// --------------------------------------------------------------- oedometer

// A reference grading must share sizes with the run's: a largest size more
// than kSizeRangeFactor from the run's is a file in another unit (mm as m,
// say) or of another specimen, and its distance would look like a result.
constexpr double kSizeRangeFactor = 10.0;

void checkSizesOverlap(const std::string &reference_path, const ReferencePsd &reference,
                       const PsdCurve &ours, const fs::path &ours_path) {
  if (reference.size_m.empty() || ours.size_m.empty()) return;
  const double ref_max = reference.size_m.back(), our_max = ours.size_m.back();
  if (ref_max <= kSizeRangeFactor * our_max && ref_max * kSizeRangeFactor >= our_max) return;
  throw ScenarioError(fmt::format(
      "{}:{}: key 'size_m' of psd '{}': largest size {:g} m, but the run's grading ({}) reaches "
      "{:g} m: more than {:g} times apart (sizes are in metres, 5 mm is 0.005; a reference of "
      "another specimen compares with runs of that specimen)",
      reference_path, reference.line, reference.label, ref_max, ours_path.string(), our_max,
      kSizeRangeFactor));
}

void psdRows(const std::string &run, const fs::path &dir, double stress_Pa, const Reference &ref,
             const std::string &stage, std::vector<ComparisonRow> &rows) {
  std::vector<const ReferencePsd *> of_stage, matching;
  for (const ReferencePsd &p : ref.psd)
    if (p.stage == stage) {
      of_stage.push_back(&p);
      if (p.stress_Pa && close(*p.stress_Pa, stress_Pa)) matching.push_back(&p);
    }
  if (of_stage.empty()) return;
  const std::string ks = "psd_" + stage + "_ks", area = "psd_" + stage + "_area_decades";
  const std::string ks_unit = "1 (fraction of mass)", area_unit = "decades";
  std::string note_prefix;
  if (matching.empty()) {
    if (of_stage.size() == 1) {
      matching.push_back(of_stage.front());
      note_prefix =
          fmt::format("no reference {} psd at {}; using the only one, ", stage, mpa(stress_Pa));
    } else {
      const std::string note =
          fmt::format("no reference {} psd at {} ({} others at other stresses)", stage,
                      mpa(stress_Pa), of_stage.size());
      rows.push_back(distanceRow(ks, run, {}, ks_unit, note));
      rows.push_back(distanceRow(area, run, {}, area_unit, note));
      return;
    }
  }
  const std::string file = "psd_" + stage + ".csv";
  const std::optional<PsdCurve> ours = readOurPsd(dir / file);
  for (const ReferencePsd *p : matching) {
    std::string note =
        note_prefix + fmt::format("reference '{}' ({})", p->label, stressText(p->stress_Pa));
    if (!ours) {
      note = "no " + file + " in the run; " + note;
      rows.push_back(distanceRow(ks, run, {}, ks_unit, note));
      rows.push_back(distanceRow(area, run, {}, area_unit, note));
      continue;
    }
    checkSizesOverlap(ref.path, *p, *ours, dir / file);
    const PsdDistance d = psdDistance(*ours, PsdCurve{p->size_m, p->percent_passing});
    rows.push_back(distanceRow(ks, run, d.ks, ks_unit, "max |P_ours - P_ref| / 100; " + note));
    rows.push_back(distanceRow(area, run, d.area_decades, area_unit,
                               "integral of |P_ours - P_ref| / 100 over log10 size; " + note));
  }
}

void creepRows(const std::string &run, const fs::path &dir, double stress_Pa, const Reference &ref,
               std::vector<ComparisonRow> &rows) {
  if (ref.creep_curves.empty()) return;
  const std::string unit = "strain (RMS)";
  std::vector<const ReferenceCreepCurve *> matching;
  for (const ReferenceCreepCurve &c : ref.creep_curves)
    if (close(c.stress_Pa, stress_Pa)) matching.push_back(&c);
  if (matching.empty()) {
    rows.push_back(distanceRow("creep_rms", run, {}, unit,
                               fmt::format("no reference creep curve at {}", mpa(stress_Pa))));
    return;
  }
  const std::optional<OurCreep> ours = readOurCreep(dir / "creep.csv");
  for (const ReferenceCreepCurve *c : matching) {
    const std::string which = fmt::format("reference '{}' at {}", c->label, mpa(c->stress_Pa));
    if (!ours) {
      rows.push_back(distanceRow("creep_rms", run, {}, unit, "no creep.csv rows; " + which));
      continue;
    }
    const CreepRms rms =
        creepRmsDifference(ours->steps, CreepCurve{c->time_s, c->creep_strain}, kCreepPoints);
    if (!rms.defined) {
      rows.push_back(distanceRow("creep_rms", run, {}, unit,
                                 ours->note + "the time ranges do not overlap; " + which));
      continue;
    }
    rows.push_back(distanceRow(
        "creep_rms", run, rms.rms, unit,
        ours->note + fmt::format("over t = {:.4g} to {:.4g} s ({} points uniform in ln t); {}",
                                 rms.t_min_s, rms.t_max_s, rms.points, which)));
  }
}

void lambdaRows(const std::string &run, double stress_Pa, std::optional<double> ours,
                const std::string &ours_note, const Reference &ref,
                std::vector<ComparisonRow> &rows) {
  const std::string unit = "1 (strain per ln t)";
  bool found = false;
  for (const ReferenceLambdaT &table : ref.lambda_t)
    for (std::size_t i = 0; i < table.stress_Pa.size(); ++i)
      if (close(table.stress_Pa[i], stress_Pa)) {
        rows.push_back(valueRow("lambda_t_ratio", run, ours, table.lambda_t[i], unit,
                                ours_note + fmt::format("ratio = ours / reference; reference "
                                                        "[[lambda_t]] '{}' at {}",
                                                        table.label, mpa(table.stress_Pa[i]))));
        found = true;
        break;
      }
  if (found) return;
  for (const ReferenceLambdaTFit &fit : ref.lambda_t_fits)
    rows.push_back(valueRow(
        "lambda_t_ratio", run, ours, powerLawAt(fit.a, fit.b, stress_Pa), unit,
        ours_note + fmt::format("ratio = ours / reference; reference fit '{}': {:.4g} (sigma / 1 "
                                "MPa)^{:.6g} at {}",
                                fit.label, fit.a, fit.b, mpa(stress_Pa))));
}

struct LambdaPoint {
  double stress_Pa = 0.0;
  std::optional<double> lambda_t;
  std::optional<double> d_max_m; ///< of the run's grading
};

// The reference's Eq. 16 size laws evaluated at d_max join its Eq. 15 fits.
Reference withSizeLaws(const Reference &ref, std::optional<double> d_max_m) {
  Reference out = ref;
  if (d_max_m)
    for (const ReferenceSizeLaw &law : ref.size_laws) out.lambda_t_fits.push_back(law.at(*d_max_m));
  return out;
}

LambdaPoint oedometerRows(const std::string &run, const fs::path &dir,
                          const nlohmann::json &manifest, const Reference &given_ref,
                          std::vector<ComparisonRow> &rows) {
  const std::optional<double> stress = parameter(manifest, "test.stress_Pa");
  if (!stress || !(*stress > 0.0))
    throw ScenarioError(fmt::format("{}: no parameter 'test.stress_Pa' (a stress in Pa, > 0)",
                                    (dir / "manifest.json").string()));
  LambdaPoint point{*stress, {}, {}};
  std::string lambda_note;
  const fs::path summary_path = dir / "summary.json";
  std::optional<double> d_max_m;
  if (fs::exists(summary_path)) {
    const nlohmann::json summary = readJsonFile(summary_path.string());
    point.lambda_t = jsonNumber(summary, "lambda_t");
    d_max_m = jsonNumber(summary, "grading_max_size_m");
    point.d_max_m = d_max_m;
    if (!point.lambda_t) lambda_note = "our lambda_t is null (no subcritical failure); ";
  } else {
    lambda_note = "no summary.json in the run; ";
  }
  if (!d_max_m && !given_ref.size_laws.empty())
    lambda_note += "no grading_max_size_m in summary.json: no size law; ";
  const Reference ref = withSizeLaws(given_ref, d_max_m);
  psdRows(run, dir, *stress, ref, "final", rows);
  psdRows(run, dir, *stress, ref, "initial", rows);
  creepRows(run, dir, *stress, ref, rows);
  lambdaRows(run, *stress, point.lambda_t, lambda_note, ref, rows);
  return point;
}

// What an Eq. 15 fit of ours is held against: every reference fit, and every
// [[lambda_t]] table of >= 2 stresses, fitted the same way.
struct FitTarget {
  double a, b;
  std::string note;
};

std::vector<FitTarget> fitTargets(const Reference &ref) {
  std::vector<FitTarget> targets;
  for (const ReferenceLambdaTFit &fit : ref.lambda_t_fits)
    targets.push_back({fit.a, fit.b,
                       fmt::format("reference fit '{}'{}", fit.label,
                                   fit.r2 ? fmt::format(" (R^2 = {:.5g})", *fit.r2) : "")});
  for (const ReferenceLambdaT &table : ref.lambda_t) {
    try {
      const PowerLawFit fit = fitPowerLaw(table.stress_Pa, table.lambda_t);
      targets.push_back({fit.a, fit.b,
                         fmt::format("reference [[lambda_t]] '{}' fitted ({} points, R^2 = {:.4g})",
                                     table.label, fit.count, fit.r_squared)});
    } catch (const std::invalid_argument &) {
      // fewer than 2 stresses: no fit to compare with
    }
  }
  return targets;
}

// lambda_t_fit_a and lambda_t_fit_b rows of one fit of ours against each target.
void fitRows(const std::string &set, const std::optional<PowerLawFit> &ours,
             const std::string &ours_note, const std::vector<FitTarget> &targets,
             std::vector<ComparisonRow> &rows) {
  const std::optional<double> a = ours ? std::optional<double>(ours->a) : std::nullopt;
  const std::optional<double> b = ours ? std::optional<double>(ours->b) : std::nullopt;
  const std::string a_unit = "1 (lambda_t at 1 MPa)", b_unit = "1 (exponent of sigma / 1 MPa)";
  if (targets.empty()) {
    const std::string note = ours_note + "; the reference has no lambda_t fit";
    rows.push_back(valueRow("lambda_t_fit_a", set, a, {}, a_unit, note));
    rows.push_back(valueRow("lambda_t_fit_b", set, b, {}, b_unit, note));
    return;
  }
  for (const FitTarget &t : targets) {
    const std::string note = ours_note + "; " + t.note + "; lambda_t = a (sigma / 1 MPa)^b";
    rows.push_back(valueRow("lambda_t_fit_a", set, a, t.a, a_unit, note));
    rows.push_back(valueRow("lambda_t_fit_b", set, b, t.b, b_unit, note));
  }
}

// Our power-law fit over the stresses of a set against every reference fit
// (and every [[lambda_t]] table of >= 2 stresses, fitted the same way).
void setRows(const std::string &set, const std::vector<LambdaPoint> &points, const Reference &ref,
             std::vector<ComparisonRow> &rows) {
  std::vector<double> all_stresses;
  for (const LambdaPoint &p : points)
    if (std::none_of(all_stresses.begin(), all_stresses.end(),
                     [&](double s) { return s == p.stress_Pa; }))
      all_stresses.push_back(p.stress_Pa);
  if (all_stresses.size() < 2) return;

  std::vector<double> stress, lambda;
  for (const LambdaPoint &p : points)
    if (p.lambda_t && *p.lambda_t > 0.0) {
      stress.push_back(p.stress_Pa);
      lambda.push_back(*p.lambda_t);
    }
  std::optional<PowerLawFit> ours;
  std::string ours_note;
  try {
    ours = fitPowerLaw(stress, lambda);
    const auto [lo, hi] = std::minmax_element(stress.begin(), stress.end());
    ours_note = fmt::format("ours: fit over {} runs, {} to {}, R^2 = {:.4g}", ours->count, mpa(*lo),
                            mpa(*hi), ours->r_squared);
  } catch (const std::invalid_argument &) {
    ours_note = fmt::format("ours: no fit, {} of {} runs have lambda_t > 0 at fewer than 2 "
                            "stresses",
                            stress.size(), points.size());
  }

  fitRows(set, ours, ours_note, fitTargets(ref), rows);
}

// A collected sweep (sweep_collect.json, written by `rockcreep sweep --collect`):
// the weighted Eq. 15 fit of each series (e.g. each scale) on its seed means
// against every reference fit and the size laws at the series' d_max.
// Returns the number of series (0 when the directory is not a collected sweep).
std::size_t sweepRows(const std::string &set, const fs::path &dir, const Reference &given_ref,
                      std::vector<ComparisonRow> &rows) {
  const fs::path path = dir / "sweep_collect.json";
  if (!fs::exists(path)) return 0;
  const nlohmann::json collected = readJsonFile(path.string());
  if (!collected.contains("stress_law_fits")) return 0;
  for (const nlohmann::json &series : collected["stress_law_fits"]) {
    PowerLawFit ours;
    ours.a = series.value("a", 0.0);
    ours.b = series.value("b", 0.0);
    ours.r_squared = series.value("r_squared", 0.0);
    const std::optional<double> d_max_m = jsonNumber(series, "d_max_m");
    const std::string note = fmt::format(
        "ours: series {}, fit on the seed means, weighted by their spread: a in [{:.4g}, {:.4g}], "
        "b in [{:.4g}, {:.4g}] (95 %), R^2 = {:.4g}",
        series.value("series", ""), series.value("a_low", 0.0), series.value("a_high", 0.0),
        series.value("b_low", 0.0), series.value("b_high", 0.0), ours.r_squared);
    fitRows(set, ours, note, fitTargets(withSizeLaws(given_ref, d_max_m)), rows);
  }
  return collected["stress_law_fits"].size();
}

// ---------------------------------------------------------------- crushing

struct OurWeibull {
  double diameter_m = 0.0;
  std::optional<double> m, sigma0_Pa;
  std::string note; ///< why m or sigma0 is missing
};

OurWeibull weibullFromJson(const nlohmann::json &entry, double diameter_m) {
  OurWeibull w;
  w.diameter_m = jsonNumber(entry, "diameter_m").value_or(diameter_m);
  w.m = jsonNumber(entry, "m");
  w.sigma0_Pa = jsonNumber(entry, "sigma0_Pa");
  if (!w.m && entry.contains("error") && entry["error"].is_string())
    w.note = "our fit: " + entry["error"].get<std::string>() + "; ";
  return w;
}

// The cracked particles' strengths in crush_results.csv, by diameter in the
// order the diameters first appear (0: the particle never cracked).
std::vector<std::pair<double, std::vector<double>>> strengthsByDiameter(const fs::path &path) {
  const CsvData table = readCsv(path.string());
  const int d_col = table.column("diameter_m"), s_col = table.column("strength_Pa");
  std::vector<std::pair<double, std::vector<double>>> groups;
  for (std::size_t i = 0; i < table.rows.size(); ++i) {
    const double d = table.number(i, d_col), s = table.number(i, s_col);
    auto group =
        std::find_if(groups.begin(), groups.end(), [&](const auto &g) { return g.first == d; });
    if (group == groups.end()) group = groups.insert(groups.end(), {d, {}});
    if (s > 0.0) group->second.push_back(s);
  }
  return groups;
}

// weibull.json (by_diameter for a series), else a fit of crush_results.csv.
std::vector<OurWeibull> readOurWeibull(const fs::path &dir, const nlohmann::json &manifest) {
  const double diameter = parameter(manifest, "particle.diameter_m").value_or(0.0);
  std::vector<OurWeibull> out;
  const fs::path weibull_path = dir / "weibull.json";
  if (fs::exists(weibull_path)) {
    const nlohmann::json weibull = readJsonFile(weibull_path.string());
    const auto by = weibull.find("by_diameter");
    if (by != weibull.end() && by->is_array() && !by->empty()) {
      for (const nlohmann::json &entry : *by) out.push_back(weibullFromJson(entry, diameter));
    } else {
      out.push_back(weibullFromJson(weibull, diameter));
    }
    return out;
  }
  const fs::path results_path = dir / "crush_results.csv";
  if (!fs::exists(results_path))
    throw ScenarioError(
        fmt::format("{}: neither weibull.json nor crush_results.csv", dir.string()));
  for (const auto &[d, strengths] : strengthsByDiameter(results_path)) {
    OurWeibull w;
    w.diameter_m = d;
    try {
      const WeibullFit fit = fitWeibull(strengths);
      w.m = fit.modulus_m;
      w.sigma0_Pa = fit.characteristic_Pa;
      w.note = "ours fitted from crush_results.csv; ";
    } catch (const std::invalid_argument &error) {
      w.note = std::string("our fit: ") + error.what() + "; ";
    }
    out.push_back(w);
  }
  return out;
}

// ", A = 0.5, s = 0.1" for what is given.
std::string crackText(const std::optional<double> &A, const std::optional<double> &s) {
  std::string text;
  if (A) text += fmt::format(", A = {:g}", *A);
  if (s) text += fmt::format(", s = {:g}", *s);
  return text;
}

void crushRows(const std::string &run, const fs::path &dir, const nlohmann::json &manifest,
               const Reference &ref, std::vector<ComparisonRow> &rows) {
  if (ref.crushing.empty()) return;
  const std::optional<double> run_A = parameter(manifest, "crack.A");
  const std::optional<double> run_s = parameter(manifest, "crack.s");
  auto conflicts = [&](const ReferenceCrushing &c) {
    return (c.A && run_A && !close(*c.A, *run_A)) || (c.s && run_s && !close(*c.s, *run_s));
  };
  for (const OurWeibull &ours : readOurWeibull(dir, manifest)) {
    std::vector<const ReferenceCrushing *> same_d, matched;
    for (const ReferenceCrushing &c : ref.crushing)
      if (close(c.diameter_m, ours.diameter_m)) {
        same_d.push_back(&c);
        if (!conflicts(c)) matched.push_back(&c);
      }
    if (same_d.empty()) {
      const std::string note =
          ours.note + fmt::format("no [[crushing]] entry at D = {}", mm(ours.diameter_m));
      rows.push_back(valueRow("weibull_m", run, ours.m, {}, "1", note));
      rows.push_back(valueRow("weibull_sigma0", run, ours.sigma0_Pa, {}, "Pa", note));
      continue;
    }
    std::string prefix = ours.note;
    if (matched.empty()) {
      prefix += fmt::format("no [[crushing]] entry at D = {} matches our crack parameters "
                            "(D = {}{}); ",
                            mm(ours.diameter_m), mm(ours.diameter_m), crackText(run_A, run_s));
      matched = same_d;
    }
    for (const ReferenceCrushing *c : matched) {
      std::optional<double> m = c->weibull_m, sigma0 = c->sigma0_Pa;
      std::string which = fmt::format("reference '{}' (D = {}{})", c->label, mm(c->diameter_m),
                                      crackText(c->A, c->s));
      if (!c->strength_Pa.empty()) {
        const WeibullFit fit = fitWeibull(c->strength_Pa); // checked when read
        m = fit.modulus_m;
        sigma0 = fit.characteristic_Pa;
        which += fmt::format(", fitted from {} strengths", fit.count);
      }
      rows.push_back(valueRow("weibull_m", run, ours.m, m, "1", prefix + which));
      rows.push_back(valueRow("weibull_sigma0", run, ours.sigma0_Pa, sigma0, "Pa",
                              prefix + which + (sigma0 ? "" : "; the reference gives no sigma0")));
    }
  }
}

std::string numberText(const std::optional<double> &value) {
  return value ? fmt::format("{:.6g}", *value) : "-";
}

} // namespace

std::vector<std::string> findRunDirectories(const std::string &run_or_set,
                                            std::vector<std::string> &warnings) {
  std::error_code error;
  if (!fs::is_directory(run_or_set, error))
    throw ScenarioError(fmt::format("{}: no such directory", run_or_set));
  std::vector<fs::path> candidates;
  if (fs::exists(fs::path(run_or_set) / "manifest.json")) {
    candidates.push_back(run_or_set);
  } else {
    for (const auto &entry : fs::directory_iterator(run_or_set))
      if (entry.is_directory() && fs::exists(entry.path() / "manifest.json"))
        candidates.push_back(entry.path());
    std::sort(candidates.begin(), candidates.end());
  }
  std::vector<std::string> runs;
  for (const fs::path &dir : candidates) {
    const std::string manifest_path = (dir / "manifest.json").string();
    const nlohmann::json manifest = readJsonFile(manifest_path);
    const std::string status = manifest.value("status", "");
    const std::string kind = manifest.value("kind", "");
    if (status != "complete") {
      warnings.push_back(
          fmt::format("{}: status '{}', not complete: skipped", manifest_path, status));
      continue;
    }
    if (kind != "oedometer_creep" && kind != "single_particle_crush") {
      warnings.push_back(
          fmt::format("{}: kind '{}' has no comparison: skipped", manifest_path, kind));
      continue;
    }
    runs.push_back(dir.string());
  }
  if (runs.empty())
    throw ScenarioError(
        fmt::format("{}: no complete run (a directory with manifest.json, or subdirectories "
                    "that are run directories)",
                    run_or_set));
  return runs;
}

Reference referenceFromRuns(const std::string &run_or_set, std::vector<std::string> &warnings) {
  Reference ref;
  ref.path = absolutePath(run_or_set);
  ref.source = "rockcreep runs in " + ref.path;
  ReferenceLambdaT lambda;
  lambda.label = fs::path(ref.path).filename().string();
  for (const std::string &dir : findRunDirectories(run_or_set, warnings)) {
    const std::string label = fs::path(absolutePath(dir)).filename().string();
    const nlohmann::json manifest = readJsonFile((fs::path(dir) / "manifest.json").string());
    if (manifest.value("kind", "") == "single_particle_crush") {
      for (const auto &[diameter, values] :
           strengthsByDiameter(fs::path(dir) / "crush_results.csv"))
        ref.crushing.push_back({label, diameter, parameter(manifest, "crack.A"),
                                parameter(manifest, "crack.s"), values, std::nullopt, std::nullopt,
                                0});
      continue;
    }
    const double stress = parameter(manifest, "test.stress_Pa").value_or(0.0);
    for (const char *stage : {"initial", "final"})
      if (const std::optional<PsdCurve> curve =
              readOurPsd(fs::path(dir) / fmt::format("psd_{}.csv", stage)))
        ref.psd.push_back({label, stage, stress, curve->size_m, curve->percent_passing, 0});
    if (const std::optional<OurCreep> creep = readOurCreep(fs::path(dir) / "creep.csv")) {
      // A reference curve is linear in ln t between its points: the steps
      // become the last value at each event time, held until just before the next.
      ReferenceCreepCurve curve{label, stress, {}, {}, 0};
      for (std::size_t i = 0; i < creep->steps.time_s.size(); ++i) {
        const double t = creep->steps.time_s[i], strain = creep->steps.creep_strain[i];
        if (!curve.time_s.empty() && t == curve.time_s.back()) {
          curve.creep_strain.back() = strain;
          continue;
        }
        const double held_until = t * (1.0 - 1e-12);
        if (!curve.time_s.empty() && held_until > curve.time_s.back()) {
          curve.time_s.push_back(held_until);
          curve.creep_strain.push_back(curve.creep_strain.back());
        }
        curve.time_s.push_back(t);
        curve.creep_strain.push_back(strain);
      }
      ref.creep_curves.push_back(std::move(curve));
    }
    const fs::path summary = fs::path(dir) / "summary.json";
    if (fs::exists(summary))
      if (const std::optional<double> value =
              jsonNumber(readJsonFile(summary.string()), "lambda_t");
          value && *value > 0.0) {
        lambda.stress_Pa.push_back(stress);
        lambda.lambda_t.push_back(*value);
      }
  }
  if (!lambda.stress_Pa.empty()) ref.lambda_t.push_back(lambda);
  return ref;
}

Comparison compareWithReference(const std::string &run_or_set, const Reference &reference) {
  Comparison out;
  out.run_or_set = run_or_set;
  out.reference = absolutePath(reference.path);
  std::vector<LambdaPoint> lambda_points;
  for (const std::string &dir : findRunDirectories(run_or_set, out.warnings)) {
    const std::string run = absolutePath(dir);
    out.runs.push_back(run);
    const nlohmann::json manifest = readJsonFile((fs::path(dir) / "manifest.json").string());
    if (manifest.value("kind", "") == "oedometer_creep")
      lambda_points.push_back(oedometerRows(run, dir, manifest, reference, out.rows));
    else
      crushRows(run, dir, manifest, reference, out.rows);
  }
  // The size laws apply to a set whose runs share one d_max.
  std::optional<double> d_max_m;
  if (!lambda_points.empty() &&
      std::all_of(lambda_points.begin(), lambda_points.end(),
                  [&](const LambdaPoint &p) { return p.d_max_m == lambda_points.front().d_max_m; }))
    d_max_m = lambda_points.front().d_max_m;
  // A collected sweep of several series (e.g. scales): one fit per series
  // instead of one over all its runs.
  if (sweepRows(absolutePath(run_or_set), run_or_set, reference, out.rows) < 2)
    setRows(absolutePath(run_or_set), lambda_points, withSizeLaws(reference, d_max_m), out.rows);
  return out;
}

std::string comparisonText(const Comparison &comparison) {
  const std::string base = absolutePath(comparison.run_or_set);
  std::vector<std::array<std::string, 8>> lines;
  lines.push_back({"quantity", "run", "ours", "reference", "difference", "ratio", "unit", "note"});
  for (const ComparisonRow &row : comparison.rows) {
    // Runs relative to the set; the set's own rows as "(set)".
    std::string run = fs::path(row.run).lexically_relative(base).string();
    if (row.run == base) {
      const bool single_run = comparison.runs.size() == 1 && comparison.runs.front() == base;
      run = single_run ? fs::path(base).filename().string() : "(set)";
    }
    lines.push_back({row.quantity, run, numberText(row.ours), numberText(row.reference),
                     numberText(row.difference), numberText(row.ratio), row.unit, row.note});
  }
  std::array<std::size_t, 8> width{};
  for (const auto &line : lines)
    for (std::size_t k = 0; k < line.size(); ++k) width[k] = std::max(width[k], line[k].size());
  std::string text = fmt::format("runs: {}\nreference: {}\n", base, comparison.reference);
  for (const auto &line : lines) {
    for (std::size_t k = 0; k + 1 < line.size(); ++k)
      // Names and units left, numbers right.
      text += (k >= 2 && k <= 5 ? fmt::format("{:>{}}  ", line[k], width[k])
                                : fmt::format("{:<{}}  ", line[k], width[k]));
    text += line.back() + "\n";
  }
  if (comparison.rows.empty())
    text += "(no rows: the reference has nothing to compare with these runs)\n";
  return text;
}

nlohmann::ordered_json comparisonJson(const Comparison &comparison) {
  auto value = [](const std::optional<double> &v) {
    return v && std::isfinite(*v) ? nlohmann::ordered_json(*v) : nlohmann::ordered_json(nullptr);
  };
  nlohmann::ordered_json rows = nlohmann::ordered_json::array();
  for (const ComparisonRow &row : comparison.rows)
    rows.push_back({{"quantity", row.quantity},
                    {"run", row.run},
                    {"ours", value(row.ours)},
                    {"reference", value(row.reference)},
                    {"difference", value(row.difference)},
                    {"ratio", value(row.ratio)},
                    {"unit", row.unit},
                    {"note", row.note}});
  nlohmann::ordered_json out;
  out["runs"] = comparison.runs;
  out["reference"] = comparison.reference;
  out["rows"] = rows;
  return out;
}

void writeComparison(const Comparison &comparison, const std::string &out_dir) {
  fs::create_directories(out_dir);
  CsvTable table({"quantity", "run", "ours", "reference", "difference", "ratio", "unit", "note"});
  auto add = [&](const std::optional<double> &v) {
    if (v && std::isfinite(*v))
      table.add(*v);
    else
      table.add(std::string());
  };
  for (const ComparisonRow &row : comparison.rows) {
    table.row().add(csvCell(row.quantity)).add(csvCell(row.run));
    add(row.ours);
    add(row.reference);
    add(row.difference);
    add(row.ratio);
    table.add(csvCell(row.unit)).add(csvCell(row.note));
  }
  table.write((fs::path(out_dir) / "comparison.csv").string());
  writeFileAtomic((fs::path(out_dir) / "comparison.json").string(),
                  comparisonJson(comparison).dump(2) + "\n");
}

} // namespace rc
