#include "quakes/app/options.h"

#include <boost/program_options.hpp>

#include <cstdlib>
#include <sstream>
#include <type_traits>

#include "quakes/analysis/errors.h"

namespace po = boost::program_options;

namespace quakes {
namespace {

const char* kUsage =
    "usage: quakes <command> [options] RECORD...\n"
    "commands:\n"
    "  increments  dn_C, drho_EE over dt_q; C(drho_EE, dn_C); CDF of drho_EE/mean at 0 (JSON)\n"
    "  detect      quake events from jumps of n_C (CSV event table)\n"
    "  regime      regime label with the numbers that decided it (JSON)\n"
    "  spectrum    Welch PSDs of n_C, rho_EE and the wall shear stress (CSV)\n"
    "  stats       CCDFs, power-law fits, model comparison, b-value, threshold sweep (JSON)\n"
    "  catalog     HDF5 event catalog and its CSV twin\n"
    "  summary     one line per run; --json: one JSON object per run\n"
    "  export      particles of events before and after (extended XYZ, LAMMPS dumps) for OVITO\n"
    "`quakes <command> --help` lists the options of a command.";

std::vector<double> parse_list(const std::string& text, const std::string& name) {
  std::vector<double> v;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    char* end = nullptr;
    const double x = std::strtod(item.c_str(), &end);
    if (item.empty() || end == item.c_str() || *end != '\0')
      throw InputError(name + " must be a comma-separated list of numbers (got '" + text + "')");
    v.push_back(x);
  }
  if (v.empty()) throw InputError(name + " must list at least one number (got '" + text + "')");
  return v;
}

// An option bound to x, with x's current value as its default, shown as the text that reads
// back exactly (exact_text for numbers, true/false for switches).
template <class T>
po::typed_value<T>* with_default(T& x) {
  if constexpr (std::is_same_v<T, bool>) return po::value(&x)->default_value(x, x ? "true" : "false");
  else if constexpr (std::is_floating_point_v<T>) return po::value(&x)->default_value(x, exact_text(x));
  else return po::value(&x)->default_value(x);
}

}  // namespace

