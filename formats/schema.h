// formats/schema.h -- the one table of the HDF5 record and checkpoint layout.
//
// Every dataset path, element type, shape, unit and meaning of the files written by
// `shearsim` and read by `quakes` is listed here and nowhere else. The layout follows
// H5MD 1.1 where it fits (https://www.nongnu.org/h5md/h5md.html): /h5md metadata group,
// time-dependent data as {step, time, value} groups. SI units throughout.
// formats/SCHEMA.md is the human-readable copy of this table.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>

namespace formats {

inline constexpr const char* kRecordSchemaName = "shearsim-record";
inline constexpr int kRecordSchemaVersion = 1;
inline constexpr const char* kCheckpointSchemaName = "shearsim-checkpoint";
// Version 2 added the run identity, the record's rows at the checkpoint, the held snapshots'
// slot and the contents' checksums (all required in 2); version 1 files still read.
inline constexpr int kCheckpointSchemaVersion = 2;

// The values of /observables/stage/value: the protocol stage of each sample row (SPEC section 3).
// The toolkit analyses only the shear stage's rows.
inline constexpr std::int32_t kStageCompress = 0;
inline constexpr std::int32_t kStageRelax = 1;
inline constexpr std::int32_t kStageDecorrelate = 2;
inline constexpr std::int32_t kStageShear = 3;

// The /parameters entry holding Z0 (the wall gap, m), from which the toolkit gets the box
// volume: section and key.
inline constexpr const char* kParamDerivedSection = "derived";
inline constexpr const char* kParamZ0 = "z0";

// One scalar time series written every sample interval under /observables/<name>/.
struct ObservableSpec {
  const char* name;
  const char* unit;
  const char* description;
};

// Column order of a sample row; the simulator fills rows in exactly this order.
enum Obs : std::size_t {
  kStrain,
  kNC,
  kRhoEE,
  kRhoET,
  kRhoK,
  kNContacts,
  kFracSliding,
  kMeanMu,
  kBottomFx,
  kBottomFy,
  kBottomFz,
  kTopFx,
  kTopFy,
  kTopFz,
  kShearStress,
  kNormalStress,
  kInertiaNumber,
  kTopWallZ,
  kMaxOverlapRatio,
  kMaxStiffness,
  kMaxDamping,
  kStabilityMargin,
  kNDampingClamped,
  kWorkWalls,
  kDissDamping,
  kDissFriction,
  kEnergyResidual,
  kAbsorbedTangential,
  kTangentialOther,
  kIntegrationResidual,
  kParticleStabilityMargin,
  kDt,
  kObsCount
};

// Observables from kObsFirstOptional on were added after records were first written: a
// reader accepts a record without them (observable() then refuses that name with the reason);
// a writer always writes all of them.
inline constexpr std::size_t kObsFirstOptional = kDt;

inline constexpr std::array<ObservableSpec, kObsCount> kObservables = {{
    {"strain", "1", "shear strain gamma = (accumulated relative wall displacement) / Z0"},
    {"n_C", "1", "mean number of touching neighbours per mobile sphere, wall spheres included"},
    {"rho_EE", "Pa", "sum over contacts of E_N = sqrt(R_ij) K_N delta^2.5 / 2.5, over X0 Y0 Z0"},
    {"rho_ET", "Pa", "tangential spring energy |F_T|^2 / (2 sqrt(delta R_ij) K_T) summed, over X0 Y0 Z0"},
    {"rho_K", "Pa", "kinetic energy (translation + rotation) of mobile spheres over X0 Y0 Z0"},
    {"n_contacts", "1", "number of touching pairs, wall contacts included"},
    {"frac_sliding", "1", "fraction of contacts whose trial tangential force exceeded mu |F_N|"},
    {"mean_mu", "1", "mean friction coefficient mu over contacts"},
    {"bottom_force_x", "N", "x force exerted by mobile spheres on the bottom wall"},
    {"bottom_force_y", "N", "y force exerted by mobile spheres on the bottom wall"},
    {"bottom_force_z", "N", "z force exerted by mobile spheres on the bottom wall"},
    {"top_force_x", "N", "x force exerted by mobile spheres on the top wall"},
    {"top_force_y", "N", "y force exerted by mobile spheres on the top wall"},
    {"top_force_z", "N", "z force exerted by mobile spheres on the top wall"},
    {"shear_stress", "Pa", "(bottom_force_x - top_force_x) / (2 X0 Y0)"},
    {"normal_stress", "Pa", "(top_force_z - bottom_force_z) / (2 X0 Y0)"},
    {"inertia_number", "1", "I = gdot d / sqrt(P / rho_s), P = normal_stress, rho_s = mobile mass / mobile volume"},
    {"top_wall_z", "m", "height of the top wall's centre plane"},
    {"max_overlap_ratio", "1", "largest delta / min(R_i, R_j) over contacts since the previous sample"},
    {"max_stiffness", "N/m", "largest contact stiffness 1.5 K_N sqrt(R_ij delta) since the previous sample"},
    {"max_damping", "kg/s", "largest contact damping K_N tau sqrt(R_ij delta) since the previous sample"},
    {"stability_margin", "1", "dt sqrt(k/m_ij) / (2 (sqrt(1+z^2) - z)) at the worst contact since the previous sample; must stay < 1"},
    {"n_damping_clamped", "1", "contacts whose normal force was clamped at zero by limit_damping since the previous sample"},
    {"work_walls", "J", "work done by the walls on the mobile spheres since the run's first step (all stages, across resumes)"},
    {"dissipated_damping", "J", "energy dissipated by normal viscous damping, integrated"},
    {"dissipated_friction", "J", "energy dissipated by frictional sliding, integrated"},
    {"energy_residual", "1",
     "SPEC audit: (work_walls - change of (E_N + E_T + kinetic) - dissipated_damping - dissipated_friction) / scale, "
     "scale = max(|work_walls|, |change| + dissipated)"},
    {"absorbed_tangential", "J", "work absorbed by the tangential contact forces, integral of -F_T . v_T dt"},
    {"tangential_other", "J",
     "absorbed_tangential - change of E_T - dissipated_friction: energy the tangential springs gain or lose by their "
     "delta-dependent stiffness and the projection onto the tangent plane (neither work nor sliding)"},
    {"integration_residual", "1",
     "(work_walls - change of (E_N + kinetic) - dissipated_damping - absorbed_tangential) / scale: the time "
     "integration error of the energy balance"},
    {"particle_stability_margin", "1",
     "largest over mobile spheres of the stability margin with all of a sphere's contacts summed "
     "(k = 1.5 K_N sum sqrt(R_ij delta), c = K_N tau sum sqrt(R_ij delta), its own mass); must stay < 1"},
    {"dt", "s",
     "time step of the step that ended at this sample (constant for a fixed integration.dt; chosen by the "
     "step control under integration.dt = auto)"},
}};


// ---------------------------------------------------------------------------------------
// Element types and shapes of the datasets below. Shapes are written in the record's sizes:
//   N  spheres (mobile first, then bottom wall, then top wall)
//   S  sample rows (one per sampling step)          F  snapshot frames
//   C  contact rows of all frames together          H  tangential-history pairs (checkpoint)
//   A  run-integrated accumulators (checkpoint)
// Leading S, F or C dimensions are extendible; everything else is fixed at creation.

enum class DType : std::uint8_t { kInt64, kInt32, kUInt8, kFloat64 };

enum class Shape : std::uint8_t {
  kThree,        // (3)
  kN,            // (N)
  kN3,           // (N, 3)
  kS,            // (S)
  kF,            // (F)
  kFN3,          // (F, N, 3)
  kC,            // (C)
  kC3,           // (C, 3)
  kH,            // (H)
  kH3,           // (H, 3)
  kA,            // (A)
};

struct DatasetSpec {
  const char* path;
  DType type;
  Shape shape;
  const char* unit;
  const char* description;
};

inline constexpr const char* dtype_name(DType t) {
  switch (t) {
    case DType::kInt64: return "int64";
    case DType::kInt32: return "int32";
    case DType::kUInt8: return "uint8";
    case DType::kFloat64: return "float64";
  }
  return "?";
}

inline constexpr const char* shape_name(Shape s) {
  switch (s) {
    case Shape::kThree: return "(3)";
    case Shape::kN: return "(N)";
    case Shape::kN3: return "(N, 3)";
    case Shape::kS: return "(S)";
    case Shape::kF: return "(F)";
    case Shape::kFN3: return "(F, N, 3)";
    case Shape::kC: return "(C)";
    case Shape::kC3: return "(C, 3)";
    case Shape::kH: return "(H)";
    case Shape::kH3: return "(H, 3)";
    case Shape::kA: return "(A)";
  }
  return "?";
}

// ---------------------------------------------------------------------------------------
// Record: groups and attributes.

inline constexpr const char* kGroupH5md = "/h5md";
inline constexpr const char* kGroupCreator = "/h5md/creator";
inline constexpr const char* kGroupAuthor = "/h5md/author";
inline constexpr const char* kGroupParameters = "/parameters";
inline constexpr const char* kGroupParticles = "/particles/all";
inline constexpr const char* kGroupBox = "/particles/all/box";
inline constexpr const char* kGroupObservables = "/observables";
inline constexpr const char* kGroupContacts = "/contacts";

inline constexpr const char* kAttrSchemaName = "schema_name";        // root, string
inline constexpr const char* kAttrSchemaVersion = "schema_version";  // root, int32
inline constexpr const char* kAttrH5mdVersion = "version";           // /h5md, int32[2] = {1, 1}
inline constexpr const char* kAttrName = "name";                     // /h5md/creator, /h5md/author
inline constexpr const char* kAttrVersion = "version";               // /h5md/creator, string
inline constexpr const char* kAttrConfigText = "config_text";        // /parameters, string
inline constexpr const char* kAttrNMobile = "n_mobile";              // /particles/all, int64
inline constexpr const char* kAttrDimension = "dimension";           // box, int32 = 3
inline constexpr const char* kAttrBoundary = "boundary";             // box, string[3]
inline constexpr const char* kAttrUnit = "unit";                     // every dataset, string
inline constexpr const char* kAttrDescription = "description";       // every dataset, string
// /parameters/<section> holds attribute <key> (the textual value) and <key> + kUnitSuffix
// (its unit, "" for text values); both strings.
inline constexpr const char* kUnitSuffix = "__unit";

inline constexpr int kH5mdVersion[2] = {1, 1};
inline constexpr const char* kAuthorName = "shearsim user";
inline constexpr std::array<const char*, 3> kBoxBoundary = {"periodic", "periodic", "none"};

// ---------------------------------------------------------------------------------------
// Record: every dataset other than the observable values (those are kObservables, at
// observable_path(k, "value")). Time-dependent groups follow H5MD: {step, time, value}.
// The sample clock (step, time) is stored once under /observables/stage and the snapshot
// clock once under /particles/all/position; every other group reaches them through the
// hard links of kRecordLinks and observable_path(k, "step" / "time").

enum RecordDataset : std::size_t {
  kDsBoxEdges,
  kDsId,
  kDsSpecies,
  kDsRadius,
  kDsSampleStep,
  kDsSampleTime,
  kDsStage,
  kDsSnapStep,
  kDsSnapTime,
  kDsPosition,
  kDsVelocity,
  kDsAngularVelocity,
  kDsSnapStrain,
  kDsContactOffset,
  kDsContactCount,
  kDsContactI,
  kDsContactJ,
  kDsContactDelta,
  kDsContactFN,
  kDsContactFT,
  kDsContactXi,
  kDsContactEN,
  kDsContactSliding,
  kDsFlushedCounts,
  kDsSnapWindow,
  kRecordDatasetCount
};

// Datasets from kDsFirstOptional on were added after records were first written: a reader
// accepts a record without them (snapshots then read as periodic, window -1), and a resumed
// record gains them; a writer always writes all of them.
inline constexpr std::size_t kDsFirstOptional = kDsSnapWindow;

inline constexpr std::array<DatasetSpec, kRecordDatasetCount> kRecordDatasets = {{
    {"/particles/all/box/edges", DType::kFloat64, Shape::kThree, "m", "box spans {X0, Y0, 0}; z is bounded by the walls (boundary 'none')"},
    {"/particles/all/id", DType::kInt64, Shape::kN, "1", "particle id; mobile spheres first, then bottom wall, then top wall"},
    {"/particles/all/species", DType::kInt32, Shape::kN, "1", "1 = small (A), 2 = large (B), 3 = bottom wall, 4 = top wall"},
    {"/particles/all/radius", DType::kFloat64, Shape::kN, "m", "sphere radius"},
    {"/observables/stage/step", DType::kInt64, Shape::kS, "1", "global integration step of each sample row (the sample clock)"},
    {"/observables/stage/time", DType::kFloat64, Shape::kS, "s", "simulated time of each sample row"},
    {"/observables/stage/value", DType::kInt32, Shape::kS, "1", "protocol stage index of each sample row"},
    {"/particles/all/position/step", DType::kInt64, Shape::kF, "1", "global integration step of each snapshot (the snapshot clock)"},
    {"/particles/all/position/time", DType::kFloat64, Shape::kF, "s", "simulated time of each snapshot"},
    {"/particles/all/position/value", DType::kFloat64, Shape::kFN3, "m", "unwrapped sphere centres"},
    {"/particles/all/velocity/value", DType::kFloat64, Shape::kFN3, "m/s", "sphere velocities"},
    {"/particles/all/angular_velocity/value", DType::kFloat64, Shape::kFN3, "rad/s", "sphere angular velocities"},
    {"/particles/all/strain/value", DType::kFloat64, Shape::kF, "1", "shear strain gamma at each snapshot"},
    {"/contacts/offset", DType::kInt64, Shape::kF, "1", "first contact row of each snapshot in the flat contact datasets"},
    {"/contacts/count", DType::kInt64, Shape::kF, "1", "number of contact rows of each snapshot (0 allowed)"},
    {"/contacts/i", DType::kInt64, Shape::kC, "1", "index of sphere i into /particles/all arrays (i < j)"},
    {"/contacts/j", DType::kInt64, Shape::kC, "1", "index of sphere j into /particles/all arrays"},
    {"/contacts/delta", DType::kFloat64, Shape::kC, "m", "overlap delta = R_i + R_j - |r_i - r_j| (> 0)"},
    {"/contacts/f_n", DType::kFloat64, Shape::kC, "N", "signed normal force on i along n = (r_i - r_j)/|r_i - r_j|, > 0 repulsive"},
    {"/contacts/f_t", DType::kFloat64, Shape::kC3, "N", "tangential force on i"},
    {"/contacts/xi", DType::kFloat64, Shape::kC3, "m", "tangential spring (Cundall-Strack history)"},
    {"/contacts/e_n", DType::kFloat64, Shape::kC, "J", "normal elastic energy sqrt(R_ij) K_N delta^2.5 / 2.5"},
    {"/contacts/sliding", DType::kUInt8, Shape::kC, "1", "1 if the Coulomb cap was active"},
    {"/flushed_counts", DType::kInt64, Shape::kThree, "1", "{S, F, C} durable at the last flush; rows past these are ignored by readers"},
    {"/particles/all/event_window/value", DType::kInt64, Shape::kF, "1",
     "event window of each snapshot: the id (from 0) of the online quake trigger's window it belongs to; -1 = a periodic snapshot"},
}};

// Extra names of shared datasets (HDF5 hard links: one object, several paths).
struct LinkSpec {
  const char* path;
  RecordDataset target;
};

inline constexpr std::array<LinkSpec, 8> kRecordLinks = {{
    {"/particles/all/velocity/step", kDsSnapStep},
    {"/particles/all/velocity/time", kDsSnapTime},
    {"/particles/all/angular_velocity/step", kDsSnapStep},
    {"/particles/all/angular_velocity/time", kDsSnapTime},
    {"/particles/all/strain/step", kDsSnapStep},
    {"/particles/all/strain/time", kDsSnapTime},
    {"/contacts/step", kDsSnapStep},
    {"/contacts/time", kDsSnapTime},
}};

// Path of an observable's dataset: field is "value" (float64 (S), the observable's unit),
// or "step" / "time" (hard links to kDsSampleStep / kDsSampleTime).
inline std::string observable_path(std::size_t k, const char* field) {
  return std::string(kGroupObservables) + "/" + kObservables[k].name + "/" + field;
}

// ---------------------------------------------------------------------------------------
// Checkpoint: arrays as datasets, scalars as root attributes (next to schema_name and
// schema_version). N and H are also stored (kCkNSpheres, kCkNHistory) so that every array
// is checked against them on read.

enum CheckpointDataset : std::size_t {
  kCkId,
  kCkType,
  kCkRadius,
  kCkMass,
  kCkPosition,
  kCkVelocity,
  kCkSpin,
  kCkForce,
  kCkTorque,
  kCkHistI,
  kCkHistJ,
  kCkHistXi,
  kCkAccumulators,
  kCheckpointDatasetCount
};

inline constexpr std::array<DatasetSpec, kCheckpointDatasetCount> kCheckpointDatasets = {{
    {"/particles/id", DType::kInt64, Shape::kN, "1", "particle id; mobile spheres first, then walls"},
    {"/particles/type", DType::kInt32, Shape::kN, "1", "1 = small (A), 2 = large (B), 3 = bottom wall, 4 = top wall"},
    {"/particles/radius", DType::kFloat64, Shape::kN, "m", "sphere radius"},
    {"/particles/mass", DType::kFloat64, Shape::kN, "kg", "sphere mass (walls: as the simulator stores them)"},
    {"/particles/position", DType::kFloat64, Shape::kN3, "m", "unwrapped sphere centres"},
    {"/particles/velocity", DType::kFloat64, Shape::kN3, "m/s", "sphere velocities"},
    {"/particles/spin", DType::kFloat64, Shape::kN3, "rad/s", "sphere angular velocities"},
    {"/particles/force", DType::kFloat64, Shape::kN3, "N", "forces of the last evaluation"},
    {"/particles/torque", DType::kFloat64, Shape::kN3, "N m", "torques of the last evaluation"},
    {"/history/i", DType::kInt64, Shape::kH, "1", "sphere i of each tangential history pair (i < j)"},
    {"/history/j", DType::kInt64, Shape::kH, "1", "sphere j of each tangential history pair"},
    {"/history/xi", DType::kFloat64, Shape::kH3, "m", "tangential spring xi of each pair"},
    {"/accumulators", DType::kFloat64, Shape::kA, "mixed", "run-integrated bookkeeping, simulator order: energies (J), running maxima (m, ratios), counts and flags"},
}};

enum class AType : std::uint8_t { kInt64, kInt32, kFloat64, kString };

struct AttributeSpec {
  const char* name;
  AType type;
  const char* unit;
  const char* description;
};

enum CheckpointScalar : std::size_t {
  kCkCreatorVersion,
  kCkConfigText,
  kCkRngState,
  kCkStep,
  kCkTime,
  kCkStage,
  kCkStageStep,
  kCkNMobile,
  kCkNSpheres,
  kCkNHistory,
  kCkBottomXOffset,
  kCkTopXOffset,
  kCkTopZ,
  kCkStrain,
  kCkBoxX,
  kCkBoxY,
  kCheckpointScalarCount
};

inline constexpr std::array<AttributeSpec, kCheckpointScalarCount> kCheckpointScalars = {{
    {"creator_version", AType::kString, "", "code version that wrote the checkpoint"},
    {"config_text", AType::kString, "", "resolved INI configuration the run was started with"},
    {"rng_state", AType::kString, "", "textual std::mt19937_64 state"},
    {"step", AType::kInt64, "1", "global step counter"},
    {"time", AType::kFloat64, "s", "simulated time"},
    {"stage", AType::kInt32, "1", "protocol stage index"},
    {"stage_step", AType::kInt64, "1", "steps done inside the current stage"},
    {"n_mobile", AType::kInt64, "1", "number of mobile spheres (the first n_mobile of N)"},
    {"n_spheres", AType::kInt64, "1", "N, the length of every /particles array"},
    {"n_history", AType::kInt64, "1", "H, the number of tangential history pairs"},
    {"bottom_x_offset", AType::kFloat64, "m", "x displacement of the bottom wall lattice"},
    {"top_x_offset", AType::kFloat64, "m", "x displacement of the top wall lattice"},
    {"top_z", AType::kFloat64, "m", "height of the top wall's centre plane"},
    {"strain", AType::kFloat64, "1", "accumulated shear strain"},
    {"box_x", AType::kFloat64, "m", "periodic span X0"},
    {"box_y", AType::kFloat64, "m", "periodic span Y0"},
}};

// Root attributes added after checkpoints were first written: a checkpoint without them reads
// as the defaults in CheckpointData (what the writers before them meant).
enum CheckpointOptionalScalar : std::size_t {
  kCkDt,
  kCkIntervalLeft,
  kCkIntervalsDone,
  kCkRunId,
  kCkRecordSamples,
  kCkRecordFrames,
  kCkRecordContacts,
  kCkHeldSlot,
  kCkScalarsSha256,
  kCheckpointOptionalScalarCount
};

inline constexpr std::array<AttributeSpec, kCheckpointOptionalScalarCount> kCheckpointOptionalScalars = {{
    {"dt", AType::kFloat64, "s", "time step of the next step (absent: the configuration's)"},
    {"interval_steps_left", AType::kInt64, "1",
     "integration.dt = auto: steps left in the current sample interval (0: the next step starts one)"},
    {"intervals_done", AType::kInt64, "1", "integration.dt = auto: sample intervals done in the current stage"},
    // version 2 (required there)
    {"run_id", AType::kString, "", "identity of the run, also in its record's /parameters/run/run_id"},
    {"record_samples", AType::kInt64, "1", "sample rows of the record when this checkpoint was written (-1: no record)"},
    {"record_frames", AType::kInt64, "1", "snapshots of the record when this checkpoint was written (-1: no record)"},
    {"record_contacts", AType::kInt64, "1", "contact rows of the record when this checkpoint was written (-1: no record)"},
    {"held_slot", AType::kInt32, "1",
     "held snapshots of the event windows in <checkpoint>.held-a.h5 (0) or .held-b.h5 (1); -1: none"},
    {"scalars_sha256", AType::kString, "",
     "SHA-256 of every other root attribute's value (each array has its own in its sha256 attribute)"},
}};

// Attribute of every checkpoint array (version 2): the SHA-256 of its values' bytes.
inline constexpr const char* kAttrSha256 = "sha256";

}  // namespace formats

// The event catalog's table (a separate schema) lives next door; it uses DType and AttributeSpec.
#include "formats/catalog_schema.h"
