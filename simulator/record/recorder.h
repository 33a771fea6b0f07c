// simulator/record/recorder.h -- what is written and when: samples, snapshots, checkpoints.
//
// Every step the recorder integrates the energy audit (SPEC section 6):
//   W   += dt (P_n + P_{n+1}) / 2,  P = sum over wall spheres of (-F_on_wall) . v_wall
//   D_d += sum over contacts of (F_N - F_el) ddelta/dt dt        (normal damping)
//   D_f += sum over sliding contacts of mu|F_N| |xi_trial - xi|  (friction)
//   A_T += sum over contacts of -F_T . v_T dt                     (absorbed tangentially)
// and keeps running maxima for the stability columns. On sample steps it writes one row of
// formats::kObservables with two residuals:
//   SPEC's   (W - d(E_N + E_T + K) - D_d - D_f) / scale   (section 6)
//   closed   (W - d(E_N + K) - D_d - A_T) / scale         (time-integration error alone)
// and their difference A_T - dE_T - D_f (tangential_other): what the tangential springs gain
// or lose through their delta-dependent stiffness K_T sqrt(R delta) and the projection of xi,
// which is neither work nor sliding. It calls formats/, never HDF5. Before a checkpoint (HDF5
// on the calling thread) the caller flushes: the record's worker is then idle.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "formats/async_record_writer.h"
#include "formats/checkpoint.h"
#include "formats/record.h"
#include "simulator/config/config.h"
#include "simulator/engine/engine.h"
#include "simulator/record/event_windows.h"

namespace sim {

// Run-integrated quantities that a checkpoint must carry (stored in CheckpointData::accumulators).
struct Audit {
  double work_walls = 0;
  double diss_damping = 0;
  double diss_friction = 0;
  double absorbed_tangential = 0;
  double e_ref = 0;          // elastic + kinetic energy when the record started
  double prev_power = 0;     // wall power of the last step; unused since the work is summed in leapfrog
                             // form, kept as slot 4 of the checkpoint's /accumulators (their layout)
  double max_sqrt_dr = 0;    // running maxima since the previous sample
  double max_overlap = 0;
  double n_clamped = 0;
  double segment_strain0 = 0;
  bool e_ref_set = false;
  double e_t_ref = 0;        // tangential spring energy when the record started
  double shear_samples = 0;      // samples taken in the shear stage
  double shear_samples_fast = 0; // of which with inertia number I > kQuasiStaticInertia (or P <= 0)

  std::vector<double> pack() const;
  void unpack(const std::vector<double>& a);
};

// The quasi-static bound on the inertia number (Tsai et al., Appendix A: I << 1e-2).
inline constexpr double kQuasiStaticInertia = 1e-2;

struct Energies {
  double e_n = 0, e_t = 0, e_k = 0;
};

// The audit's derived numbers for the current energies.
struct AuditBalance {
  double spec_residual = 0;         // SPEC section 6 residual
  double tangential_other = 0;      // J
  double integration_residual = 0;  // closed balance
};
AuditBalance balance(const Audit& a, const Energies& en);

// One sample row in formats::kObservables order from the engine's last tallied evaluation.
void sample_row(const Engine& e, const Audit& a, double strain, double shear_rate, double d, double* row);

class Recorder {
 public:
  // writer (may be null: nothing written) goes behind an AsyncRecordWriter, threaded or
  // synchronous as c.async_writer says.
  Recorder(const Config& c, std::unique_ptr<formats::RecordWriter> writer);

  // Whether the step after which stage `stage` is at `step` needs statistics, a sample row, or
  // the contacts of a snapshot (periodic, or held for the event windows in the shear stage).
  bool wants_tally(std::int64_t step, std::int32_t stage) const {
    return wants_sample(step) || wants_snapshot(step, stage);
  }
  bool wants_sample(std::int64_t step) const { return m_sample_every > 0 && step % m_sample_every == 0; }
  bool wants_snapshot(std::int64_t step, std::int32_t stage) const {
    return wants_periodic_snapshot(step) || (stage == formats::kStageShear && m_events.wants_snapshot(step));
  }
  bool wants_periodic_snapshot(std::int64_t step) const {
    return m_snapshot_every > 0 && step % m_snapshot_every == 0;
  }

