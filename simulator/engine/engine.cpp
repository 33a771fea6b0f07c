#include "simulator/engine/engine.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <sstream>

#include "simulator/contact/scenes.h"
#include "simulator/integrate/velocity_verlet.h"
#include "simulator/kernel/drift.h"
#include "simulator/kernel/fast_forces.h"
#include "simulator/kernel/sphere_pass.h"
#include "simulator/core/text.h"

namespace sim {

namespace {

std::string fmt(double v) { return num(v); }


template <class Law>
class EngineImpl final : public Engine {
 public:
  EngineImpl(Law law, Particles p, Box box, Walls walls, double dt, double skin, double max_ratio,
             const ContactParams& cp)
      : Engine(std::move(p), box, walls, dt, skin, max_ratio, cp, Law::has_history), m_law(law) {}

  void setup_forces() override {
    sync_wall_velocities(p, walls);
    list.build(p, box);
    if (kernel == Kernel::reference) {
      compute_forces<true>(m_law, p, list, 0.0, tally, nullptr, m_s_sum);
      check_finite();
    } else {
      fast_forces<true, false>(p, list, m_table, 0.0, &m_s_sum, nullptr, tally);
    }
    check_bounds(true);
    tallied_step = step_count;
  }

  void step(bool do_tally, ContactSink* sink) override {
    if (kernel == Kernel::reference) {
      first_half(p, dt);
      move_walls(p, walls, dt);
      if (list.needs_rebuild(p)) list.build(p, box);
      if (do_tally)
        compute_forces<true>(m_law, p, list, dt, tally, sink, m_s_sum);
      else
        compute_forces<false>(m_law, p, list, dt, tally, nullptr, m_s_sum);
      ++step_count;
      time += dt;
      check_finite();
      check_bounds(do_tally);
      if (do_tally) tallied_step = step_count;
      second_half(p, dt);
      audit_powers();
      return;
    }
    WorkerPool& pool = this->pool();
    pool.begin_step();
    ++m_steps_since_plan;
    const bool rebuilt = drift_and_update_list(pool);
    if (do_tally)
      fast_forces<true, true>(p, list, m_table, dt, &m_s_sum, sink, tally);
    else
      fast_forces<false, true>(p, list, m_table, dt, nullptr, nullptr, tally);
    ++step_count;
    time += dt;
    check_bounds(do_tally);
    if (do_tally) tallied_step = step_count;
    pool.end_step(!rebuilt && !do_tally);
  }

  void collect_contacts(ContactSink& sink, StepTally& t) override {
    std::vector<double> s_sum;
    evaluate_on_copies(&sink, t, s_sum);
  }
  void evaluate_tally(StepTally& t, std::vector<double>& s_sum) override { evaluate_on_copies(nullptr, t, s_sum); }

 private:
  // Evaluates the current state on copies, so that nothing of it changes.
  void evaluate_on_copies(ContactSink* sink, StepTally& t, std::vector<double>& s_sum) {
    Particles copy = p;
    VerletList l = list;
    if (kernel == Kernel::reference) {
      compute_forces<true>(m_law, copy, l, 0.0, t, sink, s_sum);
      return;
    }
    PairTable table;
    fast_forces<true, false>(copy, l, table, 0.0, &s_sum, sink, t);
  }

