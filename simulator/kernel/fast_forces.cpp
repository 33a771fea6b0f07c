#include "simulator/kernel/fast_forces.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>

namespace sim {

namespace {
double* align64(double* p) {
  const auto a = reinterpret_cast<std::uintptr_t>(p);
  return reinterpret_cast<double*>((a + 63) & ~static_cast<std::uintptr_t>(63));
}
}  // namespace


void PairTable::build(const VerletList& list, const Particles& p, const Box& box) {
  lx = box.lx;
  ly = box.ly;
  const std::size_t n = p.size();
  n_pairs = list.n_pairs();
  i.resize(n_pairs);
  j.assign(list.m_j.begin(), list.m_j.end());
  cx.resize(n_pairs);
  cy.resize(n_pairs);
  for (std::size_t a = 0; a + 1 < list.m_begin.size(); ++a)
    for (std::uint32_t k = list.m_begin[a]; k < list.m_begin[a + 1]; ++k) {
      i[k] = static_cast<std::uint32_t>(a);
      // the list's shift is -X0 round(dx / X0): recover the integer, and check it gives the
      // same double back (it must: the kernel recomputes the shift from it)
      const double qx = std::round(-list.m_shift[k].x() / lx), qy = std::round(-list.m_shift[k].y() / ly);
      cx[k] = static_cast<std::int32_t>(qx);
      cy[k] = static_cast<std::int32_t>(qy);
      if (-lx * qx != list.m_shift[k].x() || -ly * qy != list.m_shift[k].y())
        throw std::logic_error("pair table: a periodic shift is not a whole number of box spans");
    }
  ri.resize(n_pairs);
  rj.resize(n_pairs);
  r_eff.resize(n_pairs);
  for (std::size_t k = 0; k < n_pairs; ++k) {
    ri[k] = p.radius[i[k]];
    rj[k] = p.radius[j[k]];
    r_eff[k] = ri[k] * rj[k] / (ri[k] + rj[k]);
  }
  // incidence of the second spheres, by a counting sort that keeps pair order
  j_begin.assign(n + 1, 0);
  for (std::size_t k = 0; k < n_pairs; ++k) ++j_begin[j[k] + 1];
  for (std::size_t a = 0; a < n; ++a) j_begin[a + 1] += j_begin[a];
  j_pairs.resize(n_pairs);
  std::vector<std::uint32_t> fill(j_begin.begin(), j_begin.end() - 1);
  for (std::size_t k = 0; k < n_pairs; ++k) j_pairs[fill[j[k]]++] = static_cast<std::uint32_t>(k);
  xi_next.resize(list.keeps_history() ? n_pairs : 0);
  stride = n_pairs;
  out.assign(static_cast<std::size_t>(kRows) * stride, 0.0);
  width = record_width(list.keeps_history());
  rec_storage.assign(width * n_pairs + 8, 0.0);
  rec_offset = static_cast<std::size_t>(align64(rec_storage.data()) - rec_storage.data());
  built_from = list.n_builds();
}

}  // namespace sim

