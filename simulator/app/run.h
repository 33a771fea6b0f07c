// simulator/app/run.h -- one whole run (new or resumed), as called by main and by the tests.
#pragma once

#include <functional>

#include "simulator/config/config.h"
#include "simulator/protocol/protocol.h"

namespace sim {

struct RunSummary {
  std::int64_t steps = 0;
  double strain = 0;
  double wall_seconds = 0;
  double shear_seconds = 0;  // of which in the shear stage
  double shear_strain = 0;   // strain sheared in the shear stage by this process
  double energy_residual = 0;       // SPEC's audit residual of the final state
  double integration_residual = 0;  // closed balance (integration error alone)
  double tangential_other = 0;      // J, see formats::kObservables
  std::int64_t neighbour_builds = 0;
  // Steps of the last stage's engine on all threads and on one (run.threads > 1: the engine
  // falls back to one thread while that is faster, e.g. when another process holds a core).
  std::int64_t steps_all_threads = 0, steps_one_thread = 0;
  double shear_samples = 0;       // shear-stage samples of the whole run (resumes included)
  double shear_samples_fast = 0;  // of which with I > kQuasiStaticInertia (or P <= 0)
  Config config;
};

// Where a test may cut a run short (see RunIo).
struct RunHooks {
  std::function<bool(const RunState&)> stop_after_segment;
  std::int64_t stop_at_step = -1;
};

// The configuration a checkpoint was written with, plus overrides ("section.key=value"); for
// runs started from a file, Z0, phi and Vc are derived from that file again.
Config checkpoint_config(const std::string& config_text, const std::vector<std::string>& overrides, std::string* ini);

// The keys a --resume may change: what runs next and how it is written, never the scene, the
// physics, the time step or where the record and checkpoint are.
const std::vector<std::string>& resume_safe_keys();
// Throws std::invalid_argument naming the first key outside resume_safe_keys() whose value
// the overrides change (the new value and the checkpoint's).
void check_resume_overrides(const std::string& config_text, const std::vector<std::string>& overrides);

// --dry-run: the resolved options and the derived quantities as "key = value" lines (Z0, both
// phi conventions, shear rate, Vc, the single-contact dt limit at the overlap bound, the steps
// of each stage); builds the start state to know them but runs nothing. Throws as a run would.
std::string dry_run_text(const Cli& cli);

// Runs (or resumes) the run described by cli.
RunSummary run_simulation(const Cli& cli, const RunHooks& hooks = {});

}  // namespace sim
