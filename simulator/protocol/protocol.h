// simulator/protocol/protocol.h -- the stages of a run: compress, relax, decorrelate, shear.
//
// A run is a list of segments, each a wall motion held until an end condition:
//   compress      top wall moves down at compress_speed until z = Z0 (generated scenes)
//   relax         walls at rest for relax_time
//   decorrelate   per cycle: open to Z0 (1 + dilation), shear by decorrelate_strain, close to Z0
//   shear         bottom wall at -U/2, top at +U/2 along x, fixed Z0, until strain_target
// (SPEC section 3). Strain grows by U dt / Z each shearing step. Segments of fixed length have
// an integer step count fixed by the configuration, so a resumed run ends on the same step.
// The protocol drives walls only; it knows no contact law.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "simulator/config/config.h"
#include "simulator/engine/engine.h"
#include "simulator/protocol/rng.h"
#include "simulator/record/recorder.h"

namespace sim {

using formats::kStageCompress;
using formats::kStageDecorrelate;
using formats::kStageRelax;
using formats::kStageShear;
const char* stage_name(std::int32_t stage);

struct Segment {
  // kIntervals: integration.dt = auto (integrate/step_control.h), n_intervals sample
  // intervals of `interval` seconds each, dt chosen per interval.
  enum class End { kReachZ, kSteps, kIntervals };
  std::string name;
  std::int32_t stage = 0;
  double dt = 0;
  double top_vz = 0;     // m/s
  double wall_u = 0;     // m/s, relative wall speed (0: walls at rest in x)
  End end = End::kSteps;
  double target_z = 0;   // m, kReachZ
  std::int64_t n_steps = 0;  // kSteps
  std::string model;     // contact law of this segment ("" = the scene's contact.model)
  std::int64_t n_intervals = 0;  // kIntervals
  double interval = 0;           // s, kIntervals
  double dt_safety = 0;          // kIntervals: fraction of the stable dt planned for
  double dt_cap = 0;             // s, kIntervals: largest dt (0: the engine's bound_dt())
};

std::vector<Segment> plan_segments(const Config& c, bool generated);

// The largest dt of the kIntervals segment: integration.dt_max, or when 0 the single-contact
// limit at the overlap bound (Engine::bound_dt). Throws std::invalid_argument when dt_max is
// past that limit.
double auto_dt_cap(const Config& c, const Engine& e);

// Where a run stands; all of it goes into checkpoints.
struct RunState {
  std::int32_t segment = 0;
  std::int64_t segment_step = 0;
  double strain = 0;
  Audit audit;
  // kIntervals segments: steps left in the current sample interval (0: the next step starts
  // one) and intervals done in the segment.
  std::int64_t interval_left = 0;
  std::int64_t intervals_done = 0;
  // Not checkpointed: what this process spent in shearing segments (wall time per strain).
  double shear_seconds = 0;
  double shear_strain = 0;
};

struct RunIo {
  std::string config_text;
  std::string checkpoint_path;  // "" writes no checkpoints (the accuracy study's runs)
  std::int64_t checkpoint_every = 0;
  std::int64_t monitor_every = 100;  // a tallied step at least this often (stability check)
  double progress_seconds = 10;
  Rng* rng = nullptr;
  std::string run_id;  // written into every checkpoint; the record carries the same
  // Test hooks: end the run after a segment's checkpoint when this returns true, or right
  // after the periodic checkpoint of this step (as if the job had been killed there).
  std::function<bool(const RunState&)> stop_after_segment;
  std::int64_t stop_at_step = -1;
};

// Runs the segments from rs onwards. On NumericalError writes the current state to
// "<checkpoint>.failed.h5" (if it is finite) and rethrows with the paths in the message.
// The engine is replaced when a segment asks for another contact law (protocol.compress_model).
void run_protocol(std::unique_ptr<Engine>& engine, const std::vector<Segment>& segments, RunState& rs, Recorder& rec,
                  const RunIo& io);

// The same state (positions, velocities, forces, histories, walls, counters) under another
// contact law; histories the new law does not keep are dropped, missing ones start at zero.
std::unique_ptr<Engine> with_contact_law(const Engine& e, const ContactParams& cp);

// Writes a checkpoint of the current state.
void save_checkpoint(const Engine& e, const RunState& rs, const RunIo& io, const std::string& path);

}  // namespace sim
