#include "code_version.h"
#include "simulator/record/recorder.h"

#include "simulator/contact/hertz_normal.h"
#include "simulator/contact/viscous_damping.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <numbers>
#include <utility>


namespace sim {

std::vector<double> Audit::pack() const {
  return {work_walls,  diss_damping, diss_friction,   e_ref,
          prev_power,  max_sqrt_dr,  max_overlap,     n_clamped,
          segment_strain0, e_ref_set ? 1.0 : 0.0, absorbed_tangential, e_t_ref,
          shear_samples, shear_samples_fast};
}

void Audit::unpack(const std::vector<double>& a) {
  // 12 values: checkpoints written before the shear-sample counters existed (they restart at 0).
  if (a.size() != 14 && a.size() != 12)
    throw std::runtime_error("checkpoint accumulators: expected 14 (or 12) values, found " + std::to_string(a.size()));
  work_walls = a[0];
  diss_damping = a[1];
  diss_friction = a[2];
  e_ref = a[3];
  prev_power = a[4];
  max_sqrt_dr = a[5];
  max_overlap = a[6];
  n_clamped = a[7];
  segment_strain0 = a[8];
  e_ref_set = a[9] != 0.0;
  absorbed_tangential = a[10];
  e_t_ref = a[11];
  shear_samples = a.size() > 12 ? a[12] : 0.0;
  shear_samples_fast = a.size() > 13 ? a[13] : 0.0;
}

AuditBalance balance(const Audit& a, const Energies& en) {
  AuditBalance b;
  const double d_total = en.e_n + en.e_t + en.e_k - a.e_ref;
  const double d_t = en.e_t - a.e_t_ref;
  const double dissipated = a.diss_damping + a.diss_friction;
  const double scale = std::max({std::abs(a.work_walls), std::abs(d_total) + dissipated, 1e-300});
  b.spec_residual = (a.work_walls - d_total - dissipated) / scale;
  b.tangential_other = a.absorbed_tangential - d_t - a.diss_friction;
  b.integration_residual = (a.work_walls - (d_total - d_t) - a.diss_damping - a.absorbed_tangential) / scale;
  return b;
}

Recorder::Recorder(const Config& c, std::unique_ptr<formats::RecordWriter> writer)
    : m_config(c),
      m_sample_every(c.sample_every),
      m_snapshot_every(c.snapshot_every),
      m_events({c.event_snapshot_every, c.event_window_before, c.event_window_after},
               {c.trigger_dt_q, c.trigger_threshold, c.trigger_merge_gap, c.trigger_history, c.trigger_warmup}) {
  using W = formats::AsyncRecordWriter;
  if (writer) m_writer = std::make_unique<W>(std::move(writer), c.async_writer ? W::Mode::kThreaded : W::Mode::kSynchronous);
}

Energies Recorder::energies(const Engine& e) {
  Energies en;
  en.e_n = e.tally.sum_e_n;
  en.e_t = e.tally.sum_e_t;
  const Particles& p = e.p;
  for (std::size_t i = 0; i < p.n_mobile; ++i)
    en.e_k += 0.5 * p.mass[i] * p.v[i].squaredNorm() + 0.5 / p.inv_inertia[i] * p.w[i].squaredNorm();
  return en;
}

double Recorder::wall_power(const Engine& e) {
  double pw = 0;
  for (std::size_t k = e.p.n_mobile; k < e.p.size(); ++k) pw -= e.p.f[k].dot(e.p.v[k]);
  return pw;
}

void sample_row(const Engine& e, const Audit& a, double strain, double shear_rate, double d, double* row) {
  using namespace formats;
  const StepTally& t = e.tally;
  const Particles& p = e.p;
  const Energies en = Recorder::energies(e);
  const double area = e.box.lx * e.box.ly;
  const double volume = area * e.walls.top_z;
  Vec3 fb = Vec3::Zero(), ft = Vec3::Zero();
  for (std::size_t k = p.n_mobile; k < p.size(); ++k) (p.is_top(k) ? ft : fb) += p.f[k];
  // material density: mobile mass over mobile volume
  double mass = 0, vol = 0;
  for (std::size_t i = 0; i < p.n_mobile; ++i) {
    mass += p.mass[i];
    vol += 4.0 / 3.0 * std::numbers::pi * p.radius[i] * p.radius[i] * p.radius[i];
  }
  const double rho_s = mass / vol;
  row[kStrain] = strain;
  row[kNC] = static_cast<double>(2 * t.n_contacts - t.n_wall_contacts) / static_cast<double>(p.n_mobile);
  row[kRhoEE] = en.e_n / volume;
  row[kRhoET] = en.e_t / volume;
  row[kRhoK] = en.e_k / volume;
  row[kNContacts] = static_cast<double>(t.n_contacts);
  row[kFracSliding] = t.n_contacts ? static_cast<double>(t.n_sliding) / static_cast<double>(t.n_contacts) : 0.0;
  row[kMeanMu] = t.n_contacts ? t.sum_mu / static_cast<double>(t.n_contacts) : 0.0;
  row[kBottomFx] = fb.x();
  row[kBottomFy] = fb.y();
  row[kBottomFz] = fb.z();
  row[kTopFx] = ft.x();
  row[kTopFy] = ft.y();
  row[kTopFz] = ft.z();
  row[kShearStress] = (fb.x() - ft.x()) / (2 * area);
  row[kNormalStress] = (ft.z() - fb.z()) / (2 * area);
  const double pressure = row[kNormalStress];
  row[kInertiaNumber] = shear_rate == 0 ? 0.0
                        : pressure > 0  ? shear_rate * d / std::sqrt(pressure / rho_s)
                                        : std::numeric_limits<double>::infinity();
  row[kTopWallZ] = e.walls.top_z;
  row[kMaxOverlapRatio] = a.max_overlap;
  row[kMaxStiffness] = contact::hertz_stiffness(e.contact.k_n, a.max_sqrt_dr);
  row[kMaxDamping] = contact::damping_coefficient(e.contact.k_n, e.contact.tau, a.max_sqrt_dr);
  row[kStabilityMargin] = e.stability_margin(a.max_sqrt_dr);
  row[kNDampingClamped] = a.n_clamped;
  row[kWorkWalls] = a.work_walls;
  row[kDissDamping] = a.diss_damping;
  row[kDissFriction] = a.diss_friction;
  const AuditBalance b = balance(a, en);
  row[kEnergyResidual] = b.spec_residual;
  row[kAbsorbedTangential] = a.absorbed_tangential;
  row[kTangentialOther] = b.tangential_other;
  row[kIntegrationResidual] = b.integration_residual;
  row[kParticleStabilityMargin] = e.last_particle_margin;
  row[kDt] = e.dt;
}

void Recorder::after_step(const Engine& e, Audit& a, std::int32_t stage, double strain, double shear_rate,
                          ContactSink* sink, SampleClock clock) {
  const StepTally& t = e.tally;
  // Leapfrog form, like the dissipation terms (Engine::audit_powers): dt times this step's
  // power; prev_power is kept for the checkpoint layout.
  const double power = wall_power(e);
  if (e.step_count > 0) a.work_walls += e.dt * power;
  a.prev_power = power;
  a.diss_damping += t.e_damping;
  a.diss_friction += t.e_friction;
  a.absorbed_tangential += t.e_tangential;
  a.max_sqrt_dr = std::max(a.max_sqrt_dr, t.max_sqrt_dr);
  a.max_overlap = std::max(a.max_overlap, t.max_overlap_ratio);
  a.n_clamped += static_cast<double>(t.n_clamped);
  const std::int64_t step = e.step_count;
  if (clock == SampleClock::kNow || (clock == SampleClock::kSteps && wants_sample(step))) {
    if (!a.e_ref_set) {
      const Energies en = energies(e);
      a.e_ref = en.e_n + en.e_t + en.e_k;
      a.e_t_ref = en.e_t;
      a.e_ref_set = true;
    }
    double row[formats::kObsCount];
    sample_row(e, a, strain, shear_rate, m_config.d, row);
    if (stage == formats::kStageShear) {
      a.shear_samples += 1;
      if (!(row[formats::kInertiaNumber] <= kQuasiStaticInertia)) a.shear_samples_fast += 1;
    }
    if (m_writer) m_writer->append_sample(step, e.time, row, stage);
    if (m_on_sample) m_on_sample(e, row);
    a.max_sqrt_dr = a.max_overlap = a.n_clamped = 0;
    if (m_writer && stage == formats::kStageShear && m_events.active())
      m_events.on_sample(strain, row[formats::kNC], *m_writer);
  }
  if (m_writer && sink && wants_snapshot(step, stage)) {
    if (stage == formats::kStageShear && m_events.active())
      m_events.on_snapshot(snapshot(e, step, strain, *sink, m_events.reuse()), wants_periodic_snapshot(step),
                           *m_writer);
    else
      m_writer->append_snapshot(snapshot(e, step, strain, *sink));  // the writer's thread, if any, writes it
  }
}

formats::Snapshot Recorder::snapshot(const Engine& e, std::int64_t step, double strain, ContactSink& sink,
                                     formats::Snapshot s) {
  const Particles& p = e.p;
  s.step = step;
  s.time = e.time;
  s.strain = strain;
  s.window = -1;
  s.position.resize(3 * p.size());
  s.velocity.resize(3 * p.size());
  s.spin.resize(3 * p.size());
  for (std::size_t k = 0; k < p.size(); ++k)
    for (int d = 0; d < 3; ++d) {
      s.position[3 * k + d] = p.x[k][d];
      s.velocity[3 * k + d] = p.v[k][d];
      s.spin[3 * k + d] = p.w[k][d];
    }
  // a swap instead of a copy: a megabyte less to stream through the stepping core's cache
  std::swap(static_cast<formats::ContactRows&>(s), sink);
  sink.clear();
  return s;
}

int Recorder::save_held(const std::string& checkpoint_path, std::int64_t step, int slot) const {
  if (!m_writer || !m_events.active()) return -1;
  const std::string path = held_path(checkpoint_path, slot), tmp = path + ".tmp";
  formats::RecordHeader h = m_header;
  h.parameters.push_back({"held", "checkpoint_step", std::to_string(step), "1"});
  try {
    formats::RecordWriter w(tmp, h);
    for (const formats::Snapshot& s : m_events.held()) w.append_snapshot(s);
    w.close();
  } catch (...) {
    std::remove(tmp.c_str());  // a full disk leaves no half file
    throw;
  }
  std::filesystem::rename(tmp, path);
  return slot;
}

void Recorder::held_saved(const std::string& checkpoint_path, int slot) {
  std::error_code ec;
  for (int k = 0; k < 2; ++k)
    if (k != slot) std::filesystem::remove(held_path(checkpoint_path, k), ec);
  std::filesystem::remove(held_path_v1(checkpoint_path), ec);
  m_held_slot = slot;
}

formats::RecordCounts Recorder::record_counts() const {
  if (!m_writer) return {-1, -1, -1};
  return m_writer->flushed_counts();
}

void Recorder::restore_events(const std::vector<double>& strain, const std::vector<double>& n_C,
                              std::vector<formats::Snapshot>&& held, int held_slot) {
  m_events.replay(strain, n_C);
  m_events.restore_held(std::move(held));
  m_held_slot = held_slot;
}

void Recorder::finish() {
  if (m_writer) m_events.finish(*m_writer);
}

void Recorder::flush() {
  if (m_writer) m_writer->flush();
}

formats::CheckpointData to_checkpoint(const Engine& e, const std::string& config_text, const std::string& rng_state,
                                      std::int32_t segment, std::int64_t segment_step, double strain, const Audit& a) {
  formats::CheckpointData c;
  c.creator_version = CODE_VERSION;
  c.config_text = config_text;
  c.rng_state = rng_state;
  c.step = e.step_count;
  c.time = e.time;
  c.dt = e.dt;
  c.stage = segment;
  c.stage_step = segment_step;
  const Particles& p = e.p;
  c.n_mobile = static_cast<std::int64_t>(p.n_mobile);
  c.bottom_x_offset = e.walls.bottom_x;
  c.top_x_offset = e.walls.top_x;
  c.top_z = e.walls.top_z;
  c.strain = strain;
  c.accumulators = a.pack();
  c.id = p.id;
  c.type = p.type;
  c.radius = p.radius;
  c.mass = p.mass;
  auto flat = [&](const std::vector<Vec3>& v, std::vector<double>& out) {
    out.resize(3 * v.size());
    for (std::size_t k = 0; k < v.size(); ++k)
      for (int d = 0; d < 3; ++d) out[3 * k + d] = v[k][d];
  };
  flat(p.x, c.position);
  flat(p.v, c.velocity);
  flat(p.w, c.spin);
  flat(p.f, c.force);
  flat(p.t, c.torque);
  const VerletList& l = e.list;
  for (std::size_t i = 0; l.keeps_history() && i + 1 < l.m_begin.size(); ++i)
    for (std::uint32_t k = l.m_begin[i]; k < l.m_begin[i + 1]; ++k)
      if (!l.m_xi[k].isZero(0.0)) {
        c.hist_i.push_back(static_cast<std::int64_t>(i));
        c.hist_j.push_back(l.m_j[k]);
        for (int d = 0; d < 3; ++d) c.hist_xi.push_back(l.m_xi[k][d]);
      }
  c.box_x = e.box.lx;
  c.box_y = e.box.ly;
  return c;
}

void from_checkpoint(const formats::CheckpointData& c, Particles& p, Box& box, Walls& w) {
  const std::size_t n = c.id.size();
  p = Particles{};
  p.n_mobile = static_cast<std::size_t>(c.n_mobile);
  p.id = c.id;
  p.type = c.type;
  p.radius = c.radius;
  p.mass = c.mass;
  auto unflat = [&](const std::vector<double>& in, std::vector<Vec3>& out) {
    out.resize(n);
    for (std::size_t k = 0; k < n; ++k) out[k] = Vec3(in[3 * k], in[3 * k + 1], in[3 * k + 2]);
  };
  unflat(c.position, p.x);
  unflat(c.velocity, p.v);
  unflat(c.spin, p.w);
  for (std::size_t k = p.n_mobile; k < n; ++k) (c.type[k] == kTypeTopWall ? p.n_top : p.n_bottom)++;
  w.bottom_x = c.bottom_x_offset;
  w.top_x = c.top_x_offset;
  w.top_z = c.top_z;
  finish_particles(p);
  unflat(c.force, p.f);
  unflat(c.torque, p.t);
  box = {c.box_x, c.box_y};
}

void restore_engine(Engine& e, const formats::CheckpointData& c) {
  e.step_count = c.step;
  e.time = c.time;
  e.list.build(e.p, e.box);
  e.list.set_histories(c.hist_i, c.hist_j, c.hist_xi);
}

std::unique_ptr<Engine> engine_from_checkpoint(const formats::CheckpointData& c, double dt, double skin,
                                               double max_overlap_ratio, const ContactParams& cp,
                                               const std::function<void(Engine&)>& configure) {
  Particles p;
  Box box;
  Walls w;
  from_checkpoint(c, p, box, w);
  auto e = make_engine(std::move(p), box, w, dt, skin, max_overlap_ratio, cp);
  if (configure) configure(*e);
  restore_engine(*e, c);
  return e;
}

}  // namespace sim
