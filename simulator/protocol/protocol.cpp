#include "simulator/protocol/protocol.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <map>

#include "formats/checkpoint.h"
#include "simulator/integrate/step_control.h"
#include "simulator/core/text.h"

namespace sim {

const char* stage_name(std::int32_t stage) {
  switch (stage) {
    case kStageCompress: return "compress";
    case kStageRelax: return "relax";
    case kStageDecorrelate: return "decorrelate";
    case kStageShear: return "shear";
    default: return "unknown";
  }
}

namespace {

// A step count as an integer; refuses counts that do not fit (a dt of 1e-300 s, say).
std::int64_t step_count(double n, const char* what) {
  if (!(n >= 0 && n < 4.6e18))
    throw std::invalid_argument(std::string(what) + " would take " + num(n) + " steps, more than 4.6e18: choose a larger time step");
  return static_cast<std::int64_t>(n);
}

std::int64_t steps_for_strain(double strain, double u, double dt, double z) {
  // Strain per step is u dt / z; the count is fixed by the configuration alone.
  return step_count(std::ceil(strain * z / (u * dt) - 1e-9), "a shearing stage");
}

std::string duration(double s) {
  char b[64];
  if (s < 120) std::snprintf(b, sizeof b, "%.0fs", s);
  else if (s < 7200) std::snprintf(b, sizeof b, "%.0fm%02.0fs", std::floor(s / 60), std::fmod(s, 60));
  else std::snprintf(b, sizeof b, "%.0fh%02.0fm", std::floor(s / 3600), std::fmod(std::floor(s / 60), 60));
  return b;
}

}  // namespace

std::vector<Segment> plan_segments(const Config& c, bool generated) {
  std::vector<Segment> s;
  if (generated) {
    s.push_back({"compress", kStageCompress, c.dt_prepare, -c.compress_speed, 0, Segment::End::kReachZ, c.z0, 0,
                 c.compress_model == "same" ? std::string() : c.compress_model});
    if (c.relax_time > 0)
      s.push_back({"relax", kStageRelax, c.dt_prepare, 0, 0, Segment::End::kSteps, 0,
                   step_count(std::ceil(c.relax_time / c.dt_prepare - 1e-9), "protocol.relax_time"), {}});
  }
  const double z_open = c.z0 * (1 + c.decorrelate_dilation);
  for (std::int64_t k = 0; k < c.decorrelate_cycles; ++k) {
    const std::string n = "decorrelate " + std::to_string(k + 1) + "/" + std::to_string(c.decorrelate_cycles);
    s.push_back({n + " open", kStageDecorrelate, c.dt_prepare, c.compress_speed, 0, Segment::End::kReachZ, z_open, 0, {}});
    s.push_back({n + " shear", kStageDecorrelate, c.dt_prepare, 0, c.wall_speed, Segment::End::kSteps, 0,
                 steps_for_strain(c.decorrelate_strain, c.wall_speed, c.dt_prepare, z_open), {}});
    s.push_back({n + " close", kStageDecorrelate, c.dt_prepare, -c.compress_speed, 0, Segment::End::kReachZ, c.z0, 0, {}});
  }
  if (c.dt_auto) {
    Segment g{"shear", kStageShear, c.dt, 0, c.wall_speed, Segment::End::kIntervals, 0, 0, {}};
    g.n_intervals = step_count(std::ceil(c.strain_target / c.sample_strain - 1e-9), "output.sample_strain (intervals)");
    g.interval = c.sample_strain * c.z0 / c.wall_speed;
    g.dt_safety = c.dt_safety;
    g.dt_cap = c.dt_max;
    s.push_back(g);
  } else {
    s.push_back({"shear", kStageShear, c.dt, 0, c.wall_speed, Segment::End::kSteps, 0,
                 steps_for_strain(c.strain_target, c.wall_speed, c.dt, c.z0), {}});
  }
  return s;
}

double auto_dt_cap(const Config& c, const Engine& e) {
  const double bound = e.bound_dt();
  if (c.dt_max > bound)
    throw std::invalid_argument("integration.dt_max = " + exact(c.dt_max) + " s is past the stability limit " + exact(bound) +
                                " s of the stiffest contact allowed by limits.max_overlap_ratio = " +
                                exact(c.max_overlap_ratio) + "; choose integration.dt_max <= " + exact(bound) +
                                " s (or 0 for that limit)");
  return c.dt_max > 0 ? c.dt_max : bound;
}

// Fault injection for the kill tests (tests/simulator/kill_campaign.sh): SHEARSIM_FAULT =
// "<stage>:<n>" sends this process SIGKILL at the n-th checkpoint (from 1) at one of the
// writer's stages: after the record's flush, after the held file, after the checkpoint's
// rename. Unset (every real run), it does nothing.
void fault_point(const char* stage) {
  static const std::string spec = [] {
    const char* v = std::getenv("SHEARSIM_FAULT");
    return v ? std::string(v) : std::string();
  }();
  if (spec.empty()) return;
  static std::map<std::string, long> seen;
  const auto colon = spec.find(':');
  if (colon == std::string::npos || spec.compare(0, colon, stage) != 0) return;
  if (++seen[stage] == std::atol(spec.c_str() + colon + 1)) std::raise(SIGKILL);
}

// One checkpoint and its held snapshots, in an order that a kill at any point leaves either
// the old pair or the new one on disk: the record flushed (the checkpoint stores its row
// counts), the held snapshots into the slot the checkpoint on disk does not name, the
// checkpoint (written beside and renamed over), then the other slot removed. A failure
// checkpoint (main = false) has its own files and leaves the run's bookkeeping alone.
void save_checkpoint(const Engine& e, const RunState& rs, Recorder& rec, const RunIo& io, const std::string& path,
                     bool main = true) {
  rec.flush();
  fault_point("record_flush");
  const int slot = rec.save_held(path, e.step_count, main ? rec.next_held_slot() : 0);
  fault_point("held_file");
  formats::CheckpointData ck = to_checkpoint(e, io.config_text, io.rng ? io.rng->state() : std::string(), rs.segment,
                                             rs.segment_step, rs.strain, rs.audit);
  ck.interval_steps_left = rs.interval_left;
  ck.intervals_done = rs.intervals_done;
  ck.run_id = io.run_id;
  const formats::RecordCounts n = rec.record_counts();
  ck.record_samples = n.samples;
  ck.record_frames = n.frames;
  ck.record_contacts = n.contacts;
  ck.held_slot = slot;
  formats::write_checkpoint(path, ck);
  fault_point("checkpoint_rename");
  if (main) rec.held_saved(path, slot);
}

std::unique_ptr<Engine> with_contact_law(const Engine& e, const ContactParams& cp) {
  const formats::CheckpointData ck = to_checkpoint(e, "", "", 0, 0, 0, Audit{});
  auto n = engine_from_checkpoint(ck, e.dt, e.list.skin(), e.max_overlap_ratio, cp, [&](Engine& m) {
    m.n_threads = e.n_threads;
    m.kernel = e.kernel;
    m.spin_us = e.spin_us;
    m.adaptive_threads = e.adaptive_threads;
  });
  n->walls = e.walls;
  n->tally = e.tally;
  n->last_particle_margin = e.last_particle_margin;
  return n;
}

namespace {

using Clock = std::chrono::steady_clock;

// One segment under way: what its loop needs besides the engine and the run state.
struct SegmentRun {
  const Segment& seg;
  bool auto_dt;
  AutoDt control;
  Clock::time_point start = Clock::now();
  std::int64_t step0;
  double z_start;

