// simulator/engine/engine.h -- one time step of the whole system, for the contact law of the scene.
//
// The engine owns the state (particles, walls, box), the Verlet list and the step counter.
// The contact law is fixed at construction: make_engine maps contact.model to one of the
// instantiations listed in contact/scenes.h, so the force loop has no branch on the law.
// After every force evaluation the engine checks (inside the force passes, which already visit
// every sphere and contact):
//   - the explicit stability limit  dt sqrt(k/m_ij) <= 2 (sqrt(1+z^2) - z),
//     k = 1.5 K_N sqrt(R_ij delta), c = K_N tau sqrt(R_ij delta), z = c / (2 sqrt(k m_ij)),
//     at the stiffest contact, with m_ij the smallest pair mass (SPEC section 2);
//   - on tally steps, the same limit for each mobile sphere against all its contacts at once,
//     k_i = 1.5 K_N sum sqrt(R_ij delta), c_i = K_N tau sum sqrt(R_ij delta), with its own mass
//     m_i (the network is stiffer than its stiffest contact: a sphere with n contacts feels
//     their sum, and the single-contact criterion alone let an over-damped run oscillate
//     from step to step without ever tripping);
//   - the overlap bound delta / min(R_i, R_j) <= limits.max_overlap_ratio;
//   - that the summed force is finite.
// A violation throws NumericalError naming the step, the spheres and the values.
#pragma once

#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>

#include "simulator/contact/params.h"
#include "simulator/kernel/forces.h"
#include "simulator/neighbour/verlet_list.h"
#include "simulator/parallel/pool.h"
#include "simulator/core/state.h"

namespace sim {

struct NumericalError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class Engine {
 public:
  Engine(Particles p, Box box, Walls walls, double dt, double skin, double max_overlap_ratio,
         const ContactParams& cp, bool keep_history);
  virtual ~Engine() = default;

  // Force evaluation without advancing histories (start of a run).
  virtual void setup_forces() = 0;
  // One velocity-Verlet step; tally fills the per-sample statistics, sink the contacts.
  virtual void step(bool tally, ContactSink* sink) = 0;
  // Re-evaluates the contacts of the current state without changing anything (snapshots of
  // a state whose last step was not tallied).
  virtual void collect_contacts(ContactSink& sink, StepTally& tally) = 0;
  // The same evaluation's statistics and each sphere's sum of sqrt(delta R_ij) (no sink).
  virtual void evaluate_tally(StepTally& tally, std::vector<double>& s_sum) = 0;

  // The largest dt that both stability checks pass for the contacts of the last tallied
  // evaluation (each mobile sphere against its summed contacts, and the stiffest single
  // contact), +inf without contacts. Margins grow linearly with dt, so this is
  // dt / max(margins), here computed with dt = 1. Requires tallied_step == step_count.
  double stable_dt() const;
  // The same for the current state: from the last step's evaluation when it was tallied, else
  // from a fresh evaluation on copies (changes nothing).
  double stable_dt_now();
  std::int64_t tallied_step = -1;  // step_count of the last tallied evaluation

  // Stability margin (< 1 is stable) of a contact with sqrt(R_ij delta) = sqrt_dr.
  double stability_margin(double sqrt_dr) const;
  // Largest per-sphere margin of the last tallied evaluation (summed contacts, own mass).
  double particle_stability_margin(std::size_t* worst = nullptr) const;
  double last_particle_margin = 0;
  // The single-contact stability limit (s) of the stiffest contact that the overlap bound
  // limits.max_overlap_ratio allows between the scene's sizes, with the smallest pair mass;
  // the engine refuses a dt past it.
  double bound_dt() const;

  Particles p;
  Box box;
  Walls walls;
  VerletList list;
  StepTally tally;
  ContactParams contact;
  double dt;
  double max_overlap_ratio;
  std::int64_t step_count = 0;
  double time = 0;
  // Threads of the force passes; records are bit-identical for every count.
  int n_threads = 1;
  // How long a waiting thread spins before it sleeps (us), and whether the engine may run a
  // step on one thread when that is faster (another process holds a core): parallel/pool.h.
  double spin_us = 50.0;
  bool adaptive_threads = true;
  // Steps run on all threads and on the calling thread alone (production kernel).
  std::int64_t steps_parallel() const { return m_pool ? m_pool->steps_parallel() : 0; }
  std::int64_t steps_serial() const { return m_pool ? m_pool->steps_serial() : 0; }
  // Which force kernel steps the system: the production kernel, or the reference kernel
  // (simulator/kernel/forces.h, one pair at a time) that tests and benchmarks compare it against.
  enum class Kernel { fast, reference };
  Kernel kernel = Kernel::fast;

 protected:
  // Stops on a non-finite force (reference kernel; the production kernel checks in its pass).
  void check_finite() const;
  [[noreturn]] void throw_non_finite(std::size_t sphere) const;
  // Stops on a passed overlap bound or stability limit (network limit on tallied steps).
  void check_bounds(bool tallied);
  WorkerPool& pool();
  // Energy removed this step by damping and by tangential forces (into tally).
  void audit_powers();
  std::vector<double> m_s_sum;  // per-sphere sum of sqrt(delta R_ij), tally steps

 private:
  std::unique_ptr<WorkerPool> m_pool;
  double m_pool_spin_us = 0;
  double m_m_pair = 0;
  double m_bound_sqrt_dr = 0;
};

// Validates cp (throws std::invalid_argument naming the option) and builds the engine.
std::unique_ptr<Engine> make_engine(Particles p, Box box, Walls walls, double dt, double skin,
                                    double max_overlap_ratio, const ContactParams& cp);

}  // namespace sim