  // First half-kick and drift of the mobile spheres, wall motion, and the list rebuilt when
  // some sphere moved more than skin/2 since the last build. Returns whether it was rebuilt.
  bool drift_and_update_list(WorkerPool& pool) {
    const std::vector<Vec3>& x0 = list.x_at_build();
    const bool never_built = x0.size() != p.size();
    const std::size_t n_mob = p.n_mobile;
    if (never_built) {
      first_half(p, dt);
      move_walls(p, walls, dt);
      list.build(p, box);
      return true;
    }
    const std::size_t nt = step_threads(pool);
    const ThreadPlan& plan = this->plan(nt);
    m_moved.assign(nt, 0.0);
    // the walls' own motion first (as move_walls), then each thread moves its spheres: its
    // mobile ones, and the bottom wall's (thread 0) or the top wall's (last thread)
    walls.bottom_x += walls.bottom_vx * dt;
    walls.top_x += walls.top_vx * dt;
    walls.top_z += walls.top_vz * dt;
    const std::size_t first_top = n_mob + p.n_bottom;
    per_thread(pool, nt, [&](std::size_t th) {
      double moved = drift_isa(p, x0, plan.pair_begin[th], plan.pair_begin[th + 1], dt);
      auto move = [&](std::size_t a0, std::size_t a1, const Vec3& v, bool top) {
        for (std::size_t a = a0; a < a1; ++a) {
          p.v[a] = v;
          p.w[a].setZero();
          p.x[a] += dt * p.v[a];
          if (top) p.x[a].z() = walls.top_z;
          moved = std::max(moved, (p.x[a] - x0[a]).squaredNorm());
        }
      };
      if (th == 0) move(n_mob, first_top, Vec3(walls.bottom_vx, 0, 0), false);
      if (th + 1 == nt) move(first_top, p.size(), Vec3(walls.top_vx, 0, walls.top_vz), true);
      m_moved[th] = moved;
    });
    double moved = 0;
    for (double m : m_moved) moved = std::max(moved, m);
    if (moved > 0.25 * list.skin() * list.skin()) {
      list.build(p, box);
      return true;
    }
    return false;
  }

  // The production kernel (kernel/fast_forces.h) on pp and l: the pair pass, the sphere pass
  // (with kKick the second half-kick and the audit), the statistics into t, and the contacts
  // into sink. Throws NumericalError on a non-finite force.
  template <bool kTally, bool kKick>
  void fast_forces(Particles& pp, VerletList& l, PairTable& table, double dt_history, std::vector<double>* s_sum,
                   ContactSink* sink, StepTally& t) {
    if (table.built_from != l.n_builds() || table.n_pairs != l.n_pairs()) table.build(l, pp, box);
    WorkerPool& pool = this->pool();
    // (the spare table's passes, outside a step, on all of the pool's threads)
    const std::size_t nt = &table == &m_table ? step_threads(pool) : static_cast<std::size_t>(pool.n_threads());
    const ThreadPlan& plan = &table == &m_table ? this->plan(nt) : m_spare_plan;
    if (&table != &m_table) m_spare_plan.build(pp, l, table, nt);
    const std::size_t n = pp.size();
    m_blocks.resize((n + kSphereBlock - 1) / kSphereBlock);
    if constexpr (kTally) s_sum->resize(n);
    double* s_out = kTally ? s_sum->data() : nullptr;
    auto sum_block = [&](std::size_t b) {
      gather_isa<kKick, kTally>(m_law, pp, l, table, dt, b * kSphereBlock, std::min(n, (b + 1) * kSphereBlock), s_out,
                                m_blocks[b]);
    };
    // each thread's pairs, with its early blocks summed as soon as their pairs are done (in
    // steps of 8 pairs from the thread's first, so that the eight-pair pass leaves a remainder
    // at the end only); then the late blocks (ThreadPlan)
    per_thread(pool, nt, [&](std::size_t th) {
      const std::size_t k0 = l.m_begin[plan.pair_begin[th]], k1 = l.m_begin[plan.pair_begin[th + 1]];
      std::size_t done = k0;
      for (std::size_t b : plan.early[th]) {
        // the pairs up to the block's last sphere's own; for a block with wall spheres, all of them
        const std::size_t a1 = std::min(n, (b + 1) * kSphereBlock);
        const std::size_t need = a1 <= pp.n_mobile ? l.m_begin[a1] : k1;
        if (need > done) {
          const std::size_t upto = std::min(k1, k0 + (need - k0 + 7) / 8 * 8);
          pair_pass<kTally>(m_law, pp, l, table, dt_history, done, upto);
          done = upto;
        }
        sum_block(b);
      }
      if (done < k1) pair_pass<kTally>(m_law, pp, l, table, dt_history, done, k1);
    }, kSlotPairs);
    per_thread(pool, nt, [&](std::size_t th) {
      for (std::size_t b : plan.late[th]) sum_block(b);
    }, kSlotSpheres);
    if constexpr (Law::has_history) l.m_xi.swap(table.xi_next);
    BlockSums sum;
    for (const BlockSums& b : m_blocks) add_block(sum, b);
    t = sum.tally;  // (the statistics of tally steps stay zero on the others)
    if constexpr (kKick) {
      t.e_damping = -sum.p_damp * dt;
      t.e_tangential = -sum.p_tang * dt;
    }
    if (!sum.finite) throw_non_finite(sum.first_bad);
    if (sink) collect_sink(m_law, l, table, *sink);
  }

