// The online quake trigger (simulator/record/quake_trigger.h) and the event windows
// (simulator/record/event_windows.h): the trigger fires once per jump with its sign and not on
// noise; held snapshots reach the record only around a trigger, periodic ones always and in
// step order; a run killed and resumed writes the same record as an uninterrupted one.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "formats/checkpoint.h"
#include "formats/record.h"
#include "simulator/app/run.h"
#include "simulator/record/event_windows.h"
#include "simulator/record/quake_trigger.h"
#include "simulator/record/recorder.h"
#include "tests/simulator/run_helpers.h"
#include "tests/simulator/same_state.h"

using namespace sim;
namespace fs = std::filesystem;

namespace {

fs::path scratch(const std::string& name) { return testrun::scratch_in("shearsim_events_", name); }

// n_C sampled every 1e-3 strain: 6 plus Gaussian noise of 0.01, with steps of `jump` at the
// given samples.
std::vector<double> noisy_n_C(std::size_t n, const std::vector<std::pair<std::size_t, double>>& jumps) {
  std::mt19937_64 gen(11);
  std::normal_distribution<double> noise(0.0, 0.01);
  std::vector<double> v(n);
  double level = 6;
  for (std::size_t k = 0; k < n; ++k) {
    for (const auto& [at, jump] : jumps)
      if (k == at) level += jump;
    v[k] = level + noise(gen);
  }
  return v;
}

// The samples at which the trigger fires, with their signs.
std::vector<std::pair<std::size_t, int>> fires(QuakeTrigger& t, const std::vector<double>& n_C) {
  std::vector<std::pair<std::size_t, int>> out;
  for (std::size_t k = 0; k < n_C.size(); ++k)
    if (const int s = t.feed(1e-3 * static_cast<double>(k), n_C[k])) out.emplace_back(k, s);
  return out;
}

}  // namespace

TEST(QuakeTrigger, FiresOnceForEachJumpWithItsSign) {
  QuakeTrigger t(TriggerParams{});  // dt_q 0.006: a lag of 6 samples
  const auto f = fires(t, noisy_n_C(1200, {{500, 0.3}, {800, -0.3}}));
  ASSERT_EQ(f.size(), 2u);
  EXPECT_EQ(t.lag(), 6u);
  EXPECT_EQ(f[0].second, 1);
  EXPECT_GE(f[0].first, 500u);
  EXPECT_LT(f[0].first, 506u);
  EXPECT_EQ(f[1].second, -1);
  EXPECT_GE(f[1].first, 800u);
  EXPECT_LT(f[1].first, 806u);
  EXPECT_EQ(t.events(), 2);
  EXPECT_NEAR(t.sigma(), 1.4826 * 0.01 * std::sqrt(2.0) * 0.6745, 0.004);  // MAD of a difference of two N(0, 0.01)
}

TEST(QuakeTrigger, StaysQuietOnNoiseAndDuringTheWarmUp) {
  QuakeTrigger quiet(TriggerParams{});
  EXPECT_TRUE(fires(quiet, noisy_n_C(5000, {})).empty());
  QuakeTrigger early(TriggerParams{});
  EXPECT_TRUE(fires(early, noisy_n_C(200, {{50, 0.3}})).empty()) << "a jump before 100 increments were seen";
}

namespace {

// A record of two spheres; snapshots of it carry only their step and strain.
formats::RecordHeader two_spheres() {
  formats::RecordHeader h;
  h.id = {1, 2};
  h.type = {1, 2};
  h.radius = {0.5, 0.5};
  h.n_mobile = 2;
  h.box_x = h.box_y = 4;
  return h;
}

formats::Snapshot snap_at(std::int64_t step) {
  formats::Snapshot s;
  s.step = step;
  s.strain = 1e-5 * static_cast<double>(step);
  s.position.assign(6, 0.001 * static_cast<double>(step));
  s.velocity.assign(6, 0.0);
  s.spin.assign(6, 0.0);
  return s;
}

// Samples every 100 steps (strain 1e-3), held snapshots every 200, periodic every 1000, a jump
// of n_C at sample 500; from step `from` to `to`.
void drive(EventWindows& w, formats::RecordWriter& out, const std::vector<double>& n_C, std::int64_t from,
           std::int64_t to) {
  for (std::int64_t step = from; step <= to; step += 100) {
    w.on_sample(1e-5 * static_cast<double>(step), n_C[static_cast<std::size_t>(step / 100)], out);
    if (step % 200 == 0) w.on_snapshot(snap_at(step), step % 1000 == 0, out);
  }
}

const EventWindowParams kWindows{200, 0.004, 0.004};

}  // namespace

TEST(EventWindows, HeldSnapshotsReachTheRecordOnlyAroundATriggerAndPeriodicOnesAlways) {
  const std::vector<double> n_C = noisy_n_C(1200, {{500, 0.3}});
  const std::string path = scratch("windows.h5").string();
  {
    formats::RecordWriter out(path, two_spheres());
    EventWindows w(kWindows, TriggerParams{});
    drive(w, out, n_C, 0, 119900);
    w.finish(out);
    EXPECT_EQ(w.windows(), 1);
  }
  const formats::RecordReader r(path);
  const auto steps = r.snapshot_steps();
  const auto windows = r.snapshot_windows();
  ASSERT_TRUE(std::is_sorted(steps.begin(), steps.end()));
  std::vector<std::int64_t> in_window;
  for (std::size_t k = 0; k < steps.size(); ++k) {
    if (windows[k] == 0) in_window.push_back(steps[k]);
    else EXPECT_EQ(steps[k] % 1000, 0) << "an untagged snapshot that is not periodic, step " << steps[k];
  }
  // The trigger fires at a sample in [50000, 50600); the window spans 0.004 strain (400 steps)
  // before it, one held snapshot more at most, and 0.004 after it.
  ASSERT_FALSE(in_window.empty());
  EXPECT_GE(in_window.front(), 50000 - 600);
  EXPECT_LE(in_window.front(), 50000);
  EXPECT_GE(in_window.back(), 50000 + 400 - 200);
  EXPECT_LE(in_window.back(), 50600 + 400);
  for (std::size_t k = 1; k < in_window.size(); ++k) EXPECT_EQ(in_window[k] - in_window[k - 1], 200);
  // every periodic step is there once
  std::set<std::int64_t> periodic;
  for (std::int64_t s : steps)
    if (s % 1000 == 0) periodic.insert(s);
  EXPECT_EQ(periodic.size(), 120u);
  EXPECT_EQ(steps.size(), std::set<std::int64_t>(steps.begin(), steps.end()).size()) << "no snapshot twice";
}

