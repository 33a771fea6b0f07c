// The same sheared packing stepped by our engine and by LAMMPS's gran/hertz/history (the code
// the paper modified): trajectories must agree to rounding over a short run. Covers Hertz
// forces, the Cundall-Strack history and cap, torques, moving walls and the integrator.
// Damping is off here (tau = 0): with one global gamman LAMMPS cannot give wall contacts
// SPEC's damping (see bench/lammps/in.paper_bench); the damped collision test covers it.
// Skipped when the Debian lammps package (binary lmp) is not installed.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "formats/checkpoint.h"
#include "simulator/app/run.h"
#include "simulator/protocol/scene.h"
#include "simulator/record/recorder.h"
#include "simulator/start_file.h"

using namespace sim;
namespace fs = std::filesystem;

namespace {

std::string find_lmp() {
  for (const char* name : {"lmp", "lmp_serial"})
    if (std::system((std::string("command -v ") + name + " >/dev/null 2>&1").c_str()) == 0) return name;
  return "";
}

}  // namespace

TEST(LammpsParity, ShearedPackingStepsLikeGranHertzHistory) {
  const std::string lmp = find_lmp();
  if (lmp.empty()) GTEST_SKIP() << "LAMMPS (Debian package lammps) not installed";
  const fs::path dir = fs::temp_directory_path() / ("shearsim_lammps_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  // A compressed, briefly sheared tiny packing with the Coulomb law.
  const std::string ini = std::string(SOURCE_DIR) + "/simulator/scenes/tiny.ini";
  const std::string ck_path = (dir / "state.ckpt.h5").string();
  std::vector<std::string> args = {"shearsim", "--config", ini, "--contact.model=ch", "--contact.tau=0",
                                   "--protocol.strain_target=0.005", "--output.sample_every=0",
                                   "--output.snapshot_every=0", "--output.checkpoint=" + ck_path,
                                   "--output.file=" + (dir / "unused.h5").string()};
  std::vector<const char*> av;
  for (auto& a : args) av.push_back(a.c_str());
  const Cli cli = parse_command_line(static_cast<int>(av.size()), av.data());
  run_simulation(cli);
  const formats::CheckpointData ck = formats::read_checkpoint(ck_path);
  const Config& c = cli.config;

  Particles p;
  Box box;
  Walls w;
  from_checkpoint(ck, p, box, w);
  // Hand the state to LAMMPS, histories zero on both sides; walls move at -U/2 and +U/2.
  w.bottom_vx = -0.5 * c.wall_speed;
  w.top_vx = 0.5 * c.wall_speed;
  w.top_vz = 0;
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
  ContactParams cp = c.contact;
  cp.model = "ch";
  auto e = make_engine(std::move(p), box, w, c.dt, c.skin, c.max_overlap_ratio, cp);
  e->setup_forces();  // fresh list, zero histories, forces at the start as LAMMPS's setup
  for (int s = 0; s < n_steps; ++s) e->step(s == n_steps - 1, nullptr);
  ASSERT_GT(e->tally.n_sliding, 0) << "the comparison should include sliding contacts";

  double worst_x = 0, worst_v = 0, worst_w = 0, v_scale = 0, w_scale = 0, moved = 0;
  for (std::size_t k = 0; k < out.size(); ++k) {
    const std::size_t i = static_cast<std::size_t>(out.id[k] - 1);
    if (i >= e->p.n_mobile) continue;
    Vec3 dx(out.position[3 * k], out.position[3 * k + 1], out.position[3 * k + 2]);
    dx -= e->p.x[i];
    dx.x() -= box.lx * std::round(dx.x() / box.lx);
    dx.y() -= box.ly * std::round(dx.y() / box.ly);
    worst_x = std::max(worst_x, dx.norm());
    moved = std::max(moved, (e->p.x[i] - x_start[i]).norm());
    const Vec3 v(out.velocity[3 * k], out.velocity[3 * k + 1], out.velocity[3 * k + 2]);
    const Vec3 om(out.omega[3 * k], out.omega[3 * k + 1], out.omega[3 * k + 2]);
    worst_v = std::max(worst_v, (v - e->p.v[i]).norm());
    worst_w = std::max(worst_w, (om - e->p.w[i]).norm());
    v_scale = std::max(v_scale, e->p.v[i].norm());
    w_scale = std::max(w_scale, e->p.w[i].norm());
  }
  RecordProperty("max_position_difference_m", std::to_string(worst_x));
  EXPECT_LT(worst_x, 1e-12 * c.d) << "spheres moved up to " << moved << " m";
  EXPECT_LT(worst_v, 1e-9 * v_scale) << "largest speed " << v_scale;
  EXPECT_LT(worst_w, 1e-9 * w_scale) << "largest spin " << w_scale;
  std::printf("LAMMPS parity over %d steps: |dx| <= %.3e m, |dv| <= %.3e m/s (max v %.3e), |dw| <= %.3e rad/s (max %.3e)\n",
              n_steps, worst_x, worst_v, v_scale, worst_w, w_scale);
}
