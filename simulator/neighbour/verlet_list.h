// simulator/neighbour/verlet_list.h -- cell list + half Verlet list with a skin.
//
// Pairs (i, j), i < j, whose centres are closer than R_i + R_j + skin, i mobile (wall-wall
// pairs never interact). Periodic in x and y: each pair stores the image shift s so that
// r_i - r_j + s is the minimum-image separation; with unwrapped positions s stays valid until
// the next build. Rebuilt when some sphere moved more than skin/2 since the last build.
// Each sphere's neighbours are sorted by j, so the order in which contact forces are summed
// does not depend on the skin or on when the list was built: trajectories are bit-identical
// across skins and across a restart. Tangential histories sit in an array parallel to the
// pair list and are carried over by a merge at every build (no map look-ups).
#pragma once

#include <cstdint>
#include <vector>

#include "simulator/core/state.h"

namespace sim {

class VerletList {
 public:
  // keep_history: false for laws without tangential history (no history array at all).
  explicit VerletList(double skin, bool keep_history = true);

  // Builds the list from the current positions; keeps the history of pairs present before.
  void build(const Particles& p, const Box& box);
  bool needs_rebuild(const Particles& p) const;

  double skin() const { return m_skin; }
  std::int64_t n_builds() const { return m_n_builds; }
  std::size_t n_pairs() const { return m_j.size(); }

  // CSR layout: pairs of mobile sphere i are [begin(i), begin(i+1)).
  std::vector<std::uint32_t> m_begin;
  std::vector<std::uint32_t> m_j;
  std::vector<Vec3> m_shift;
  std::vector<Vec3> m_xi;  // tangential history of each pair (zero while not touching); empty if not kept
  bool keeps_history() const { return m_keep_history; }
  // Positions at the last build (empty before the first).
  const std::vector<Vec3>& x_at_build() const { return m_x_at_build; }

  // Replaces all histories by the given touching pairs (for restart); throws if a pair is
  // not in the list.
  void set_histories(const std::vector<std::int64_t>& hi, const std::vector<std::int64_t>& hj,
                     const std::vector<double>& xi);

 private:
  double m_skin;
  bool m_keep_history;
  std::int64_t m_n_builds = 0;
  std::vector<Vec3> m_x_at_build;
  // scratch, kept to avoid reallocation at each build
  std::vector<std::uint32_t> m_old_begin, m_old_j;
  std::vector<Vec3> m_old_xi;
};

}  // namespace sim
