// quakes/app/point.h -- where one run sits in a state diagram and what it found there
// (analysis/diagram.h's RunPoint): taken from an analysed record, written into the summary
// JSON as its "point" object, and read back from a summary, so that `quakes diagram
// --summaries` combines committed summaries exactly as it combines records.
#pragma once

#include <string>

#include "quakes/analysis/diagram.h"
#include "quakes/app/analysis.h"
#include "quakes/io/json.h"

namespace quakes {

// The run's point: its place from /parameters (derived/phi, contact/model, the model's
// control value, protocol/wall_speed, protocol/seed), its numbers from the analysis. Throws
// DataError naming the record and the key when one is missing or malformed.
RunPoint run_point(const Analysis& a, const Options& o);

// The point as a JSON object (every RunPoint field but the file; NaN as null).
Json point_json(const RunPoint& p);

// The point of a summary object (its "point" member); file names the summary in messages.
// Throws DataError naming the file and the member when one is missing or of the wrong type.
RunPoint point_from_json(const Json& summary, const std::string& file);

}  // namespace quakes
