#include "code_version.h"
#include "simulator/app/run.h"
#include "simulator/contact/scenes.h"

#include "simulator/integrate/step_control.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <ctime>
#include <map>
#include <random>
#include <regex>
#include <sstream>

#include "formats/checkpoint.h"
#include "formats/file_lock.h"
#include "simulator/app/outputs.h"
#include "formats/record.h"
#include "simulator/protocol/scene.h"
#include "simulator/core/text.h"

namespace sim {

namespace {

std::vector<std::string> split_lines(const std::string& s) {
  std::vector<std::string> out;
  std::istringstream in(s);
  for (std::string line; std::getline(in, line);)
    if (!line.empty()) out.push_back(line);
  return out;
}

formats::RecordHeader make_header(const Config& c, const std::string& ini, const Particles& p, const Box& box,
                                  const std::string& run_id) {
  formats::RecordHeader h;
  h.creator = "shearsim";
  h.creator_version = CODE_VERSION;
  h.config_text = ini;
  h.parameters = parameter_list(c);
  h.parameters.push_back({"run", "run_id", run_id, ""});
  h.id = p.id;
  h.type = p.type;
  h.radius = p.radius;
  h.n_mobile = static_cast<std::int64_t>(p.n_mobile);
  h.box_x = box.lx;
  h.box_y = box.ly;
  return h;
}

// A new run's identity: its start time (UTC) and 64 random bits, in its record and every
// checkpoint, so that a resume can tell its own record from another run's.
std::string new_run_id() {
  char when[32] = "unknown-time";
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  if (gmtime_r(&t, &tm)) std::strftime(when, sizeof when, "%Y%m%dT%H%M%SZ", &tm);
  std::random_device rd;
  const std::uint64_t bits = (static_cast<std::uint64_t>(rd()) << 32) ^ rd();
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(bits));
  return std::string(when) + "-" + hex;
}

bool recording(const Config& c) { return c.sample_every > 0 || c.snapshot_every > 0; }

}  // namespace

Config checkpoint_config(const std::string& config_text, const std::vector<std::string>& overrides, std::string* ini) {
  // Checkpoints written before scene.phi_convention existed meant the mobile-only phi: read them so.
  std::string text = config_text;
  static const std::regex has_key(R"((^|\n)[ \t]*phi_convention[ \t]*=)");
  if (!std::regex_search(text, has_key)) text = "[scene]\nphi_convention = mobile\n" + text;
  Config c = parse_ini_text(text, overrides, ini, "the checkpoint's stored configuration");
  if (!c.start_file.empty()) scene_from_file(c);  // re-derives Z0, phi and Vc from the start packing
  return c;
}

namespace {
// "section.key" -> value of a resolved INI text (as resolved_text writes it).
std::map<std::string, std::string> resolved_values(const std::string& ini) {
  std::map<std::string, std::string> out;
  std::string section;
  for (const std::string& line : split_lines(ini)) {
    if (line.front() == '[') {
      section = line.substr(1, line.find(']') - 1);
      continue;
    }
    const auto eq = line.find(" = ");
    if (eq != std::string::npos) out[section + "." + line.substr(0, eq)] = line.substr(eq + 3);
  }
  return out;
}
}  // namespace

const std::vector<std::string>& resume_safe_keys() {
  static const std::vector<std::string> keys = {
      "protocol.strain_target", "output.sample_every",     "output.snapshot_every", "output.checkpoint_every",
      "output.progress_seconds", "output.async_writer",    "limits.monitor_every",  "run.threads",
      "run.spin_us"};
  return keys;
}

