// The production force kernel (simulator/kernel/fast_forces.h) bit for bit: its records and
// states across thread counts, its pair pass across instruction sets, and Stribeck with a huge
// Vc equal to Coulomb through it. Against the reference kernel: test_kernel.cpp.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <limits>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "formats/checkpoint.h"
#include "formats/record.h"
#include "simulator/engine/engine.h"
#include "simulator/kernel/fast_forces.h"
#include "simulator/kernel/sphere_pass.h"
#include "tests/simulator/kernel_helpers.h"
#include "tests/simulator/same_state.h"

using namespace sim;
using namespace kerneltest;

// Whole runs of the tiny scene with 1, 2 and 3 threads (adaptive: the engine may run steps on
// one thread) give the same bits: final checkpoint, every sample row and every snapshot. Then
// engines on the sheared state with adaptive_threads = false (every step on all threads; no
// config option sets it) step 500 steps with statistics and contact sinks: same bits again.
TEST(FastKernel, RecordsAreBitIdenticalForOneTwoAndThreeThreads) {
  const auto t0 = std::chrono::steady_clock::now();
  const fs::path dir = scratch_dir("threads");
  const std::vector<std::string> base = {"protocol.strain_target=0.005", "protocol.phi_init=0.35",
                                         "protocol.compress_speed=0.1", "output.snapshot_every=1000"};
  for (int nt : {1, 2, 3}) {
    auto opts = base;
    opts.push_back("run.threads=" + std::to_string(nt));
    run_simulation(tiny_cli(dir, "t" + std::to_string(nt), opts));
  }
  const formats::CheckpointData ck1 = formats::read_checkpoint((dir / "t1.ckpt.h5").string());
  formats::RecordReader r1((dir / "t1.h5").string());
  ASSERT_GT(r1.n_samples(), 10u);
  ASSERT_GT(r1.n_snapshots(), 1u);
  for (int nt : {2, 3}) {
    SCOPED_TRACE("run.threads=" + std::to_string(nt));
    const std::string name = "t" + std::to_string(nt);
    expect_same_state(ck1, formats::read_checkpoint((dir / (name + ".ckpt.h5")).string()));
    expect_same_record((dir / "t1.h5").string(), (dir / (name + ".h5")).string(),
                       {"run.threads", "output.file", "output.checkpoint"});
  }
  {  // the snapshots hold contacts (the sinks ran)
    const formats::Snapshot last = r1.snapshot(r1.n_snapshots() - 1);
    EXPECT_GT(last.ci.size(), 100u);
  }
  const double t_runs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  // All threads on every step.
  Prepared s{tiny_cli(dir, "t1", base).config, ck1};
  struct Out {
    std::unique_ptr<Engine> e;
    std::vector<double> tallies;
    ContactSink sinks;
  };
  std::vector<Out> outs;
  const int n_steps = 500;
  for (int nt : {1, 2, 3}) {
    Out o;
    o.e = engine_from(s, s.config.contact, Engine::Kernel::fast, nt, false);
    o.e->setup_forces();
    for (int k = 1; k <= n_steps; ++k) {
      const bool tallied = k % 10 == 0;
      o.e->step(tallied, k % 100 == 0 ? &o.sinks : nullptr);
      const auto f = tally_fields(o.e->tally);
      o.tallies.insert(o.tallies.end(), f.begin(), f.end());
    }
    if (nt > 1) {
      EXPECT_EQ(o.e->steps_parallel(), n_steps) << nt << " threads: every step on all threads";
      EXPECT_EQ(o.e->steps_serial(), 0) << nt << " threads";
    }
    outs.push_back(std::move(o));
  }
  const Out& a = outs[0];
  ASSERT_GT(a.sinks.ci.size(), 500u);
  std::printf("%zu pairs in the list, %zu spheres\n", a.e->list.n_pairs(), a.e->p.size());
  for (std::size_t u = 1; u < outs.size(); ++u) {
    const Out& b = outs[u];
    SCOPED_TRACE(std::to_string(u + 1) + " threads, adaptive_threads = false");
    EXPECT_EQ(a.e->p.x, b.e->p.x);
    EXPECT_EQ(a.e->p.v, b.e->p.v);
    EXPECT_EQ(a.e->p.w, b.e->p.w);
    EXPECT_EQ(a.e->p.f, b.e->p.f);
    EXPECT_EQ(a.e->p.t, b.e->p.t);
    EXPECT_EQ(a.e->list.m_j, b.e->list.m_j);
    EXPECT_EQ(a.e->list.m_xi, b.e->list.m_xi);
    EXPECT_EQ(a.tallies, b.tallies);
    expect_same_rows(a.sinks, b.sinks, "sinks");
  }
  std::printf("RecordsAreBitIdentical: runs %.2f s, total %.2f s\n", t_runs,
              std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  if (!HasFailure()) clean_up(dir);
}

// mu = mu(0) (Vc / max(v, Vc)) is mu(0) times exactly 1 below Vc: with Vc = 1e30 m/s the
// Stribeck law must step the sheared packing exactly as Coulomb does, in the production kernel.
TEST(FastKernel, StribeckWithHugeVcEqualsCoulombBitForBit) {
  const fs::path dir = scratch_dir("stribeck");
  const Prepared s = prepare(dir, {"contact.model=ch"});
  ContactParams cp_ch = s.config.contact, cp_sh = s.config.contact;
  cp_ch.model = "ch";
  cp_sh.model = "sh";
  cp_sh.v_c = 1e30;
  auto ch = engine_from(s, cp_ch, Engine::Kernel::fast, 1);
  auto sh = engine_from(s, cp_sh, Engine::Kernel::fast, 1);
  ch->setup_forces();
  sh->setup_forces();
  EXPECT_EQ(ch->p.f, sh->p.f);
  EXPECT_EQ(ch->p.t, sh->p.t);
  std::int64_t n_sliding = 0;
  std::vector<double> t_ch, t_sh;
  for (int k = 1; k <= 300; ++k) {
    const bool tallied = k % 10 == 0;
    ch->step(tallied, nullptr);
    sh->step(tallied, nullptr);
    const auto a = tally_fields(ch->tally), b = tally_fields(sh->tally);
    t_ch.insert(t_ch.end(), a.begin(), a.end());
    t_sh.insert(t_sh.end(), b.begin(), b.end());
    if (tallied) n_sliding += ch->tally.n_sliding;
  }
  EXPECT_EQ(ch->p.x, sh->p.x);
  EXPECT_EQ(ch->p.v, sh->p.v);
  EXPECT_EQ(ch->p.w, sh->p.w);
  EXPECT_EQ(ch->p.f, sh->p.f);
  EXPECT_EQ(ch->p.t, sh->p.t);
  EXPECT_EQ(ch->list.m_xi, sh->list.m_xi);
  EXPECT_EQ(t_ch, t_sh);
  EXPECT_GT(n_sliding, 0) << "friction's cap must act for the comparison to mean anything";
  std::printf("%lld sliding contacts over the tallied steps\n", static_cast<long long>(n_sliding));
  if (!HasFailure()) clean_up(dir);
}

// The pair pass compiled for the build's target, for x86-64-v3 and for x86-64-v4 (whichever
// this CPU runs) gives the same bits: same trajectory, histories and statistics. With
// x86-64-v4 the pair pass is the eight-pair form (kernel/pair_lanes.h), so this compares it
// with the portable loop, for every law and for both forms of the Stribeck law's power.
TEST(FastKernel, EveryInstructionSetGivesTheSameBits) {
  const KernelIsa best = best_kernel_isa();
  if (best == KernelIsa::portable) GTEST_SKIP() << "this CPU runs only the portable pair pass";
  const fs::path dir = scratch_dir("isa");
  const std::pair<std::string, double> cases[] = {{"ch", 1.0}, {"sh", 1.0}, {"sh", 0.6}, {"frictionless", 1.0}};
  for (const auto& [model, alpha] : cases) {
    SCOPED_TRACE(model + ", alpha " + std::to_string(alpha));
    const Prepared s = prepare(dir, {"contact.model=" + model});
    ContactParams cp = s.config.contact;
    cp.v_c = 1e-3;  // sh: most contacts on the weakening branch
    cp.alpha = alpha;
    struct Run {
      std::vector<Vec3> x, v, w, f, xi;
      std::vector<double> tallies;
    };
    std::vector<Run> runs;
    std::vector<KernelIsa> isas = {KernelIsa::portable, KernelIsa::v3, KernelIsa::v4};
    while (isas.back() != best) isas.pop_back();
    for (KernelIsa isa : isas) {
      force_kernel_isa(isa);
      auto e = engine_from(s, cp, Engine::Kernel::fast, 1);
      e->setup_forces();
      Run r;
      std::int64_t slid = 0;
      for (int k = 1; k <= 300; ++k) {
        e->step(k % 10 == 0, nullptr);
        const auto t = tally_fields(e->tally);
        r.tallies.insert(r.tallies.end(), t.begin(), t.end());
        if (k % 10 == 0) slid += e->tally.n_sliding;
      }
      // the cap must act (the eight-pair form skips its arithmetic where no pair slides)
      if (model != "frictionless") {
        EXPECT_GT(slid, 0);
      }
      r.x = e->p.x;
      r.v = e->p.v;
      r.w = e->p.w;
      r.f = e->p.f;
      r.xi = e->list.m_xi;
      runs.push_back(std::move(r));
    }
    force_kernel_isa(best);
    for (std::size_t k = 1; k < runs.size(); ++k) {
      SCOPED_TRACE(model + ": " + kernel_isa_name(isas[k]) + " against " + kernel_isa_name(isas[0]));
      EXPECT_EQ(runs[k].x, runs[0].x);
      EXPECT_EQ(runs[k].v, runs[0].v);
      EXPECT_EQ(runs[k].w, runs[0].w);
      EXPECT_EQ(runs[k].f, runs[0].f);
      EXPECT_EQ(runs[k].xi, runs[0].xi);
      EXPECT_EQ(runs[k].tallies, runs[0].tallies);
    }
    // the reference kernel rounds differently: the same comparison against it must fail,
    // or this test could not see a difference between instruction sets either
    auto ref = engine_from(s, cp, Engine::Kernel::reference, 1);
    ref->setup_forces();
    for (int k = 1; k <= 300; ++k) ref->step(k % 10 == 0, nullptr);
    EXPECT_NE(ref->p.x, runs[0].x);
  }
  if (!HasFailure()) clean_up(dir);
}

// The sphere pass's per-block pair statistics (block_pair_stats, in interleaved lanes) against
// the plain rule one pair at a time: largest sqrt(delta R), largest overlap ratio and the first
// pair that has it, the clamped count. Ranges of every length
// 0..40 (full lane groups and tails), with ties of the largest ratio in different lanes, NaNs
// (never taken) and a start value in the tally that no pair beats.
TEST(FastKernel, BlockStatisticsFollowThePlainRule) {
  const std::size_t n = 64;
  PairTable pt;
  pt.n_pairs = n;
  pt.stride = n;
  pt.out.assign(static_cast<std::size_t>(PairTable::kRows) * n, 0.0);
  pt.i.resize(n);
  pt.j.resize(n);
  std::uint64_t seed = 12345;
  auto uniform = [&]() {
    seed = seed * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<double>(seed >> 11) * 0x1.0p-53;
  };
  for (std::size_t k = 0; k < n; ++k) {
    pt.i[k] = static_cast<std::uint32_t>(k / 3);
    pt.j[k] = static_cast<std::uint32_t>(100 + k);
    const bool touching = uniform() < 0.8;
    pt.row(PairTable::kSqrtDr)[k] = touching ? uniform() : 0.0;
    // ratios on a coarse grid, so that the largest one often occurs several times
    pt.row(PairTable::kRatio)[k] = touching ? 0.01 * static_cast<double>(1 + static_cast<int>(4 * uniform())) : 0.0;
    pt.row(PairTable::kFlags)[k] = touching ? static_cast<double>(static_cast<int>(4 * uniform())) : 0.0;
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  pt.row(PairTable::kRatio)[7] = nan;
  pt.row(PairTable::kSqrtDr)[13] = nan;
  int ties = 0;
  for (double start_ratio : {0.0, 0.035}) {
    for (std::size_t k0 : {0u, 5u}) {
      for (std::size_t len = 0; len <= 40; ++len) {
        const std::size_t k1 = k0 + len;
        StepTally plain, lanes;
        plain.max_overlap_ratio = lanes.max_overlap_ratio = start_ratio;
        int n_max = 0;
        for (std::size_t k = k0; k < k1; ++k) {
          plain.n_clamped += static_cast<std::int64_t>(pt.row(PairTable::kFlags)[k]) >> 1;
          plain.max_sqrt_dr = std::max(plain.max_sqrt_dr, pt.row(PairTable::kSqrtDr)[k]);
          if (pt.row(PairTable::kRatio)[k] > plain.max_overlap_ratio) {
            plain.max_overlap_ratio = pt.row(PairTable::kRatio)[k];
            plain.worst_i = pt.i[k];
            plain.worst_j = pt.j[k];
          }
        }
        for (std::size_t k = k0; k < k1; ++k) n_max += pt.row(PairTable::kRatio)[k] == plain.max_overlap_ratio;
        ties += n_max > 1;
        block_pair_stats(pt, k0, k1, lanes);
        SCOPED_TRACE("pairs [" + std::to_string(k0) + ", " + std::to_string(k1) + "), start " +
                     std::to_string(start_ratio));
        EXPECT_EQ(lanes.max_sqrt_dr, plain.max_sqrt_dr);
        EXPECT_EQ(lanes.max_overlap_ratio, plain.max_overlap_ratio);
        EXPECT_EQ(lanes.worst_i, plain.worst_i);
        EXPECT_EQ(lanes.worst_j, plain.worst_j);
        EXPECT_EQ(lanes.n_clamped, plain.n_clamped);
      }
    }
  }
  EXPECT_GT(ties, 20);  // the first-pair rule was exercised
}
