// Stiff and extreme scenes (issue: numerical stability). Every case either runs with finite
// observables and a bounded energy-balance residual at a dt the monitor accepts, or is
// refused before anything runs with a message naming the option; none may produce a NaN.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "formats/checkpoint.h"
#include "formats/record.h"
#include "simulator/app/run.h"
#include "simulator/protocol/scene.h"
#include "simulator/record/recorder.h"

#include "tests/simulator/expect_error.h"
#include "tests/simulator/run_helpers.h"

using namespace sim;
namespace fs = std::filesystem;

namespace {

struct Case {
  const char* name;
  std::vector<std::string> overrides;
  const char* refused_option;  // nullptr: must run
};

void PrintTo(const Case& c, std::ostream* os) { *os << c.name; }

fs::path scratch(const std::string& name) { return testrun::scratch_in("shearsim_extreme_", name); }

Cli cli_for(const Case& c) {
  std::vector<std::string> args = {"shearsim", "--config", std::string(SOURCE_DIR) + "/simulator/scenes/tiny.ini",
                                   "--output.file=" + scratch(std::string(c.name) + ".h5").string(),
                                   "--output.checkpoint=" + scratch(std::string(c.name) + ".ckpt.h5").string()};
  bool strain_given = false;
  for (const auto& o : c.overrides) strain_given |= o.rfind("protocol.strain_target=", 0) == 0;
  if (!strain_given) args.push_back("--protocol.strain_target=0.01");
  for (const auto& o : c.overrides) args.push_back("--" + o);
  std::vector<const char*> argv;
  for (auto& a : args) argv.push_back(a.c_str());
  return parse_command_line(static_cast<int>(argv.size()), argv.data());
}

// The tiny packing after preparation and a short shear, as a checkpoint.
formats::CheckpointData prepared_state(const std::string& name) {
  const Case base{name.c_str(), {"protocol.strain_target=0.001", "output.sample_every=0", "output.snapshot_every=0"},
                  nullptr};
  run_simulation(cli_for(base));
  return formats::read_checkpoint(scratch(name + ".ckpt.h5").string());
}

// An engine with law cp at step dt from that checkpoint (histories restored).
std::unique_ptr<Engine> engine_from(const formats::CheckpointData& ck, const ContactParams& cp, double dt) {
  return engine_from_checkpoint(ck, dt, 1e-3, 0.5, cp);
}

class Extreme : public ::testing::TestWithParam<Case> {};

}  // namespace

TEST_P(Extreme, RunsFiniteOrIsRefusedUpFront) {
  const Case& c = GetParam();
  const Cli cli = cli_for(c);
  if (c.refused_option) {
    try {
      run_simulation(cli);
      FAIL() << c.name << " should have been refused";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(c.refused_option), std::string::npos) << e.what();
    }
    EXPECT_FALSE(fs::exists(scratch(std::string(c.name) + ".h5"))) << "nothing may be written before refusing";
    return;
  }
  const RunSummary s = run_simulation(cli);
  EXPECT_NEAR(s.strain, 0.01, 1e-3);
  formats::RecordReader r(scratch(std::string(c.name) + ".h5").string());
  ASSERT_GT(r.n_samples(), 10u);
  for (const auto& spec : formats::kObservables) {
    const auto v = r.observable(spec.name).value;
    for (double x : v) {
      if (std::string(spec.name) == "inertia_number") ASSERT_FALSE(std::isnan(x)) << spec.name;  // inf: no pressure
      else ASSERT_TRUE(std::isfinite(x)) << c.name << ": " << spec.name << " = " << x;
    }
  }
  const auto margin = r.observable("stability_margin").value;
  for (double m : margin) EXPECT_LT(m, 1.0);
  EXPECT_LT(std::abs(s.integration_residual), 2e-3) << c.name;  // measured 3e-5 to 4e-4
  std::printf("%-22s n_C(end) %.3f  residuals: SPEC %.2e, integration %.2e, max margin %.3f\n", c.name,
              r.observable("n_C").value.back(), s.energy_residual, s.integration_residual,
              *std::max_element(margin.begin(), margin.end()));
}