void check_resume_overrides(const std::string& config_text, const std::vector<std::string>& overrides) {
  std::string before, after;
  checkpoint_config(config_text, {}, &before);
  checkpoint_config(config_text, overrides, &after);
  const auto a = resolved_values(before), b = resolved_values(after);
  const auto& safe = resume_safe_keys();
  for (const auto& [key, value] : b) {
    const auto it = a.find(key);
    const std::string old = it == a.end() ? std::string("(unset)") : it->second;
    if (old == value || std::find(safe.begin(), safe.end(), key) != safe.end()) continue;
    std::string allowed;
    for (const auto& k : safe) allowed += (allowed.empty() ? "" : ", ") + k;
    throw std::invalid_argument("--resume: " + key + " = " + value + " differs from the checkpoint's " + key + " = " +
                                old + "; a resumed run keeps the scene, physics and outputs it started with (only " +
                                allowed + " may change)");
  }
}

std::string dry_run_text(const Cli& cli) {
  Config c = cli.config;
  const bool generated = c.start_file.empty();
  Rng rng(static_cast<std::uint64_t>(c.seed));
  Scene s = generated ? generate_scene(c, rng) : scene_from_file(c);
  // The margin is proportional to dt: probe at a dt far inside the limit, then scale.
  const double probe = 1e-12;
  auto e = make_engine(s.p, s.box, s.walls, probe, c.skin, c.max_overlap_ratio, c.contact);
  const double dt_limit = e->bound_dt();
  check_output_paths(c, recording(c), cli.config_file, "");
  // every refusal of the run: make_engine at the run's dt refuses a dt past the limit
  make_engine(s.p, s.box, s.walls, std::max(c.dt, c.dt_prepare), c.skin, c.max_overlap_ratio, c.contact);
  if (c.dt_auto) auto_dt_cap(c, *e);
  std::ostringstream o;
  o << "# shearsim --dry-run: resolved options\n" << cli.resolved_ini << "\n# derived\n[derived]\n";
  auto line = [&](const char* key, double v, const char* unit) {
    o << key << " = " << exact(v) << (unit[0] ? std::string("  # ") + unit : std::string()) << "\n";
  };
  line("z0", c.z0, "m");
  line("z0_over_d", c.z0 / c.d, "d");
  line("phi", c.phi_paper, "paper convention: mobile spheres plus half of every wall sphere");
  line("phi_mobile", c.phi_mobile, "mobile spheres only");
  o << "n_mobile = " << s.p.n_mobile << "\nn_wall = " << s.p.size() - s.p.n_mobile << "\n";
  line("shear_rate", c.shear_rate, "1/s");
  if (contact::Laws::uses_v_c(c.contact.model)) line("v_c", c.contact.v_c, "m/s");
  line("dt_limit", dt_limit, "s, single contact at the overlap bound limits.max_overlap_ratio");
  line("dt_margin", std::max(c.dt, c.dt_prepare) / dt_limit,
       c.dt_auto ? "dt_prepare / dt_limit, must be < 1" : "max(dt, dt_prepare) / dt_limit, must be < 1");
  if (c.dt_auto) {
    line("dt_auto_cap", auto_dt_cap(c, *e), "s, the largest dt integration.dt = auto takes");
    line("sample_interval", c.sample_strain * c.z0 / c.wall_speed, "s of shear between samples");
  }
  double sim_time = 0;
  for (const Segment& g : plan_segments(c, generated)) {
    std::string key = "steps_" + g.name;
    for (char& ch : key)
      if (ch == ' ' || ch == '/') ch = '_';
    std::int64_t n = g.n_steps;
    std::string note;
    if (g.end == Segment::End::kIntervals) {
      const StepPlan fewest = plan_steps(g.interval, auto_dt_cap(c, *e));
      n = g.n_intervals * fewest.steps;
      note = "  # at least: " + std::to_string(g.n_intervals) + " sample intervals of >= " +
             std::to_string(fewest.steps) + " steps (dt = auto, at most dt_auto_cap)";
      sim_time += static_cast<double>(g.n_intervals) * g.interval;
      o << key << " = " << n << note << "\n";
      continue;
    }
    if (g.end == Segment::End::kReachZ) {
      const double z_from = g.top_vz < 0 ? (g.name == "compress" ? s.walls.top_z : c.z0 * (1 + c.decorrelate_dilation))
                                         : c.z0;
      n = static_cast<std::int64_t>(std::ceil(std::abs(g.target_z - z_from) / (std::abs(g.top_vz) * g.dt)));
      note = "  # estimate: wall travel / (speed dt)";
    }
    sim_time += static_cast<double>(n) * g.dt;
    o << key << " = " << n << note << "\n";
  }
  line("simulated_time", sim_time, "s");
  return o.str();
}

