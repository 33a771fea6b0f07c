#include "simulator/app/accuracy.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include <boost/program_options.hpp>

#include "formats/checkpoint.h"
#include "simulator/app/run.h"
#include "simulator/protocol/protocol.h"
#include "simulator/record/recorder.h"

namespace po = boost::program_options;

namespace sim {

namespace {

struct MeanSe {
  double mean = NAN, se = NAN;
};

MeanSe batch_means(const std::vector<double>& x, int batches) {
  MeanSe r;
  if (x.empty()) return r;
  double s = 0;
  for (double v : x) s += v;
  r.mean = s / static_cast<double>(x.size());
  const std::size_t per = x.size() / static_cast<std::size_t>(batches);
  if (per == 0 || batches < 2) return r;
  std::vector<double> m;
  for (int b = 0; b < batches; ++b) {
    double bs = 0;
    for (std::size_t k = 0; k < per; ++k) bs += x[static_cast<std::size_t>(b) * per + k];
    m.push_back(bs / static_cast<double>(per));
  }
  double mm = 0;
  for (double v : m) mm += v;
  mm /= static_cast<double>(m.size());
  double var = 0;
  for (double v : m) var += (v - mm) * (v - mm);
  var /= static_cast<double>(m.size() - 1);
  r.se = std::sqrt(var / static_cast<double>(m.size()));
  return r;
}

struct Row {
  double dt = 0;      // s: the fixed dt, or under dt = auto the mean dt taken
  double safety = 0;  // integration.dt_safety of a dt = auto run, 0 for a fixed dt
  std::string status = "ok";
  std::int64_t steps = 0;
  double wall = 0, per_strain = 0;
  MeanSe nc, rho, tau;
  double spec_residual = NAN, integration_residual = NAN, max_margin = 0;
  double max_network_margin = 0;  // largest particle_stability_margin at a sample
};

// One run from ck: a fixed dt (safety 0), or dt = auto with that safety (dt then unused).
Row run_one(const formats::CheckpointData& ck, const Config& c, double dt, double safety, const AccuracyOptions& o) {
  Row row;
  row.dt = dt;
  row.safety = safety;
  std::unique_ptr<Engine> e;
  try {
    e = engine_from_checkpoint(ck, safety > 0 ? c.dt_prepare : dt, c.skin, c.max_overlap_ratio, c.contact,
                               [&](Engine& m) { m.n_threads = o.threads; });
  } catch (const std::invalid_argument& err) {
    row.status = std::string("refused: ") + err.what();
    return row;
  }
  const double z = e->walls.top_z;
  // the same shear stage as a run's (protocol.h), one segment, no checkpoints
  Segment g{"shear", kStageShear, dt, 0, c.wall_speed, Segment::End::kSteps, 0, 0, {}};
  if (safety > 0) {
    g.end = Segment::End::kIntervals;
    g.dt = e->dt;
    g.n_intervals = o.samples;
    g.interval = o.strain / o.samples * z / c.wall_speed;
    g.dt_safety = safety;
  } else {
    g.n_steps = static_cast<std::int64_t>(std::ceil(o.strain * z / (c.wall_speed * dt) - 1e-9));
  }
  Config rc = c;
  rc.sample_every = safety > 0 ? 0 : std::max<std::int64_t>(1, g.n_steps / o.samples);
  rc.snapshot_every = 0;
  Recorder rec(rc, nullptr);
  std::vector<double> nc, rho, tau;
  rec.set_on_sample([&](const Engine&, const double* r) {
    nc.push_back(r[formats::kNC]);
    rho.push_back(r[formats::kRhoEE]);
    tau.push_back(r[formats::kShearStress]);
    row.max_margin = std::max(row.max_margin, r[formats::kStabilityMargin]);
    row.max_network_margin = std::max(row.max_network_margin, r[formats::kParticleStabilityMargin]);
  });
  Audit audit;
  {  // the balance starts from the energies of the restored state, not of the first sample
    StepTally t0;
    ContactSink unused;
    e->collect_contacts(unused, t0);
    const StepTally keep = e->tally;
    e->tally = t0;
    const Energies en = Recorder::energies(*e);
    e->tally = keep;
    audit.e_ref = en.e_n + en.e_t + en.e_k;
    audit.e_t_ref = en.e_t;
    audit.e_ref_set = true;
  }
  const std::int64_t step0 = e->step_count;
  const double time0 = e->time;
  RunState rs;
  rs.strain = ck.strain;
  rs.audit = audit;
  RunIo io;
  io.monitor_every = c.monitor_every;
  io.progress_seconds = 0;
  const auto t0 = std::chrono::steady_clock::now();
  try {
    run_protocol(e, {g}, rs, rec, io);
  } catch (const NumericalError& err) {
    row.status = std::string("failed: ") + err.what();
  }
  audit = rs.audit;
  row.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  row.steps = e->step_count - step0;
  if (safety > 0 && row.steps > 0) row.dt = (e->time - time0) / static_cast<double>(row.steps);
  row.per_strain = row.wall / o.strain;
  row.nc = batch_means(nc, o.batches);
  row.rho = batch_means(rho, o.batches);
  row.tau = batch_means(tau, o.batches);
  StepTally t;
  ContactSink sink;
  e->collect_contacts(sink, t);
  e->tally = t;
  const AuditBalance b = balance(audit, Recorder::energies(*e));
  row.spec_residual = b.spec_residual;
  row.integration_residual = b.integration_residual;
  return row;
}

std::vector<double> parse_list(const std::string& s, const char* option = "--dt",
                               const char* what = "positive times in s") {
  std::vector<double> v;
  std::stringstream in(s);
  for (std::string item; std::getline(in, item, ',');) {
    std::size_t used = 0;
    double x = 0;
    try {
      x = std::stod(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != item.size() || !(x > 0))
      throw std::invalid_argument(std::string(option) + " must be a comma-separated list of " + what + " (got '" + s + "')");
    v.push_back(x);
  }
  std::sort(v.begin(), v.end());
  return v;
}

}  // namespace

AccuracyOptions parse_accuracy_options(int argc, const char* const* argv, bool* help, std::string* help_text) {
  AccuracyOptions o;
  std::string dts = "1e-5,2e-5,5e-5,1e-4,2e-4,5e-4";
  std::string autos;
  po::options_description d(
      "shearsim accuracy: the same state sheared by the same strain at several time steps.\n"
      "Any --section.key=value scene option overrides the checkpoint's configuration");
  d.add_options()("help,h", "this list")("from", po::value<std::string>(&o.from), "checkpoint to start from (required)")(
      "strain", po::value<double>(&o.strain)->default_value(o.strain), "strain sheared per run [1; > 0]")(
      "dt", po::value<std::string>(&dts)->default_value(dts), "time steps [s; comma-separated, > 0]; the smallest is the reference")(
      "auto", po::value<std::string>(&autos),
      "also runs with integration.dt = auto at these dt_safety values [1; comma-separated, in (0, 1)], one sample "
      "interval per sample")(
      "samples", po::value<int>(&o.samples)->default_value(o.samples), "samples per run [1; >= 20]")(
      "batches", po::value<int>(&o.batches)->default_value(o.batches), "blocks of the batch-means error [1; >= 2]")(
      "threads", po::value<int>(&o.threads)->default_value(o.threads), "threads of the force passes [1; >= 1]")(
      "csv", po::value<std::string>(&o.csv), "write the table as CSV here")(
      "plot", po::value<std::string>(&o.plot), "write a PNG of error against wall time here (python3-matplotlib)");
  po::variables_map vm;
  try {
    auto parsed = po::command_line_parser(argc, argv).options(d).allow_unregistered().run();
    po::store(parsed, vm);
    po::notify(vm);
    for (const auto& opt : parsed.options)
      if (opt.unregistered) {
        for (const auto& tok : opt.original_tokens) {
          const std::string t = tok.rfind("--", 0) == 0 ? tok.substr(2) : tok;
          if (t.find('=') == std::string::npos || t.find('.') == std::string::npos)
            throw std::invalid_argument("unknown option '" + tok + "' (scene overrides are --section.key=value)");
          o.overrides.push_back(t);
        }
      }
  } catch (const std::invalid_argument&) {
    throw;
  } catch (const std::exception& e) {
    throw std::invalid_argument(std::string("bad option: ") + e.what());
  }
  if (vm.count("help")) {
    std::ostringstream s;
    s << d;
    *help = true;
    *help_text = s.str();
    return o;
  }
  *help = false;
  if (o.from.empty()) throw std::invalid_argument("--from must name a checkpoint (got nothing)");
  if (!(o.strain > 0)) throw std::invalid_argument("--strain must be > 0 (got " + std::to_string(o.strain) + ")");
  if (o.samples < 20) throw std::invalid_argument("--samples must be >= 20 (got " + std::to_string(o.samples) + ")");
  if (o.batches < 2 || o.batches > o.samples)
    throw std::invalid_argument("--batches must be in [2, samples] (got " + std::to_string(o.batches) + ")");
  if (o.threads < 1) throw std::invalid_argument("--threads must be >= 1 (got " + std::to_string(o.threads) + ")");
  o.dts = parse_list(dts);
  if (!autos.empty()) {
    o.safeties = parse_list(autos, "--auto", "values in (0, 1)");
    for (double v : o.safeties)
      if (!(v < 1)) throw std::invalid_argument("--auto must list values in (0, 1) (got '" + autos + "')");
  }
  return o;
}

int run_accuracy(const AccuracyOptions& o) {
  const formats::CheckpointData ck = formats::read_checkpoint(o.from);
  const Config c = checkpoint_config(ck.config_text, o.overrides, nullptr);
  std::printf("accuracy study from %s: model %s, phi %.4f, %lld mobile spheres, strain %g per run, U = %g m/s\n",
              o.from.c_str(), c.contact.model.c_str(), c.phi, static_cast<long long>(ck.n_mobile), o.strain, c.wall_speed);
  std::vector<Row> rows;
  for (double dt : o.dts) {
    std::fprintf(stderr, "[accuracy] dt = %g s ...\n", dt);
    rows.push_back(run_one(ck, c, dt, 0, o));
    std::fprintf(stderr, "[accuracy] dt = %g s: %s, %.1f s\n", dt, rows.back().status.c_str(), rows.back().wall);
  }
  for (double safety : o.safeties) {
    std::fprintf(stderr, "[accuracy] dt = auto, safety %g ...\n", safety);
    rows.push_back(run_one(ck, c, 0, safety, o));
    std::fprintf(stderr, "[accuracy] dt = auto, safety %g: %s, mean dt %g s, %.1f s\n", safety,
                 rows.back().status.c_str(), rows.back().dt, rows.back().wall);
  }
  const Row& ref = rows.front();
  auto err = [](const MeanSe& a, const MeanSe& r) { return std::abs(a.mean - r.mean); };
  auto tol = [](const MeanSe& a, const MeanSe& r) { return 2 * std::sqrt(a.se * a.se + r.se * r.se); };
  std::printf("%-9s %-8s %-6s %9s %9s %10s | %9s %8s %8s | %10s %9s %9s | %10s %9s %9s | %10s %10s %7s %7s\n", "dt_s",
              "dt_mode", "status", "steps", "wall_s", "s/strain", "n_C", "se", "|err|", "rho_EE_Pa", "se", "|err|",
              "tau_Pa", "se", "|err|", "E_resid", "int_resid", "margin", "net_mrg");
  double recommended = NAN;
  std::ofstream csv;
  if (!o.csv.empty()) {
    csv.open(o.csv);
    if (!csv) throw std::runtime_error("--csv: cannot write '" + o.csv + "'");
    csv.precision(10);
    csv << "dt_s,status,steps,wall_s,wall_s_per_strain,mean_nC,se_nC,err_nC,mean_rhoEE_Pa,se_rhoEE,err_rhoEE,"
           "mean_shear_stress_Pa,se_shear_stress,err_shear_stress,energy_residual,integration_residual,max_margin,"
           "dt_safety,max_network_margin\n";
  }
  for (const Row& r : rows) {
    const bool ok = r.status == "ok";
    char mode[32];
    if (r.safety > 0) std::snprintf(mode, sizeof mode, "auto%g", r.safety);
    else std::snprintf(mode, sizeof mode, "fixed");
    std::printf("%-9.3g %-8s %-6s %9lld %9.1f %10.1f | %9.5f %8.2g %8.2g | %10.4g %9.2g %9.2g | %10.4g %9.2g %9.2g | %10.2e %10.2e %7.3f %7.3f\n",
                r.dt, mode, ok ? "ok" : r.status.substr(0, 6).c_str(), static_cast<long long>(r.steps), r.wall, r.per_strain,
                r.nc.mean, r.nc.se, err(r.nc, ref.nc), r.rho.mean, r.rho.se, err(r.rho, ref.rho), r.tau.mean, r.tau.se,
                err(r.tau, ref.tau), r.spec_residual, r.integration_residual, r.max_margin, r.max_network_margin);
    if (!ok) std::printf("          %s\n", r.status.c_str());
    if (ok && r.safety == 0 && ref.status == "ok" && err(r.nc, ref.nc) <= tol(r.nc, ref.nc) && err(r.rho, ref.rho) <= tol(r.rho, ref.rho) &&
        err(r.tau, ref.tau) <= tol(r.tau, ref.tau))
      recommended = r.dt;
    if (csv)
      csv << r.dt << "," << (ok ? "ok" : "not_ok") << "," << r.steps << "," << r.wall << "," << r.per_strain << ","
          << r.nc.mean << "," << r.nc.se << "," << err(r.nc, ref.nc) << "," << r.rho.mean << "," << r.rho.se << ","
          << err(r.rho, ref.rho) << "," << r.tau.mean << "," << r.tau.se << "," << err(r.tau, ref.tau) << ","
          << r.spec_residual << "," << r.integration_residual << "," << r.max_margin << "," << r.safety << "," << r.max_network_margin << "\n";
  }
  if (std::isfinite(recommended))
    std::printf("recommended dt: %g s (largest whose n_C, rho_EE and shear-stress means stay within 2 combined standard "
                "errors of the dt = %g s run)\n", recommended, ref.dt);
  else
    std::printf("no dt passed the comparison\n");
  if (csv) {
    csv.close();
    std::printf("table written to %s\n", o.csv.c_str());
  }
  if (!o.plot.empty()) {
    if (o.csv.empty()) throw std::invalid_argument("--plot needs --csv (the plot is drawn from the CSV)");
    const std::string cmd = "/usr/bin/python3 " + std::string(SOURCE_DIR) + "/scripts/plot_accuracy.py '" + o.csv +
                            "' '" + o.plot + "'";
    if (std::system(cmd.c_str()) != 0) std::fprintf(stderr, "shearsim accuracy: plotting failed (%s)\n", cmd.c_str());
    else std::printf("plot written to %s\n", o.plot.c_str());
  }
  return 0;
}

}  // namespace sim