TEST(EventWindows, HeldSnapshotsAndReplayedSamplesContinueAsIfUninterrupted) {
  const std::vector<double> n_C = noisy_n_C(1200, {{500, 0.3}, {900, -0.3}});
  for (const std::int64_t cut : {49800, 50300, 90000}) {  // before a trigger (ring full), inside a window, before
    SCOPED_TRACE("cut at step " + std::to_string(cut));
    const std::string a = scratch("straight.h5").string(), b = scratch("cut.h5").string();
    {
      formats::RecordWriter out(a, two_spheres());
      EventWindows w(kWindows, TriggerParams{});
      drive(w, out, n_C, 0, 119900);
      w.finish(out);
    }
    std::vector<formats::Snapshot> held;
    {
      formats::RecordWriter out(b, two_spheres());
      EventWindows w(kWindows, TriggerParams{});
      drive(w, out, n_C, 0, cut);
      held = w.held();
    }
    {
      auto out = formats::RecordWriter::resume(b, cut);
      EventWindows w(kWindows, TriggerParams{});
      std::vector<double> strain, nc;
      for (std::int64_t step = 0; step <= cut; step += 100) {
        strain.push_back(1e-5 * static_cast<double>(step));
        nc.push_back(n_C[static_cast<std::size_t>(step / 100)]);
      }
      w.replay(strain, nc);
      w.restore_held(std::move(held));
      drive(w, *out, n_C, cut + 100, 119900);
      w.finish(*out);
    }
    const formats::RecordReader ra(a), rb(b);
    EXPECT_EQ(ra.snapshot_steps(), rb.snapshot_steps());
    EXPECT_EQ(ra.snapshot_windows(), rb.snapshot_windows());
  }
}

// A whole run of the tiny scene with event windows, killed twice (once with snapshots held,
// once inside a window) and resumed: the same record and final state as one run.
TEST(EventWindows, TinySceneKilledAndResumedWritesTheSameRecord) {
  auto cli = [](const std::string& name, const std::vector<std::string>& extra) {
    std::vector<std::string> args = {"shearsim", "--config", testrun::kTinyScene,
                                     "--output.file=" + scratch(name + ".h5").string(),
                                     "--output.checkpoint=" + scratch(name + ".ckpt.h5").string(),
                                     "--protocol.strain_target=0.3", "--output.snapshot_every=0",
                                     "--output.event_snapshot_every=250", "--output.checkpoint_every=500",
                                     "--output.progress_seconds=0", "--trigger.warmup=50"};
    args.insert(args.end(), extra.begin(), extra.end());
    return testrun::command_line(args);
  };
  run_simulation(cli("straight", {}));
  const formats::RecordReader ra(scratch("straight.h5").string());
  const auto steps = ra.snapshot_steps(), windows = ra.snapshot_windows();
  ASSERT_GT(steps.size(), 10u) << "the tiny scene's trigger should fire in 0.3 strain";
  std::printf("%zu snapshots in %lld windows\n", steps.size(), static_cast<long long>(windows.back() + 1));
  // cut B inside the first window, cut A 0.01 strain (about 450 steps) before the window opens
  std::int64_t first = steps.front(), last = first;
  for (std::size_t k = 0; k < steps.size() && windows[k] == windows.front(); ++k) last = steps[k];
  const std::int64_t cut_b = ((first + last) / 2 / 500) * 500, cut_a = ((first - 1000) / 500) * 500;
  ASSERT_LT(cut_a, cut_b);
  RunHooks ha;
  ha.stop_at_step = cut_a;
  run_simulation(cli("cut", {}), ha);
  const std::string ck = scratch("cut.ckpt.h5").string();
  ASSERT_EQ(formats::read_checkpoint(ck).step, cut_a);
  const formats::CheckpointData at_a = formats::read_checkpoint(ck);
  ASSERT_GE(at_a.held_slot, 0);
  ASSERT_TRUE(fs::exists(Recorder::held_path(ck, at_a.held_slot)));
  EXPECT_FALSE(fs::exists(Recorder::held_path(ck, 1 - at_a.held_slot))) << "the other slot is removed once the checkpoint is on disk";
  RunHooks hb;
  hb.stop_at_step = cut_b;
  run_simulation(testrun::command_line({"shearsim", "--resume", ck}), hb);
  ASSERT_EQ(formats::read_checkpoint(ck).step, cut_b);
  run_simulation(testrun::command_line({"shearsim", "--resume", ck}));
  expect_same_state(formats::read_checkpoint(scratch("straight.ckpt.h5").string()), formats::read_checkpoint(ck));
  expect_same_record(scratch("straight.h5").string(), scratch("cut.h5").string(), {"output.file", "output.checkpoint"});
}
