#include "simulator/protocol/scene.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>

#include "formats/checkpoint.h"
#include "simulator/start/start_file.h"
#include "simulator/core/text.h"

namespace sim {

namespace {

constexpr double kPi = std::numbers::pi;

void add_walls(Particles& p, const Config& c, double top_z) {
  const auto nx = static_cast<std::size_t>(std::llround(c.box_x / c.d));
  const auto ny = static_cast<std::size_t>(std::llround(c.box_y / c.d));
  p.n_bottom = p.n_top = nx * ny;
  for (int wall = 0; wall < 2; ++wall)
    for (std::size_t iy = 0; iy < ny; ++iy)
      for (std::size_t ix = 0; ix < nx; ++ix) {
        const Vec3 ref((static_cast<double>(ix) + 0.5) * c.d, (static_cast<double>(iy) + 0.5) * c.d,
                       wall == 0 ? 0.0 : top_z);
        p.id.push_back(static_cast<std::int64_t>(p.id.size()) + 1);
        p.type.push_back(wall == 0 ? kTypeBottomWall : kTypeTopWall);
        p.radius.push_back(0.5 * c.d);
        p.mass.push_back(0.0);
        p.x.push_back(ref);
      }
}

// The mobile spheres, small ones first, without positions.
void add_mobile_spheres(Particles& p, const Config& c) {
  const std::size_t n = static_cast<std::size_t>(c.n_small + c.n_large);
  p.n_mobile = n;
  p.x.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const bool small = i < static_cast<std::size_t>(c.n_small);
    p.id.push_back(static_cast<std::int64_t>(i) + 1);
    p.type.push_back(small ? kTypeSmall : kTypeLarge);
    p.radius.push_back(0.5 * (small ? kDiameterSmall : kDiameterLarge) * c.d);
    p.mass.push_back(c.mass);
  }
}

// The spheres placed so far, binned in cells of one large diameter (periodic in x and y): a new sphere
// needs to look at the 27 cells around its own.
struct PlacementGrid {
  double box_x, box_y, z_top;
  int gx, gy, gz;
  std::vector<std::vector<std::size_t>> cells;

  PlacementGrid(const Config& c, double z_init)
      : box_x(c.box_x), box_y(c.box_y), z_top(z_init),
        gx(std::max(1, static_cast<int>(c.box_x / (kDiameterLarge * c.d)))),
        gy(std::max(1, static_cast<int>(c.box_y / (kDiameterLarge * c.d)))),
        gz(std::max(1, static_cast<int>(z_init / (kDiameterLarge * c.d)))),
        cells(static_cast<std::size_t>(gx) * gy * gz) {}

  std::size_t cell_of(const Vec3& x, int& cx, int& cy, int& cz) const {
    cx = std::min(gx - 1, static_cast<int>(x.x() / (box_x / gx)));
    cy = std::min(gy - 1, static_cast<int>(x.y() / (box_y / gy)));
    cz = std::clamp(static_cast<int>(x.z() / (z_top / gz)), 0, gz - 1);
    return (static_cast<std::size_t>(cz) * gy + cy) * gx + cx;
  }
  // True when a sphere of radius r at x overlaps none placed (touching counts as overlap).
  bool free(const Vec3& x, double r, const Particles& p) const {
    int cx, cy, cz;
    cell_of(x, cx, cy, cz);
    for (int dz = -1; dz <= 1; ++dz) {
      const int zz = cz + dz;
      if (zz < 0 || zz >= gz) continue;
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const int xx = (cx + dx + gx) % gx, yy = (cy + dy + gy) % gy;
          for (std::size_t j : cells[(static_cast<std::size_t>(zz) * gy + yy) * gx + xx]) {
            Vec3 dd = x - p.x[j];
            dd.x() -= box_x * std::round(dd.x() / box_x);
            dd.y() -= box_y * std::round(dd.y() / box_y);
            const double rr = r + p.radius[j];
            if (dd.squaredNorm() <= rr * rr) return false;
          }
        }
    }
    return true;
  }
  void add(const Vec3& x, std::size_t i) {
    int cx, cy, cz;
    cells[cell_of(x, cx, cy, cz)].push_back(i);
  }
};

