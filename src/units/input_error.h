// The error type for bad input, below every module that reads files.
#pragma once

#include <stdexcept>

namespace rc {

/// Bad input (a scenario, grading, CSV, reference or specimen file, or a --set
/// override): the message names the file, the line, the key and the expected
/// unit, and carries all main prints; the CLI turns it into exit status 2.
class ScenarioError : public std::runtime_error {
public:
  using std::runtime_error::runtime_error;
};

} // namespace rc
