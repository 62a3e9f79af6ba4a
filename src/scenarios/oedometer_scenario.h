// The "oedometer_creep" scenario kind: parameters (paper Table 1 by default),
// one specimen's run and its output files.
#pragma once

#include "scenarios/oedometer.h"
#include "scenarios/registry.h"

namespace rc {

ScenarioKind oedometerScenarioKind();

/// The test definition that resolved parameters describe; the grading file is
/// read relative to the scenario file's folder. Throws ScenarioError.
OedometerDef oedometerDef(const ParamSet &params, const std::string &scenario_file);

/// Long-term compressibility index (Eq. 14): lambda_t = d eps / ln(t2/t1), t1 the
/// creep time of the first subcritical failure (start of creep strain), t2 the end.
struct CompressibilityIndex {
  double lambda_t = 0.0;
  double t1_s = 0.0;
  double t2_s = 0.0;
  double strain_t1 = 0.0;
  double strain_t2 = 0.0;
  double fitted_slope = 0.0; ///< least squares of strain on ln t over the subcritical events
  bool defined = false;
};
CompressibilityIndex compressibilityIndex(const OedometerResult &result);

} // namespace rc