  SegmentRun(const Segment& s, const Engine& e, const RunState& rs)
      : seg(s), auto_dt(s.end == Segment::End::kIntervals), step0(rs.segment_step), z_start(e.walls.top_z) {
    if (auto_dt) {
      control.safety = s.dt_safety;
      control.cap = s.dt_cap > 0 ? s.dt_cap : e.bound_dt();
      control.interval = s.interval;
    }
  }
  bool done(const Engine& e, const RunState& rs) const {
    switch (seg.end) {
      case Segment::End::kSteps: return rs.segment_step >= seg.n_steps;
      case Segment::End::kIntervals: return rs.intervals_done >= seg.n_intervals;
      default: return e.walls.top_z == seg.target_z;
    }
  }
};

// Sets the engine up for a segment: its contact law, dt, wall motion and the audit's origin.
void enter_segment(std::unique_ptr<Engine>& engine, const Segment& seg, const ContactParams& scene_law, RunState& rs) {
  ContactParams law = scene_law;
  if (!seg.model.empty()) law.model = seg.model;
  if (law.model != engine->contact.model) engine = with_contact_law(*engine, law);
  Engine& e = *engine;
  // (an interval under way keeps the dt it was planned with: the checkpoint's)
  if (seg.end != Segment::End::kIntervals || rs.interval_left == 0) e.dt = seg.dt;
  set_shearing(e.walls, seg.wall_u);
  e.walls.top_vz = seg.top_vz;
  if (rs.segment_step == 0) rs.audit.segment_strain0 = rs.strain;
}

// The stage, its progress, the strain, the speed and the time left, on stderr.
void report_progress(const SegmentRun& run, const Engine& e, const RunState& rs) {
  const Segment& seg = run.seg;
  const double el = std::chrono::duration<double>(Clock::now() - run.start).count();
  const double sps = static_cast<double>(rs.segment_step - run.step0) / std::max(el, 1e-9);
  double frac, left_steps;
  if (seg.end == Segment::End::kSteps) {
    frac = static_cast<double>(rs.segment_step) / static_cast<double>(std::max<std::int64_t>(seg.n_steps, 1));
    left_steps = static_cast<double>(seg.n_steps - rs.segment_step);
  } else if (run.auto_dt) {
    frac = static_cast<double>(rs.intervals_done) / static_cast<double>(std::max<std::int64_t>(seg.n_intervals, 1));
    left_steps = static_cast<double>(seg.n_intervals - rs.intervals_done) * seg.interval / e.dt;
  } else {
    frac = std::abs(e.walls.top_z - run.z_start) / std::max(std::abs(seg.target_z - run.z_start), 1e-300);
    left_steps = std::abs(seg.target_z - e.walls.top_z) / (std::abs(seg.top_vz) * e.dt);
  }
  std::fprintf(stderr,
               "[%s] %5.1f%%  strain %.4f  z %.5f m  dt %.3g s  %.0f steps/s  %.3f us/particle-step  "
               "segment left %s\n",
               seg.name.c_str(), 100 * frac, rs.strain, e.walls.top_z, e.dt, sps,
               1e6 / (sps * static_cast<double>(e.p.n_mobile)), duration(left_steps / sps).c_str());
}

// One step of a segment with its sample, snapshot and dt bookkeeping.
void segment_step(SegmentRun& run, Engine& e, RunState& rs, Recorder& rec, const RunIo& io, ContactSink& sink) {
  const Segment& seg = run.seg;
  if (seg.end == Segment::End::kReachZ) {
    // Land exactly on the target: the last step moves only the remaining distance.
    const double left = seg.target_z - e.walls.top_z;
    e.walls.top_vz = std::abs(left) <= std::abs(seg.top_vz) * e.dt ? left / e.dt : std::copysign(std::abs(seg.top_vz), left);
  }
  if (run.auto_dt && rs.interval_left == 0) {
    const StepPlan plan = run.control.start(e.stable_dt_now());
    rs.interval_left = plan.steps;
    e.dt = plan.dt;
  }
  const std::int64_t next = e.step_count + 1;
  const bool sample_due = run.auto_dt && rs.interval_left == 1;
  const bool snap = rec.wants_snapshot(next, seg.stage);
  const bool tally = (run.auto_dt ? sample_due || snap : rec.wants_tally(next, seg.stage)) || next % io.monitor_every == 0;
  if (snap) sink.clear();
  e.step(tally, snap ? &sink : nullptr);
  if (seg.end == Segment::End::kReachZ && std::abs(seg.target_z - e.walls.top_z) <= 1e-12 * seg.target_z)
    set_top_z(e.p, e.walls, seg.target_z);
  if (seg.wall_u > 0) rs.strain += seg.wall_u * e.dt / e.walls.top_z;
  ++rs.segment_step;
  if (run.auto_dt && --rs.interval_left == 0) ++rs.intervals_done;
  const Recorder::SampleClock clock = !run.auto_dt ? Recorder::SampleClock::kSteps
                                      : sample_due  ? Recorder::SampleClock::kNow
                                                    : Recorder::SampleClock::kNotNow;
  rec.after_step(e, rs.audit, seg.stage, rs.strain, seg.wall_u / e.walls.top_z, snap ? &sink : nullptr, clock);
  if (run.auto_dt && tally && rs.interval_left > 0) {
    // the packing stiffened within the interval: plan its rest again (the step just
    // taken and its audit keep the dt they were made with)
    const StepPlan plan = run.control.revise(e.dt, rs.interval_left, e.stable_dt());
    if (plan.steps > 0) {
      rs.interval_left = plan.steps;
      e.dt = plan.dt;
    }
  }
}

// A numerical stop: the record flushed, the state at the failure saved beside the last good
// checkpoint where it is finite, and the error rethrown naming both.
[[noreturn]] void stop_numerical(const NumericalError& err, const Segment& seg, const Engine& e, const RunState& rs,
                                 Recorder& rec, const RunIo& io) {
  rec.flush();
  std::string where;
  bool finite = true;
  for (std::size_t i = 0; i < e.p.n_mobile && finite; ++i)
    finite = e.p.x[i].allFinite() && e.p.v[i].allFinite() && e.p.w[i].allFinite();
  if (io.checkpoint_path.empty()) throw NumericalError(std::string(err.what()) + " (stage " + seg.name + ")");
  if (finite) {
    const std::string failed = io.checkpoint_path + ".failed.h5";
    save_checkpoint(e, rs, rec, io, failed, false);
    where = "; the state at the failure is in " + failed;
  }
  throw NumericalError(std::string(err.what()) + " (stage " + seg.name +
                       "); the record is flushed up to here; the last good checkpoint is " + io.checkpoint_path + where);
}

// Runs one segment to its end. False when the run is to stop inside it (io.stop_at_step).
bool run_segment(SegmentRun& run, Engine& e, RunState& rs, Recorder& rec, const RunIo& io, ContactSink& sink,
                 Clock::time_point& last_report) {
  try {
    while (!run.done(e, rs)) {
      segment_step(run, e, rs, rec, io, sink);
      if (io.checkpoint_every > 0 && !io.checkpoint_path.empty() && e.step_count % io.checkpoint_every == 0 &&
          !run.done(e, rs)) {
        save_checkpoint(e, rs, rec, io, io.checkpoint_path);
        if (e.step_count == io.stop_at_step) return false;
      }
      if (io.progress_seconds > 0 && (e.step_count & 255) == 0 &&
          std::chrono::duration<double>(Clock::now() - last_report).count() >= io.progress_seconds) {
        last_report = Clock::now();
        report_progress(run, e, rs);
      }
    }
  } catch (const NumericalError& err) {
    stop_numerical(err, run.seg, e, rs, rec, io);
  }
  return true;
}

// After a segment's last step: the shear totals, the flush, the checkpoint that starts the
// next segment, the done line. Returns the run state the next segment starts from.
RunState leave_segment(const SegmentRun& run, const Engine& e, RunState& rs, Recorder& rec, const RunIo& io) {
  const Segment& seg = run.seg;
  if (seg.stage == kStageShear) {
    rs.shear_seconds += std::chrono::duration<double>(Clock::now() - run.start).count();
    rs.shear_strain += rs.strain - rs.audit.segment_strain0;
  }
  rec.flush();
  RunState next = rs;
  ++next.segment;
  next.segment_step = 0;
  next.interval_left = next.intervals_done = 0;
  if (!io.checkpoint_path.empty()) save_checkpoint(e, next, rec, io, io.checkpoint_path);
  if (io.progress_seconds > 0)
    std::fprintf(stderr, "[%s] done at step %lld, strain %.4f, z %.6f m\n", seg.name.c_str(),
                 static_cast<long long>(e.step_count), rs.strain, e.walls.top_z);
  return next;
}

}  // namespace

void run_protocol(std::unique_ptr<Engine>& engine, const std::vector<Segment>& segments, RunState& rs, Recorder& rec,
                  const RunIo& io) {
  ContactSink sink;
  auto last_report = Clock::now();
  const ContactParams scene_law = engine->contact;
  for (; rs.segment < static_cast<std::int32_t>(segments.size());
       ++rs.segment, rs.segment_step = 0, rs.interval_left = 0, rs.intervals_done = 0) {
    const Segment& seg = segments[static_cast<std::size_t>(rs.segment)];
    enter_segment(engine, seg, scene_law, rs);
    SegmentRun run(seg, *engine, rs);
    if (!run_segment(run, *engine, rs, rec, io, sink, last_report)) return;
    RunState next = leave_segment(run, *engine, rs, rec, io);
    if (io.stop_after_segment && io.stop_after_segment(next)) {
      rs = next;
      return;
    }
  }
}

}  // namespace sim