INSTANTIATE_TEST_SUITE_P(
    StiffAndExtreme, Extreme,
    ::testing::Values(
        Case{"kn_x1000_default_dt", {"contact.k_n=1.5e9", "contact.k_t=1.5e9"}, "integration.dt"},
        // compressed with friction the tiny box jams early and passes the overlap bound (tested
        // below); compressed frictionless it packs denser first
        Case{"phi_0767", {"scene.phi=0.767", "protocol.compress_model=frictionless"}, nullptr},
        Case{"phi_055", {"scene.phi=0.55"}, nullptr},
        Case{"mu0_0001", {"contact.model=ch", "contact.mu0=0.001"}, nullptr},
        Case{"mu0_2", {"contact.model=ch", "contact.mu0=2.0"}, nullptr},
        Case{"sl_1em3", {"contact.slipperiness=1e-3"}, nullptr},
        Case{"sl_1e3", {"contact.slipperiness=1e3"}, nullptr},
        Case{"tau_1em2_default_dt", {"contact.tau=1e-2"}, "integration.dt"},
        Case{"tau_1em2", {"contact.tau=1e-2", "integration.dt=1e-5", "integration.dt_prepare=1e-5",
                          "protocol.compress_speed=0.1", "protocol.phi_init=0.35"}, nullptr},
        Case{"tau_1em4", {"contact.tau=1e-4"}, nullptr},
        // Vc given directly: through Sl = 0.01 an alpha of 0.25 would put Vc at 1e8 d gdot
        Case{"alpha_025", {"contact.alpha=0.25", "contact.slipperiness=0", "contact.v_c=1e-4"}, nullptr},
        Case{"alpha_2", {"contact.alpha=2", "contact.slipperiness=0", "contact.v_c=1e-4"}, nullptr}),
    [](const ::testing::TestParamInfo<Case>& i) { return std::string(i.param.name); });

// SPEC section 7's expectations for the two ends of the friction axes, on the tiny packing
// (phi = 0.671), sheared to strain 0.02: near mu0 -> 0 at phi above ~0.64, n_C is near 6 or
// more; high Sl looks like frictionless. The last is checked as a comparison with the other end:
// n_C at Sl = 1e3 (and at mu0 = 0.001) lies nearer the frictionless n_C than the one of CH with
// mu0 = 1.
TEST(ExtremeExpectations, NearlyFrictionlessAndVerySlipperyLookFrictionless) {
  const auto shear_mean_nc = [](const char* name, std::vector<std::string> law) {
    law.push_back("protocol.strain_target=0.02");
    run_simulation(cli_for(Case{name, law, nullptr}));
    formats::RecordReader r(scratch(std::string(name) + ".h5").string());
    const auto nc = r.observable("n_C").value;
    const auto stage = r.sample_stage();
    double sum = 0;
    int n = 0;
    for (std::size_t i = 0; i < nc.size(); ++i)
      if (stage[i] == 3) {
        sum += nc[i];
        ++n;
      }
    EXPECT_GT(n, 10) << name;
    return sum / n;
  };
  const double frictionless = shear_mean_nc("expect_frictionless", {"contact.model=frictionless"});
  const double ch_mu1 = shear_mean_nc("expect_ch_mu1", {"contact.model=ch", "contact.mu0=1"});
  const double ch_small = shear_mean_nc("expect_ch_mu0001", {"contact.model=ch", "contact.mu0=0.001"});
  const double sh_slippery = shear_mean_nc("expect_sh_sl1e3", {"contact.model=sh", "contact.slipperiness=1e3"});
  std::printf("mean n_C in the shear: frictionless %.3f, CH mu0 = 1 %.3f, CH mu0 = 0.001 %.3f, SH Sl = 1e3 %.3f\n",
              frictionless, ch_mu1, ch_small, sh_slippery);
  EXPECT_GE(ch_small, 6.0);
  EXPECT_GE(frictionless, 6.0);
  EXPECT_LT(ch_mu1, frictionless) << "friction must lower n_C (SPEC 7: n_C falls as mu0 rises)";
  EXPECT_LT(std::abs(ch_small - frictionless), std::abs(ch_mu1 - frictionless));
  EXPECT_LT(std::abs(sh_slippery - frictionless), std::abs(ch_mu1 - frictionless));
}