// Random sequential addition between the walls at z_init, large spheres first.
void place_randomly(Particles& p, const Config& c, double z_init, Rng& rng) {
  const std::size_t n = p.n_mobile;
  PlacementGrid grid(c, z_init);
  const int max_tries = 100000;
  for (std::size_t step = 0; step < n; ++step) {
    const std::size_t i = n - 1 - step;  // large spheres sit at the end
    const double r = p.radius[i];
    const double z_lo = 0.5 * c.d + r, z_hi = z_init - 0.5 * c.d - r;
    bool placed = false;
    for (int attempt = 0; attempt < max_tries && !placed; ++attempt) {
      const Vec3 x(rng.uniform() * c.box_x, rng.uniform() * c.box_y, z_lo + rng.uniform() * (z_hi - z_lo));
      if (grid.free(x, r, p)) {
        p.x[i] = x;
        grid.add(x, i);
        placed = true;
      }
    }
    if (!placed)
      throw std::invalid_argument("protocol.phi_init = " + std::to_string(c.phi_init) +
                                  " is too dense for random placement (sphere " + std::to_string(step + 1) + " of " +
                                  std::to_string(n) + " found no free spot); use a smaller value");
  }
}

// Numbers the mobile spheres along z (ids follow): neighbours then have nearby indices, which
// keeps each thread's spheres and pairs in its own core's cache (simulator/kernel/fast_forces.h).
void order_along_z(Particles& p) {
  const std::size_t n = p.n_mobile;
  std::vector<std::size_t> order(n);
  for (std::size_t i = 0; i < n; ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return p.x[a].z() < p.x[b].z(); });
  const Particles q = p;
  for (std::size_t k = 0; k < n; ++k) {
    p.x[k] = q.x[order[k]];
    p.type[k] = q.type[order[k]];
    p.radius[k] = q.radius[order[k]];
    p.mass[k] = q.mass[order[k]];
  }
}

}  // namespace

Scene generate_scene(const Config& c, Rng& rng) {
  Scene s;
  s.box = {c.box_x, c.box_y};
  const double z_init = c.z0 * c.phi_mobile / c.phi_init;
  add_mobile_spheres(s.p, c);
  place_randomly(s.p, c, z_init, rng);
  order_along_z(s.p);
  add_walls(s.p, c, z_init);
  finish_particles(s.p);
  s.walls.top_z = z_init;
  return s;
}

StartConfig to_start_config(const Particles& p, const Box& box, const Walls& w, double d, double wall_density) {
  StartConfig sc;
  for (std::size_t k = 0; k < p.size(); ++k) {
    sc.id.push_back(p.id[k]);
    sc.type.push_back(p.type[k]);
    sc.diameter.push_back(2 * p.radius[k]);
    const double vol = 4.0 / 3.0 * kPi * p.radius[k] * p.radius[k] * p.radius[k];
    sc.density.push_back(k < p.n_mobile ? p.mass[k] / vol : wall_density);
    const Vec3 v = k < p.n_mobile ? p.v[k] : Vec3(p.is_top(k) ? w.top_vx : w.bottom_vx, 0, p.is_top(k) ? w.top_vz : 0);
    const Vec3 om = k < p.n_mobile ? p.w[k] : Vec3::Zero();
    const Vec3 x(p.x[k].x() - box.lx * std::floor(p.x[k].x() / box.lx),
                 p.x[k].y() - box.ly * std::floor(p.x[k].y() / box.ly), p.x[k].z());
    for (int a = 0; a < 3; ++a) {
      sc.position.push_back(x[a]);
      sc.velocity.push_back(v[a]);
      sc.omega.push_back(om[a]);
    }
  }
  sc.lo[0] = sc.lo[1] = 0;
  sc.hi[0] = box.lx;
  sc.hi[1] = box.ly;
  sc.lo[2] = -d;
  sc.hi[2] = w.top_z + d;
  return sc;
}

StartConfig start_config_of_checkpoint(const std::string& path) {
  const formats::CheckpointData ck = formats::read_checkpoint(path);
  StartConfig sc;
  const std::size_t n = ck.id.size();
  sc.id = ck.id;
  sc.type = ck.type;
  for (std::size_t k = 0; k < n; ++k) {
    const double r = ck.radius[k];
    sc.diameter.push_back(2 * r);
    const double vol = 4.0 / 3.0 * kPi * r * r * r;
    const bool mobile = static_cast<std::int64_t>(k) < ck.n_mobile;
    sc.density.push_back(mobile ? ck.mass[k] / vol : 1000.0);  // wall spheres: any density (they are kinematic)
    for (int a = 0; a < 3; ++a) {
      double x = ck.position[3 * k + a];
      if (a < 2) {
        const double l = a == 0 ? ck.box_x : ck.box_y;
        x -= l * std::floor(x / l);
      }
      sc.position.push_back(x);
      sc.velocity.push_back(mobile ? ck.velocity[3 * k + a] : 0.0);
      sc.omega.push_back(mobile ? ck.spin[3 * k + a] : 0.0);
    }
  }
  sc.hi[0] = ck.box_x;
  sc.hi[1] = ck.box_y;
  sc.lo[2] = -1;
  sc.hi[2] = ck.top_z + 1;
  return sc;
}

