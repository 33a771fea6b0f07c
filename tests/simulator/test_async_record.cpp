// tests/simulator/test_async_record.cpp -- output.async_writer: a whole run of the tiny scene
// writes the same record with the record's own thread as without it, across a resume too.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "formats/checkpoint.h"
#include "formats/record.h"
#include "simulator/app/run.h"
#include "tests/simulator/run_helpers.h"
#include "tests/simulator/same_state.h"

using namespace sim;

namespace {

std::string scratch(const std::string& name) { return testrun::scratch_in("shearsim_async_", name).string(); }

// A shorter preparation; snapshots every 500 steps and a checkpoint (so a flush) every 1000:
// the worker has snapshots queued at flushes.
Cli tiny_cli(const std::string& name, bool async) {
  return testrun::command_line({"shearsim", "--config", testrun::kTinyScene, "--output.file=" + scratch(name + ".h5"),
                                "--output.checkpoint=" + scratch(name + ".ckpt.h5"), "--protocol.phi_init=0.35",
                                "--protocol.compress_speed=0.1", "--protocol.strain_target=0.006",
                                "--output.snapshot_every=500", "--output.checkpoint_every=1000",
                                std::string("--output.async_writer=") + (async ? "true" : "false")});
}

}  // namespace

TEST(AsyncWriter, TinyRunWritesTheSameRecordThreadedOrNot) {
  run_simulation(tiny_cli("sync", false));
  run_simulation(tiny_cli("async", true));
  // threaded up to a periodic checkpoint in the shear stage, resumed without the thread
  const std::int64_t end = formats::read_checkpoint(scratch("sync.ckpt.h5")).step;
  RunHooks cut;
  cut.stop_at_step = (end / 2 / 1000) * 1000;
  run_simulation(tiny_cli("cut", true), cut);
  ASSERT_EQ(formats::read_checkpoint(scratch("cut.ckpt.h5")).step, cut.stop_at_step);
  run_simulation(testrun::command_line({"shearsim", "--resume", scratch("cut.ckpt.h5"), "--output.async_writer=false"}));

  const formats::RecordReader sync(scratch("sync.h5")), async(scratch("async.h5"));
  EXPECT_EQ(sync.parameter("output", "async_writer").value, "false");
  EXPECT_EQ(async.parameter("output", "async_writer").value, "true");
  EXPECT_GE(sync.n_snapshots(), 20u);
  const std::vector<std::string> differ = {"output.file", "output.checkpoint", "output.async_writer"};
  expect_same_record(scratch("sync.h5"), scratch("async.h5"), differ);
  expect_same_record(scratch("sync.h5"), scratch("cut.h5"), differ);
  expect_same_state(formats::read_checkpoint(scratch("sync.ckpt.h5")), formats::read_checkpoint(scratch("cut.ckpt.h5")));
}
