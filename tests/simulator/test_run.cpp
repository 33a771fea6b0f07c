// Whole runs of the tiny scene: plausible observables, determinism, skin independence,
// restart equivalence, momentum balance with the walls, output switches and bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "formats/checkpoint.h"
#include "formats/record.h"
#include "simulator/app/run.h"
#include "simulator/integrate/velocity_verlet.h"
#include "simulator/protocol/scene.h"
#include "simulator/record/recorder.h"
#include "simulator/start/start_file.h"
#include "tests/simulator/run_helpers.h"
#include "tests/simulator/same_state.h"

using namespace sim;
namespace fs = std::filesystem;

namespace {

const std::string& kTiny = testrun::kTinyScene;

fs::path scratch(const std::string& name) { return testrun::scratch_in("shearsim_test_", name); }

Cli tiny_cli(const std::string& name, std::vector<std::string> extra = {}) {
  std::vector<std::string> args = {"shearsim", "--config", kTiny, "--output.file=" + scratch(name + ".h5").string(),
                                   "--output.checkpoint=" + scratch(name + ".ckpt.h5").string()};
  for (auto& e : extra) args.push_back("--" + e);
  return testrun::command_line(args);
}

Cli resume_cli(const std::string& ckpt) { return testrun::command_line({"shearsim", "--resume", ckpt}); }

formats::CheckpointData final_state(const std::string& name) {
  return formats::read_checkpoint(scratch(name + ".ckpt.h5").string());
}


}  // namespace

TEST(TinyScene, ShearsWithFinitePlausibleObservables) {
  run_simulation(tiny_cli("plain"));
  formats::RecordReader r(scratch("plain.h5").string());
  const auto stage = r.sample_stage();
  const auto nc = r.observable("n_C"), rho = r.observable("rho_EE"), p = r.observable("normal_stress");
  const auto inertia = r.observable("inertia_number"), margin = r.observable("stability_margin");
  ASSERT_EQ(stage.size(), nc.value.size());
  std::size_t n_shear = 0;
  for (std::size_t k = 0; k < stage.size(); ++k) {
    ASSERT_TRUE(std::isfinite(nc.value[k]));
    ASSERT_TRUE(std::isfinite(rho.value[k]));
    EXPECT_LT(margin.value[k], 1.0);
    if (stage[k] != kStageShear) continue;
    ++n_shear;
    EXPECT_GT(nc.value[k], 2.0);   // a packed, sheared bidisperse packing: a few contacts each
    EXPECT_LT(nc.value[k], 10.0);
    EXPECT_GT(rho.value[k], 0.0);
    EXPECT_LT(rho.value[k], 1e4);  // Pa; overlaps of order 1e-3 d give ~1 Pa
    EXPECT_GT(p.value[k], 0.0);
    EXPECT_LT(inertia.value[k], 1e-1);
  }
  EXPECT_GT(n_shear, 50u);
  // Snapshots: the Coulomb cap holds at every contact (mu <= mu(0) = 1 for Stribeck).
  ASSERT_GT(r.n_snapshots(), 1u);
  const formats::Snapshot s = r.snapshot(r.n_snapshots() - 1);
  ASSERT_GT(s.ci.size(), 0u);
  for (std::size_t k = 0; k < s.ci.size(); ++k) {
    const double ft = std::sqrt(s.f_t[3 * k] * s.f_t[3 * k] + s.f_t[3 * k + 1] * s.f_t[3 * k + 1] +
                                s.f_t[3 * k + 2] * s.f_t[3 * k + 2]);
    EXPECT_LE(ft, std::abs(s.f_n[k]) * (1 + 1e-12));
    EXPECT_GT(s.delta[k], 0.0);
    EXPECT_LT(s.ci[k], s.cj[k]);
  }
}