TEST(ExtremeStiff, KnTimes1000RunsFromAPreparedStateAtAnAcceptedDt) {
  // Preparing with K_N x 1000 needs dt ~ 1e-7 s for millions of steps; instead the tiny
  // packing prepared at the paper's stiffness is handed to a 1000x stiffer law: its overlaps
  // then push hard, which is the violent case the monitor must survive.
  const formats::CheckpointData ck = prepared_state("kn_prepare");
  ContactParams cp;
  cp.model = "sh";
  cp.k_n = cp.k_t = 1.5e9;
  cp.v_c = 1e-3;
  try {
    engine_from(ck, cp, 5e-5);
    FAIL() << "dt = 5e-5 s must be refused for K_N = 1.5e9 Pa";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("stability limit"), std::string::npos);
  }
  const double dt = 5e-8;  // the network monitor stops 2e-7 s (margin 2.1)
  auto e = engine_from(ck, cp, dt);
  e->setup_forces();
  double e0 = 0;
  for (std::size_t i = 0; i < e->p.n_mobile; ++i) e0 += 0.5 * e->p.mass[i] * e->p.v[i].squaredNorm();
  e0 += e->tally.sum_e_n;  // closed balance: the tangential springs enter through what they absorb
  double out = 0;
  for (int s = 0; s < 3000; ++s) {
    e->step(true, nullptr);
    out += e->tally.e_damping + e->tally.e_tangential;
  }
  const Energies en = Recorder::energies(*e);
  for (std::size_t i = 0; i < e->p.n_mobile; ++i) ASSERT_TRUE(e->p.x[i].allFinite() && e->p.v[i].allFinite());
  EXPECT_LT(e->stability_margin(e->tally.max_sqrt_dr), 1.0);
  // walls barely move in 3000 steps: the energy released by the overlaps is damped or kinetic
  const double residual = (e0 - (en.e_n + en.e_k) - out) / e0;
  std::printf("K_N x 1000 at dt = %g s: initial energy %.4g J, residual %.2e, margin %.3f\n", dt, e0, residual,
              e->stability_margin(e->tally.max_sqrt_dr));
  EXPECT_LT(std::abs(residual), 1e-3);  // measured 2.6e-5
}

TEST(ExtremeStop, DensestPackingCompressedWithFrictionStopsCleanlyAtTheOverlapBound) {
  // 0.767 of mobile spheres alone (Z0 = 13.3 d in the paper box, denser than any scene of the
  // paper, whose 0.767 counts the wall spheres' halves): compressed with mu = 1 the overlaps
  // pass the bound. In the paper's convention 0.767 compresses with friction within the bound.
  const Case c{"phi_0767_friction", {"scene.phi=0.767", "scene.phi_convention=mobile"}, nullptr};
  try {
    run_simulation(cli_for(c));
    FAIL() << "expected the overlap bound to stop the compression";
  } catch (const NumericalError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("limits.max_overlap_ratio"), std::string::npos) << m;
    EXPECT_NE(m.find("stage compress"), std::string::npos) << m;
  }
  // the state at the failure is saved and finite; the record is readable up to the stop
  const formats::CheckpointData ck = formats::read_checkpoint(scratch("phi_0767_friction.ckpt.h5.failed.h5").string());
  for (double x : ck.position) ASSERT_TRUE(std::isfinite(x));
  formats::RecordReader r(scratch("phi_0767_friction.h5").string());
  EXPECT_GT(r.n_samples(), 10u);
}

TEST(ExtremeStop, NonFiniteStateStopsNamingTheSphere) {
  ContactParams cp;
  cp.model = "ch";
  auto e = engine_from(prepared_state("nan_prepare"), cp, 5e-5);
  e->p.v[17].x() = std::nan("");
  // "sphere id": sphere 17 or a neighbour it poisoned
  expect_error<NumericalError>([&] { for (int s = 0; s < 10; ++s) e->step(false, nullptr); },
                               {"non-finite", "sphere id", "at step"}, "a NaN velocity must stop the run");
}
