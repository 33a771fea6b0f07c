// tests/quakes/test_real.cpp -- the toolkit on a real record of the simulator's tiny scene
// (written by the CTest fixture quakes_tiny_record, see CMakeLists.txt): the run reads as a
// shear-stage series, the summary's counts and means agree with `quakes detect` and with the
// record's own series, and stats, spectrum, regime and catalog succeed. The results are
// printed for the closing notes.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>

#include "formats/catalog.h"
#include "quakes/analysis/steady.h"
#include "quakes/io/run.h"
#include "test_util.h"

using namespace testutil;

namespace {
}  // namespace

TEST(RealRecord, ReadsAsAShearStageSeries) {
  const quakes::Run r = quakes::read_run(kRecord);
  ASSERT_GT(r.strain.size(), 100u);
  EXPECT_LT(r.strain.size(), r.n_samples_total);  // the preparation rows are dropped
  for (std::size_t i = 1; i < r.strain.size(); ++i) ASSERT_GT(r.strain[i], r.strain[i - 1]);
  EXPECT_GT(r.strain.back(), 0.4);
  for (double n : r.n_C) {
    ASSERT_GT(n, 2.0);
    ASSERT_LT(n, 12.0);
  }
  EXPECT_GT(r.volume, 0);
  EXPECT_EQ(r.z0_source, "parameters/derived/z0");
  EXPECT_FALSE(r.snapshot_steps.empty());
}

// The summary's counts and means against two other paths: the rows of `quakes detect` (its
// events and their types) and the record's own shear series summed here.
TEST(RealRecord, SummaryAgreesWithDetectAndWithTheRecordsSeries) {
  TempDir dir;
  const auto r = run(kQuakes + " summary --json " + kRecord, dir);
  ASSERT_EQ(r.rc, 0) << r.err;
  const Json j = parse_json(r.out);
  std::printf("tiny scene: %s", r.out.c_str());

  const auto d = run(kQuakes + " detect " + kRecord, dir);
  ASSERT_EQ(d.rc, 0) << d.err;
  std::istringstream rows(d.out);
  std::string line;
  int events = 0, type1 = 0, type2 = 0;
  bool header = true;
  while (std::getline(rows, line)) {
    if (line.empty() || line[0] == '#') continue;
    if (header) {  // the type is the 16th column
      ASSERT_EQ(line.rfind("index_minus,", 0), 0u) << line;
      header = false;
      continue;
    }
    std::istringstream cols(line);
    std::string cell;
    for (int k = 0; k < 16; ++k) std::getline(cols, cell, ',');
    ++events;
    type1 += cell == "1";
    type2 += cell == "2";
  }
  EXPECT_EQ(j["n_events"].num, events);
  EXPECT_EQ(j["n_type1"].num, type1);
  EXPECT_EQ(j["n_type2"].num, type2);

  const quakes::Run series = quakes::read_run(kRecord);
  double sum_nc = 0, sum_rho = 0;
  for (std::size_t i = 0; i < series.n_C.size(); ++i) {
    sum_nc += series.n_C[i];
    sum_rho += series.rho_EE[i];
  }
  const double n = static_cast<double>(series.n_C.size());
  EXPECT_NEAR(j["mean_nC"].num, sum_nc / n, 1e-12 * sum_nc / n);
  EXPECT_NEAR(j["mean_rhoEE"].num, sum_rho / n, 1e-12 * sum_rho / n);
  // SPEC section 7: every run well inside the quasi-static limit.
  EXPECT_LT(j["max_inertia_number"].num, 1e-2);
  EXPECT_EQ(j["parameters"]["increments"]["dt_q"].num, 0.006);
}

TEST(RealRecord, DetectStatsSpectrumRegimeAndCatalogSucceed) {
  TempDir dir;
  const auto d = run(kQuakes + " detect " + kRecord, dir);
  ASSERT_EQ(d.rc, 0) << d.err;
  EXPECT_NE(d.out.find("index_minus,index_plus"), std::string::npos);

  const auto s = run(kQuakes + " stats --stats.p_precision=0.1 " + kRecord, dir);
  ASSERT_EQ(s.rc, 0) << s.err;
  const Json st = parse_json(s.out);
  EXPECT_EQ(st["threshold_sweep"].items.size(), 6u);
  EXPECT_EQ(st["energy_unit"].str, "J");

  const auto p = run(kQuakes + " spectrum " + kRecord, dir);
  ASSERT_EQ(p.rc, 0) << p.err;
  EXPECT_NE(p.out.find("f_Hz,f_per_strain"), std::string::npos);

  const auto g = run(kQuakes + " regime " + kRecord, dir);
  ASSERT_EQ(g.rc, 0) << g.err;
  EXPECT_FALSE(parse_json(g.out)["reason"].str.empty());

  const auto c = run(kQuakes + " catalog " + kRecord + " -o " + dir.file("cat.h5"), dir);
  ASSERT_EQ(c.rc, 0) << c.err;
  const formats::Catalog cat = formats::read_catalog(dir.file("cat.h5"));
  for (const auto& e : cat.events) {
    EXPECT_LT(e.index_minus, e.index_plus);
    EXPECT_GE(e.snapshot_before, 0);
    EXPECT_LE(e.snapshot_step_before, e.step_minus);
    if (e.snapshot_after >= 0) {
      EXPECT_GE(e.snapshot_step_after, e.step_plus);
    }
    EXPECT_EQ(e.type == 1, e.dn_C > 0);
  }
  std::printf("tiny scene catalog: %zu events\n", cat.events.size());
}