namespace {

// What run_simulation starts from: a new scene or a checkpoint, with its recorder.
struct RunStart {
  std::vector<formats::FileLock> locks;  // first: released after everything else is closed
  Config c;
  std::string ini;
  std::string run_id;
  std::unique_ptr<Engine> engine;
  std::unique_ptr<Recorder> rec;
  RunState rs;
  bool generated = false;
  Rng rng{0};
};

// What a resumed run needs to continue its event windows: the record's header, its shear
// samples up to the checkpoint, and the snapshots held at the checkpoint (beside it).
struct EventState {
  formats::RecordHeader header;
  std::vector<double> strain, n_C;
  std::vector<formats::Snapshot> held;
};

std::string run_id_of(const formats::RecordHeader& h) {
  for (const formats::Parameter& p : h.parameters)
    if (p.section == "run" && p.key == "run_id") return p.value;
  return "";
}

// The record a checkpoint continues must be that run's: the same run identity.
void check_record_identity(const std::string& record, const std::string& checkpoint, const formats::CheckpointData& ck) {
  if (ck.run_id.empty()) return;  // version 1 checkpoints carry none
  const formats::RecordReader rd(record);
  const std::string id = run_id_of(rd.header());
  if (id != ck.run_id)
    throw formats::FormatError(record + ": this record belongs to another run (run_id '" + id + "') than the checkpoint " +
                               checkpoint + " (run_id '" + ck.run_id + "'); resume with the record the checkpoint was "
                               "written with, or start a new run");
}

// The held snapshots of a checkpoint: version 2 names its slot (-1: none), and the file must
// be there and be that checkpoint's; version 1 had one file, used when it matches.
std::vector<formats::Snapshot> held_snapshots(const std::string& checkpoint, const formats::CheckpointData& ck) {
  std::vector<formats::Snapshot> out;
  if (ck.run_id.empty()) {
    const std::string held = Recorder::held_path_v1(checkpoint);
    std::error_code ec;
    if (!std::filesystem::exists(held, ec)) {
      std::fprintf(stderr, "shearsim: %s is missing: a window opening within output.event_window_before strain of "
                           "the resume lacks the snapshots before it\n", held.c_str());
      return out;
    }
    const formats::RecordReader h(held);
    if (h.parameter("held", "checkpoint_step").value != std::to_string(ck.step)) {
      std::fprintf(stderr, "shearsim: %s belongs to another checkpoint (step %s, this one %lld): its held snapshots "
                           "are not used\n", held.c_str(), h.parameter("held", "checkpoint_step").value.c_str(),
                   static_cast<long long>(ck.step));
      return out;
    }
    for (std::size_t k = 0; k < h.n_snapshots(); ++k) out.push_back(h.snapshot(k));
    return out;
  }
  if (ck.held_slot < 0) return out;
  const std::string held = Recorder::held_path(checkpoint, ck.held_slot);
  std::error_code ec;
  if (!std::filesystem::exists(held, ec))
    throw formats::FormatError(held + ": the held snapshots of checkpoint " + checkpoint +
                               " are missing (they are written before it and removed only after a later one)");
  const formats::RecordReader h(held);
  if (h.parameter("held", "checkpoint_step").value != std::to_string(ck.step) || run_id_of(h.header()) != ck.run_id)
    throw formats::FormatError(held + ": holds the snapshots of another checkpoint (step " +
                               h.parameter("held", "checkpoint_step").value + ", run_id '" + run_id_of(h.header()) +
                               "') than " + checkpoint + " (step " + std::to_string(ck.step) + ", run_id '" + ck.run_id + "')");
  for (std::size_t k = 0; k < h.n_snapshots(); ++k) out.push_back(h.snapshot(k));
  return out;
}

EventState event_state(const std::string& record, const std::string& checkpoint, const formats::CheckpointData& ck) {
  EventState st;
  {
    const formats::RecordReader rd(record);
    st.header = rd.header();
    st.header.parameters.erase(std::remove_if(st.header.parameters.begin(), st.header.parameters.end(),
                                              [](const formats::Parameter& p) { return p.section == "held"; }),
                               st.header.parameters.end());
    const std::vector<std::int32_t> stage = rd.sample_stage();
    const formats::Series strain = rd.observable("strain"), n_C = rd.observable("n_C");
    // the samples the record held at the checkpoint (version 1: those up to its step)
    const std::size_t n = ck.record_samples >= 0 ? std::min<std::size_t>(static_cast<std::size_t>(ck.record_samples), stage.size())
                                                 : stage.size();
    for (std::size_t k = 0; k < n; ++k)
      if (stage[k] == kStageShear && strain.step[k] <= ck.step) {
        st.strain.push_back(strain.value[k]);
        st.n_C.push_back(n_C.value[k]);
      }
  }
  st.held = held_snapshots(checkpoint, ck);
  return st;
}

void resume_start(const Cli& cli, RunStart& r) {
  const formats::CheckpointData ck = formats::read_checkpoint(cli.resume);
  check_resume_overrides(ck.config_text, split_lines(cli.resolved_ini));
  Config& c = r.c;
  c = checkpoint_config(ck.config_text, split_lines(cli.resolved_ini), &r.ini);
  const bool rec_on = recording(c);
  check_output_paths(c, rec_on, "", cli.resume);
  r.locks = lock_outputs(c, rec_on, cli.command);
  r.run_id = ck.run_id;
  r.generated = c.start_file.empty();
  r.engine = engine_from_checkpoint(ck, std::max(c.dt, c.dt_prepare), c.skin, c.max_overlap_ratio, c.contact,
                                    [&](Engine& e) {
                                      if (c.dt_auto) auto_dt_cap(c, e);  // refuses a bad dt_max before anything is written
                                      e.n_threads = c.threads;
                                      e.spin_us = c.spin_us;
                                    });
  if (ck.dt > 0) r.engine->dt = ck.dt;  // the next step's (older checkpoints: set by the protocol's segment)
  r.rng.set_state(ck.rng_state);
  r.rs.segment = ck.stage;
  r.rs.segment_step = ck.stage_step;
  r.rs.strain = ck.strain;
  r.rs.interval_left = ck.interval_steps_left;
  r.rs.intervals_done = ck.intervals_done;
  r.rs.audit.unpack(ck.accumulators);
  if (rec_on) formats::extend_cut_record(c.output);
  if (rec_on) check_record_identity(c.output, cli.resume, ck);
  EventState events;
  if (rec_on && c.event_snapshot_every > 0) events = event_state(c.output, cli.resume, ck);
  std::unique_ptr<formats::RecordWriter> w;
  const formats::RecordCounts keep{ck.record_samples, ck.record_frames, ck.record_contacts};
  if (rec_on) w = formats::RecordWriter::resume(c.output, ck.step, ck.run_id.empty() ? nullptr : &keep);
  r.rec = std::make_unique<Recorder>(c, std::move(w));
  if (rec_on && c.event_snapshot_every > 0) {
    r.rec->set_header(events.header);
    r.rec->restore_events(events.strain, events.n_C, std::move(events.held), ck.held_slot);
  }
}

void fresh_start(const Cli& cli, RunStart& r) {
  Config& c = r.c;
  c = cli.config;
  r.ini = cli.resolved_ini;
  check_output_paths(c, recording(c), cli.config_file, "");
  r.locks = lock_outputs(c, recording(c), cli.command);
  r.run_id = new_run_id();
  r.generated = c.start_file.empty();
  r.rng = Rng(static_cast<std::uint64_t>(c.seed));
  Scene s = r.generated ? generate_scene(c, r.rng) : scene_from_file(c);
  r.engine = make_engine(std::move(s.p), s.box, s.walls, std::max(c.dt, c.dt_prepare), c.skin, c.max_overlap_ratio,
                         c.contact);
  Engine& e = *r.engine;
  if (c.dt_auto) auto_dt_cap(c, e);  // refuses a dt_max past the limit before anything is written
  e.n_threads = c.threads;
  e.spin_us = c.spin_us;
  e.setup_forces();
  std::unique_ptr<formats::RecordWriter> w;
  const formats::RecordHeader header = make_header(c, r.ini, e.p, e.box, r.run_id);
  if (recording(c)) w = std::make_unique<formats::RecordWriter>(c.output, header);
  r.rec = std::make_unique<Recorder>(c, std::move(w));
  r.rec->set_header(header);
  ContactSink sink;
  if (r.rec->wants_snapshot(0, kStageCompress)) {
    StepTally t;
    e.collect_contacts(sink, t);
  }
  r.rec->after_step(e, r.rs.audit, kStageCompress, 0.0, 0.0, &sink);
  if (c.progress_seconds > 0)
    std::fprintf(stderr,
                 "[generate] %zu mobile spheres, %zu wall spheres, Z0 = %.6g m (%.4f d), phi = %.4f (paper: wall "
                 "spheres' halves count), phi_mobile = %.4f, gdot = %.4g 1/s%s\n",
                 e.p.n_mobile, e.p.size() - e.p.n_mobile, c.z0, c.z0 / c.d, c.phi_paper, c.phi_mobile, c.shear_rate,
                 contact::Laws::uses_v_c(c.contact.model) ? (", Vc = " + num(c.contact.v_c, 4) + " m/s").c_str() : "");
}

// The energy residuals of the final state.
void final_balance(Engine& engine, const RunState& rs, RunSummary& summary) {
  StepTally t;
  ContactSink sink;
  engine.collect_contacts(sink, t);
  const StepTally keep = engine.tally;
  engine.tally = t;
  const Energies en = Recorder::energies(engine);
  engine.tally = keep;
  const AuditBalance b = balance(rs.audit, en);
  summary.energy_residual = b.spec_residual;
  summary.integration_residual = b.integration_residual;
  summary.tangential_other = b.tangential_other;
}

}  // namespace

