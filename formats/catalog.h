// formats/catalog.h -- writer and reader of a quake event catalog (HDF5, layout in schema.h,
// section "Event catalog"; documented in formats/SCHEMA.md).
//
// A catalog is what `quakes catalog` produces from one run record: one row per detected
// event, the parameters that produced it and the SHA-256 of the record it came from. It is
// written so that the same input and parameters give a byte-identical file: no object
// timestamps (HDF5 stores creation/modification times in object headers unless told not to),
// no wall-clock time anywhere, attributes in a fixed order. The file is written to
// "<path>.tmp" and renamed over <path>, so a failure never leaves a half-written catalog.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "formats/record.h"  // FormatError, Parameter

namespace formats {

// One event; field meanings and units are kCatalogColumns in schema.h.
struct CatalogEvent {
  std::int64_t index_minus = 0, index_plus = 0;
  std::int64_t step_minus = 0, step_plus = 0;
  double t_minus = 0, t_plus = 0;
  double strain_minus = 0, strain_plus = 0;
  double duration = 0, duration_strain = 0;
  double dn_C = 0, drho_EE = 0;
  double energy_drop = 0, energy_drop_J = 0;
  double peak_sigma = 0;
  std::int32_t type = 0;  // 1 = Type-I, 2 = Type-II
  std::int64_t snapshot_before = -1, snapshot_after = -1;
  std::int64_t snapshot_step_before = -1, snapshot_step_after = -1;
  std::int64_t window = -1;  // event window holding both snapshots, -1 if none
};

struct Catalog {
  std::string creator = "quakes";
  std::string creator_version;
  std::string input_name;    // file name of the record, no directory
  std::string input_sha256;  // 64 lowercase hex digits
  std::int64_t input_bytes = 0;
  std::string input_schema;  // e.g. "shearsim-record/1"
  // Every parameter and derived number, stored as /parameters/<section> attributes; read
  // back grouped by section, sections in order of first appearance.
  std::vector<Parameter> parameters;
  std::vector<CatalogEvent> events;
};

// Throws FormatError (invalid parameter names, duplicate keys, HDF5 failure).
void write_catalog(const std::string& path, const Catalog& c);
// Throws FormatError; checks schema_name and schema_version before anything else.
Catalog read_catalog(const std::string& path);

}  // namespace formats
