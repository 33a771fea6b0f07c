#include "simulator/neighbour/verlet_list.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

namespace sim {

VerletList::VerletList(double skin, bool keep_history) : m_skin(skin), m_keep_history(keep_history) {
  if (!(skin > 0)) throw std::invalid_argument("neighbour.skin must be > 0 m (got " + std::to_string(skin) + ")");
}

bool VerletList::needs_rebuild(const Particles& p) const {
  if (m_x_at_build.size() != p.size()) return true;
  const double limit_sq = 0.25 * m_skin * m_skin;
  for (std::size_t i = 0; i < p.size(); ++i)
    if ((p.x[i] - m_x_at_build[i]).squaredNorm() > limit_sq) return true;
  return false;
}

namespace {

// All spheres binned by a counting sort into cells at least `cut` wide (periodic in x and y,
// bounded in z by the spheres' own extent).
struct CellBins {
  int nx = 1, ny = 1, nz = 1;
  std::vector<int> cell_of;                // per sphere
  std::vector<std::uint32_t> cell_start;   // per cell, and one past the last
  std::vector<std::uint32_t> items;        // spheres in cell order

  CellBins(const Particles& p, const Box& box, double skin) {
    const std::size_t n = p.size();
    double r_max = 0, z_min = 0, z_max = 0;
    for (std::size_t i = 0; i < n; ++i) {
      r_max = std::max(r_max, p.radius[i]);
      z_min = (i == 0) ? p.x[i].z() : std::min(z_min, p.x[i].z());
      z_max = (i == 0) ? p.x[i].z() : std::max(z_max, p.x[i].z());
    }
    const double cut = 2 * r_max + skin;
    if (box.lx < 2 * cut || box.ly < 2 * cut)
      throw std::invalid_argument("box spans must exceed twice the neighbour cut-off " + std::to_string(2 * cut) +
                                  " m (got " + std::to_string(box.lx) + " x " + std::to_string(box.ly) + ")");
    nx = std::max(1, static_cast<int>(box.lx / cut));
    ny = std::max(1, static_cast<int>(box.ly / cut));
    nz = std::max(1, static_cast<int>((z_max - z_min) / cut) + 1);
    const double cwx = box.lx / nx, cwy = box.ly / ny;
    cell_of.resize(n);
    cell_start.assign(static_cast<std::size_t>(nx) * ny * nz + 1, 0);
    for (std::size_t i = 0; i < n; ++i) {
      const double xw = p.x[i].x() - box.lx * std::floor(p.x[i].x() / box.lx);
      const double yw = p.x[i].y() - box.ly * std::floor(p.x[i].y() / box.ly);
      const int cx = std::min(static_cast<int>(xw / cwx), nx - 1);
      const int cy = std::min(static_cast<int>(yw / cwy), ny - 1);
      const int cz = std::min(static_cast<int>((p.x[i].z() - z_min) / cut), nz - 1);
      cell_of[i] = (cz * ny + cy) * nx + cx;
      ++cell_start[cell_of[i] + 1];
    }
    for (std::size_t c = 1; c < cell_start.size(); ++c) cell_start[c] += cell_start[c - 1];
    items.resize(n);
    std::vector<std::uint32_t> fill(cell_start.begin(), cell_start.end() - 1);
    for (std::size_t i = 0; i < n; ++i) items[fill[cell_of[i]]++] = static_cast<std::uint32_t>(i);
  }

  // The distinct cells around cell c (periodic images of a narrow box counted once), sorted.
  void stencil(int c, std::vector<int>& out) const {
    const int cx = c % nx, cy = (c / nx) % ny, cz = c / (nx * ny);
    out.clear();
    for (int dz = -1; dz <= 1; ++dz) {
      const int zz = cz + dz;
      if (zz < 0 || zz >= nz) continue;
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) out.push_back((zz * ny + (cy + dy + ny) % ny) * nx + (cx + dx + nx) % nx);
    }
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
  }
};

}  // namespace

void VerletList::build(const Particles& p, const Box& box) {
  const std::size_t n_mob = p.n_mobile;
  const CellBins bins(p, box, m_skin);
  std::swap(m_old_begin, m_begin);
  std::swap(m_old_j, m_j);
  std::swap(m_old_xi, m_xi);
  const bool have_old = m_keep_history && m_old_begin.size() == n_mob + 1;
  m_begin.assign(n_mob + 1, 0);
  m_j.clear();
  m_shift.clear();
  m_xi.clear();

  std::vector<std::pair<std::uint32_t, Vec3>> cand;
  std::vector<int> stencil;
  for (std::size_t i = 0; i < n_mob; ++i) {
    bins.stencil(bins.cell_of[i], stencil);
    cand.clear();
    for (int sc : stencil)
      for (std::uint32_t k = bins.cell_start[sc]; k < bins.cell_start[sc + 1]; ++k) {
        const std::uint32_t j = bins.items[k];
        if (j <= i) continue;
        Vec3 d = p.x[i] - p.x[j];
        const Vec3 s(-box.lx * std::round(d.x() / box.lx), -box.ly * std::round(d.y() / box.ly), 0.0);
        d += s;
        const double rc = p.radius[i] + p.radius[j] + m_skin;
        if (d.squaredNorm() < rc * rc) cand.emplace_back(j, s);
      }
    std::sort(cand.begin(), cand.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    // Carry the histories over: both old and new neighbours of i are sorted by j.
    std::uint32_t o = have_old ? m_old_begin[i] : 0;
    const std::uint32_t o_end = have_old ? m_old_begin[i + 1] : 0;
    for (const auto& [j, s] : cand) {
      while (o < o_end && m_old_j[o] < j) ++o;
      m_j.push_back(j);
      m_shift.push_back(s);
      if (m_keep_history) m_xi.push_back((o < o_end && m_old_j[o] == j) ? m_old_xi[o] : Vec3::Zero());
    }
    m_begin[i + 1] = static_cast<std::uint32_t>(m_j.size());
  }
  m_x_at_build = p.x;
  ++m_n_builds;
}

void VerletList::set_histories(const std::vector<std::int64_t>& hi, const std::vector<std::int64_t>& hj,
                               const std::vector<double>& xi) {
  for (auto& h : m_xi) h.setZero();
  if (!m_keep_history) return;  // the law keeps none: histories of another law are dropped
  for (std::size_t k = 0; k < hi.size(); ++k) {
    const auto i = static_cast<std::size_t>(hi[k]);
    const auto j = static_cast<std::uint32_t>(hj[k]);
    if (i + 1 >= m_begin.size()) throw std::runtime_error("history pair names sphere " + std::to_string(i) + " out of range");
    auto first = m_j.begin() + m_begin[i], last = m_j.begin() + m_begin[i + 1];
    auto it = std::lower_bound(first, last, j);
    if (it == last || *it != j)
      throw std::runtime_error("history pair (" + std::to_string(i) + ", " + std::to_string(j) +
                               ") is not within the neighbour cut-off: checkpoint and positions disagree");
    m_xi[static_cast<std::size_t>(it - m_j.begin())] = Vec3(xi[3 * k], xi[3 * k + 1], xi[3 * k + 2]);
  }
}

}  // namespace sim
