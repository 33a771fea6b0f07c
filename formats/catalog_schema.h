// formats/catalog_schema.h -- the table of the event catalog's layout (included by schema.h).
#pragma once

#include <array>
#include <cstddef>

#include "formats/schema.h"

namespace formats {

// =======================================================================================
// Event catalog (`quakes catalog`): a separate schema with its own name and version, read and
// written by formats/catalog.h. Added after the record and checkpoint schemas; nothing above
// this line depends on it.
//
// Layout: root attributes (kCatalogRootAttributes, next to schema_name and schema_version);
// /parameters/<section> attributes <key> and <key>__unit (strings), exactly as in a record;
// one dataset per event field under /events, all of shape (E), E = number of events (0
// allowed), contiguous and uncompressed, each with `unit` and `description` attributes.
// No object carries a timestamp, so the same input and parameters give the same bytes.

inline constexpr const char* kCatalogSchemaName = "quakes-catalog";
inline constexpr int kCatalogSchemaVersion = 1;
inline constexpr const char* kGroupCatalogEvents = "/events";
inline constexpr const char* kGroupCatalogParameters = "/parameters";

enum CatalogRootAttribute : std::size_t {
  kCatCreator,
  kCatCreatorVersion,
  kCatInputName,
  kCatInputSha256,
  kCatInputBytes,
  kCatInputSchema,
  kCatNEvents,
  kCatalogRootAttributeCount
};

inline constexpr std::array<AttributeSpec, kCatalogRootAttributeCount> kCatalogRootAttributes = {{
    {"creator", AType::kString, "", "program that wrote the catalog (quakes)"},
    {"creator_version", AType::kString, "", "toolkit version (project version + git describe)"},
    {"input_name", AType::kString, "", "file name of the analysed record, without its directory"},
    {"input_sha256", AType::kString, "", "SHA-256 of the analysed record's bytes, 64 lowercase hex digits"},
    {"input_bytes", AType::kInt64, "1", "size of the analysed record in bytes"},
    {"input_schema", AType::kString, "", "schema of the analysed record, as name/version (shearsim-record/1)"},
    {"n_events", AType::kInt64, "1", "E, the length of every /events dataset"},
}};

// Columns of the event table, in CSV column order; each is /events/<name>, shape (E).
struct CatalogColumnSpec {
  const char* name;
  DType type;
  const char* unit;
  const char* description;
};

enum CatalogColumn : std::size_t {
  kEvIndexMinus,
  kEvIndexPlus,
  kEvStepMinus,
  kEvStepPlus,
  kEvTimeMinus,
  kEvTimePlus,
  kEvStrainMinus,
  kEvStrainPlus,
  kEvDuration,
  kEvDurationStrain,
  kEvDnC,
  kEvDrhoEE,
  kEvEnergyDrop,
  kEvEnergyDropJ,
  kEvPeakSigma,
  kEvType,
  kEvSnapshotBefore,
  kEvSnapshotAfter,
  kEvSnapshotStepBefore,
  kEvSnapshotStepAfter,
  kEvWindow,
  kCatalogColumnCount
};

// Columns from kCatalogFirstOptional on were added after catalogs were first written: a reader
// accepts a catalog without them (window: -1).
inline constexpr std::size_t kCatalogFirstOptional = kEvWindow;

inline constexpr std::array<CatalogColumnSpec, kCatalogColumnCount> kCatalogColumns = {{
    {"index_minus", DType::kInt64, "1", "shear-stage sample index of t- (the last sample before the jump)"},
    {"index_plus", DType::kInt64, "1", "shear-stage sample index of t+ (the first sample after the jump)"},
    {"step_minus", DType::kInt64, "1", "global integration step of t-"},
    {"step_plus", DType::kInt64, "1", "global integration step of t+"},
    {"t_minus", DType::kFloat64, "s", "simulated time t- at the start of the event"},
    {"t_plus", DType::kFloat64, "s", "simulated time t+ at the end of the event"},
    {"strain_minus", DType::kFloat64, "1", "shear strain at t-"},
    {"strain_plus", DType::kFloat64, "1", "shear strain at t+"},
    {"duration", DType::kFloat64, "s", "t+ - t-"},
    {"duration_strain", DType::kFloat64, "1", "strain(t+) - strain(t-)"},
    {"dn_C", DType::kFloat64, "1", "n_C(t+) - n_C(t-); > 0 for Type-I, < 0 for Type-II"},
    {"drho_EE", DType::kFloat64, "Pa", "rho_EE(t+) - rho_EE(t-)"},
    {"energy_drop", DType::kFloat64, "Pa", "rho_EE(t-) - rho_EE(t+), elastic energy released per volume (J/m^3)"},
    {"energy_drop_J", DType::kFloat64, "J", "energy_drop times the box volume X0 Y0 Z0 (NaN if the volume is unknown)"},
    {"peak_sigma", DType::kFloat64, "1", "largest |dn_C - median(dn_C)| / noise scale over the event's increments"},
    {"type", DType::kInt32, "1", "1 = Type-I (n_C rises), 2 = Type-II (n_C drops)"},
    {"snapshot_before", DType::kInt64, "1", "index of the last snapshot with step <= step_minus (-1 if none)"},
    {"snapshot_after", DType::kInt64, "1", "index of the first snapshot with step >= step_plus (-1 if none)"},
    {"snapshot_step_before", DType::kInt64, "1", "global step of snapshot_before (-1 if none)"},
    {"snapshot_step_after", DType::kInt64, "1", "global step of snapshot_after (-1 if none)"},
    {"window", DType::kInt64, "1", "event window of the record (its id, from 0) that holds both snapshots; -1 if none (no windows, or outside them)"},
}};

}  // namespace formats
