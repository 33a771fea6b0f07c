// The same sheared packing stepped by our engine and by LAMMPS's gran/hertz/history (the code
// the paper modified): trajectories must agree to rounding over a short run. Covers Hertz
// forces, the Cundall-Strack history and cap, torques, moving walls and the integrator.
// The first test has damping off (tau = 0): with frozen walls and one global gamman LAMMPS
// cannot give wall contacts SPEC's damping (see bench/lammps/in.paper_bench; the damped
// collision test in test_engine.cpp covers the damping law itself). The second turns damping
// on and makes LAMMPS's damping equal ours on every contact by giving the wall spheres the
// mobile mass and moving them without fix freeze (bench/lammps/in.parity_damped).
// Skipped when the Debian lammps package (binary lmp) is not installed.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <numbers>
#include <sstream>
#include <vector>

#include "formats/checkpoint.h"
#include "simulator/app/run.h"
#include "simulator/protocol/scene.h"
#include "simulator/record/recorder.h"
#include "simulator/start/start_file.h"

using namespace sim;
namespace fs = std::filesystem;

namespace {

// The tiny scene with the Coulomb law and normal damping tau (s), compressed and sheared to
// strain 0.005, as its checkpoint in a fresh folder of its own, <tmp>/<name>_<pid> (the tests
// of this binary run in parallel as separate processes under CTest).
struct Prepared {
  fs::path dir;
  Cli cli;
  formats::CheckpointData ck;
};
Prepared sheared_tiny_packing(const std::string& name, const std::string& tau) {
  const fs::path dir = fs::temp_directory_path() / (name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string ini = std::string(SOURCE_DIR) + "/simulator/scenes/tiny.ini";
  const std::string ck_path = (dir / "state.ckpt.h5").string();
  std::vector<std::string> args = {"shearsim", "--config", ini, "--contact.model=ch", "--contact.tau=" + tau,
                                   "--protocol.strain_target=0.005", "--output.sample_every=0",
                                   "--output.snapshot_every=0", "--output.checkpoint=" + ck_path,
                                   "--output.file=" + (dir / "unused.h5").string()};
  std::vector<const char*> av;
  for (auto& a : args) av.push_back(a.c_str());
  Prepared p{dir, parse_command_line(static_cast<int>(av.size()), av.data()), {}};
  run_simulation(p.cli);
  p.ck = formats::read_checkpoint(ck_path);
  return p;
}

std::string find_lmp() {
  for (const char* name : {"lmp", "lmp_serial"})
    if (std::system((std::string("command -v ") + name + " >/dev/null 2>&1").c_str()) == 0) return name;
  return "";
}

// Our engine on the state handed to LAMMPS (Coulomb law; fresh list and zero histories, forces
// at the start as LAMMPS's setup), stepped n_steps, the last step tallied.
std::unique_ptr<Engine> our_run(Particles p, const Box& box, const Walls& w, const Config& c, int n_steps) {
  ContactParams cp = c.contact;
  cp.model = "ch";
  auto e = make_engine(std::move(p), box, w, c.dt, c.skin, c.max_overlap_ratio, cp);
  e->setup_forces();
  for (int s = 0; s < n_steps; ++s) e->step(s == n_steps - 1, nullptr);
  return e;
}

// Our mobile spheres against LAMMPS's final state, matched by id (positions across the
// periodic box): the largest differences and the scales they are measured against.
struct Differences {
  double x = 0, v = 0, w = 0;  // largest |dx| (m), |dv| (m/s), |dw| (rad/s)
  double v_scale = 0, w_scale = 0, moved = 0;  // largest speed, spin and distance from x_start
  std::size_t n_mobile = 0;  // mobile spheres in LAMMPS's state
};
Differences mobile_differences(const StartConfig& out, const Engine& e, const Box& box,
                               const std::vector<Vec3>& x_start) {
  Differences d;
  for (std::size_t k = 0; k < out.size(); ++k) {
    const std::size_t i = static_cast<std::size_t>(out.id[k] - 1);
    if (i >= e.p.n_mobile) continue;
    ++d.n_mobile;
    Vec3 dx(out.position[3 * k], out.position[3 * k + 1], out.position[3 * k + 2]);
    dx -= e.p.x[i];
    dx.x() -= box.lx * std::round(dx.x() / box.lx);
    dx.y() -= box.ly * std::round(dx.y() / box.ly);
    d.x = std::max(d.x, dx.norm());
    d.moved = std::max(d.moved, (e.p.x[i] - x_start[i]).norm());
    const Vec3 v(out.velocity[3 * k], out.velocity[3 * k + 1], out.velocity[3 * k + 2]);
    const Vec3 om(out.omega[3 * k], out.omega[3 * k + 1], out.omega[3 * k + 2]);
    d.v = std::max(d.v, (v - e.p.v[i]).norm());
    d.w = std::max(d.w, (om - e.p.w[i]).norm());
    d.v_scale = std::max(d.v_scale, e.p.v[i].norm());
    d.w_scale = std::max(d.w_scale, e.p.w[i].norm());
  }
  return d;
}

// Per-atom forces "id fx fy fz" from a LAMMPS custom dump (one frame), by atom id.
std::map<std::int64_t, Vec3> read_force_dump(const std::string& path) {
  std::ifstream in(path);
  std::map<std::int64_t, Vec3> f;
  std::string line;
  bool atoms = false;
  while (std::getline(in, line)) {
    if (line.rfind("ITEM:", 0) == 0) {
      atoms = line.rfind("ITEM: ATOMS id fx fy fz", 0) == 0;
      continue;
    }
    if (!atoms) continue;
    std::istringstream ls(line);
    std::int64_t id;
    double fx, fy, fz;
    if (ls >> id >> fx >> fy >> fz) f[id] = Vec3(fx, fy, fz);
  }
  return f;
}

}  // namespace

TEST(LammpsParity, ShearedPackingStepsLikeGranHertzHistory) {
  const std::string lmp = find_lmp();
  if (lmp.empty()) GTEST_SKIP() << "LAMMPS (Debian package lammps) not installed";
  // A compressed, briefly sheared tiny packing with the Coulomb law.
  const Prepared prep = sheared_tiny_packing("shearsim_lammps", "0");
  const fs::path& dir = prep.dir;
  const formats::CheckpointData& ck = prep.ck;
  const Config& c = prep.cli.config;

  Particles p;
  Box box;
  Walls w;
  from_checkpoint(ck, p, box, w);
  // Hand the state to LAMMPS, histories zero on both sides; walls move at -U/2 and +U/2.
  set_shearing(w, c.wall_speed);
  const StartConfig wrapped = to_start_config(p, box, w, c.d);
  std::vector<Vec3> x_start = p.x;
  write_lammps_data((dir / "start.data").string(), wrapped, UnitSystem::si, "parity test");
  const int n_steps = 200;
  {
    std::ofstream in(dir / "in.parity");
    in.precision(17);
    in << "units si\natom_style sphere\nboundary p p f\ncomm_modify vel yes\n"
       << "read_data start.data\n"
       << "group mobile type 1 2\ngroup bottom type 3\ngroup top type 4\ngroup walls type 3 4\n"
       << "pair_style gran/hertz/history " << c.contact.k_n << " " << c.contact.k_t << " 0.0 0.0 "
       << c.contact.mu0 << " 0\npair_coeff * *\n"
       << "neighbor 0.001 bin\nneigh_modify delay 0 every 1 check yes exclude type 3 3 exclude type 4 4 "
          "exclude type 3 4\n"
       << "fix fr walls freeze\n"
       << "fix mb bottom move linear " << -0.5 * c.wall_speed << " 0 0\n"
       << "fix mt top move linear " << 0.5 * c.wall_speed << " 0 0\n"
       << "fix nve mobile nve/sphere\n"
       << "timestep " << c.dt << "\nthermo 0\nrun " << n_steps << "\nwrite_data end.data\n";
  }
  const std::string cmd = "cd " + dir.string() + " && " + lmp + " -in in.parity -log none -screen none";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  const StartConfig out = read_lammps_data((dir / "end.data").string(), UnitSystem::si);

  // Our engine from the same state.
  const auto e = our_run(std::move(p), box, w, c, n_steps);
  ASSERT_GT(e->tally.n_sliding, 0) << "the comparison should include sliding contacts";

  const Differences d = mobile_differences(out, *e, box, x_start);
  RecordProperty("max_position_difference_m", std::to_string(d.x));
  EXPECT_LT(d.x, 1e-12 * c.d) << "spheres moved up to " << d.moved << " m";
  EXPECT_LT(d.v, 1e-9 * d.v_scale) << "largest speed " << d.v_scale;
  EXPECT_LT(d.w, 1e-9 * d.w_scale) << "largest spin " << d.w_scale;
  std::printf("LAMMPS parity over %d steps: |dx| <= %.3e m, |dv| <= %.3e m/s (max v %.3e), |dw| <= %.3e rad/s (max %.3e)\n",
              n_steps, d.x, d.v, d.v_scale, d.w, d.w_scale);
  if (!HasFailure()) fs::remove_all(dir);
}

namespace {

// Wall loads: the force on each wall sphere, and each wall's total, ours against LAMMPS's.
struct WallLoads {
  double worst_f = 0, f_scale = 0, damp_on_walls = 0, worst_total = 0, total_scale = 0;
};
WallLoads wall_loads(const Engine& e, const std::map<std::int64_t, Vec3>& f_lmp) {
  WallLoads r;
  Vec3 total_ours[2] = {Vec3::Zero(), Vec3::Zero()}, total_lmp[2] = {Vec3::Zero(), Vec3::Zero()};
  for (std::size_t k = e.p.n_mobile; k < e.p.size(); ++k) {
    const auto it = f_lmp.find(e.p.id[k]);
    EXPECT_NE(it, f_lmp.end()) << "wall sphere id " << e.p.id[k] << " missing from the dump";
    if (it == f_lmp.end()) continue;
    r.worst_f = std::max(r.worst_f, (it->second - e.p.f[k]).norm());
    r.f_scale = std::max(r.f_scale, e.p.f[k].norm());
    r.damp_on_walls = std::max(r.damp_on_walls, e.p.f_damp[k].norm());
    const int side = e.p.is_top(k) ? 1 : 0;
    total_ours[side] += e.p.f[k];
    total_lmp[side] += it->second;
  }
  for (int side = 0; side < 2; ++side) {
    r.worst_total = std::max(r.worst_total, (total_lmp[side] - total_ours[side]).norm());
    r.total_scale = std::max(r.total_scale, total_ours[side].norm());
  }
  return r;
}

}  // namespace

// Damping on, walls moving: a briefly sheared tiny packing (CH law, tau = 1e-3 s, the paper's
// value) handed to LAMMPS with bench/lammps/in.parity_damped, which weighs the wall spheres
// like the mobile ones and moves them without fix freeze, so that meff = m/2 on every contact
// and gamman = 2 K_N tau / m reproduces our damping on wall contacts too (with frozen walls
// those get twice our damping; see the script's header). Compares the mobile spheres' state
// and the force on every wall sphere after the run.
TEST(LammpsParity, DampedShearWithMassiveMovingWallsStepsLikeGranHertzHistory) {
  const std::string lmp = find_lmp();
  if (lmp.empty()) GTEST_SKIP() << "LAMMPS (Debian package lammps) not installed";
  const Prepared prep = sheared_tiny_packing("shearsim_lammps_damped", "1e-3");
  const fs::path& dir = prep.dir;
  const formats::CheckpointData& ck = prep.ck;
  const Config& c = prep.cli.config;
  ASSERT_GT(c.contact.tau, 0.0);
  ASSERT_FALSE(c.contact.limit_damping) << "in.parity_damped runs LAMMPS without limit_damping";

  Particles p;
  Box box;
  Walls w;
  from_checkpoint(ck, p, box, w);
  // The mapping needs one mass m for every mobile sphere (the scene gives each c.mass) and
  // the wall spheres weighted alike in LAMMPS (density of a sphere of the wall diameter).
  const double m = p.mass[0];
  for (std::size_t i = 0; i < p.n_mobile; ++i) ASSERT_EQ(p.mass[i], m) << "sphere " << i;
  const double d_wall = 2 * p.radius[p.n_mobile];
  for (std::size_t k = p.n_mobile; k < p.size(); ++k) ASSERT_EQ(2 * p.radius[k], d_wall) << "wall sphere " << k;
  const double wall_density = m / (std::numbers::pi / 6 * d_wall * d_wall * d_wall);
  set_shearing(w, c.wall_speed);
  const StartConfig wrapped = to_start_config(p, box, w, c.d, wall_density);
  std::vector<Vec3> x_start = p.x;
  write_lammps_data((dir / "start.data").string(), wrapped, UnitSystem::si, "damped parity test");
  const int n_steps = 200;
  {
    std::ostringstream cmd;
    cmd.precision(17);
    cmd << "cd '" << dir.string() << "' && " << lmp << " -in '" << SOURCE_DIR << "/bench/lammps/in.parity_damped'"
        << " -log none -screen none -var datafile start.data -var enddata end.data -var forcedump walls.dump"
        << " -var nsteps " << n_steps << " -var dt " << c.dt << " -var KN " << c.contact.k_n << " -var KT "
        << c.contact.k_t << " -var mu0 " << c.contact.mu0 << " -var tau " << c.contact.tau << " -var m " << m
        << " -var U " << c.wall_speed << " -var skin " << c.skin;
    ASSERT_EQ(std::system(cmd.str().c_str()), 0) << cmd.str();
  }
  const StartConfig out = read_lammps_data((dir / "end.data").string(), UnitSystem::si);
  const std::map<std::int64_t, Vec3> f_lmp = read_force_dump((dir / "walls.dump").string());
  ASSERT_EQ(f_lmp.size(), p.size() - p.n_mobile) << "one force line per wall sphere";

  const auto e = our_run(std::move(p), box, w, c, n_steps);
  ASSERT_GT(e->tally.n_sliding, 0) << "the comparison should include sliding contacts";
  ASSERT_GT(e->tally.n_wall_contacts, 0);

  // Nothing integrates the wall spheres: no spin.
  for (std::size_t k = 0; k < out.size(); ++k) {
    if (static_cast<std::size_t>(out.id[k] - 1) >= e->p.n_mobile) {
      EXPECT_EQ(Vec3(out.omega[3 * k], out.omega[3 * k + 1], out.omega[3 * k + 2]), Vec3::Zero()) << "id " << out.id[k];
    }
  }
  const Differences d = mobile_differences(out, *e, box, x_start);
  ASSERT_EQ(d.n_mobile, e->p.n_mobile);

  const WallLoads wl = wall_loads(*e, f_lmp);
  const double worst_f = wl.worst_f, f_scale = wl.f_scale, damp_on_walls = wl.damp_on_walls;
  const double worst_total = wl.worst_total, total_scale = wl.total_scale;

  // Tolerances: those of the undamped test, for agreement to rounding rather than bit
  // identity (the two codes order their sums differently). Measured here over 200 steps:
  // about 1e-16 m in position (1e-14 d), 3e-13 relative in velocity and spin, 2e-14 relative
  // in the wall forces; the limits leave a factor of about 100 on positions and 1000 or more
  // on the rest, for a force kernel that rounds differently. Forces get the velocities'
  // relative bound (a relative force error e gives a velocity error of about e v_max). A
  // wrong damping is far outside them: the last check makes sure that the damping force on
  // the wall spheres exceeds the force tolerance a thousandfold, so that giving wall contacts
  // twice the damping (the frozen-wall mapping of in.paper_bench) cannot pass.
  EXPECT_LT(d.x, 1e-12 * c.d) << "spheres moved up to " << d.moved << " m";
  EXPECT_LT(d.v, 1e-9 * d.v_scale) << "largest speed " << d.v_scale;
  EXPECT_LT(d.w, 1e-9 * d.w_scale) << "largest spin " << d.w_scale;
  EXPECT_LT(worst_f, 1e-9 * f_scale) << "largest force on a wall sphere " << f_scale << " N";
  EXPECT_LT(worst_total, 1e-9 * total_scale) << "largest wall load " << total_scale << " N";
  EXPECT_GT(damp_on_walls, 1e3 * 1e-9 * f_scale) << "damping on wall contacts too weak for the test to see it";
  RecordProperty("max_position_difference_m", std::to_string(d.x));
  std::printf("Damped LAMMPS parity over %d steps: |dx| <= %.3e m, |dv| <= %.3e m/s (max v %.3e), "
              "|dw| <= %.3e rad/s (max %.3e), wall sphere |df| <= %.3e N (max f %.3e, max damping %.3e), "
              "wall load |dF| <= %.3e N (max %.3e)\n",
              n_steps, d.x, d.v, d.v_scale, d.w, d.w_scale, worst_f, f_scale, damp_on_walls, worst_total, total_scale);
  if (!HasFailure()) fs::remove_all(dir);
}