Options parse_command_line(int argc, char** argv) {
  Options o;
  if (argc < 2) throw InputError("no command given (see quakes --help)");
  o.command = argv[1];
  if (o.command == "--help" || o.command == "-h" || o.command == "help") {
    o.help = true;
    o.help_text = kUsage;
    return o;
  }
  const std::vector<std::string> known = {"increments", "detect", "regime", "spectrum", "stats", "catalog", "summary", "export"};
  if (std::find(known.begin(), known.end(), o.command) == known.end())
    throw InputError("unknown command '" + o.command + "' (expected increments, detect, regime, spectrum, stats, "
                     "catalog, summary or export; see quakes --help)");
  const std::string& c = o.command;
  const bool uses_inc = c != "spectrum", uses_det = c != "spectrum" && c != "increments";
  const bool uses_steady = c == "regime" || c == "summary" || c == "catalog";
  const bool uses_reg = c == "regime" || c == "summary", uses_spec = c == "spectrum", uses_stats = c == "stats";

  std::string sweep;
  po::options_description general("general");
  general.add_options()("help,h", "this help")("output,o", po::value(&o.output),
                                                c == "catalog"  ? "HDF5 catalog to write (required)"
                                                : c == "export" ? "directory to write (default: <record stem>_export)"
                                                                : "file to write instead of stdout");
  if (c == "increments")
    general.add_options()("series", po::value(&o.series_out), "CSV of the increment series to write")(
        "cdf", po::value(&o.cdf_out), "CSV of the CDF of drho_EE/mean(rho_EE) to write");
  if (c == "catalog") general.add_options()("csv", po::value(&o.csv_out), "CSV twin (default: output with .csv)");
  if (c == "summary") general.add_options()("json", po::bool_switch(&o.json), "one JSON object per run");
  if (c == "export")
    general.add_options()("event", po::value(&o.event), "the event to export (its index in `quakes detect`, from 0)")(
        "all", po::bool_switch(&o.all_events), "export every event that has snapshots on both sides");

  po::options_description inc("increments");
  inc.add_options()("increments.dt_q", with_default(o.inc.dt_q),
                    "increment interval, a strain step")(
      "increments.min_lags", with_default(o.inc.min_lags),
      "refuse series shorter than this many intervals")(
      "increments.drop_level", with_default(o.inc.drop_level),
      "level of drho_EE/mean(rho_EE) for frac_below")(
      "increments.confidence", with_default(o.inc.confidence),
      "confidence of the interval of the CDF at 0");
  po::options_description det("detect");
  det.add_options()("detect.threshold", with_default(o.det.threshold),
                    "jump threshold in units of 1.4826 MAD(dn_C)")(
      "detect.merge_gap", with_default(o.det.merge_gap),
      "strain gap below which same-sign jumps are one event")(
      "detect.min_jump", with_default(o.det.min_jump),
      "absolute floor of the threshold on |dn_C - median| (0 = none)")(
      "detect.pair_tolerance", with_default(o.det.pair_tolerance),
      "t-/t+: shortest pair within this many noise scales of the largest rise")(
      "detect.pair_min_share", with_default(o.det.pair_min_share),
      "t-/t+: and rising at least this share of it")(
      "detect.pair_window_cap", with_default(o.det.pair_window_cap),
      "longest window (samples) searched for the shortest pair");
  po::options_description reg("regime");
  reg.add_options()("regime.quake_fraction", with_default(o.reg.quake_fraction),
                    "frac_below at or above which a run is quaking")(
      "regime.min_events", with_default(o.reg.min_events),
      "fewest quakes for a quaking run")(
      "regime.min_rate", with_default(o.reg.min_rate),
      "fewest quakes per unit strain for a quaking run")(
      "regime.type_fraction", with_default(o.reg.type_fraction),
      "share of one type for a pure Type-I/II label")(
      "regime.mu_split", with_default(o.reg.mu_split),
      "mean mu between full friction (>=) and free slipping")(
      "regime.release_type_sigma",
      with_default(o.reg.release_type_sigma),
      "net n_C change (noise scales of dn_C) that types an energy release without an n_C jump");
  po::options_description sty("steady state and quasi-static check");
  sty.add_options()("steady.block", with_default(o.steady.block),
                    "strain width of the reported windows (means and errors along the run)")(
      "steady.batches", with_default(o.steady.batches),
      "batches per window for its batch-means error")(
      "steady.batch", with_default(o.steady.batch),
      "strain width of the batch means the MSER truncation works on")(
      "steady.window", with_default(o.steady.window),
      "strain of the final averaging window")(
      "steady.inertia_limit",
      with_default(o.steady.inertia_limit),
      "quasi-static bound on the inertia number")(
      "steady.inertia_fraction",
      with_default(o.steady.inertia_fraction),
      "largest fraction of shear samples above inertia_limit for a quasi-static run");
  po::options_description spec("spectrum");
  spec.add_options()("spectrum.segments", with_default(o.spec.segments),
                     "Welch segments")(
      "spectrum.overlap", with_default(o.spec.overlap), "segment overlap fraction")(
      "spectrum.window", with_default(o.spec.window), "hann | boxcar")(
      "spectrum.detrend", with_default(o.spec.detrend), "linear | constant | none");
  po::options_description st("stats");
  st.add_options()("stats.p_precision", with_default(o.stats.p_precision),
                   "bootstrap p-value precision (0.25/eps^2 replicates); 0 skips")(
      "stats.error_resamples", with_default(o.stats.error_resamples),
      "bootstrap resamples for the error of alpha; 0 skips")(
      "stats.seed", with_default(o.stats.seed), "bootstrap seed")(
      "stats.min_samples", with_default(o.stats.min_samples),
      "fewest positive values for a fit")(
      "stats.xmin_method", with_default(o.stats.xmin_method),
      "linear | stratified")(
      "stats.xmin", with_default(o.stats.xmin),
      "fixed x_min of the power-law fits; 0 = chosen by the KS distance")(
      "stats.finite_size_correction",
      with_default(o.stats.finite_size_correction),
      "plfit's finite-size correction")(
      "stats.llr_significance", with_default(o.stats.llr_significance),
      "Vuong p below which a preference is reported")(
      "stats.mc_energy", with_default(o.stats.mc_energy),
      "energy of completeness for the b-value (J, or Pa without volume); 0 = fitted x_min")(
      "stats.sweep", po::value(&sweep)->default_value("3,4,5,6,8,10"), "detection thresholds of the sweep");

  po::options_description all("quakes " + c);
  all.add(general);
  if (uses_inc) all.add(inc);
  if (uses_det) all.add(det);
  if (uses_reg) all.add(reg);
  if (uses_steady) all.add(sty);
  if (uses_spec) all.add(spec);
  if (uses_stats) all.add(st);
  po::options_description hidden;
  hidden.add_options()("input", po::value(&o.inputs));
  po::options_description parse;
  parse.add(all).add(hidden);
  po::positional_options_description pos;
  pos.add("input", -1);

  po::variables_map vm;
  try {
    po::store(po::command_line_parser(argc - 1, argv + 1).options(parse).positional(pos).run(), vm);
    po::notify(vm);
  } catch (const po::error& e) {
    throw InputError(std::string(e.what()) + " (see quakes " + c + " --help)");
  }
  if (vm.count("help")) {
    std::ostringstream ss;
    ss << "usage: quakes " << c << " [options] RECORD" << (c == "summary" ? "..." : "")
       << (c == "export" ? " (--event K | --all)" : "") << "\n" << all;
    o.help = true;
    o.help_text = ss.str();
    return o;
  }
  if (uses_stats) o.stats.sweep = parse_list(sweep, "stats.sweep");
  if (o.inputs.empty()) throw InputError("quakes " + c + ": no input record given");
  if (c != "summary" && o.inputs.size() > 1)
    throw InputError("quakes " + c + " takes one record (got " + std::to_string(o.inputs.size()) + ")");
  if (c == "catalog" && o.output.empty()) throw InputError("quakes catalog: --output (-o) is required");
  if (c == "export") {
    const bool one = vm.count("event") > 0;
    if (one == o.all_events) throw InputError("quakes export: give exactly one of --event K and --all");
    if (one && o.event < 0) throw InputError("quakes export: --event must be >= 0 (got " + std::to_string(o.event) + ")");
  }
  o.inc.validate();
  o.det.validate();
  o.reg.validate();
  o.steady.validate();
  o.spec.validate();
  o.stats.validate();
  return o;
}

}  // namespace quakes
