// simulator/kernel/pair_table.h -- the production kernel's per-pair arrays: constants made
// with each neighbour list, results written by the pair pass and read by the sphere pass.
#pragma once

#include <cstdint>
#include <vector>

#include "simulator/core/state.h"
#include "simulator/neighbour/verlet_list.h"

namespace sim {

// Per-pair constants (rebuilt with the list) and per-pair results (rewritten every step).
struct PairTable {
  std::int64_t built_from = -1;  // VerletList::n_builds() of the list this table was made from
  std::size_t n_pairs = 0;
  std::vector<std::uint32_t> i, j;                    // the pair's spheres (i mobile, i < j)
  // Periodic image of the pair: r_i - r_j + (-X0 cx, -Y0 cy, 0) is the minimum image, the
  // same shift the list stores (-X0 round(dx / X0)), as two integers instead of two doubles.
  std::vector<std::int32_t> cx, cy;
  double lx = 0, ly = 0;
  // The pair's radii and R_eff = R_i R_j / (R_i + R_j), for the AVX-512 pair pass: three
  // vector loads instead of two gathers of radii and a division.
  std::vector<double> ri, rj, r_eff;
  // The pairs in which sphere a is the second sphere: j_pairs[j_begin[a] .. j_begin[a+1]),
  // in increasing i (so in increasing pair index).
  std::vector<std::uint32_t> j_begin, j_pairs;
  std::vector<Vec3> xi_next;  // the histories the pair pass writes (then swapped into the list)
  std::vector<double> rec_storage;
  std::size_t rec_offset = 0;

  // Results. What the sphere pass reads for every pair, in both of its spheres' sums, is one
  // record per pair: four 4-lane groups, each ready to be added to a sphere's sums as it is,
  // so that the sphere pass does no arithmetic on a pair but one product for the torque:
  //   F  = F_N n + F_T      the force on i (lane 3: F_N),
  //   D  = F_d n            its damping part (lane 3: F_d),
  //   C  = -(n x F_T)       the torque on i per metre of lever arm (the torque on a sphere of
  //                         radius R is R C for i and j alike; lane 3: 0),
  //   T  = F_T              the tangential force on i (lane 3: the energy dissipated by
  //                         sliding this step, J).
  // n is the unit normal from j to i, F_N the normal force on i along n (damping included),
  // F_d its damping part. Without friction a record is F and D only. Lane 3 of a group is
  // summed with the rest and never read from a sum.
  enum Field { kFx, kFy, kFz, kFn, kDx, kDy, kDz, kFd, kCx, kCy, kCz, kCpad, kTx, kTy, kTz, kTpad };
  static constexpr std::size_t record_width(bool history) { return history ? 16 : 8; }
  std::size_t width = 16;  // record_width() of the table's law
  // n_pairs records of `width` doubles, 64-byte aligned in the table's own storage (a copy
  // of the table keeps the offset: still correct, perhaps not aligned)
  double* records() { return rec_storage.data() + rec_offset; }
  const double* records() const { return rec_storage.data() + rec_offset; }
  // What only the first sphere's sums read (statistics and checks), as rows of n_pairs:
  enum Row {
    kSqrtDr,     // sqrt(delta R_ij), m; > 0 exactly when the pair touches
    kRatio,      // delta / min(R_i, R_j)
    kFlags,      // 1 when the Coulomb cap acted, + 2 when limit_damping clamped F_N
    kMu,         // friction coefficient used (statistics steps only)
    kDelta,      // overlap, m (statistics steps only)
    kRows
  };
  std::vector<double> out;
  std::size_t stride = 0;
  double* row(int r) { return out.data() + static_cast<std::size_t>(r) * stride; }
  const double* row(int r) const { return out.data() + static_cast<std::size_t>(r) * stride; }

  // Rebuilds the constants and the incidence from the list (after every list build).
  void build(const VerletList& list, const Particles& p, const Box& box);
};

// The x y z components of a vector of Vec3 as one flat array (Vec3 holds exactly three
// doubles). Not v.data()->data(): for an empty vector (no history kept yet, no pairs) that is
// a member call through a null pointer, undefined behaviour that UBSan reports.
inline const double* flat(const std::vector<Vec3>& v) { return v.empty() ? nullptr : v.front().data(); }
inline double* flat(std::vector<Vec3>& v) { return v.empty() ? nullptr : v.front().data(); }

}  // namespace sim
