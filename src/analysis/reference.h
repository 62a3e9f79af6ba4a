// Reference results to compare runs with: a TOML file of published numbers
// (data/paper_results.toml) or a user's own export (data/example_reference.toml
// documents the format). Read once and validated; every error names the file,
// the line, the key and the unit expected.
//
// Top level: format = "rockcreep-reference", version = 1, source = "..."
// (provenance), then any of five data sections, each an array of tables so a
// file can hold several entries: [[psd]], [[creep_curve]], [[crushing]],
// [[lambda_t]], [[lambda_t_fit]], [[lambda_t_size_law]]. Unknown keys inside them are errors. Any
// other single [table] ([table1], [notes], ...) is documentation and ignored;
// other top-level keys and other arrays of tables are errors, so a misspelt
// section does not pass silently. Entries are named in messages by section
// and 0-based index: psd[0] is the first [[psd]].
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace rc {

/// [[psd]]: percent passing by mass.
struct ReferencePsd {
  std::string label;
  std::string stage;                   ///< "initial" or "final"
  std::optional<double> stress_Pa;     ///< creep stress of the test, > 0
  std::vector<double> size_m;          ///< sieve sizes, > 0, strictly increasing
  std::vector<double> percent_passing; ///< 0-100, non-decreasing, one per size
  int line = 0;                        ///< of the table in the file
};

/// [[creep_curve]]: creep strain since the start of creep against time.
struct ReferenceCreepCurve {
  std::string label;
  double stress_Pa = 0.0;           ///< > 0
  std::vector<double> time_s;       ///< >= 0, strictly increasing
  std::vector<double> creep_strain; ///< dimensionless, one per time
  int line = 0;
};

/// [[crushing]]: single-particle crushing statistics at one diameter. Either
/// individual strengths (>= 3) or the Weibull parameters (m and/or sigma0).
struct ReferenceCrushing {
  std::string label;
  double diameter_m = 0.0;         ///< > 0; the paper's D = 0.018
  std::optional<double> A, s;      ///< crack parameters, 0-1
  std::vector<double> strength_Pa; ///< individual strengths, > 0
  std::optional<double> weibull_m; ///< Weibull modulus, > 0
  std::optional<double> sigma0_Pa; ///< characteristic strength, > 0
  int line = 0;
};

/// [[lambda_t]]: the compressibility index lambda_t (Eq. 14) at stresses.
struct ReferenceLambdaT {
  std::string label;
  std::vector<double> stress_Pa; ///< > 0
  std::vector<double> lambda_t;  ///< > 0, one per stress
  int line = 0;
};

/// [[lambda_t_fit]]: lambda_t = a (sigma / 1 MPa)^b (Eq. 15).
struct ReferenceLambdaTFit {
  std::string label;
  double a = 0.0; ///< > 0, lambda_t at 1 MPa
  double b = 0.0; ///< exponent
  std::optional<double> r2;
  int line = 0;
};

/// [[lambda_t_size_law]]: a and b of Eq. 15 against the maximum particle size
/// (Eq. 16): a = a_coefficient (d_max / size_unit_m)^a_exponent,
/// b = b_slope ln(d_max / size_unit_m) + b_intercept. The paper's d_max is in
/// mm: size_unit_m = 1e-3.
struct ReferenceSizeLaw {
  std::string label;
  double a_coefficient = 0.0; ///< > 0; the paper's 8.192e-7
  double a_exponent = 0.0;    ///< the paper's 1.1794
  double b_slope = 0.0;       ///< the paper's -0.875
  double b_intercept = 0.0;   ///< the paper's 5.56
  double size_unit_m = 1e-3;  ///< unit of d_max in the law, m (> 0)
  int line = 0;
  /// The law's Eq. 15 fit at one maximum particle size (m, > 0).
  ReferenceLambdaTFit at(double d_max_m) const;
};

struct Reference {
  std::string path;
  std::string source; ///< provenance, non-empty
  std::vector<ReferencePsd> psd;
  std::vector<ReferenceCreepCurve> creep_curves;
  std::vector<ReferenceCrushing> crushing;
  std::vector<ReferenceLambdaT> lambda_t;
  std::vector<ReferenceLambdaTFit> lambda_t_fits;
  std::vector<ReferenceSizeLaw> size_laws;
};

/// Reads and validates a reference file. Throws ScenarioError
/// ("file:line: key: expected ...").
Reference readReference(const std::string &path);

/// Writes a reference in this format (e.g. runs turned into a reference, for
/// `rockcreep compare` against another run or for sharing), atomically.
void writeReference(const Reference &reference, const std::string &path);

/// The same from text; path is only used in messages.
Reference parseReference(const std::string &text, const std::string &path);

} // namespace rc