namespace sim {

namespace {
// Cuts [0, n) into nt ranges whose summed cost follows the shares, at multiples of `grain`
// (the last range ends at n); returns the nt + 1 boundaries.
std::vector<std::size_t> cut_by_share(const std::vector<double>& cost, std::size_t n, std::size_t grain,
                                      const std::vector<double>& share) {
  const std::size_t nt = share.size();
  double total = 0;
  for (double c : cost) total += c;
  std::vector<std::size_t> begin(nt + 1, n);
  begin[0] = 0;
  double acc = 0, upto = share[0];
  std::size_t t = 0;
  for (std::size_t g = 0; g < cost.size(); ++g) {
    while (t + 1 < nt && acc >= total * upto) {
      ++t;
      begin[t] = std::min(n, g * grain);
      upto += share[t];
    }
    acc += cost[g];
  }
  return begin;
}
}  // namespace

void ThreadPlan::build(const Particles& p, const VerletList& list, const PairTable& pt, std::size_t nt) {
  n_threads = nt;
  built_from = pt.built_from;
  const std::size_t n = p.size(), n_mob = p.n_mobile;
  const std::size_t n_blocks = (n + kSphereBlock - 1) / kSphereBlock;
  if (pair_share.size() != nt) pair_share.assign(nt, 1.0 / static_cast<double>(nt));
  // pair pass and drift: per sphere, its own pairs (and its drift and its sums)
  std::vector<double> pair_cost(n_mob);
  for (std::size_t a = 0; a < n_mob; ++a)
    pair_cost[a] = (list.m_begin[a + 1] - list.m_begin[a]) + 0.3 * (pt.j_begin[a + 1] - pt.j_begin[a]) + 0.5;
  pair_begin = cut_by_share(pair_cost, n_mob, 1, pair_share);
  std::vector<std::size_t> thread_of(n_mob, 0);
  for (std::size_t t = 0; t < nt; ++t)
    for (std::size_t a = pair_begin[t]; a < pair_begin[t + 1]; ++a) thread_of[a] = t;
  early.assign(nt, {});
  late.assign(nt, {});
  std::vector<std::size_t> late_blocks;
  std::vector<double> late_cost;
  for (std::size_t b = 0; b < n_blocks; ++b) {
    const std::size_t a0 = b * kSphereBlock, a1 = std::min(n, a0 + kSphereBlock);
    // early: every pair of the block's spheres (their own, and those in which they are the
    // second sphere) has its first sphere in one thread's range
    const std::size_t t = thread_of[a0 < n_mob ? a0 : pt.j_begin[a0] < pt.j_begin[a0 + 1] ? pt.i[pt.j_pairs[pt.j_begin[a0]]] : 0];
    bool is_early = true;
    for (std::size_t a = a0; is_early && a < a1; ++a) {
      if (a < n_mob && thread_of[a] != t) is_early = false;
      for (std::uint32_t u = pt.j_begin[a]; is_early && u < pt.j_begin[a + 1]; ++u)
        if (thread_of[pt.i[pt.j_pairs[u]]] != t) is_early = false;
    }
    if (is_early) {
      early[t].push_back(b);
      continue;
    }
    late_blocks.push_back(b);
    double c = 0;
    for (std::size_t a = a0; a < a1; ++a)
      c += (pt.j_begin[a + 1] - pt.j_begin[a]) + (a < n_mob ? list.m_begin[a + 1] - list.m_begin[a] : 0) + 1.0;
    late_cost.push_back(c);
  }
  // the late blocks, which any thread can do once all pairs are done: cut in block order (the
  // lower ones, nearer the lower threads' spheres, to the lower threads) into equal shares
  const std::vector<std::size_t> cut =
      cut_by_share(late_cost, late_blocks.size(), 1, std::vector<double>(nt, 1.0 / static_cast<double>(nt)));
  for (std::size_t t = 0; t < nt; ++t)
    for (std::size_t q = cut[t]; q < cut[t + 1]; ++q) late[t].push_back(late_blocks[q]);
}

}  // namespace sim

namespace sim {

namespace {
KernelIsa detect_isa() {
#ifdef SHEARSIM_KERNEL_DISPATCH
  __builtin_cpu_init();
  if (__builtin_cpu_supports("x86-64-v4")) return KernelIsa::v4;
  if (__builtin_cpu_supports("x86-64-v3")) return KernelIsa::v3;
#endif
  return KernelIsa::portable;
}
KernelIsa g_isa = detect_isa();
}  // namespace

KernelIsa best_kernel_isa() {
  static const KernelIsa best = detect_isa();
  return best;
}
KernelIsa kernel_isa() { return g_isa; }
void force_kernel_isa(KernelIsa isa) {
  if (static_cast<int>(isa) > static_cast<int>(best_kernel_isa()))
    throw std::invalid_argument(std::string("this CPU cannot run the ") + kernel_isa_name(isa) + " force kernel");
  g_isa = isa;
}
const char* kernel_isa_name(KernelIsa isa) {
  switch (isa) {
    case KernelIsa::v4:
      return "x86-64-v4 (AVX-512)";
    case KernelIsa::v3:
      return "x86-64-v3 (AVX2)";
    default:
      return "portable";
  }
}

}  // namespace sim