TEST(RealRecord, SummaryAndRegimeCarryTheSteadyStateAndQuasiStaticFindings) {
  TempDir dir;
  const quakes::Run run_data = quakes::read_run(kRecord);
  const auto r = run(kQuakes + " summary --json " + kRecord, dir);
  ASSERT_EQ(r.rc, 0) << r.err;
  const Json j = parse_json(r.out);
  ASSERT_TRUE(j.has("steady")) << r.out;
  ASSERT_TRUE(j.has("quasi_static")) << r.out;
  ASSERT_EQ(j["steady"].kind, Json::kObject);
  ASSERT_EQ(j["quasi_static"].kind, Json::kObject);
  const Json& st = j["steady"];
  EXPECT_EQ(st["steady"].kind, Json::kBool);
  EXPECT_FALSE(st["reason"].str.empty());
  // The same findings as the library on the record's shear series.
  const quakes::SteadyResult want = quakes::steady_state(run_data.strain, run_data.n_C, run_data.rho_EE,
                                                         run_data.shear_stress, quakes::SteadyParams{});
  EXPECT_EQ(st["steady"].b, want.steady);
  EXPECT_EQ(st["reason"].str, want.reason);
  EXPECT_EQ(st["windows"].items.size(), want.blocks_nC.size());
  EXPECT_EQ(st["final_window_short"].b, want.final_window_short);
  EXPECT_NEAR(st["mean_nC"].num, want.final_nC.mean, 1e-9);
  EXPECT_GT(st["se_nC"].num, 0.0);
  // Strain 0.05 .. 0.5 holds enough batches of 0.05 for the MSER truncation, but is shorter
  // than the final window of 1: not steady, steady_strain null.
  EXPECT_NE(want.reason.find("MSER truncation after "), std::string::npos) << want.reason;
  EXPECT_TRUE(want.final_window_short);
  EXPECT_FALSE(st["steady"].b);
  EXPECT_EQ(st["steady_strain"].kind, Json::kNull);
  const Json& qs = j["quasi_static"];
  EXPECT_EQ(qs["quasi_static"].kind, Json::kBool);
  EXPECT_TRUE(qs["quasi_static"].b);  // max I < 1e-2 (checked in SummaryJsonIsSane)
  EXPECT_EQ(qs["n_samples"].num, static_cast<double>(run_data.inertia_number.size()));
  EXPECT_EQ(qs["n_above"].num, 0.0);
  EXPECT_NEAR(qs["max_finite"].num, j["max_inertia_number"].num, 1e-15);
  std::printf("tiny scene steady: %s; quasi-static: %s\n", st["reason"].str.c_str(), qs["reason"].str.c_str());

  // The CLI with some steady.* options against the library with the same parameters.
  struct Both {
    Json cli;
    quakes::SteadyResult lib;
  };
  auto both = [&](const std::string& options, const quakes::SteadyParams& p) {
    const auto r = run(kQuakes + " summary --json " + options + " " + kRecord, dir);
    EXPECT_EQ(r.rc, 0) << r.err;
    Both b{parse_json(r.out), quakes::steady_state(run_data.strain, run_data.n_C, run_data.rho_EE,
                                                   run_data.shear_stress, p)};
    EXPECT_EQ(b.cli["steady"]["reason"].str, b.lib.reason);
    EXPECT_EQ(b.cli["steady"]["steady"].b, b.lib.steady);
    return b;
  };

  // Windows of 0.1 strain and a final window of 0.2, inside the record: the MSER truncation
  // decides (steady.block sets only the reported windows).
  const Both fine = both("--steady.block=0.1 --steady.window=0.2", {.block = 0.1, .window = 0.2});
  EXPECT_GE(fine.lib.blocks_nC.size(), 4u);
  EXPECT_EQ(fine.cli["steady"]["windows"].items.size(), fine.lib.blocks_nC.size());
  EXPECT_FALSE(fine.cli["steady"]["final_window_short"].b);
  EXPECT_NE(fine.lib.reason.find("MSER truncation after "), std::string::npos) << fine.lib.reason;
  EXPECT_EQ(fine.cli["parameters"]["steady"]["block"].num, 0.1);
  EXPECT_EQ(fine.cli["parameters"]["steady"]["batch"].num, 0.05);
  std::printf("tiny scene steady, windows of 0.1, final window 0.2: %s\n", fine.lib.reason.c_str());

  // Batches of 0.1: the CLI passes steady.batch on (fewer batches, as the reason says).
  const Both wide = both("--steady.window=0.2 --steady.batch=0.1", {.batch = 0.1, .window = 0.2});
  EXPECT_NE(wide.lib.reason.find("batches of 0.1 strain"), std::string::npos) << wide.lib.reason;
  EXPECT_EQ(wide.cli["parameters"]["steady"]["batch"].num, 0.1);

  const auto g = run(kQuakes + " regime " + kRecord, dir);
  ASSERT_EQ(g.rc, 0) << g.err;
  const Json rg = parse_json(g.out);
  ASSERT_TRUE(rg.has("quasi_static")) << g.out;
  EXPECT_EQ(rg["quasi_static"].kind, Json::kBool);
  EXPECT_TRUE(rg["quasi_static"].b);

  expect_one_line_error(run(kQuakes + " summary --steady.block=0 " + kRecord, dir), 2, "steady.block");
  expect_one_line_error(run(kQuakes + " summary --steady.batch=0 " + kRecord, dir), 2, "steady.batch must be > 0");
}