  // The thread plan of the engine's own table, remade with the table or the thread count.
  const ThreadPlan& plan(std::size_t nt) {
    if (m_table.built_from != list.n_builds() || m_table.n_pairs != list.n_pairs()) m_table.build(list, p, box);
    // a step the pool runs on the calling thread alone, in a pool of several: the one-thread
    // plan, so that the step does a one-thread engine's work (the several threads' plan done
    // part by part leaves more blocks for after the pairs, when their records are out of cache)
    if (nt == 1 && pool().n_threads() > 1) {
      if (m_plan_one.n_threads != 1 || m_plan_one.built_from != m_table.built_from) m_plan_one.build(p, list, m_table, 1);
      return m_plan_one;
    }
    // remade with the table, and every kRebalanceSteps steps when the threads' paces differ
    const bool stale = m_plan.n_threads != nt || m_plan.built_from != m_table.built_from;
    if (stale || (nt > 1 && m_steps_since_plan >= kRebalanceSteps)) {
      m_steps_since_plan = 0;
      if (rebalance(nt) || stale) m_plan.build(p, list, m_table, nt);
    }
    return m_plan;
  }
  static constexpr std::int64_t kRebalanceSteps = 1024;
  std::int64_t m_steps_since_plan = 0;

  // Moves each thread's share of the pairs (with their early blocks) towards its measured pace
  // since the last plan: thread t did share[t] of the work in its part_seconds, so its pace is
  // share / seconds. Returns whether a share changed (paces more than 5 % apart). The late
  // blocks are cut into equal shares of their work (ThreadPlan::build).
  bool rebalance(std::size_t nt) {
    WorkerPool& pool = this->pool();
    const bool moved = rebalance_one(m_plan.pair_share, pool.part_seconds(kSlotPairs), nt);
    pool.reset_part_seconds();
    return moved;
  }
  static bool rebalance_one(std::vector<double>& share, const std::vector<double>& sec, std::size_t nt) {
    if (share.size() != nt || sec.size() != nt) {
      share.clear();
      return true;
    }
    double total = 0;
    for (double x : sec) total += x;
    if (total < 1e-3) return false;  // too little to go by
    std::vector<double> pace(nt);
    double sum = 0, lo = 1e300, hi = 0;
    for (std::size_t t = 0; t < nt; ++t) {
      sum += pace[t] = share[t] / std::max(sec[t], 1e-9);
      lo = std::min(lo, pace[t]);
      hi = std::max(hi, pace[t]);
    }
    if (hi < 1.05 * lo) return false;
    for (std::size_t t = 0; t < nt; ++t)
      share[t] = std::clamp(0.5 * share[t] + 0.5 * pace[t] / sum, 0.1 / static_cast<double>(nt), 1.0);
    double norm = 0;
    for (double x : share) norm += x;
    for (double& x : share) x /= norm;
    return true;
  }
  // The threads of this step's passes: the pool's, or 1 when the pool runs the step on the
  // calling thread alone; and a per-thread pass over that many.
  static std::size_t step_threads(const WorkerPool& pool) {
    return pool.serial_step() ? 1 : static_cast<std::size_t>(pool.n_threads());
  }
  template <class F>
  static void per_thread(WorkerPool& pool, std::size_t nt, const F& part, int slot = 0) {
    if (nt == 1)
      part(std::size_t{0});
    else
      pool.run_per_thread(part, slot);
  }

  // time slots of the pool: the drift and the pair pass with the early blocks (one split), the late blocks
  static constexpr int kSlotPairs = 0, kSlotSpheres = 1;

