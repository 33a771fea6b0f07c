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

namespace formats {

inline constexpr const char* kRecordSchemaName = "shearsim-record";
inline constexpr int kRecordSchemaVersion = 1;
inline constexpr const char* kCheckpointSchemaName = "shearsim-checkpoint";
inline constexpr int kCheckpointSchemaVersion = 1;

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
  kObsCount
};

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
    {"work_walls", "J", "work done by the walls on the mobile spheres since the start of the stage record"},
    {"dissipated_damping", "J", "energy dissipated by normal viscous damping, integrated"},
    {"dissipated_friction", "J", "energy dissipated by frictional sliding, integrated"},
    {"energy_residual", "1", "(work_walls - change of elastic+kinetic - dissipated) / max(|work_walls|, tiny)"},
}};

}  // namespace formats
