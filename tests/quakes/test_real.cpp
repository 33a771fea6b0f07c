// tests/quakes/test_real.cpp -- the toolkit on a real record of the simulator's tiny scene
// (written by the CTest fixture quakes_tiny_record, see CMakeLists.txt): the run reads as a
// shear-stage series, and detect, stats, spectrum, summary --json, regime and catalog
// succeed with sane numbers. The results are printed for the closing notes.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "formats/catalog.h"
#include "quakes/io/run.h"
#include "test_util.h"

using testutil::Json;
using testutil::parse_json;
using testutil::run;
using testutil::TempDir;

namespace {
const std::string kQuakes = QUAKES_BIN;
const std::string kRecord = TINY_RECORD;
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

TEST(RealRecord, SummaryJsonIsSane) {
  TempDir dir;
  const auto r = run(kQuakes + " summary --json " + kRecord, dir);
  ASSERT_EQ(r.rc, 0) << r.err;
  const Json j = parse_json(r.out);
  std::printf("tiny scene: %s", r.out.c_str());
  EXPECT_GE(j["n_events"].num, 0);
  EXPECT_EQ(j["n_events"].num, j["n_type1"].num + j["n_type2"].num);
  const std::string regime = j["regime"].str;
  EXPECT_TRUE(regime == "full_friction" || regime == "type_I_quaking" || regime == "mixed" ||
              regime == "type_II_quaking" || regime == "fully_unjammed" || regime == "free_slipping")
      << regime;
  EXPECT_GE(j["corr_drho_dn"].num, -1.0);
  EXPECT_LE(j["corr_drho_dn"].num, 1.0);
  EXPECT_GE(j["cdf_drho_at_zero"].num, 0.0);
  EXPECT_LE(j["cdf_drho_at_zero"].num, 1.0);
  EXPECT_LE(j["cdf_drho_ci_low"].num, j["cdf_drho_at_zero"].num);
  EXPECT_GE(j["frac_drho_below_minus_0p1"].num, 0.0);
  EXPECT_GT(j["mean_nC"].num, 3.0);
  EXPECT_LT(j["mean_nC"].num, 12.0);
  EXPECT_GT(j["mean_rhoEE"].num, 0.0);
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
