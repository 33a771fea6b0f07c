#include "quakes/app/options.h"

#include <boost/program_options.hpp>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <stdexcept>
#include <type_traits>

#include "quakes/analysis/errors.h"

namespace po = boost::program_options;

namespace quakes {
namespace {

// Boost.Program_options (1.74) builds a message by replacing each %placeholder% of its
// template for as long as one is found, so an option text that holds a placeholder itself
// (--x%canonical_option%=1) made quakes hang (as shearsim, simulator/app/config.cpp, where
// fuzz/fuzz_ini found it). The copy stands a private character in for '%' in what is
// substituted and puts '%' back into the finished message.
struct DefusedPoError : po::error_with_option_name {
  static constexpr char kStandIn = '\x1f';
  explicit DefusedPoError(const po::error_with_option_name& e) : po::error_with_option_name(e) {
    for (auto& entry : m_substitutions) std::replace(entry.second.begin(), entry.second.end(), '%', kStandIn);
  }
};

std::string defused_message(const po::error_with_option_name& e) {
  std::string m = DefusedPoError(e).what();
  std::replace(m.begin(), m.end(), DefusedPoError::kStandIn, '%');
  return m;
}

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
    "  diagram     runs grouped into state-diagram points (phi, model, Sl or mu0): seeds combined (CSV)\n"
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

// Adds the option <section>.<key> bound to field, described by the parameters' own entries()
// (the text that the records and the catalog store), so that --help and the files say one
// thing. A key the parameters do not list is a programming error.
template <class Params>
ParamEntry param_entry(const Params& params, const std::string& key) {
  for (const ParamEntry& e : params.entries())
    if (e.key == key) return e;
  throw std::logic_error("option " + key + " has no parameter entry");
}
template <class Params, class T>
void add_param(po::options_description& d, const Params& params, T& field, const std::string& key) {
  const ParamEntry e = param_entry(params, key);
  d.add_options()((e.section + "." + key).c_str(), with_default(field), e.description.c_str());
}

}  // namespace

namespace {
// An output that is one of the input records would replace it: refused before anything runs.
void refuse_outputs_over_inputs(const Options& o) {
  namespace fs = std::filesystem;
  std::vector<std::pair<std::string, std::string>> outs = {
      {"--output (-o)", o.output}, {"--series", o.series_out}, {"--cdf", o.cdf_out}, {"--csv", o.csv_out}};
  if (o.command == "catalog" && o.csv_out.empty() && !o.output.empty())
    outs.push_back({"--csv (by default --output with .csv)", fs::path(o.output).replace_extension(".csv").string()});
  for (const auto& [name, out] : outs) {
    if (out.empty()) continue;
    for (const std::string& in : o.inputs) {
      std::error_code ea, eb;
      if (fs::weakly_canonical(out, ea) == fs::weakly_canonical(in, eb))
        throw InputError("quakes " + o.command + ": " + name + " '" + out + "' is the input record '" + in +
                         "'; writing there would replace the record: choose another path");
    }
  }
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
  const std::vector<std::string> known = {"increments", "detect", "regime", "spectrum", "stats",
                                          "catalog", "summary", "export", "diagram"};
  if (std::find(known.begin(), known.end(), o.command) == known.end())
    throw InputError("unknown command '" + o.command + "' (expected increments, detect, regime, spectrum, stats, "
                     "catalog, summary, export or diagram; see quakes --help)");
  const std::string& c = o.command;
  const bool uses_inc = c != "spectrum", uses_det = c != "spectrum" && c != "increments";
  const bool many_inputs = c == "summary" || c == "diagram";
  const bool uses_steady = c == "regime" || c == "summary" || c == "catalog" || c == "diagram";
  const bool uses_reg = c == "regime" || c == "summary" || c == "diagram";
  const bool uses_spec = c == "spectrum", uses_stats = c == "stats";

  std::string sweep;
  po::options_description general("general");
  general.add_options()("help,h", "this help")("output,o", po::value(&o.output),
                                                c == "catalog"   ? "HDF5 catalog to write (required)"
                                                : c == "export"  ? "directory to write (default: <record stem>_export)"
                                                : c == "diagram" ? "CSV file to write instead of stdout"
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
  add_param(inc, o.inc, o.inc.dt_q, "dt_q");
  add_param(inc, o.inc, o.inc.min_lags, "min_lags");
  add_param(inc, o.inc, o.inc.drop_level, "drop_level");
  add_param(inc, o.inc, o.inc.confidence, "confidence");
  po::options_description det("detect");
  add_param(det, o.det, o.det.threshold, "threshold");
  add_param(det, o.det, o.det.merge_gap, "merge_gap");
  add_param(det, o.det, o.det.min_jump, "min_jump");
  add_param(det, o.det, o.det.pair_tolerance, "pair_tolerance");
  add_param(det, o.det, o.det.pair_min_share, "pair_min_share");
  add_param(det, o.det, o.det.pair_window_cap, "pair_window_cap");
  po::options_description reg("regime");
  add_param(reg, o.reg, o.reg.quake_fraction, "quake_fraction");
  add_param(reg, o.reg, o.reg.min_events, "min_events");
  add_param(reg, o.reg, o.reg.min_rate, "min_rate");
  add_param(reg, o.reg, o.reg.type_fraction, "type_fraction");
  add_param(reg, o.reg, o.reg.mu_split, "mu_split");
  add_param(reg, o.reg, o.reg.release_type_sigma, "release_type_sigma");
  po::options_description sty("steady state and quasi-static check");
  add_param(sty, o.steady, o.steady.block, "block");
  add_param(sty, o.steady, o.steady.batches, "batches");
  add_param(sty, o.steady, o.steady.batch, "batch");
  add_param(sty, o.steady, o.steady.window, "window");
  add_param(sty, o.steady, o.steady.inertia_limit, "inertia_limit");
  add_param(sty, o.steady, o.steady.inertia_fraction, "inertia_fraction");
  po::options_description spec("spectrum");
  add_param(spec, o.spec, o.spec.segments, "segments");
  add_param(spec, o.spec, o.spec.overlap, "overlap");
  add_param(spec, o.spec, o.spec.window, "window");
  add_param(spec, o.spec, o.spec.detrend, "detrend");
  po::options_description st("stats");
  add_param(st, o.stats, o.stats.p_precision, "p_precision");
  add_param(st, o.stats, o.stats.error_resamples, "error_resamples");
  add_param(st, o.stats, o.stats.seed, "seed");
  add_param(st, o.stats, o.stats.min_samples, "min_samples");
  add_param(st, o.stats, o.stats.xmin_method, "xmin_method");
  add_param(st, o.stats, o.stats.xmin, "xmin");
  add_param(st, o.stats, o.stats.finite_size_correction, "finite_size_correction");
  add_param(st, o.stats, o.stats.llr_significance, "llr_significance");
  add_param(st, o.stats, o.stats.mc_energy, "mc_energy");
  st.add_options()("stats.sweep", po::value(&sweep)->default_value("3,4,5,6,8,10"),
                   param_entry(o.stats, "sweep").description.c_str());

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
  } catch (const po::error_with_option_name& e) {
    throw InputError(defused_message(e) + " (see quakes " + c + " --help)");
  } catch (const po::error& e) {
    throw InputError(std::string(e.what()) + " (see quakes " + c + " --help)");
  }
  if (vm.count("help")) {
    std::ostringstream ss;
    ss << "usage: quakes " << c << " [options] RECORD" << (many_inputs ? "..." : "")
       << (c == "export" ? " (--event K | --all)" : "") << "\n" << all;
    o.help = true;
    o.help_text = ss.str();
    return o;
  }
  if (uses_stats) o.stats.sweep = parse_list(sweep, "stats.sweep");
  if (o.inputs.empty()) throw InputError("quakes " + c + ": no input record given");
  if (!many_inputs && o.inputs.size() > 1)
    throw InputError("quakes " + c + " takes one record (got " + std::to_string(o.inputs.size()) + ")");
  if (c == "catalog" && o.output.empty()) throw InputError("quakes catalog: --output (-o) is required");
  refuse_outputs_over_inputs(o);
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