  // When a sample row is due: every output.sample_every steps (kSteps), or where the caller's
  // step control says (integration.dt = auto samples at fixed strain: kNow on the step that
  // ends a sample interval, kNotNow on the others).
  enum class SampleClock { kSteps, kNow, kNotNow };
  // After each engine step (or the set-up evaluation): integrates the audit and writes what is due.
  void after_step(const Engine& e, Audit& audit, std::int32_t stage, double strain, double shear_rate,
                  ContactSink* sink, SampleClock clock = SampleClock::kSteps);
  void flush();
  // The end of the run: periodic snapshots still held for the event windows are written.
  void finish();
  const EventWindows& event_windows() const { return m_events; }
  // Event windows across checkpoints: the held snapshots go to a file beside the checkpoint
  // (a record with the run's header and checkpoint_step in /parameters/held), and a resume
  // replays the record's shear samples up to the checkpoint and takes them back. There are
  // two such files, slots a and b, used in turn: a checkpoint names its slot, and the next
  // checkpoint writes the other one, so a kill at any point leaves the checkpoint on disk
  // with the held file it names (the pair is never mixed).
  void set_header(const formats::RecordHeader& h) { m_header = h; }
  // Writes the held snapshots of step into slot `slot` of checkpoint_path; returns the slot,
  // or -1 when nothing is held (no record, or no event windows).
  int save_held(const std::string& checkpoint_path, std::int64_t step, int slot) const;
  // The slot the next checkpoint at checkpoint_path writes, and the bookkeeping once that
  // checkpoint is on disk naming `slot` (-1: none): the other slot's file is removed.
  int next_held_slot() const { return m_held_slot == 0 ? 1 : 0; }
  void held_saved(const std::string& checkpoint_path, int slot);
  void restore_events(const std::vector<double>& strain, const std::vector<double>& n_C,
                      std::vector<formats::Snapshot>&& held, int held_slot);
  static std::string held_path(const std::string& checkpoint_path, int slot) {
    return checkpoint_path + (slot == 1 ? ".held-b.h5" : ".held-a.h5");
  }
  // The one held file of checkpoints of version 1.
  static std::string held_path_v1(const std::string& checkpoint_path) { return checkpoint_path + ".held.h5"; }
  // The record's rows made durable by the last flush (-1 each without a record).
  formats::RecordCounts record_counts() const;
  // Also hands every sample row to this function (the accuracy study collects them so).
  void set_on_sample(std::function<void(const Engine&, const double*)> f) { m_on_sample = std::move(f); }

  static Energies energies(const Engine& e);
  // A full snapshot of the engine's state with the contacts of sink.
  // The snapshot of this step, filled into s (whose arrays, if it has any, are reused). The
  // contact rows are taken from sink by a swap, not copied; sink is left empty (holding s's
  // old storage for the next snapshot step).
  static formats::Snapshot snapshot(const Engine& e, std::int64_t step, double strain, ContactSink& sink,
                                    formats::Snapshot s = {});
  static double wall_power(const Engine& e);

 private:
  Config m_config;
  std::unique_ptr<formats::AsyncRecordWriter> m_writer;
  std::int64_t m_sample_every, m_snapshot_every;
  EventWindows m_events;
  formats::RecordHeader m_header;
  int m_held_slot = -1;  // the slot named by the checkpoint on disk
  std::function<void(const Engine&, const double*)> m_on_sample;
};

// Full-state conversion for checkpoints.
formats::CheckpointData to_checkpoint(const Engine& e, const std::string& config_text, const std::string& rng_state,
                                      std::int32_t segment, std::int64_t segment_step, double strain, const Audit& a);
// Rebuilds particles and walls; the engine must then be made from them and restore_engine called.
void from_checkpoint(const formats::CheckpointData& c, Particles& p, Box& box, Walls& w);
// Step counter, time, neighbour list and tangential histories of the checkpoint.
void restore_engine(Engine& e, const formats::CheckpointData& c);
// The two above with make_engine between them: an engine of law cp at step dt in the checkpoint's
// state. configure (threads, kernel, walls) runs on the new engine before the state goes in.
std::unique_ptr<Engine> engine_from_checkpoint(const formats::CheckpointData& c, double dt, double skin,
                                               double max_overlap_ratio, const ContactParams& cp,
                                               const std::function<void(Engine&)>& configure = {});

}  // namespace sim