  Law m_law;
  PairTable m_table;
  ThreadPlan m_plan, m_plan_one, m_spare_plan;
  std::vector<BlockSums> m_blocks;
  std::vector<double> m_moved;
};

}  // namespace

Engine::Engine(Particles p_in, Box box_in, Walls walls_in, double dt_in, double skin, double max_ratio,
               const ContactParams& cp, bool keep_history)
    : p(std::move(p_in)),
      box(box_in),
      walls(walls_in),
      list(skin, keep_history),
      contact(cp),
      dt(dt_in),
      max_overlap_ratio(max_ratio) {
  if (!(dt > 0) || !std::isfinite(dt)) throw std::invalid_argument("integration.dt must be > 0 s (got " + fmt(dt) + ")");
  if (!(max_ratio > 0 && max_ratio < 1))
    throw std::invalid_argument("limits.max_overlap_ratio must be in (0, 1) (got " + fmt(max_ratio) + ")");
  std::vector<double> masses;
  std::set<double> radii;
  for (std::size_t i = 0; i < p.size(); ++i) {
    radii.insert(p.radius[i]);
    if (i < p.n_mobile) masses.push_back(p.mass[i]);
  }
  std::sort(masses.begin(), masses.end());
  if (masses.empty()) throw std::invalid_argument("the scene has no mobile spheres");
  m_m_pair = masses.size() > 1 ? masses[0] * masses[1] / (masses[0] + masses[1]) : masses[0];
  for (double a : radii)
    for (double b : radii) {
      const double delta = max_ratio * std::min(a, b);
      m_bound_sqrt_dr = std::max(m_bound_sqrt_dr, std::sqrt(a * b / (a + b) * delta));
    }
  const double margin = stability_margin(m_bound_sqrt_dr);
  if (margin > 1.0)
    throw std::invalid_argument("integration.dt = " + fmt(dt) + " s is past the stability limit " + fmt(dt / margin) +
                                " s of the stiffest contact allowed by limits.max_overlap_ratio = " + fmt(max_ratio) +
                                " (K_N = " + fmt(cp.k_n) + " Pa, tau = " + fmt(cp.tau) + " s); choose dt < " +
                                fmt(dt / margin) + " s");
}

namespace {
// dt sqrt(k/m) / (2 (sqrt(1+z^2) - z)), z = c / (2 sqrt(k m)), with k and c of sqrt_dr.
double margin_of(double dt, double k_n, double tau, double sqrt_dr, double m) {
  const double k = contact::hertz_stiffness(k_n, sqrt_dr);
  const double c = contact::damping_coefficient(k_n, tau, sqrt_dr);
  if (k <= 0) return 0.0;
  const double omega = std::sqrt(k / m);
  const double z = c / (2.0 * std::sqrt(k * m));
  return dt * omega / (2.0 * (std::sqrt(1.0 + z * z) - z));
}
}  // namespace

void Engine::audit_powers() {
  // Velocity Verlet read as leapfrog: K(n+3/2) - K(n+1/2) = dt sum F(n+1) . v(n+1) exactly, with
  // v(n+1) the full-step velocity. So the damping and tangential forces of this step, dotted
  // with the full-step velocities of all spheres (walls included), are the energy the scheme
  // removes through them; the pair loop's half-step estimate would be first order only.
  double p_damp = 0, p_tang = 0;
  for (std::size_t k = 0; k < p.size(); ++k) {
    p_damp += p.f_damp[k].dot(p.v[k]);
    p_tang += p.f_tang[k].dot(p.v[k]) + p.t[k].dot(p.w[k]);
  }
  tally.e_damping = -p_damp * dt;
  tally.e_tangential = -p_tang * dt;
}

double Engine::stability_margin(double sqrt_dr) const {
  return margin_of(dt, contact.k_n, contact.tau, sqrt_dr, m_m_pair);
}

namespace {
// The largest stable dt for per-sphere sums s_sum (masses mass) and the stiffest contact max_sqrt_dr.
double stable_dt_of(const Engine& e, const std::vector<double>& s_sum, double max_sqrt_dr, double m_pair) {
  double worst = margin_of(1.0, e.contact.k_n, e.contact.tau, max_sqrt_dr, m_pair);
  for (std::size_t i = 0; i < e.p.n_mobile && i < s_sum.size(); ++i)
    worst = std::max(worst, margin_of(1.0, e.contact.k_n, e.contact.tau, s_sum[i], e.p.mass[i]));
  return worst > 0 ? 1.0 / worst : std::numeric_limits<double>::infinity();
}
}  // namespace

double Engine::bound_dt() const { return 1.0 / margin_of(1.0, contact.k_n, contact.tau, m_bound_sqrt_dr, m_m_pair); }

double Engine::stable_dt() const { return stable_dt_of(*this, m_s_sum, tally.max_sqrt_dr, m_m_pair); }

double Engine::stable_dt_now() {
  if (tallied_step == step_count) return stable_dt();
  StepTally t;
  std::vector<double> s_sum;
  evaluate_tally(t, s_sum);
  return stable_dt_of(*this, s_sum, t.max_sqrt_dr, m_m_pair);
}

double Engine::particle_stability_margin(std::size_t* worst) const {
  double best = 0;
  for (std::size_t i = 0; i < p.n_mobile && i < m_s_sum.size(); ++i) {
    const double m = margin_of(dt, contact.k_n, contact.tau, m_s_sum[i], p.mass[i]);
    if (m > best) {
      best = m;
      if (worst) *worst = i;
    }
  }
  return best;
}

WorkerPool& Engine::pool() {
  const int nt = std::max(1, n_threads);
  if (!m_pool || m_pool->n_threads() != nt || m_pool_spin_us != spin_us) {
    m_pool = std::make_unique<WorkerPool>(nt, spin_us);
    m_pool_spin_us = spin_us;
  }
  m_pool->set_adaptive(adaptive_threads);
  return *m_pool;
}

void Engine::throw_non_finite(std::size_t bad) const {
  throw NumericalError("non-finite force or torque on sphere id " + std::to_string(p.id[bad]) + " (index " +
                       std::to_string(bad) + ") at step " + std::to_string(step_count) + ", position (" +
                       fmt(p.x[bad].x()) + ", " + fmt(p.x[bad].y()) + ", " + fmt(p.x[bad].z()) + ") m");
}

void Engine::check_finite() const {
  double sum = 0;
  for (std::size_t i = 0; i < p.n_mobile; ++i) sum += p.f[i].squaredNorm() + p.t[i].squaredNorm();
  if (std::isfinite(sum)) return;
  std::size_t bad = 0;
  while (bad < p.n_mobile && std::isfinite(p.f[bad].squaredNorm() + p.t[bad].squaredNorm())) ++bad;
  throw_non_finite(bad);
}

void Engine::check_bounds(bool tallied) {
  if (tally.max_overlap_ratio > max_overlap_ratio)
    throw NumericalError("overlap bound passed at step " + std::to_string(step_count) + ": spheres id " +
                         std::to_string(p.id[tally.worst_i]) + " and id " + std::to_string(p.id[tally.worst_j]) +
                         " overlap by delta/min(R) = " + fmt(tally.max_overlap_ratio) +
                         " > limits.max_overlap_ratio = " + fmt(max_overlap_ratio));
  if (tallied) {
    std::size_t worst = 0;
    last_particle_margin = particle_stability_margin(&worst);
    if (last_particle_margin > 1.0)
      throw NumericalError("time step past the stability limit of the contact network at step " +
                           std::to_string(step_count) + ": sphere id " + std::to_string(p.id[worst]) +
                           " has summed contact stiffness " + fmt(contact::hertz_stiffness(contact.k_n, m_s_sum[worst])) +
                           " N/m and damping " + fmt(contact::damping_coefficient(contact.k_n, contact.tau, m_s_sum[worst])) +
                           " kg/s, margin " + fmt(last_particle_margin) + " > 1 at dt = " + fmt(dt) +
                           " s; choose integration.dt < " + fmt(dt / last_particle_margin) + " s");
  }
  const double margin = stability_margin(tally.max_sqrt_dr);
  if (margin > 1.0)
    throw NumericalError("time step past the stability limit at step " + std::to_string(step_count) +
                         ": margin " + fmt(margin) + " > 1 at the stiffest contact (sqrt(R delta) = " + fmt(tally.max_sqrt_dr) +
                         " m; the most overlapped pair is spheres id " + std::to_string(p.id[tally.worst_i]) + " and id " +
                         std::to_string(p.id[tally.worst_j]) + "); choose integration.dt < " + fmt(dt / margin) + " s");
}

std::unique_ptr<Engine> make_engine(Particles p, Box box, Walls walls, double dt, double skin, double max_ratio,
                                    const ContactParams& cp) {
  std::unique_ptr<Engine> e;
  const bool found = contact::Laws::visit(cp, [&](auto law) {
    e = std::make_unique<EngineImpl<decltype(law)>>(law, std::move(p), box, walls, dt, skin, max_ratio, cp);
  });
  if (!found)
    throw std::invalid_argument("contact.model must be one of " + contact::Laws::names() + " (got '" + cp.model +
                                "')");
  return e;
}

}  // namespace sim
