// quakes/analysis/errors.h -- the two kinds of failure the analysis reports.
//
// InputError: a parameter or argument is out of its range ("detect.threshold must be > 0
// (got -1)"); the CLI exits with 2. DataError: the series themselves cannot be analysed
// (NaN, too short for the increment interval, non-monotonic strain); the CLI exits with 4.
// File and format failures are formats::FormatError (exit 3) and never come from here.
#pragma once

#include <stdexcept>
#include <string>

namespace quakes {

struct InputError : std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};

struct DataError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The shortest text that reads back as the same double (std::to_chars), used in messages and
// in every stored parameter, so that a stored value can be passed back on the command line.
std::string exact_text(double v);

}  // namespace quakes
