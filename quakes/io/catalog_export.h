// quakes/io/catalog_export.h -- turns detected events of one run into the event catalog
// (formats/catalog.h) and its CSV twin.
//
// Per event, beyond the detector's fields (detect.h): the global steps of t- and t+, the
// energy drop in J (energy drop density times the box volume X0 Y0 Z0), and the snapshots
// nearest before and after: the last snapshot with step <= step(t-) and the first with
// step >= step(t+) (-1 where there is none), so that the configurations on both sides of a
// quake can be compared.
//
// CSV twin: '#' comment lines with the catalog's root attributes and every parameter
// ("# [section] key = value (unit)"), then a header row with the column names of
// kCatalogColumns and one row per event; numbers as the shortest text that reads back exactly.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "formats/catalog.h"
#include "quakes/analysis/detect.h"
#include "quakes/analysis/series.h"
#include "quakes/io/run.h"

namespace quakes {

struct InputIdentity {
  std::string sha256;
  std::int64_t bytes = 0;
};

formats::Catalog build_catalog(const Run& run, const InputIdentity& input, const DetectResult& det,
                               const std::vector<ParamEntry>& parameters, const std::string& version);

std::string catalog_csv(const formats::Catalog& c);

}  // namespace quakes
