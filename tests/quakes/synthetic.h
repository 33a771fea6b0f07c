// tests/quakes/synthetic.h -- synthetic series with known answers, and records made of them.
//
// A noisy sawtooth: n_C drifts steadily between planted jumps (up: Type-I, down: Type-II),
// rho_EE rises steadily and falls back to its base level at each jump, so the planted energy
// drop is known too. Pure noise: Gaussian (optionally quantised to steps of 1/n_mobile, as
// n_C is, or AR(1)-correlated). Everything is seeded.
#pragma once

#include <cmath>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "formats/record.h"
#include "formats/schema.h"

namespace synth {

struct Series {
  std::vector<double> time, strain, n_C, rho_EE, shear_stress;
  // planted jumps: n_C changes between samples at[k]-1 and at[k]
  std::vector<std::size_t> at;
  std::vector<double> jump;         // n_C jump (signed)
  std::vector<double> energy_drop;  // rho_EE(before) - rho_EE(after), Pa
};

inline constexpr double kStrainStep = 0.0005;  // 12 samples per dt_q = 0.006
inline constexpr double kDt = 0.005;           // s

inline void clock(Series& s, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) {
    s.time.push_back(10.0 + kDt * static_cast<double>(i));
    s.strain.push_back(0.001 + kStrainStep * static_cast<double>(i));
  }
}

struct SawtoothSpec {
  std::size_t n = 20000;
  double noise = 0.01;         // sigma of n_C noise per sample
  double snr_min = 8, snr_max = 20;  // jump sizes in units of the dn_C noise sigma*sqrt(2)
  double down_share = 0.5;     // fraction of Type-II (down) jumps
  std::size_t gap_min = 60, gap_max = 160;  // samples between jumps
  double drift = -2e-4;        // n_C per sample between jumps
  double rho_base = 50, rho_rise = 0.05, rho_noise = 0.01;  // Pa, Pa per sample, Pa
};

inline Series sawtooth(std::uint64_t seed, const SawtoothSpec& p) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::uniform_real_distribution<double> unif(0.0, 1.0);
  Series s;
  clock(s, p.n);
  std::size_t next = p.gap_min + static_cast<std::size_t>(unif(rng) * static_cast<double>(p.gap_max - p.gap_min));
  double level = 6.0, rho = p.rho_base;
  const double sigma_dn = p.noise * std::sqrt(2.0);
  for (std::size_t i = 0; i < p.n; ++i) {
    if (i == next && i + p.gap_min < p.n) {
      const double size = (p.snr_min + (p.snr_max - p.snr_min) * unif(rng)) * sigma_dn;
      const double j = unif(rng) < p.down_share ? -size : size;
      level += j;
      s.at.push_back(i);
      s.jump.push_back(j);
      s.energy_drop.push_back(rho - p.rho_base);
      rho = p.rho_base;
      next = i + p.gap_min + static_cast<std::size_t>(unif(rng) * static_cast<double>(p.gap_max - p.gap_min));
    } else if (i > 0) {
      level += p.drift;
      rho += p.rho_rise;
    }
    s.n_C.push_back(level + p.noise * gauss(rng));
    s.rho_EE.push_back(rho + p.rho_noise * gauss(rng));
    s.shear_stress.push_back(100.0 + gauss(rng));
  }
  return s;
}

struct NoiseSpec {
  std::size_t n = 20000;
  double noise = 0.01;
  double quantum = 0;  // > 0: n_C rounded to multiples of it
  double ar = 0;       // AR(1) coefficient of the n_C noise
};

inline Series pure_noise(std::uint64_t seed, const NoiseSpec& p) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  Series s;
  clock(s, p.n);
  double e = 0;
  for (std::size_t i = 0; i < p.n; ++i) {
    e = p.ar * e + std::sqrt(1 - p.ar * p.ar) * p.noise * gauss(rng);
    double v = 6.0 + e;
    if (p.quantum > 0) v = p.quantum * std::round(v / p.quantum);
    s.n_C.push_back(v);
    s.rho_EE.push_back(50.0 + 0.5 * gauss(rng));
    s.shear_stress.push_back(100.0 + gauss(rng));
  }
  return s;
}

// A record whose shear stage holds the series: a few preparation rows (stage 0) first, then
// one shear row per sample; a snapshot every snapshot_every shear samples. The other
// observables are plausible constants (mean_mu 0.9, inertia number 1e-4). extra: parameters
// stored besides derived/z0 and synthetic/kind.
inline void write_record(const std::string& path, const Series& s, std::size_t snapshot_every = 50,
                         double mean_mu = 0.9, const std::vector<formats::Parameter>& extra = {}) {
  formats::RecordHeader h;
  h.creator_version = "synthetic";
  h.config_text = "[synthetic]\n";
  h.parameters = {{"derived", "z0", "0.1", "m"}, {"synthetic", "kind", "sawtooth", ""}};
  h.parameters.insert(h.parameters.end(), extra.begin(), extra.end());
  for (std::int64_t k = 0; k < 3; ++k) {
    h.id.push_back(k);
    h.type.push_back(k == 0 ? 1 : static_cast<std::int32_t>(k + 2));
    h.radius.push_back(0.005);
  }
  h.n_mobile = 1;
  h.box_x = 0.06;
  h.box_y = 0.04;
  formats::RecordWriter w(path, h);
  std::vector<double> row(formats::kObsCount, 0.0);
  std::int64_t step = 0;
  for (int k = 0; k < 5; ++k) {
    row[formats::kNC] = 1.0;
    row[formats::kTopWallZ] = 0.2;
    w.append_sample(step, 0.001 * k, row.data(), 0);
    step += 100;
  }
  for (std::size_t i = 0; i < s.strain.size(); ++i) {
    std::fill(row.begin(), row.end(), 0.0);
    row[formats::kStrain] = s.strain[i];
    row[formats::kNC] = s.n_C[i];
    row[formats::kRhoEE] = s.rho_EE[i];
    row[formats::kShearStress] = s.shear_stress[i];
    row[formats::kNormalStress] = 1000.0;
    row[formats::kInertiaNumber] = 1e-4;
    row[formats::kMeanMu] = mean_mu;
    row[formats::kFracSliding] = 0.1;
    row[formats::kTopWallZ] = 0.1;
    w.append_sample(step, s.time[i], row.data(), 3);
    if (i % snapshot_every == 0) {
      formats::Snapshot snap;
      snap.step = step;
      snap.time = s.time[i];
      snap.strain = s.strain[i];
      snap.position.assign(9, 0.01);
      snap.velocity.assign(9, 0.0);
      snap.spin.assign(9, 0.0);
      w.append_snapshot(snap);
    }
    step += 100;
  }
  w.close();
}

}  // namespace synth