RunSummary run_simulation(const Cli& cli, const RunHooks& hooks) {
  const auto t0 = std::chrono::steady_clock::now();
  RunStart r;
  if (!cli.resume.empty())
    resume_start(cli, r);
  else
    fresh_start(cli, r);
  const Config& c = r.c;
  const std::vector<Segment> segments = plan_segments(c, r.generated);
  RunIo io;
  io.config_text = r.ini;
  io.checkpoint_path = c.checkpoint;
  io.checkpoint_every = c.checkpoint_every;
  io.monitor_every = c.monitor_every;
  io.progress_seconds = c.progress_seconds;
  io.rng = &r.rng;
  io.run_id = r.run_id;
  io.stop_after_segment = hooks.stop_after_segment;
  io.stop_at_step = hooks.stop_at_step;
  const std::int64_t step0 = r.engine->step_count;
  const double strain0 = r.rs.strain;
  run_protocol(r.engine, segments, r.rs, *r.rec, io);
  if (r.rs.segment >= static_cast<std::int32_t>(segments.size())) r.rec->finish();
  r.rec->flush();
  RunSummary summary;
  summary.steps = r.engine->step_count - step0;
  summary.strain = r.rs.strain - strain0;
  summary.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  summary.neighbour_builds = r.engine->list.n_builds();
  summary.steps_one_thread = r.engine->steps_serial();
  summary.steps_all_threads = r.engine->steps_parallel();
  summary.shear_seconds = r.rs.shear_seconds;
  summary.shear_strain = r.rs.shear_strain;
  summary.config = c;
  summary.shear_samples = r.rs.audit.shear_samples;
  summary.shear_samples_fast = r.rs.audit.shear_samples_fast;
  final_balance(*r.engine, r.rs, summary);
  return summary;
}

}  // namespace sim