TEST(TinyScene, SameSeedSameBitsOtherSeedOtherBits) {
  run_simulation(tiny_cli("det_a", {"protocol.strain_target=0.01"}));
  run_simulation(tiny_cli("det_b", {"protocol.strain_target=0.01"}));
  run_simulation(tiny_cli("det_c", {"protocol.strain_target=0.01", "protocol.seed=8"}));
  expect_same_state(final_state("det_a"), final_state("det_b"));
  EXPECT_NE(final_state("det_a").position, final_state("det_c").position);
}

TEST(TinyScene, TrajectoryDoesNotDependOnTheSkin) {
  const auto a = run_simulation(tiny_cli("skin_a", {"protocol.strain_target=0.01", "neighbour.skin=0.0005"}));
  const auto b = run_simulation(tiny_cli("skin_b", {"protocol.strain_target=0.01", "neighbour.skin=0.003"}));
  EXPECT_GT(a.neighbour_builds, b.neighbour_builds);
  expect_same_state(final_state("skin_a"), final_state("skin_b"));
}

TEST(TinyScene, ResumedRunIsBitIdenticalToAnUninterruptedOne) {
  const std::vector<std::string> opts = {"protocol.strain_target=0.02", "output.checkpoint_every=1000"};
  run_simulation(tiny_cli("straight", opts));
  // cut 1: at the end of the compression stage; cut 2: in the middle of the shear stage
  RunHooks h1;
  h1.stop_after_segment = [](const RunState& rs) { return rs.segment == 1; };
  run_simulation(tiny_cli("cut", opts), h1);
  const std::int64_t cut1 = formats::read_checkpoint(scratch("cut.ckpt.h5").string()).step;
  const std::int64_t end = final_state("straight").step;
  RunHooks h2;
  h2.stop_at_step = ((cut1 + end) / 2 / 1000) * 1000;  // a periodic checkpoint inside the shear stage
  ASSERT_GT(h2.stop_at_step, cut1);
  run_simulation(resume_cli(scratch("cut.ckpt.h5").string()), h2);
  EXPECT_EQ(formats::read_checkpoint(scratch("cut.ckpt.h5").string()).step, h2.stop_at_step);
  run_simulation(resume_cli(scratch("cut.ckpt.h5").string()));
  expect_same_state(final_state("straight"), final_state("cut"));
  expect_same_series(scratch("straight.h5").string(), scratch("cut.h5").string());
  formats::RecordReader ra(scratch("straight.h5").string()), rb(scratch("cut.h5").string());
  ASSERT_EQ(ra.n_snapshots(), rb.n_snapshots());
  const auto x = ra.snapshot(ra.n_snapshots() - 1), y = rb.snapshot(rb.n_snapshots() - 1);
  EXPECT_EQ(x.position, y.position);
  EXPECT_EQ(x.f_t, y.f_t);
}

TEST(TinyScene, ForcesBalanceAndMomentumFollowsTheWallForces) {
  Cli cli = tiny_cli("momentum");
  Config c = cli.config;
  Rng rng(c.seed);
  Scene s = generate_scene(c, rng);
  auto e = make_engine(std::move(s.p), s.box, s.walls, c.dt, c.skin, c.max_overlap_ratio, c.contact);
  e->walls.top_vz = -0.2;  // squeeze fast so that many contacts and wall contacts form
  e->setup_forces();
  auto momentum = [&] {
    Vec3 m = Vec3::Zero();
    for (std::size_t i = 0; i < e->p.n_mobile; ++i) m += e->p.mass[i] * e->p.v[i];
    return m;
  };
  auto mobile_force = [&] {
    Vec3 f = Vec3::Zero();
    for (std::size_t i = 0; i < e->p.n_mobile; ++i) f += e->p.f[i];
    return f;
  };
  const Vec3 m0 = momentum();
  Vec3 impulse = Vec3::Zero();
  Vec3 f_prev = mobile_force();
  std::int64_t wall_contacts = 0;
  for (int k = 0; k < 6000; ++k) {
    e->step(true, nullptr);
    wall_contacts += e->tally.n_wall_contacts;
    Vec3 total = Vec3::Zero();
    double scale = 0;
    for (std::size_t i = 0; i < e->p.size(); ++i) {
      total += e->p.f[i];
      scale += e->p.f[i].norm();
    }
    ASSERT_LE(total.norm(), 1e-12 * scale + 1e-300);  // Newton's third law with the walls
    const Vec3 f_now = mobile_force();
    impulse += 0.5 * e->dt * (f_prev + f_now);         // velocity Verlet's momentum update
    f_prev = f_now;
  }
  ASSERT_GT(wall_contacts, 0);
  // the mobile spheres' momentum changed by exactly the impulse of the forces (walls' included)
  EXPECT_LE((momentum() - m0 - impulse).norm(), 1e-10 * (impulse.norm() + 1e-12));
}

