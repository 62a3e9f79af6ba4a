// Internal to the oedometer_creep scenario kind: its parameters (the paper's
// Table 1 by default) and what crack.parameter_set derives from them;
// oedometerDef (oedometer_scenario.h) reads them into an OedometerDef.
#pragma once

#include "scenarios/params.h"

#include <vector>

namespace rc::detail {

/// Every key of the kind with its unit, doc, default and range.
std::vector<ParamSpec> oedometerParams();
/// crack.parameter_set = "text": K_c and K_0 of the paper's text instead of Table 1.
void deriveOedometerParams(ParamSet &params);

} // namespace rc::detail
