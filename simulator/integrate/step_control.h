// simulator/integrate/step_control.h -- integration.dt = auto: the time step from the
// stability monitor, at a fixed strain per sample.
//
// The shear stage is cut into sample intervals of equal duration T = sample_strain Z0 / U
// (the wall speed and Z0 are fixed there, so equal time is equal strain). At the start of an
// interval the step is planned from the current contacts:
//   target = min(safety * dt_stable, dt_cap),   n = ceil(T / target),   dt = T / n,
// dt_stable being the largest dt that the network check (each sphere against its summed
// contacts) and the single-contact check both pass (Engine::stable_dt). n steps of dt then end
// exactly on the interval's end, where the sample is taken, so the series stays uniform in
// strain and in time while dt follows the packing. Within an interval dt changes only when
// the packing stiffens: when a monitored step finds dt above (1 + safety) / 2 of its stable
// dt, the rest of the interval (left steps of dt) is planned again the same way. All of it
// depends on the state alone, so a resumed run makes the same choices as an uninterrupted
// one; the checkpoint holds dt and the steps left.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

namespace sim {

struct StepPlan {
  std::int64_t steps = 0;  // steps to cover the duration
  double dt = 0;           // s, duration / steps
};

// The fewest steps of at most target that cover duration, and their common dt.
inline StepPlan plan_steps(double duration, double target) {
  StepPlan p;
  const double n = std::ceil(duration / target * (1 - 1e-12));
  p.steps = static_cast<std::int64_t>(std::max(1.0, n));
  p.dt = duration / static_cast<double>(p.steps);
  return p;
}

struct AutoDt {
  double safety = 0.5;  // fraction of the stable dt planned for
  double cap = 0;       // s, the largest dt ever taken
  double interval = 0;  // s, duration of one sample interval

  double target(double stable_dt) const { return std::min(safety * stable_dt, cap); }
  // Plan a fresh interval.
  StepPlan start(double stable_dt) const { return plan_steps(interval, target(stable_dt)); }
  // After a monitored step with `left` steps of dt still to go: a new plan of the rest when dt
  // is past (1 + safety) / 2 of the stable dt, else steps = 0 (keep going).
  StepPlan revise(double dt, std::int64_t left, double stable_dt) const {
    if (left <= 0 || !(dt > 0.5 * (1 + safety) * stable_dt)) return {};
    return plan_steps(static_cast<double>(left) * dt, target(stable_dt));
  }
};

}  // namespace sim