Scene scene_from_file(Config& c) {
  const StartConfig f = c.start_format == "lammps" ? read_lammps_data(c.start_file, parse_unit_system(c.start_units, "start.units"))
                        : c.start_format == "checkpoint" ? start_config_of_checkpoint(c.start_file)
                                                         : read_extxyz(c.start_file);
  Scene s;
  s.box = {f.hi[0] - f.lo[0], f.hi[1] - f.lo[1]};
  c.box_x = s.box.lx;
  c.box_y = s.box.ly;
  std::vector<std::size_t> mobile, bottom, top;
  for (std::size_t k = 0; k < f.size(); ++k) {
    if (f.type[k] == c.bottom_type)
      bottom.push_back(k);
    else if (f.type[k] == c.top_type)
      top.push_back(k);
    else
      mobile.push_back(k);
  }
  const std::string what = "start.file '" + c.start_file + "'";
  if (bottom.empty() || top.empty())
    throw StartFileError(what + " has no spheres of start.bottom_type = " + std::to_string(c.bottom_type) +
                                " or start.top_type = " + std::to_string(c.top_type) + " (both walls are needed)");
  if (mobile.empty()) throw StartFileError(what + " has no mobile spheres");
  const double z_bottom = f.position[3 * bottom[0] + 2], z_top = f.position[3 * top[0] + 2];
  for (auto k : bottom)
    if (std::abs(f.position[3 * k + 2] - z_bottom) > 1e-9 * c.d)
      throw StartFileError(what + ": bottom-wall spheres are not in one plane (z = " +
                                  std::to_string(f.position[3 * k + 2]) + " vs " + std::to_string(z_bottom) + ")");
  for (auto k : top)
    if (std::abs(f.position[3 * k + 2] - z_top) > 1e-9 * c.d)
      throw StartFileError(what + ": top-wall spheres are not in one plane");
  if (!(z_top > z_bottom)) throw StartFileError(what + ": top wall must lie above the bottom wall");
  for (auto k : mobile) {
    const double z = f.position[3 * k + 2];
    if (!(z > z_bottom && z < z_top))
      throw StartFileError(what + ": mobile sphere id " + std::to_string(f.id[k]) + " lies outside the walls (z = " +
                           num(z) + " m; the walls' centre planes are at z = " + num(z_bottom) + " and " + num(z_top) +
                           " m)");
  }
  double d_max = 0;
  for (auto k : mobile) d_max = std::max(d_max, f.diameter[k]);
  Particles& p = s.p;
  p.n_mobile = mobile.size();
  double volume = 0;
  auto push = [&](std::size_t k, std::int32_t type, double mass) {
    p.id.push_back(f.id[k]);
    p.type.push_back(type);
    p.radius.push_back(0.5 * f.diameter[k]);
    p.mass.push_back(mass);
    p.x.emplace_back(f.position[3 * k], f.position[3 * k + 1], f.position[3 * k + 2] - z_bottom);
    p.v.emplace_back(f.velocity[3 * k], f.velocity[3 * k + 1], f.velocity[3 * k + 2]);
    p.w.emplace_back(f.omega[3 * k], f.omega[3 * k + 1], f.omega[3 * k + 2]);
  };
  for (auto k : mobile) {
    const double r = 0.5 * f.diameter[k];
    const double vol = 4.0 / 3.0 * kPi * r * r * r;
    if (!(f.density[k] > 0))
      throw StartFileError(what + ": sphere id " + std::to_string(f.id[k]) + " has density <= 0");
    volume += vol;
    push(k, f.diameter[k] < d_max ? kTypeSmall : kTypeLarge, f.density[k] * vol);
  }
  p.n_bottom = bottom.size();
  p.n_top = top.size();
  for (auto k : bottom) push(k, kTypeBottomWall, 0.0);
  for (auto k : top) push(k, kTypeTopWall, 0.0);
  for (std::size_t k = p.n_mobile; k < p.size(); ++k) {
    p.v[k].setZero();
    p.w[k].setZero();
  }
  finish_particles(p);
  s.walls.top_z = z_top - z_bottom;
  c.z0 = s.walls.top_z;
  double wall_inside = 0;  // half of every wall sphere lies between the centre planes
  for (std::size_t k = p.n_mobile; k < p.size(); ++k) wall_inside += 2.0 / 3.0 * kPi * std::pow(p.radius[k], 3);
  c.phi_mobile = volume / (c.box_x * c.box_y * c.z0);
  c.phi_paper = (volume + wall_inside) / (c.box_x * c.box_y * c.z0);
  c.phi = c.phi_convention == "paper" ? c.phi_paper : c.phi_mobile;
  c.shear_rate = c.wall_speed / c.z0;
  derive_v_c(c);
  return s;
}

}  // namespace sim
