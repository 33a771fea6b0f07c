// integration.dt = auto: the plan of steps, whole runs of the tiny scene (uniform strain
// sampling, dt following the stable dt, the margins it keeps), resume equivalence in the
// middle of a sample interval, and the refusals of its options.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "formats/checkpoint.h"
#include "formats/record.h"
#include "simulator/app/run.h"
#include "simulator/integrate/step_control.h"
#include "tests/simulator/run_helpers.h"
#include "tests/simulator/same_state.h"

using namespace sim;
namespace fs = std::filesystem;

namespace {

const std::string& kTiny = testrun::kTinyScene;

fs::path scratch(const std::string& name) { return testrun::scratch_in("shearsim_autodt_", name); }

sim::Cli cli_of(const std::vector<std::string>& args) { return testrun::command_line(args); }

// The tiny scene under dt = auto, sampled every strain 5e-4 (100 samples in strain 0.05).
Cli auto_cli(const std::string& name, std::vector<std::string> extra = {}) {
  std::vector<std::string> args = {"shearsim", "--config", kTiny, "--output.file=" + scratch(name + ".h5").string(),
                                   "--output.checkpoint=" + scratch(name + ".ckpt.h5").string(),
                                   "--integration.dt=auto", "--output.sample_strain=5e-4"};
  for (auto& e : extra) args.push_back("--" + e);
  return cli_of(args);
}

// The message refusing the tiny scene with these options (none given by default here).
std::string refusal(std::vector<std::string> extra) {
  std::vector<std::string> args = {"shearsim", "--config", kTiny, "--output.file=" + scratch("bad.h5").string()};
  for (auto& e : extra) args.push_back("--" + e);
  try {
    cli_of(args);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

struct ShearSeries {
  std::vector<double> strain, dt, margin, time;
  std::vector<std::int64_t> step;
};

ShearSeries shear_series(const std::string& path) {
  formats::RecordReader r(path);
  const auto stage = r.sample_stage();
  const auto strain = r.observable("strain"), dt = r.observable("dt"), m = r.observable("particle_stability_margin");
  ShearSeries s;
  for (std::size_t k = 0; k < stage.size(); ++k)
    if (stage[k] == 3) {
      s.strain.push_back(strain.value[k]);
      s.dt.push_back(dt.value[k]);
      s.margin.push_back(m.value[k]);
      s.time.push_back(strain.time[k]);
      s.step.push_back(strain.step[k]);
    }
  return s;
}

}  // namespace

TEST(PlanSteps, FewestStepsOfAtMostTheTargetCoverTheDuration) {
  const StepPlan a = plan_steps(1.0, 0.3);  // 4 steps of 0.25
  EXPECT_EQ(a.steps, 4);
  EXPECT_EQ(a.dt, 0.25);
  const StepPlan b = plan_steps(1.0, 0.25);  // exactly 4: no fifth step from rounding
  EXPECT_EQ(b.steps, 4);
  const StepPlan c = plan_steps(1.0, 5.0);  // at least one step
  EXPECT_EQ(c.steps, 1);
  EXPECT_EQ(c.dt, 1.0);
  const StepPlan d = plan_steps(1e-2, 3e-5);
  EXPECT_EQ(d.steps, 334);
  EXPECT_LE(d.dt, 3e-5);
}

TEST(PlanSteps, AutoDtPlansForSafetyTimesStableAndRevisesOnlyPastTheMidpoint) {
  AutoDt a;
  a.safety = 0.5;
  a.cap = 1.0;
  a.interval = 10.0;
  EXPECT_EQ(a.start(1.0).steps, 20);   // target 0.5
  EXPECT_EQ(a.start(100.0).steps, 10);  // the cap
  EXPECT_EQ(a.start(std::numeric_limits<double>::infinity()).steps, 10);  // no contacts: the cap
  // dt 0.5 with 8 steps left: kept while dt <= 0.75 stable, re-planned beyond
  EXPECT_EQ(a.revise(0.5, 8, 0.7).steps, 0);
  const StepPlan r = a.revise(0.5, 8, 0.6);  // 4 s left at target 0.3: 14 steps
  EXPECT_EQ(r.steps, 14);
  EXPECT_NEAR(r.dt * 14, 4.0, 1e-12);
}

TEST(AutoDt, ShearSamplesAtFixedStrainWithDtFollowingTheStableStep) {
  const RunSummary s = run_simulation(auto_cli("plain"));
  ASSERT_NEAR(s.strain, 0.05, 1e-9);
  const ShearSeries r = shear_series(scratch("plain.h5").string());
  ASSERT_EQ(r.strain.size(), 100u);
  for (std::size_t k = 1; k < r.strain.size(); ++k) {
    EXPECT_NEAR(r.strain[k] - r.strain[k - 1], 5e-4, 1e-12) << k;  // the toolkit's fixed strain step
    const double dtime = r.time[k] - r.time[k - 1];
    EXPECT_NEAR(dtime, 5e-4 * s.config.z0 / s.config.wall_speed, 1e-12) << k;
  }
  // dt varies with the packing, stays below the cap, and keeps the network margin near the
  // planned fraction: at most the re-planning threshold (1 + 0.5) / 2 (plus the drift of one
  // monitor interval), and not far below 0.5 (dt is not needlessly small)
  const auto [lo, hi] = std::minmax_element(r.dt.begin(), r.dt.end());
  EXPECT_LT(*lo, *hi);
  EXPECT_LT(*hi, 2.0950498756369456e-4);  // the tiny scene's single-contact limit at the overlap bound
  std::vector<double> m = r.margin;
  std::sort(m.begin(), m.end());
  EXPECT_LT(m.back(), 0.75 + 0.02);
  EXPECT_GT(m[m.size() / 2], 0.45);
  // dt is larger than the tiny scene's fixed 5e-5 s: fewer steps for the same strain
  EXPECT_GT(m.size(), 0u);
  EXPECT_GT(*lo, 5e-5);
}

TEST(AutoDt, ResumedInTheMiddleOfASampleIntervalIsBitIdentical) {
  const std::vector<std::string> opts = {"protocol.strain_target=0.02", "output.checkpoint_every=997"};
  run_simulation(auto_cli("straight", opts));
  const ShearSeries r = shear_series(scratch("straight.h5").string());
  ASSERT_GE(r.step.size(), 10u);
  // a periodic checkpoint (multiple of 997) strictly inside a shear sample interval
  std::int64_t cut = 0;
  for (std::size_t k = 5; k + 1 < r.step.size() && cut == 0; ++k) {
    const std::int64_t c = (r.step[k] / 997 + 1) * 997;
    if (c < r.step[k + 1]) cut = c;
  }
  ASSERT_GT(cut, 0);
  RunHooks h;
  h.stop_at_step = cut;
  run_simulation(auto_cli("cut", opts), h);
  const formats::CheckpointData ck = formats::read_checkpoint(scratch("cut.ckpt.h5").string());
  ASSERT_EQ(ck.step, cut);
  EXPECT_GT(ck.interval_steps_left, 0);  // the cut is inside an interval
  EXPECT_GT(ck.dt, 5e-5);                // and holds the planned dt, not the configuration's
  run_simulation(cli_of({"shearsim", "--resume", scratch("cut.ckpt.h5").string()}));
  expect_same_state(formats::read_checkpoint(scratch("straight.ckpt.h5").string()),
                    formats::read_checkpoint(scratch("cut.ckpt.h5").string()));
  expect_same_series(scratch("straight.h5").string(), scratch("cut.h5").string());
}

TEST(AutoDt, FixedDtRecordsItsDtInEverySample) {
  const std::vector<std::string> args = {"shearsim", "--config", kTiny,
                                         "--output.file=" + scratch("fixed.h5").string(),
                                         "--output.checkpoint=" + scratch("fixed.ckpt.h5").string(),
                                         "--protocol.strain_target=0.005"};
  run_simulation(cli_of(args));
  formats::RecordReader r(scratch("fixed.h5").string());
  const auto dt = r.observable("dt");
  ASSERT_GT(dt.value.size(), 10u);
  for (double v : dt.value) EXPECT_EQ(v, 5e-5);
}

TEST(AutoDt, OptionsOutsideTheirRangeAreRefusedNamingThem) {
  const std::string a = "integration.dt=auto", g = "output.sample_strain=5e-4";
  EXPECT_NE(refusal({a}).find("output.sample_strain must be > 0 when integration.dt = auto"), std::string::npos);
  EXPECT_NE(refusal({a, g, "integration.dt_safety=1"}).find("integration.dt_safety must be in (0, 1) (got 1)"),
            std::string::npos);
  EXPECT_NE(refusal({a, g, "integration.dt_max=-1"}).find("integration.dt_max must be >= 0 s"), std::string::npos);
  EXPECT_NE(refusal({a, g, "integration.dt_prepare=0"})
                .find("integration.dt_prepare must be > 0 s when integration.dt = auto"),
            std::string::npos);
  EXPECT_NE(refusal({"integration.dt=fast"}).find("integration.dt must be a time in s or auto (got 'fast')"),
            std::string::npos);
  EXPECT_NE(refusal({"integration.dt=1e-5x"}).find("integration.dt must be a time in s or auto (got '1e-5x')"),
            std::string::npos);
  EXPECT_NE(refusal({g}).find("output.sample_strain must be 0 unless integration.dt = auto"), std::string::npos);
  EXPECT_EQ(refusal({a, g}), "");  // and the tiny scene under auto is accepted
  // a dt_max past the limit at the overlap bound: refused before anything is written
  try {
    run_simulation(auto_cli("capped", {"integration.dt_max=1e-3"}));
    FAIL() << "dt_max past the limit ran";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("integration.dt_max = 0.001 s is past the stability limit"),
              std::string::npos)
        << e.what();
  }
  EXPECT_FALSE(fs::exists(scratch("capped.h5")));
}