TEST(TinyScene, FrictionlessKeepsNoHistoryAndSnapshotsOffWritesNone) {
  run_simulation(tiny_cli("nofric", {"contact.model=frictionless", "protocol.strain_target=0.01",
                                     "output.snapshot_every=0"}));
  EXPECT_TRUE(final_state("nofric").hist_i.empty());
  {  // and holds no history array at all
    Particles p;
    Box box;
    Walls w;
    from_checkpoint(final_state("nofric"), p, box, w);
    ContactParams cp;
    cp.model = "frictionless";
    auto e = make_engine(std::move(p), box, w, 5e-5, 1e-3, 0.5, cp);
    e->setup_forces();
    EXPECT_GT(e->list.n_pairs(), 0u);
    EXPECT_TRUE(e->list.m_xi.empty());
  }
  formats::RecordReader r(scratch("nofric.h5").string());
  EXPECT_EQ(r.n_snapshots(), 0u);
  EXPECT_GT(r.n_samples(), 0u);
  run_simulation(tiny_cli("ch", {"contact.model=ch", "protocol.strain_target=0.01"}));
  EXPECT_FALSE(final_state("ch").hist_i.empty());
  // no time series and no snapshots: no record at all
  run_simulation(tiny_cli("silent", {"protocol.strain_target=0.01", "output.sample_every=0",
                                     "output.snapshot_every=0"}));
  EXPECT_FALSE(fs::exists(scratch("silent.h5")));
}

TEST(Config, BadInputIsRefusedWithOptionValueAndRange) {
  auto message = [](std::vector<std::string> extra) -> std::string {
    try {
      tiny_cli("bad", std::move(extra));
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_EQ(message({"scene.phi=1.2"}), "scene.phi must be in (0, 0.9) (got 1.2)");
  EXPECT_NE(message({"contact.k_n=-5"}).find("contact.k_n must be > 0 Pa (got -5)"), std::string::npos);
  EXPECT_NE(message({"scene.mass=0"}).find("scene.mass"), std::string::npos);
  EXPECT_NE(message({"scene.box_x=0.065"}).find("multiple of scene.d"), std::string::npos);
  EXPECT_NE(message({"contact.model=hooke"}).find("contact.model"), std::string::npos);
  EXPECT_NE(message({"scene.no_such_key=1"}).find("no_such_key"), std::string::npos);
  EXPECT_NE(message({"contact.model=sh", "contact.slipperiness=0", "contact.v_c=0"}).find("contact.v_c"),
            std::string::npos);
  // unknown key inside the INI file
  const fs::path ini = scratch("unknown.ini");
  std::ofstream(ini) << "[scene]\nphi = 0.6\nsizes = 3\n";
  std::vector<const char*> argv = {"shearsim", "--config", ini.c_str()};
  EXPECT_THROW(parse_command_line(3, argv.data()), std::invalid_argument);
  // dt past the stability limit is refused before anything runs
  Cli cli = tiny_cli("dt", {"integration.dt=0.01", "integration.dt_prepare=0.01"});
  try {
    run_simulation(cli);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("integration.dt"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(scratch("dt.h5")));
  // outputs that are the same file as another output or the input (issue 11, item 1): the
  // checkpoint would have replaced the record, the run would overwrite its own start packing
  auto paths_message = [](const std::string& output, const std::string& checkpoint, const std::string& start) {
    std::vector<std::string> args = {"shearsim", "--config", kTiny, "--output.file=" + output,
                                     "--output.checkpoint=" + checkpoint};
    if (!start.empty()) args.insert(args.end(), {"--start.file=" + start, "--start.format=checkpoint"});
    try {
      testrun::command_line(args);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  const std::string rec = scratch("paths.h5").string(), ck = scratch("paths.ckpt.h5").string();
  EXPECT_NE(paths_message(rec, rec, "").find("output.checkpoint must be another file than output.file (got '"),
            std::string::npos);
  EXPECT_NE(paths_message(rec, scratch("x/../paths.h5").string(), "").find("output.checkpoint must be another file"),
            std::string::npos);  // the same file spelled otherwise
  EXPECT_NE(paths_message(rec, ck, ck).find("output.checkpoint must be another file than start.file"), std::string::npos);
  EXPECT_NE(paths_message(ck, scratch("other.ckpt.h5").string(), ck).find("output.file must be another file than start.file"),
            std::string::npos);
  EXPECT_EQ(paths_message(rec, ck, ""), "");
  // in-range values that would overflow a count (issue 11, item 5), and --output beside
  // --output.file (item 6): refused naming the option
  EXPECT_NE(message({"integration.dt=1e-300"}).find("integration.dt must be large enough for the shear stage"),
            std::string::npos);
  EXPECT_NE(message({"integration.dt_prepare=1e-300"}).find("integration.dt_prepare must be large enough"),
            std::string::npos);
  EXPECT_EQ(message({"protocol.seed=-1"}), "protocol.seed must be >= 0 (got -1)");
  EXPECT_NE(message({"scene.n_small=9223372036854775807"}).find("scene.n_small must be in [0, 100000000]"),
            std::string::npos);
  EXPECT_NE(message({"output=" + scratch("other.h5").string()}).find("--output and --output.file name the same thing"),
            std::string::npos);
  // an unreadable start file
  Cli from_file = tiny_cli("nofile", {"start.file=/nonexistent/packing.data"});
  EXPECT_ANY_THROW(run_simulation(from_file));
}

TEST(TinyScene, DecorrelationCyclesOpenShearAndClose) {
  run_simulation(tiny_cli("decor", {"protocol.decorrelate_cycles=1", "protocol.decorrelate_strain=0.01",
                                    "protocol.decorrelate_dilation=0.05", "protocol.strain_target=0.005"}));
  formats::RecordReader r(scratch("decor.h5").string());
  const auto stage = r.sample_stage();
  const auto z = r.observable("top_wall_z"), strain = r.observable("strain");
  const double z0 = std::stod(r.parameter("derived", "z0").value);
  double z_max_decor = 0, strain_end_decor = 0;
  bool saw_shear = false;
  for (std::size_t k = 0; k < stage.size(); ++k) {
    if (stage[k] == kStageDecorrelate) {
      z_max_decor = std::max(z_max_decor, z.value[k]);
      strain_end_decor = strain.value[k];
      EXPECT_FALSE(saw_shear);  // stages come in order
    }
    if (stage[k] == kStageShear) {
      saw_shear = true;
      EXPECT_NEAR(z.value[k], z0, 1e-12 * z0);  // closed back to Z0 exactly
    }
  }
  EXPECT_TRUE(saw_shear);
  EXPECT_NEAR(z_max_decor, 1.05 * z0, 1e-9 * z0);
  EXPECT_NEAR(strain_end_decor, 0.01, 2e-3);
  EXPECT_NEAR(final_state("decor").strain, 0.015, 1e-3);
}

TEST(TinyScene, StartsFromALammpsDataFileOfItsOwnPacking) {
  run_simulation(tiny_cli("export", {"protocol.strain_target=0.002"}));
  const formats::CheckpointData ck = final_state("export");
  Particles p;
  Box box;
  Walls w;
  from_checkpoint(ck, p, box, w);
  StartConfig sc = to_start_config(p, box, w, 0.01);
  std::fill(sc.velocity.begin(), sc.velocity.end(), 0.0);
  const double z_top = w.top_z;
  const fs::path data = scratch("packing.data");
  write_lammps_data(data.string(), sc, UnitSystem::cgs, "tiny packing in cgs");
  const auto s = run_simulation(tiny_cli("from_file", {"start.file=" + data.string(), "start.units=cgs",
                                                       "protocol.strain_target=0.002"}));
  EXPECT_NEAR(s.config.z0, z_top, 1e-12);
  EXPECT_NEAR(s.config.phi, 0.671, 1e-9);  // the same packing, in another unit system
  EXPECT_NEAR(s.strain, 0.002, 1e-4);
  formats::RecordReader r(scratch("from_file.h5").string());
  for (double v : r.observable("n_C").value) EXPECT_GT(v, 2.0);
  // the same packing as extended XYZ (types 3 and 4 are the walls there too)
  const fs::path xyz = scratch("packing.xyz");
  write_extxyz(xyz.string(), sc, "tiny packing");
  const auto sx = run_simulation(tiny_cli("from_xyz", {"start.file=" + xyz.string(), "start.format=extxyz",
                                                       "protocol.strain_target=0.002"}));
  EXPECT_NEAR(sx.config.phi, 0.671, 1e-9);
  EXPECT_NEAR(sx.config.z0, z_top, 1e-12);
  // same contacts at the start (the cgs file cost one rounding, so not the same bits)
  formats::RecordReader rx(scratch("from_xyz.h5").string());
  EXPECT_EQ(rx.observable("n_C").value.front(), r.observable("n_C").value.front());
  EXPECT_NEAR(rx.observable("rho_EE").value.front(), r.observable("rho_EE").value.front(),
              1e-9 * r.observable("rho_EE").value.front());
}

TEST(TinyScene, TwoThreadsAreReproducibleAndSkinIndependent) {
  // a shorter preparation: threads on 290 spheres are all overhead, and CTest runs in parallel
  const std::vector<std::string> base = {"protocol.strain_target=0.005", "run.threads=2", "protocol.phi_init=0.35",
                                         "protocol.compress_speed=0.1"};
  auto with = [&](std::string extra) {
    auto v = base;
    v.push_back(std::move(extra));
    return v;
  };
  run_simulation(tiny_cli("t2_a", with("neighbour.skin=0.001")));
  run_simulation(tiny_cli("t2_b", with("neighbour.skin=0.001")));
  run_simulation(tiny_cli("t2_c", with("neighbour.skin=0.0025")));
  expect_same_state(final_state("t2_a"), final_state("t2_b"));
  expect_same_state(final_state("t2_a"), final_state("t2_c"));
}

// Issue 11, item 4: a resume that would change the physics (here the friction law and mu0,
// which the run would have used while /parameters kept the old ones) or that names a --config
// is refused, naming the key and both values; the safe keys may change, and the change is in
// the checkpoints written after it.
TEST(Resume, RefusesChangedPhysicsAndAConfigAcceptsTheSafeKeys) {
  RunHooks cut;
  cut.stop_after_segment = [](const RunState& rs) { return rs.segment == 1; };  // after the compression
  run_simulation(tiny_cli("rs", {"protocol.strain_target=0.002"}), cut);
  const std::string ck = scratch("rs.ckpt.h5").string();
  auto refusal = [&](std::vector<std::string> extra) -> std::string {
    std::vector<std::string> args = {"shearsim", "--resume", ck};
    for (auto& e : extra) args.push_back(e);
    try {
      run_simulation(testrun::command_line(args));
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "";
  };
  const auto before = fs::last_write_time(ck);
  const std::string m = refusal({"--contact.model=ch", "--contact.mu0=0.2"});
  EXPECT_NE(m.find("--resume: contact.model = ch differs from the checkpoint's contact.model = sh"), std::string::npos)
      << m;
  EXPECT_NE(refusal({"--contact.mu0=0.2"}).find("contact.mu0 = 0.2 differs from the checkpoint's contact.mu0 = 1"),
            std::string::npos);
  EXPECT_NE(refusal({"--integration.dt=1e-5"}).find("integration.dt"), std::string::npos);
  EXPECT_NE(refusal({"--output.file=/tmp/elsewhere.h5"}).find("output.file"), std::string::npos);
  EXPECT_NE(refusal({"--config", kTiny}).find("--resume takes no --config"), std::string::npos);
  EXPECT_EQ(fs::last_write_time(ck), before);  // nothing ran, nothing was rewritten
  // a value equal to the checkpoint's is no change
  EXPECT_EQ(refusal({"--contact.model=sh", "--protocol.strain_target=0.004", "--output.progress_seconds=0"}), "");
  const formats::CheckpointData after = formats::read_checkpoint(ck);
  EXPECT_NE(after.config_text.find("strain_target = 0.004"), std::string::npos);
  EXPECT_NEAR(after.strain, 0.004, 1e-5);  // the new target was run to
}

// start.format = checkpoint: one prepared packing starts runs of other physics (the sweep
// workflow's shared preparation). The new run has the checkpoint's walls, Z0 and phi, its
// spheres where the checkpoint had them (x, y folded into the box) with their velocities, and
// its own contact law; a file that is no checkpoint is refused as a file error.
TEST(TinyScene, StartsFromAPreparedCheckpointWithAnotherContactLaw) {
  run_simulation(tiny_cli("prep", {"contact.model=ch", "protocol.strain_target=0"}));
  const formats::CheckpointData ck = final_state("prep");
  ASSERT_EQ(ck.stage, 3);  // after the (zero-strain) shear segment: compressed and at rest
  const StartConfig sc = start_config_of_checkpoint(scratch("prep.ckpt.h5").string());
  ASSERT_EQ(sc.size(), ck.id.size());
  for (std::size_t k = 0; k < sc.size(); ++k) {
    EXPECT_EQ(sc.position[3 * k + 2], ck.position[3 * k + 2]);
    EXPECT_GE(sc.position[3 * k], 0.0);
    EXPECT_LT(sc.position[3 * k], ck.box_x);
    const double dx = ck.position[3 * k] - sc.position[3 * k];
    EXPECT_NEAR(dx / ck.box_x, std::round(dx / ck.box_x), 1e-12);  // the same place up to a period
    if (static_cast<std::int64_t>(k) < ck.n_mobile) {
      EXPECT_EQ(sc.velocity[3 * k], ck.velocity[3 * k]);
    }
  }
  const auto s = run_simulation(tiny_cli("from_ckpt", {"start.file=" + scratch("prep.ckpt.h5").string(),
                                                       "start.format=checkpoint", "contact.model=sh",
                                                       "contact.slipperiness=0.1", "protocol.strain_target=0.002"}));
  EXPECT_NEAR(s.config.z0, ck.top_z, 1e-15);
  EXPECT_NEAR(s.config.phi, 0.671, 1e-12);
  EXPECT_NEAR(s.strain, 0.002, 1e-4);
  EXPECT_GT(s.config.contact.v_c, 0);  // Vc from Sl and the file's Z0
  formats::RecordReader r(scratch("from_ckpt.h5").string());
  EXPECT_EQ(r.header().n_mobile, ck.n_mobile);
  for (double v : r.observable("n_C").value) EXPECT_GT(v, 4.0);  // a jammed packing from the first sample
  EXPECT_THROW(run_simulation(tiny_cli("not_ckpt", {"start.file=" + kTiny, "start.format=checkpoint"})),
               formats::FormatError);
}
